//! The RTDE client against the in-process controller emulator: negotiation, recipes, streaming, inputs moving the
//! emulated joints, refusals, protective stop, link loss, and malformed packets from a server.

use std::time::{Duration, Instant};

use binpick::hw::rtde::{
    ClientConfig, Emulator, EmulatorConfig, InputRecipe, Protocol, RobotMode, RtdeClient, RtdeError, RtdeType,
    SafetyMode, Value,
};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

/// Generous limits: CI machines are loaded, and none of these tests is about timing.
const PATIENCE: Duration = Duration::from_secs(5);

fn config() -> ClientConfig {
    // 25 periods (200 ms at 125 Hz): a busy test machine must not look like a lost link.
    ClientConfig { lost_after_periods: 25, ..ClientConfig::default() }
}

async fn connect(emu: &Emulator) -> RtdeClient {
    RtdeClient::connect(emu.addr(), config()).await.expect("connect to the emulator")
}

const RECIPE: [&str; 5] = ["actual_q", "robot_mode", "safety_mode", "output_int_register_24", "timestamp"];

#[tokio::test]
async fn negotiates_v2_sets_up_a_recipe_and_streams_at_about_the_rate() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    emu.set_output_int_register(24, 42);
    let mut client = connect(&emu).await;
    assert_eq!(client.protocol(), Protocol::V2);
    assert_eq!(client.controller_version(), emu.config().controller_version);

    let recipe = client.setup_outputs(&RECIPE, 125.0).await.unwrap();
    assert_eq!(recipe.types, [RtdeType::Vector6d, RtdeType::Int32, RtdeType::Int32, RtdeType::Int32, RtdeType::Double]);
    assert!(recipe.id.is_some(), "protocol 2 numbers output recipes");
    client.start().await.unwrap();

    let window = Duration::from_millis(400);
    let begin = Instant::now();
    let mut count = 0u32;
    let mut last_time = f64::NEG_INFINITY;
    while begin.elapsed() < window {
        let s = client.next_state().await.unwrap();
        count += 1;
        assert_eq!(s.actual_q, Some(emu.config().initial_q));
        assert_eq!(s.robot_mode, Some(RobotMode::Running));
        assert_eq!(s.safety_mode, Some(SafetyMode::Normal));
        assert_eq!(s.output_int_registers.get(&24), Some(&42));
        let t = s.timestamp.unwrap();
        assert!(t > last_time, "controller time advances between packages: {t} after {last_time}");
        last_time = t;
    }
    // 125 Hz for 0.4 s is 50 packages. Loose bounds: a loaded machine delivers fewer, but never more than the rate
    // allows over the time that really passed.
    let elapsed = begin.elapsed().as_secs_f64();
    assert!(
        count >= 10 && f64::from(count) <= 125.0 * elapsed * 1.2 + 5.0,
        "{count} packages in {elapsed} s at 125 Hz"
    );
    assert!(client.packages_received() >= u64::from(count));
}

#[tokio::test]
async fn e_series_streams_at_500_hz_and_a_cb3_caps_500_at_its_rate_with_a_warning() {
    let emu = Emulator::start(EmulatorConfig::e_series()).await.unwrap();
    let mut client = connect(&emu).await;
    client.setup_outputs(&["actual_q"], 500.0).await.unwrap();
    client.start().await.unwrap();
    let begin = Instant::now();
    tokio::time::sleep(Duration::from_millis(400)).await;
    let fast = client.packages_received() as f64;
    let elapsed = begin.elapsed().as_secs_f64();
    // 200 expected; at most what 500 Hz allows, and (loosely) more than a 125 Hz stream would have managed.
    assert!(fast >= 30.0 && fast <= 500.0 * elapsed * 1.2 + 5.0, "{fast} packages in {elapsed} s at 500 Hz");

    let cb3 = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&cb3).await;
    client.setup_outputs(&["actual_q"], 500.0).await.unwrap();
    client.start().await.unwrap();
    client.next_state().await.unwrap();
    let warned = client.text_messages().iter().any(|m| m.message.contains("500") && m.message.contains("125"));
    assert!(warned, "the capped rate is reported in a text message: {:?}", client.text_messages());
}

