//! `UrArm` against the in-process controller emulator running the uploaded control program: the uploaded script is
//! the shipped program; a planned pick streamed through the `Arm` port moves the emulated joints along the planned
//! path and ends at the span's end; a protective stop and a dropped connection mid-trajectory are reported and the
//! arm stops; bad trajectories are refused before anything moves; the program's watchdog stops an abandoned stream.

use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::support::{OnRuntimeThread, Recorder};
use binpick::cell::doubles::RecordingGripper;
use binpick::cell::{Arm, ArmError, GripperState, ObjectStatus, execute_pick};
use binpick::config::{CellConfig, load_cell};
use binpick::hw::rtde::{ClientConfig, Emulator, EmulatorConfig, RtdeClient, SafetyMode, Value};
use binpick::hw::ur_arm::{ArmLimits, UrArm, UrArmConfig};
use binpick::hw::urscript::{PROGRAM_MARKER, ProgramParams, Status};
use binpick::robot::plan::{PickPlan, PickPlanner};
use binpick::robot::timing::{JointLimits, TimedTrajectory, time_path};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use tokio::io::AsyncWriteExt;

/// Generous: the test machine is loaded and none of these tests is about timing.
const PATIENCE: Duration = Duration::from_secs(10);

/// An emulator on its own runtime thread, so the blocking `UrArm` can run on the test thread.
struct Controller(OnRuntimeThread<Arc<Emulator>>);

impl Controller {
    fn start(initial_q: [f64; 6]) -> Controller {
        Controller::with(EmulatorConfig { initial_q, ..EmulatorConfig::cb3() })
    }

    fn with(config: EmulatorConfig) -> Controller {
        Controller(OnRuntimeThread::start(async { Arc::new(Emulator::start(config).await.unwrap()) }))
    }

    fn emu(&self) -> &Emulator {
        self.0.get()
    }

    /// For helper threads; the emulator stops when the last handle goes.
    fn shared(&self) -> Arc<Emulator> {
        self.0.get().clone()
    }
}

fn cell() -> CellConfig {
    load_cell(None).expect("embedded cell config")
}

fn limits(cell: &CellConfig) -> ArmLimits {
    ArmLimits::from_model(PickPlanner::new(cell).unwrap().model())
}

fn params() -> ProgramParams {
    // 0.4 s: a loaded test machine must not look like a dead client.
    ProgramParams { watchdog_s: 0.4, ..ProgramParams::default() }
}

fn arm_config(emu: &Emulator, cell: &CellConfig) -> UrArmConfig {
    UrArmConfig {
        client: ClientConfig { lost_after_periods: 25, ..ClientConfig::default() },
        program: params(),
        settle_timeout: Duration::from_secs(3),
        ..UrArmConfig::new(emu.addr(), emu.secondary_addr(), limits(cell))
    }
}

/// A pick at the bin centre, 5 cm above the floor, from home.
fn pick_plan(cell: &CellConfig) -> PickPlan {
    let floor = cell.bin.isometry() * nalgebra::Point3::new(0.0, 0.0, cell.bin.floor_thickness);
    let grasp = Isometry3::from_parts(
        Translation3::new(floor.x, floor.y, floor.z + 0.05),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.3),
    );
    let home = cell.robot.home_deg.map(f64::to_radians);
    PickPlanner::new(cell).unwrap().plan(&grasp, &home).unwrap_or_else(|r| panic!("rejected: {r}"))
}

