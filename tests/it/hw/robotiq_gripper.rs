//! `RobotiqGripper` (the `Gripper` port on the Robotiq URCap socket) against the emulated gripper: activation on
//! connect, closing onto an object and onto nothing, opening, faults, a move that does not finish, and a gripper
//! that goes away or never answers. The last test needs a real gripper and is ignored.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use binpick::cell::ports::{Gripper, GripperError, ObjectStatus};
use binpick::hw::robotiq::{RobotiqEmulator, RobotiqEmulatorConfig};
use binpick::hw::robotiq_gripper::{RobotiqGripper, RobotiqGripperConfig};

use crate::support::OnRuntimeThread;

/// An emulated gripper on its own runtime thread, so the blocking adapter can run on the test thread.
struct Emulated(OnRuntimeThread<RobotiqEmulator>);

impl Emulated {
    fn start(object_at: Option<u8>) -> Emulated {
        let config = RobotiqEmulatorConfig { object_at, ..Default::default() };
        Emulated(OnRuntimeThread::start(async { RobotiqEmulator::start(config).await.unwrap() }))
    }

    fn emu(&self) -> &RobotiqEmulator {
        self.0.get()
    }

    fn addr(&self) -> SocketAddr {
        self.emu().addr()
    }

    /// The gripper socket goes away (its connections close) while its runtime keeps running.
    fn go_away(&mut self) {
        self.0.go_away();
    }
}

/// The finger position at which an object of `width` (m) stops the fingers, by the default mapping.
fn pos_for_width(width: f64) -> u8 {
    let c = RobotiqGripperConfig::default();
    (f64::from(c.closed_position) * (1.0 - width / c.opening_at_open)).round() as u8
}

#[test]
fn closing_on_an_object_holds_it_at_its_width_and_opening_frees_it() {
    let width = 0.040;
    let emulated = Emulated::start(Some(pos_for_width(width)));
    let config = RobotiqGripperConfig { speed: 200, force: 60, ..Default::default() };
    let mut gripper = RobotiqGripper::connect(emulated.addr(), &config).unwrap();
    let sent = emulated.emu().received();
    let reset = sent.iter().position(|l| l == "SET ACT 0").expect("an inactive gripper is reset first");
    let act = sent.iter().position(|l| l == "SET ACT 1").expect("then activated");
    assert!(reset < act, "{sent:?}");

    let held = gripper.close().unwrap();
    assert_eq!(held.object, ObjectStatus::Holding);
    // One POS unit is 0.37 mm of opening.
    assert!((held.opening - width).abs() < 0.5e-3, "opening {} m, object {width} m", held.opening);
    assert!(emulated.emu().received().contains(&"SET POS 255 SPE 200 FOR 60 GTO 1".to_string()), "configured speed");
    let state = gripper.state().unwrap();
    assert_eq!((state.object, state.opening), (held.object, held.opening), "state() reads the same");

    let open = gripper.open().unwrap();
    assert_eq!(open.object, ObjectStatus::AtPosition);
    assert!((open.opening - 0.085).abs() < 1e-9, "{}", open.opening);
    assert_eq!(emulated.emu().position(), 0.0);
}

#[test]
fn closing_on_nothing_reaches_the_end_of_the_stroke() {
    let emulated = Emulated::start(None);
    let mut gripper = RobotiqGripper::connect(emulated.addr(), &RobotiqGripperConfig::default()).unwrap();
    let closed = gripper.close().unwrap();
    assert_eq!(closed.object, ObjectStatus::AtPosition);
    assert_eq!(closed.opening, 0.0);
    assert_eq!(emulated.emu().position(), 255.0);
}

