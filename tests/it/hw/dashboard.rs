//! The dashboard client against the dashboard emulator, which drives the same emulated controller the RTDE stream
//! reports: power-up, program load / play / stop, protective-stop unlock, and refusals as errors.

use std::time::{Duration, Instant};

use binpick::hw::dashboard::{Command, DashboardClient, DashboardEmulator, DashboardError};
use binpick::hw::rtde::{ClientConfig, Emulator, EmulatorConfig, RobotMode, RtdeClient, RuntimeState, SafetyMode};

const PATIENCE: Duration = Duration::from_secs(5);

async fn cell(mode: RobotMode) -> (Emulator, DashboardEmulator, DashboardClient) {
    let rtde = Emulator::start(EmulatorConfig { initial_robot_mode: mode, ..EmulatorConfig::cb3() }).await.unwrap();
    let dash = DashboardEmulator::start(rtde.controller(), &["binpick.urp"]).await.unwrap();
    let client = DashboardClient::connect(dash.addr(), PATIENCE).await.expect("greeting accepted");
    (rtde, dash, client)
}

#[tokio::test]
async fn powers_up_loads_and_plays_and_rtde_sees_it() {
    let (rtde, dash, mut client) = cell(RobotMode::PowerOff).await;
    assert_eq!(client.robot_mode().await.unwrap(), RobotMode::PowerOff);
    // Brakes cannot release without power: the mode stays.
    client.brake_release().await.unwrap();
    assert_eq!(client.robot_mode().await.unwrap(), RobotMode::PowerOff);

    client.power_on().await.unwrap();
    assert_eq!(client.robot_mode().await.unwrap(), RobotMode::Idle);
    client.brake_release().await.unwrap();
    assert_eq!(client.robot_mode().await.unwrap(), RobotMode::Running);

    let e = client.play().await.unwrap_err();
    assert!(matches!(&e, DashboardError::Refused { command, .. } if command == "play"), "nothing loaded: {e}");
    let e = client.load("missing.urp").await.unwrap_err();
    assert!(e.to_string().contains("File not found: missing.urp"), "{e}");
    assert!(matches!(client.load("a\nstop.urp").await, Err(DashboardError::BadProgram { .. })));
    client.load("binpick.urp").await.unwrap();
    assert_eq!(dash.loaded_program().as_deref(), Some("binpick.urp"));
    client.play().await.unwrap();

    let mut rtde_client =
        RtdeClient::connect(rtde.addr(), ClientConfig { lost_after_periods: 25, ..ClientConfig::default() })
            .await
            .unwrap();
    rtde_client.setup_outputs(&["robot_mode", "runtime_state", "robot_status_bits"], 125.0).await.unwrap();
    rtde_client.start().await.unwrap();
    let s = rtde_client.next_state().await.unwrap();
    assert_eq!(s.robot_mode, Some(RobotMode::Running));
    assert_eq!(s.runtime_state, Some(RuntimeState::Playing));
    assert_eq!(s.robot_status_bits, Some(0b11), "powered, program running");

    client.stop().await.unwrap();
    let deadline = Instant::now() + PATIENCE;
    while rtde_client.next_state().await.unwrap().runtime_state != Some(RuntimeState::Stopped) {
        assert!(Instant::now() < deadline, "stop never showed in runtime_state");
    }
    assert!(dash.received().contains(&"power on".to_string()), "{:?}", dash.received());
}

#[tokio::test]
async fn unlock_protective_stop_only_from_a_protective_stop() {
    let (rtde, dash, mut client) = cell(RobotMode::Running).await;
    let e = client.unlock_protective_stop().await.unwrap_err();
    assert!(matches!(e, DashboardError::Refused { .. }), "no stop to unlock: {e}");
    rtde.inject_protective_stop();
    assert_eq!(client.safety_status().await.unwrap(), SafetyMode::ProtectiveStop);
    client.unlock_protective_stop().await.unwrap();
    assert_eq!(client.safety_status().await.unwrap(), SafetyMode::Normal);
    assert_eq!(dash.received().iter().filter(|l| *l == "unlock protective stop").count(), 2);
}

#[tokio::test]
async fn unknown_lines_and_a_wrong_greeting_are_errors() {
    let (_rtde, _dash, mut client) = cell(RobotMode::Running).await;
    let reply = client.send(&Command::Load(String::new())).await.unwrap();
    assert!(reply.starts_with("could not understand"), "{reply}");
    client.quit().await.unwrap();

    // A server that is not a dashboard server.
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let server = tokio::spawn(async move {
        use tokio::io::AsyncWriteExt;
        let (mut s, _) = listener.accept().await.unwrap();
        s.write_all(b"SSH-2.0-OpenSSH_9.6\n").await.unwrap();
        tokio::time::sleep(PATIENCE).await;
    });
    let e = DashboardClient::connect(addr, PATIENCE).await.err().expect("wrong greeting");
    assert!(matches!(&e, DashboardError::Greeting { got, .. } if got.starts_with("SSH")), "{e}");
    server.abort();
}
