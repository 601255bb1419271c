//! The Robotiq URCap socket client against the emulated gripper: activation, closing onto an object and onto
//! nothing, faults, and malformed replies.

use std::time::Duration;

use binpick::hw::robotiq::{
    GripperStatus, ObjectStatus, RobotiqClient, RobotiqEmulator, RobotiqEmulatorConfig, RobotiqError, RobotiqTiming,
    Var,
};

async fn gripper(object_at: Option<u8>) -> (RobotiqEmulator, RobotiqClient) {
    let emu = RobotiqEmulator::start(RobotiqEmulatorConfig { object_at, ..Default::default() }).await.unwrap();
    let client = RobotiqClient::connect(emu.addr(), RobotiqTiming::default()).await.unwrap();
    (emu, client)
}

#[tokio::test]
async fn activates_then_closes_onto_an_object_and_opens_again() {
    let (emu, mut client) = gripper(Some(140)).await;
    assert_eq!(client.get(Var::Pos).await.unwrap(), None, "position is not readable before activation");
    client.activate().await.unwrap();
    assert_eq!(client.status().await.unwrap(), Some(GripperStatus::Active));
    let sent = emu.received();
    let reset = sent.iter().position(|l| l == "SET ACT 0").expect("reset first");
    let act = sent.iter().position(|l| l == "SET ACT 1").expect("then activate");
    assert!(reset < act, "{sent:?}");

    let status = client.close(255, 50).await.unwrap();
    assert_eq!(status, ObjectStatus::StoppedClosing);
    assert!(status.holds_object());
    assert_eq!(client.get(Var::Pos).await.unwrap(), Some(140), "the fingers stopped on the object");
    assert!(emu.received().contains(&"SET POS 255 SPE 255 FOR 50 GTO 1".to_string()));

    assert_eq!(client.open(255, 50).await.unwrap(), ObjectStatus::AtPosition);
    assert_eq!(emu.position(), 0.0);
}

#[tokio::test]
async fn closing_on_nothing_reaches_the_end_of_the_stroke() {
    let (emu, mut client) = gripper(None).await;
    client.activate().await.unwrap();
    let status = client.move_to(200, 255, 10).await.unwrap();
    assert_eq!(status, ObjectStatus::AtPosition);
    assert!(!status.holds_object());
    assert_eq!(emu.position(), 200.0);
}

#[tokio::test]
async fn moving_before_activation_and_injected_faults_are_errors() {
    let (emu, mut client) = gripper(None).await;
    let e = client.move_to(100, 255, 10).await.unwrap_err();
    assert!(matches!(e, RobotiqError::Fault { code: 7 }), "{e}");

    client.activate().await.unwrap();
    emu.inject_fault(0x0b);
    let e = client.move_to(100, 255, 10).await.unwrap_err();
    assert!(matches!(e, RobotiqError::Fault { code: 0x0b }), "{e}");
}

#[tokio::test]
async fn a_silent_or_garbled_server_is_an_error() {
    // A server that answers GET with garbage and stays silent on SET.
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let server = tokio::spawn(async move {
        use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
        let (s, _) = listener.accept().await.unwrap();
        let (rd, mut wr) = s.into_split();
        let mut lines = BufReader::new(rd).lines();
        while let Ok(Some(line)) = lines.next_line().await {
            if line.starts_with("GET") {
                wr.write_all(b"POS banana\n").await.unwrap();
            }
        }
    });
    let timing = RobotiqTiming { reply_timeout: Duration::from_millis(200), ..Default::default() };
    let mut client = RobotiqClient::connect(addr, timing).await.unwrap();
    let e = client.get(Var::Pos).await.unwrap_err();
    assert!(matches!(&e, RobotiqError::BadReply { reply, .. } if reply == "POS banana"), "{e}");
    let e = client.set(&[(Var::Act, 1)]).await.unwrap_err();
    assert!(matches!(&e, RobotiqError::Timeout { command, .. } if command == "SET ACT 1"), "{e}");
    server.abort();
}