#[tokio::test]
async fn input_double_registers_move_the_emulated_joints_at_bounded_speed() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    let registers: Vec<String> = (24..30).map(|i| format!("input_double_register_{i}")).collect();
    let names: Vec<&str> = registers.iter().map(String::as_str).collect();
    let inputs = client.setup_inputs(&names).await.unwrap();
    assert_eq!(inputs.types, [RtdeType::Double; 6]);
    client.setup_outputs(&["actual_q", "timestamp", "input_double_register_24"], 125.0).await.unwrap();
    client.start().await.unwrap();

    let q0 = emu.config().initial_q;
    let target: [f64; 6] = std::array::from_fn(|i| q0[i] + [0.3, -0.2, 0.1, 0.0, 0.05, 0.25][i]);
    client.send_inputs(&inputs, &target.map(Value::Double)).await.unwrap();

    let max_speed = emu.config().max_joint_speed;
    let deadline = Instant::now() + PATIENCE;
    let mut prev = client.next_state().await.unwrap();
    loop {
        let s = client.next_state().await.unwrap();
        let (q, p) = (s.actual_q.unwrap(), prev.actual_q.unwrap());
        let dt = s.timestamp.unwrap() - prev.timestamp.unwrap();
        for i in 0..6 {
            assert!((q[i] - p[i]).abs() <= max_speed * dt + 1e-9, "joint {i} moved {} in {dt} s", q[i] - p[i]);
        }
        if q.iter().zip(&target).all(|(a, b)| (a - b).abs() < 1e-9) {
            assert_eq!(s.input_double_registers.get(&24), Some(&target[0]), "the register reads back");
            break;
        }
        assert!(Instant::now() < deadline, "joints {q:?} never reached {target:?}");
        prev = s;
    }
    assert_eq!(emu.joints(), target);

    // A value of the wrong type is refused before anything is sent.
    let mut wrong = target.map(Value::Double).to_vec();
    wrong[2] = Value::Int32(1);
    let e = client.send_inputs(&inputs, &wrong).await.unwrap_err();
    assert!(e.to_string().contains("input_double_register_26"), "{e}");
}

#[tokio::test]
async fn unknown_variables_and_owned_registers_are_clear_errors() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    let e = client.setup_outputs(&["actual_q", "actual_joint_bogus"], 125.0).await.unwrap_err();
    assert!(matches!(&e, RtdeError::NotFound { names } if names == &["actual_joint_bogus"]), "{e}");
    assert!(e.to_string().contains("actual_joint_bogus"));
    let e = client.setup_inputs(&["output_int_register_24"]).await.unwrap_err();
    assert!(matches!(&e, RtdeError::NotFound { .. }), "outputs are not writable: {e}");
    // Without a valid output recipe there is nothing to start.
    assert!(matches!(client.start().await, Err(RtdeError::NotReady { .. })));

    client.setup_inputs(&["input_int_register_24"]).await.unwrap();
    let mut other = connect(&emu).await;
    let e = other.setup_inputs(&["input_int_register_25", "input_int_register_24"]).await.unwrap_err();
    assert!(matches!(&e, RtdeError::InUse { names } if names == &["input_int_register_24"]), "{e}");

    // The owner leaving frees the register.
    drop(client);
    let deadline = Instant::now() + PATIENCE;
    while emu.connections() > 1 {
        assert!(Instant::now() < deadline, "the emulator never noticed the closed connection");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    other.setup_inputs(&["input_int_register_24"]).await.unwrap();
}

#[tokio::test]
async fn an_injected_protective_stop_shows_in_the_decoded_state() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    client.setup_outputs(&["actual_q", "safety_mode", "safety_status_bits", "runtime_state"], 125.0).await.unwrap();
    client.start().await.unwrap();
    let s = client.next_state().await.unwrap();
    assert!(!s.is_protective_stopped(), "{s:?}");

    emu.inject_protective_stop();
    let deadline = Instant::now() + PATIENCE;
    let s = loop {
        let s = client.next_state().await.unwrap();
        if s.safety_mode != Some(SafetyMode::Normal) {
            break s;
        }
        assert!(Instant::now() < deadline, "the protective stop never showed");
    };
    assert_eq!(s.safety_mode, Some(SafetyMode::ProtectiveStop));
    assert_eq!(s.safety_status_bits.unwrap() & (1 << 2), 1 << 2, "bit 2 is the protective stop");
    assert!(s.is_protective_stopped());
}

#[tokio::test]
async fn a_closed_connection_is_reported_as_lost() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    let inputs = client.setup_inputs(&["input_int_register_30"]).await.unwrap();
    client.setup_outputs(&RECIPE, 125.0).await.unwrap();
    client.start().await.unwrap();
    client.next_state().await.unwrap();
    emu.disconnect_all();
    let result = tokio::time::timeout(PATIENCE, async {
        loop {
            if let Err(e) = client.next_state().await {
                return e;
            }
        }
    })
    .await
    .expect("the loss is detected");
    assert!(matches!(result, RtdeError::ConnectionLost { .. }), "{result}");
    let e = client.send_inputs(&inputs, &[Value::Int32(1)]).await.unwrap_err();
    assert!(matches!(e, RtdeError::ConnectionLost { .. }), "later calls fail the same way: {e}");
}