#[test]
fn reconnecting_to_an_active_gripper_does_not_reset_it() {
    let emulated = Emulated::start(Some(120));
    let config = RobotiqGripperConfig::default();
    let mut first = RobotiqGripper::connect(emulated.addr(), &config).unwrap();
    assert_eq!(first.close().unwrap().object, ObjectStatus::Holding);
    drop(first);
    let before = emulated.emu().received().len();
    let mut second = RobotiqGripper::connect(emulated.addr(), &config).unwrap();
    let sent = emulated.emu().received();
    assert!(!sent[before..].iter().any(|l| l.starts_with("SET ACT")), "no reset of a held object: {sent:?}");
    assert_eq!(second.state().unwrap().object, ObjectStatus::Holding);
}

#[test]
fn a_fault_is_reported_with_its_code() {
    let emulated = Emulated::start(None);
    let mut gripper = RobotiqGripper::connect(emulated.addr(), &RobotiqGripperConfig::default()).unwrap();
    emulated.emu().inject_fault(0x0E);
    match gripper.close() {
        Err(GripperError::Fault(m)) => assert!(m.contains("0x0E") && m.contains("overcurrent"), "{m}"),
        other => panic!("expected a fault, got {other:?}"),
    }
    assert!(matches!(gripper.state(), Err(GripperError::Fault(_))), "the fault stays until reset");
}

#[test]
fn a_move_that_does_not_finish_in_time_is_a_timeout() {
    let emulated = Emulated::start(None);
    // SPE 0 takes about 5 s for the stroke.
    let config = RobotiqGripperConfig { speed: 0, move_timeout_s: 0.3, ..Default::default() };
    let mut gripper = RobotiqGripper::connect(emulated.addr(), &config).unwrap();
    assert_eq!(gripper.close(), Err(GripperError::Timeout(0.3)));
}

#[test]
fn a_gripper_that_goes_away_or_never_answers_is_an_error_not_a_hang() {
    let mut emulated = Emulated::start(None);
    let config = RobotiqGripperConfig { reply_timeout_s: 0.5, ..Default::default() };
    let mut gripper = RobotiqGripper::connect(emulated.addr(), &config).unwrap();
    let addr = emulated.addr();
    emulated.go_away();
    let begin = Instant::now();
    assert!(matches!(gripper.close(), Err(GripperError::Fault(_))));
    assert!(matches!(gripper.open(), Err(GripperError::Fault(_))), "and stays an error");
    match RobotiqGripper::connect(addr, &config) {
        Err(GripperError::Fault(m)) => assert!(m.contains(&addr.to_string()), "{m}"),
        other => panic!("connecting to a closed port: {:?}", other.err()),
    }
    assert!(begin.elapsed() < Duration::from_secs(5), "{:?}", begin.elapsed());

    // A socket that accepts (in its backlog) and never answers.
    let silent = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let begin = Instant::now();
    match RobotiqGripper::connect(silent.local_addr().unwrap(), &config) {
        Err(GripperError::Fault(m)) => assert!(m.contains("no reply"), "{m}"),
        other => panic!("a silent gripper: {:?}", other.err()),
    }
    assert!(begin.elapsed() < Duration::from_secs(5), "{:?}", begin.elapsed());
}

#[test]
#[ignore = "needs a real Robotiq 2F-85: BINPICK_ROBOTIQ_ADDR=<controller>:63352, fingers free to move"]
fn real_gripper_opens_and_closes() {
    let addr: SocketAddr = std::env::var("BINPICK_ROBOTIQ_ADDR")
        .expect("BINPICK_ROBOTIQ_ADDR")
        .parse()
        .expect("BINPICK_ROBOTIQ_ADDR as host:port");
    let mut gripper = RobotiqGripper::connect(addr, &RobotiqGripperConfig::default()).unwrap();
    let open = gripper.open().unwrap();
    eprintln!("open: {open:?}");
    assert!(open.opening > 0.08, "{open:?}");
    let closed = gripper.close().unwrap();
    eprintln!("closed: {closed:?}");
    assert_ne!(closed.object, ObjectStatus::Moving);
    assert!(closed.opening < open.opening);
    gripper.open().unwrap();
}