fn max_error(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn wait_for(what: &str, mut done: impl FnMut() -> bool) {
    let begin = Instant::now();
    while !done() {
        assert!(begin.elapsed() < PATIENCE, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn connecting_uploads_the_shipped_program_and_it_reports_ready() {
    let cell = cell();
    let c = Controller::start(cell.robot.home_deg.map(f64::to_radians));
    let arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let script = c.emu().uploaded_script().expect("a script was uploaded");
    assert_eq!(script, params().render().unwrap(), "the uploaded script is the shipped program");
    assert!(script.contains(PROGRAM_MARKER));
    assert_eq!(c.emu().script_error(), None);
    assert_eq!(c.emu().program_status(), Some(Status::Ready));
    assert_eq!(arm.state().and_then(|s| s.output_int_registers.get(&24).copied()), Some(Status::Ready as i32));
}

#[test]
fn a_planned_pick_streamed_through_the_port_follows_the_plan() {
    let cell = cell();
    let plan = pick_plan(&cell);
    let c = Controller::start(plan.waypoints[0]);
    let mut arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let start = arm.configuration().unwrap();
    assert!(max_error(&start, &plan.waypoints[0]) < 1e-9, "configuration() reads actual_q");

    let emu = c.shared();
    let recorder = Recorder::start(move || emu.joints());
    let held = GripperState { opening: 0.05, object: ObjectStatus::Holding };
    let mut gripper = RecordingGripper::closing_on(held);
    let run = execute_pick(&mut arm, &mut gripper, &plan).unwrap_or_else(|e| panic!("pick failed: {e}"));
    let seen = recorder.stop();
    assert!(run.carried());

    let end = *plan.trajectory.waypoints().last().unwrap();
    let error = max_error(&c.emu().joints(), &end);
    assert!(error < 2e-3, "the emulated arm ends {error} rad from the plan's end");
    // Every recorded configuration lies on the planned path (near some 125 Hz sample), and the path was covered.
    let path = plan.trajectory.sample(125.0).unwrap();
    let mut reached = vec![false; path.len()];
    for q in &seen {
        let (i, d) =
            path.iter().enumerate().map(|(i, s)| (i, max_error(q, &s.q))).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!(d < 0.03, "a recorded configuration is {d} rad off the planned path");
        reached[i] = true;
    }
    let covered = reached.iter().filter(|r| **r).count();
    assert!(seen.len() > 50 && covered > path.len() / 20, "{} recordings cover {covered} samples", seen.len());
}

/// Runs `act` on a helper thread once the emulated arm has moved `moved` rad away from where it stands.
fn once_moving(c: &Controller, moved: f64, act: impl FnOnce(&Emulator) + Send + 'static) -> JoinHandle<()> {
    let emu = c.shared();
    let q0 = emu.joints();
    std::thread::spawn(move || {
        let begin = Instant::now();
        while max_error(&emu.joints(), &q0) < moved && begin.elapsed() < PATIENCE {
            std::thread::sleep(Duration::from_millis(2));
        }
        act(&emu);
    })
}

fn first_span(plan: &PickPlan) -> [f64; 2] {
    [0.0, plan.trajectory.boundary_times()[plan.stops[0]]]
}

#[test]
fn a_protective_stop_mid_trajectory_is_a_fault_naming_it_and_the_joints_stop() {
    let cell = cell();
    let plan = pick_plan(&cell);
    let c = Controller::start(plan.waypoints[0]);
    let mut arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let helper = once_moving(&c, 0.1, Emulator::inject_protective_stop);
    let err = arm.execute(&plan.trajectory, first_span(&plan)).unwrap_err();
    helper.join().unwrap();
    let ArmError::Fault(reason) = &err else { panic!("not a fault: {err:?}") };
    assert!(reason.contains("protective stop"), "{reason}");
    assert_eq!(c.emu().controller().safety_mode(), SafetyMode::ProtectiveStop);
    let stopped = c.emu().joints();
    let end = plan.trajectory.state_at(first_span(&plan)[1]).0;
    assert!(max_error(&stopped, &end) > 0.05, "the arm stopped short of the span's end");
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(c.emu().joints(), stopped, "no motion after the protective stop");

    // Cleared and played again, the program runs the stopj the adapter left: the stream does not resume.
    c.emu().clear_protective_stop();
    c.emu().play();
    wait_for("the program to finish the stopj", || c.emu().program_status() == Some(Status::Done));
    std::thread::sleep(Duration::from_millis(100));
    assert!(max_error(&c.emu().joints(), &stopped) < 1e-9, "the stream did not resume");
}

#[test]
fn a_dropped_connection_mid_trajectory_is_reported_and_the_watchdog_stops_the_arm() {
    let cell = cell();
    let plan = pick_plan(&cell);
    let c = Controller::start(plan.waypoints[0]);
    let mut arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let helper = once_moving(&c, 0.1, Emulator::disconnect_all);
    let err = arm.execute(&plan.trajectory, first_span(&plan)).unwrap_err();
    helper.join().unwrap();
    let ArmError::Fault(reason) = &err else { panic!("not a fault: {err:?}") };
    assert!(reason.contains("connection to the controller lost"), "{reason}");
    wait_for("the watchdog to stop the arm", || {
        c.emu().program_status() == Some(Status::WatchdogFault) && c.emu().joint_speeds() == [0.0; 6]
    });
    let end = plan.trajectory.state_at(first_span(&plan)[1]).0;
    assert!(max_error(&c.emu().joints(), &end) > 0.01, "the arm stopped before the span's end");
    assert!(arm.configuration().is_err(), "the lost link stays reported");
}

#[test]
fn trajectories_with_a_nan_or_outside_the_joint_limits_are_refused_before_anything_moves() {
    let cell = cell();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let c = Controller::start(home);
    let mut arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let timing = JointLimits::from_config(&cell, 1.0).unwrap();
    let mut beyond = home;
    beyond[2] = 3.5; // the elbow's limit is +-pi
    let over: TimedTrajectory = time_path(&[home, beyond], &timing, &[]).unwrap();
    let command_before = c.emu().input_int_register(24);
    let sequence_before = c.emu().input_int_register(25);

    let err = arm.execute(&over, [0.0, over.duration()]).unwrap_err().to_string();
    assert!(err.contains("joint 3") && err.contains("outside"), "{err}");
    let err = arm.execute(&over, [0.0, f64::NAN]).unwrap_err().to_string();
    assert!(err.contains("not a finite"), "{err}");

    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(c.emu().joints(), home, "nothing moved");
    assert_eq!(c.emu().input_int_register(24), command_before, "no command was sent");
    assert_eq!(c.emu().input_int_register(25), sequence_before, "no command was sent");
    assert_eq!(c.emu().program_status(), Some(Status::Ready));
}

#[test]
fn an_e_series_streams_at_500_hz() {
    let cell = cell();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let c = Controller::with(EmulatorConfig { initial_q: home, ..EmulatorConfig::e_series() });
    let mut arm = UrArm::connect(UrArmConfig { frequency: 500.0, ..arm_config(c.emu(), &cell) }).expect("connect");
    let mut goal = home;
    goal[0] -= 0.3;
    goal[3] += 0.2;
    let move_ = time_path(&[home, goal], &JointLimits::from_config(&cell, 1.0).unwrap(), &[]).unwrap();
    arm.execute(&move_, [0.0, move_.duration()]).unwrap();
    assert!(max_error(&c.emu().joints(), &goal) < 2e-3, "{:?}", c.emu().joints());
}

#[test]
fn an_unreachable_secondary_interface_is_a_clear_error() {
    let cell = cell();
    let c = Controller::start(cell.robot.home_deg.map(f64::to_radians));
    // A port nothing listens on any more.
    let closed = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap();
    let config = UrArmConfig { secondary: closed, ..arm_config(c.emu(), &cell) };
    let err = UrArm::connect(config).err().expect("no program, no arm").to_string();
    assert!(err.contains("uploading the control program") && err.contains(&closed.to_string()), "{err}");
    assert_eq!(c.emu().program_status(), None, "no program runs");
}

#[test]
fn connecting_during_a_protective_stop_names_it() {
    let cell = cell();
    let c = Controller::start(cell.robot.home_deg.map(f64::to_radians));
    c.emu().inject_protective_stop();
    let err = UrArm::connect(arm_config(c.emu(), &cell)).err().expect("no arm in a protective stop").to_string();
    assert!(err.contains("protective stop"), "{err}");
}

#[test]
fn movej_moves_to_the_goal_and_reports_done() {
    let cell = cell();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let c = Controller::start(home);
    let mut arm = UrArm::connect(arm_config(c.emu(), &cell)).expect("connect");
    let mut goal = home;
    goal[0] += 0.2;
    goal[4] -= 0.1;
    arm.move_joints(goal, PATIENCE).unwrap();
    assert!(max_error(&c.emu().joints(), &goal) < 1e-3);
    assert_eq!(c.emu().program_status(), Some(Status::Done), "the program reported the move done");
    wait_for("the program to go idle after the move", || c.emu().program_status() == Some(Status::Ready));
}

/// Drives the register protocol by hand: a servoj stream toward a far target whose client stops bumping.
#[tokio::test]
async fn the_watchdog_stops_the_arm_when_the_client_stops_bumping() {
    let home = [0.0, -1.5, 1.5, -1.5, -1.5, 0.0];
    let emu = Emulator::start(EmulatorConfig { initial_q: home, ..EmulatorConfig::cb3() }).await.unwrap();
    let mut rtde = RtdeClient::connect(emu.addr(), ClientConfig { lost_after_periods: 25, ..ClientConfig::default() })
        .await
        .unwrap();
    rtde.setup_outputs(&["actual_q", "output_int_register_24", "output_int_register_25"], 125.0).await.unwrap();
    let inputs = rtde.setup_inputs(&binpick::hw::ur_arm::INPUTS).await.unwrap();
    rtde.start().await.unwrap();
    let mut target = home;
    target[0] += 3.0;
    let values = |cmd: i32, seq: i32, wd: i32| {
        let mut v = vec![Value::Int32(cmd), Value::Int32(seq), Value::Int32(wd)];
        v.extend(target.iter().map(|q| Value::Double(*q)));
        v
    };

    // Idle first, so the uploaded program starts with nothing to do.
    rtde.send_inputs(&inputs, &values(0, 0, 0)).await.unwrap();
    let script = ProgramParams::default().render().unwrap(); // 0.1 s watchdog
    let mut secondary = tokio::net::TcpStream::connect(emu.secondary_addr()).await.unwrap();
    secondary.write_all(script.as_bytes()).await.unwrap();
    secondary.shutdown().await.unwrap();
    let begin = Instant::now();
    while emu.program_status() != Some(Status::Ready) {
        assert!(begin.elapsed() < PATIENCE, "program not ready: {:?}", emu.script_error());
        tokio::time::sleep(Duration::from_millis(5)).await;
    }

    // Stream for a few cycles, then go silent with the connection open.
    for wd in 1..=5 {
        rtde.next_state().await.unwrap();
        rtde.send_inputs(&inputs, &values(1, 1, wd)).await.unwrap();
    }
    let begin = Instant::now();
    while emu.program_status() != Some(Status::WatchdogFault) || emu.joint_speeds() != [0.0; 6] {
        assert!(begin.elapsed() < PATIENCE, "the watchdog never stopped the arm: {:?}", emu.program_status());
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    let q = emu.joints();
    assert!(q[0] - home[0] > 0.02, "the stream moved the arm first: {q:?}");
    assert!(target[0] - q[0] > 0.5, "stopped well short of the target: {q:?}");
    tokio::time::sleep(Duration::from_millis(100)).await;
    assert_eq!(emu.joints(), q, "at rest after the watchdog");
    let state = rtde.next_state().await.unwrap();
    assert_eq!(state.output_int_registers.get(&24), Some(&(Status::WatchdogFault as i32)));

    // A foreign script is refused and leaves the program running.
    let mut secondary = tokio::net::TcpStream::connect(emu.secondary_addr()).await.unwrap();
    secondary.write_all(b"def other():\n  movej([0, 0, 0, 0, 0, 0])\nend\nother()\n").await.unwrap();
    secondary.shutdown().await.unwrap();
    let begin = Instant::now();
    while emu.script_error().is_none() {
        assert!(begin.elapsed() < PATIENCE, "the foreign script was not rejected");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(emu.script_error().unwrap().contains("marker"), "{:?}", emu.script_error());
    assert_eq!(emu.program_status(), Some(Status::WatchdogFault));
}