#[tokio::test]
async fn a_silent_link_is_lost_after_the_configured_periods_and_pause_disarms_the_watchdog() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    client.setup_outputs(&RECIPE, 125.0).await.unwrap();
    client.start().await.unwrap();
    client.next_state().await.unwrap();

    // Paused, silence is expected: longer than the watchdog without loss.
    client.pause().await.unwrap();
    let paused_at = client.packages_received();
    tokio::time::sleep(Duration::from_millis(400)).await;
    assert!(client.lost().is_none(), "a paused link is not lost: {:?}", client.lost());
    assert!(client.packages_received() <= paused_at + 1, "no packages while paused");

    client.start().await.unwrap();
    client.next_state().await.unwrap();
    emu.set_stalled(true);
    let stalled_at = Instant::now();
    let e = tokio::time::timeout(PATIENCE, async {
        loop {
            if let Err(e) = client.next_state().await {
                return e;
            }
        }
    })
    .await
    .expect("a silent link is detected");
    let waited = stalled_at.elapsed();
    assert!(matches!(&e, RtdeError::ConnectionLost { detail } if detail.contains("no data package")), "{e}");
    // 25 periods at 125 Hz = 200 ms: not before (allowing one package in flight), and well within the patience.
    assert!(waited >= Duration::from_millis(150), "declared lost after only {waited:?}");
}

#[tokio::test]
async fn falls_back_to_protocol_1_and_still_streams() {
    let emu = Emulator::start(EmulatorConfig { max_protocol: 1, ..EmulatorConfig::cb3() }).await.unwrap();
    let mut client = connect(&emu).await;
    assert_eq!(client.protocol(), Protocol::V1);
    let recipe = client.setup_outputs(&["actual_q", "robot_mode"], 125.0).await.unwrap();
    assert_eq!(recipe.id, None, "protocol 1 has no output recipe id");
    client.start().await.unwrap();
    let s = client.next_state().await.unwrap();
    assert_eq!(s.actual_q, Some(emu.config().initial_q));
    assert_eq!(s.robot_mode, Some(RobotMode::Running));
}

#[tokio::test]
async fn a_controller_that_rejects_both_protocols_is_an_error() {
    let emu = Emulator::start(EmulatorConfig { max_protocol: 0, ..EmulatorConfig::cb3() }).await.unwrap();
    let e = RtdeClient::connect(emu.addr(), config()).await.err().expect("no protocol to speak");
    assert!(matches!(e, RtdeError::ProtocolRejected), "{e}");
}

/// A hand-written server that accepts protocol 2 and then answers the version request with a truncated packet.
#[tokio::test]
async fn a_malformed_server_packet_is_an_error_not_a_panic() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let server = tokio::spawn(async move {
        let (mut s, _) = listener.accept().await.unwrap();
        let mut request = [0u8; 5];
        s.read_exact(&mut request).await.unwrap();
        assert_eq!(request, [0x00, 0x05, 0x56, 0x00, 0x02], "the client asks for protocol 2 first");
        s.write_all(&[0x00, 0x04, 0x56, 0x01]).await.unwrap();
        let mut request = [0u8; 3];
        s.read_exact(&mut request).await.unwrap();
        assert_eq!(request, [0x00, 0x03, 0x76]);
        // 'v' needs 16 payload bytes; this one has 4.
        s.write_all(&[0x00, 0x07, 0x76, 0x00, 0x00, 0x00, 0x03]).await.unwrap();
        // Keep the socket open so the error is the packet, not the close.
        tokio::time::sleep(PATIENCE).await;
    });
    let e = RtdeClient::connect(addr, config()).await.err().expect("a truncated reply is refused");
    assert!(e.to_string().contains("truncated"), "{e}");
    server.abort();
}

#[tokio::test]
async fn the_controller_reports_a_package_for_an_unknown_recipe_in_a_text_message() {
    let emu = Emulator::start(EmulatorConfig::cb3()).await.unwrap();
    let mut client = connect(&emu).await;
    let real = client.setup_inputs(&["input_int_register_24"]).await.unwrap();
    let forged = InputRecipe { id: real.id.wrapping_add(8), ..real.clone() };
    client.send_inputs(&forged, &[Value::Int32(5)]).await.unwrap();
    let deadline = Instant::now() + PATIENCE;
    let wanted = format!("unknown input recipe {}", forged.id);
    while !client.text_messages().iter().any(|m| m.message == wanted && m.source == "RTDE") {
        assert!(Instant::now() < deadline, "no text message {wanted:?}: {:?}", client.text_messages());
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // The emulator answered after handling the forged package, which changed nothing; the real recipe does.
    assert_eq!(emu.input_int_register(24), Some(0));
    client.send_inputs(&real, &[Value::Int32(6)]).await.unwrap();
    while emu.input_int_register(24) != Some(6) {
        assert!(Instant::now() < deadline, "register 24 is {:?}", emu.input_int_register(24));
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}
