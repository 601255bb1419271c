//! `binpick cell` against the in-process emulators (RTDE controller running the uploaded
//! program, dashboard, Robotiq socket) with a scanner command that copies a PLY of a simulated
//! scan: a dry run moves nothing and writes its picture and plan; a real run follows the dry
//! run's plan at the speed cap, logs as `binpick trials` does and asks the operator; a
//! protective stop mid-trajectory halts the loop with its reason and leaves every earlier log
//! line on disk; the safety wrapper refuses an out-of-workspace or too fast trajectory before
//! anything moves; a bad config is a clear error. Tests for a real robot are `#[ignore]`d.

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::emulated_cell::{self, Controller, scanner_command, write_scan};
use super::{real_cell_config, real_host};
use crate::support::Recorder;
use crate::support::binpick;
use binpick::app::cell::run;
use binpick::cell::safety::{SafeArm, SafetyConfig, SafetyLimits, WorkspaceBox};
use binpick::cell::trial_log::read_lines;
use binpick::cell::trials::{SceneResult, TrialEnd};
use binpick::cell::{Arm, ArmError};
use binpick::config::{CellConfig, load_cell, project_file};
use binpick::hw::dashboard::DashboardClient;
use binpick::hw::real_cell::{RealCell, read_joints};
use binpick::hw::rtde::{ClientConfig, EmulatorConfig, RobotMode};
use binpick::hw::ur_arm::{ArmLimits, UrArm, UrArmConfig};
use binpick::hw::ur_cell::CellOptions;
use binpick::hw::urscript::ProgramParams;
use binpick::robot::model::RobotModel;
use binpick::robot::timing::{JointLimits, time_path};

/// Generous: the test machine is loaded and none of these tests is about timing.
const PATIENCE: Duration = Duration::from_secs(60);

fn cell() -> CellConfig {
    load_cell(None).unwrap()
}

fn home(cell: &CellConfig) -> [f64; 6] {
    cell.robot.home_deg.map(f64::to_radians)
}

/// `ur5_cell.yaml` for the emulators with a scanner command that copies `scan` (metres), the
/// speed cap and power-on given.
fn write_config(dir: &Path, c: &Controller, scan: &Path, speed: f64, power_on: bool) -> PathBuf {
    let lines = [
        scanner_command(&format!("cp {} {{out}}", scan.display())),
        ("unit", "  unit: metres".into()),
        ("power_on", format!("  power_on: {power_on}")),
        ("max_speed_fraction", format!("  max_speed_fraction: {speed}")),
    ];
    emulated_cell::write_config(dir, c, &lines)
}

fn options(config: &Path, out: &Path) -> CellOptions {
    CellOptions {
        config: Some(config.into()),
        host: None,
        dry_run: false,
        yes: false,
        out: out.into(),
        predictor: Default::default(),
        command: None,
        model: None,
        scene: "novel-a".into(),
        objects: None,
        seed: None,
    }
}

/// Runs `binpick cell` in-process with `answers` on stdin; returns its summary and what it asked.
fn run_cell(options: &CellOptions, answers: &str) -> (Result<String, String>, String) {
    let mut input = Cursor::new(answers.as_bytes().to_vec());
    let mut asked = Vec::new();
    let result = run(options, &mut input, &mut asked).map_err(|e| e.to_string());
    (result, String::from_utf8(asked).unwrap())
}

fn max_error(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The 125 Hz joint samples of `dry-run-trajectory.csv`.
fn dry_run_samples(dir: &Path) -> Vec<[f64; 6]> {
    let text = std::fs::read_to_string(dir.join("dry-run-trajectory.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(1).take(6).map(|x| x.parse().unwrap()).collect();
            std::array::from_fn(|j| v[j])
        })
        .collect()
}

fn attempts(dir: &Path) -> Vec<serde_json::Value> {
    read_lines(&dir.join("attempts.jsonl")).unwrap()
}

#[test]
fn a_dry_run_moves_nothing_and_writes_the_picture_and_the_plan() {
    let cell = cell();
    let c = Controller::start(EmulatorConfig { initial_q: home(&cell), ..EmulatorConfig::cb3() });
    let dir = tempfile::tempdir().unwrap();
    let scan = write_scan(dir.path());
    let config = write_config(dir.path(), &c, &scan, 0.25, true);
    let out = dir.path().join("run");
    let before = c.emu().joints();
    let (result, asked) = run_cell(&CellOptions { dry_run: true, ..options(&config, &out) }, "");
    let text = result.unwrap();
    assert!(text.contains("would pick the grasp") && text.contains("the safety limits accept the plan"), "{text}");
    assert!(text.contains("read from 127.0.0.1"), "planned from the arm's joints: {text}");
    assert!(asked.is_empty(), "a dry run asks nothing: {asked}");
    assert_eq!(c.emu().joints(), before, "nothing moved");
    assert_eq!(c.emu().uploaded_script(), None, "no program was uploaded");
    assert!(c.robotiq().received().is_empty(), "the gripper was not touched");
    assert!(c.dashboard().received().is_empty(), "no power-on in a dry run");
    let png = std::fs::read(out.join("dry-run.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("dry-run.json")).unwrap()).unwrap();
    assert_eq!(plan["stops_before_motion"], serde_json::Value::Null);
    assert_eq!(plan["plan"]["spans"].as_array().unwrap().len(), 3, "to the grasp, to the drop, back");
    let waypoints = plan["plan"]["waypoints"].as_array().unwrap();
    let first: Vec<f64> = waypoints[0]["q_deg"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(first.iter().zip(&cell.robot.home_deg).all(|(a, b)| (a - b).abs() < 1e-6), "{first:?}");
    assert!(!out.join("attempts.jsonl").exists(), "a dry run logs no attempt");
}

#[test]
fn a_real_run_powers_on_follows_the_dry_runs_plan_at_the_cap_and_logs_as_trials_do() {
    let cell = cell();
    let c = Controller::start(EmulatorConfig {
        initial_q: home(&cell),
        initial_robot_mode: RobotMode::PowerOff,
        ..EmulatorConfig::cb3()
    });
    let dir = tempfile::tempdir().unwrap();
    let scan = write_scan(dir.path());
    let speed = 0.5;
    let config = write_config(dir.path(), &c, &scan, speed, true);
    let out = dir.path().join("run");
    let (dry, _) = run_cell(&CellOptions { dry_run: true, ..options(&config, &out) }, "");
    dry.unwrap();
    let planned = dry_run_samples(&out);

    // y to start; one object in the bin; Enter twice: the gripper's account (carried, none knocked out).
    let emu = c.shared();
    let recorder = Recorder::start(move || emu.joints());
    let (result, asked) = run_cell(&options(&config, &out), "y\n1\n\n\n");
    let seen = recorder.stop();
    let text = result.unwrap_or_else(|e| panic!("{e}"));
    assert!(asked.contains("speed cap   50 %") && asked.contains("Type y to start"), "{asked}");
    assert!(asked.contains("How many objects") && asked.contains("held an object to the drop zone"), "{asked}");
    assert!(text.contains("| cell | novel-a | 0 | 1 | 1 | 1 | 100.0 % | 1 | 100.0 % | 0 | BinEmpty |"), "{text}");

    let sent = c.dashboard().received();
    assert!(sent.iter().any(|l| l == "power on") && sent.iter().any(|l| l == "brake release"), "{sent:?}");
    assert!(!sent.iter().any(|l| l.contains("unlock")), "{sent:?}");
    // The plan streamed is timed at the cap and reaches it (the emulator's own speeds say more
    // about the machine's load: a late cycle makes it catch up at full speed).
    let cap = speed * std::f64::consts::PI;
    let peak = planned[..planned.len() - 1].windows(2).map(|w| max_error(&w[0], &w[1]) * 125.0).fold(0.0, f64::max);
    assert!(peak <= cap * 1.001 && peak > 0.9 * cap, "peak joint speed {peak} rad/s, cap {cap}");
    // Every recorded configuration lies on the dry run's plan, and the plan was covered.
    let mut reached = vec![false; planned.len()];
    for q in &seen {
        let (i, d) =
            planned.iter().enumerate().map(|(i, s)| (i, max_error(q, s))).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!(d < 0.03, "a recorded configuration is {d} rad off the planned path");
        reached[i] = true;
    }
    let covered = reached.iter().filter(|r| **r).count();
    assert!(covered > planned.len() / 20, "{} recordings cover {covered} of {} samples", seen.len(), planned.len());
    assert!(max_error(&c.emu().joints(), planned.last().unwrap()) < 2e-3, "the arm ends where the plan ends");
    assert!(c.robotiq().received().iter().any(|l| l.contains("GTO 1")), "the gripper moved");

    let lines = attempts(&out);
    assert_eq!(lines.len(), 1);
    assert_eq!((lines[0]["set"].as_str(), lines[0]["success"].as_bool()), (Some("cell"), Some(true)));
    assert_eq!(lines[0]["removed"], serde_json::json!(["object-1"]));
    let scenes: Vec<SceneResult> = read_lines(&out.join("scenes.jsonl")).unwrap();
    assert_eq!((scenes.len(), scenes[0].ended_by, scenes[0].completion_rate()), (1, TrialEnd::BinEmpty, 1.0));
    for file in ["scenes.csv", "summary.md", "cell_runs.jsonl"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    assert!(std::fs::read_dir(out.join("pictures")).unwrap().count() == 1, "one picture per attempt");
}

#[test]
fn a_protective_stop_halts_the_loop_with_its_reason_and_the_log_keeps_every_line() {
    let cell = cell();
    let c = Controller::start(EmulatorConfig { initial_q: home(&cell), ..EmulatorConfig::cb3() });
    let dir = tempfile::tempdir().unwrap();
    let scan = write_scan(dir.path());
    let config = write_config(dir.path(), &c, &scan, 1.0, false);
    let out = dir.path().join("run");
    // Once the first attempt is logged: stop the arm 0.1 rad into the second attempt's motion.
    let (emu, log) = (c.shared(), out.join("attempts.jsonl"));
    let helper = std::thread::spawn(move || {
        let begin = Instant::now();
        let lines = || std::fs::read_to_string(&log).map(|t| t.lines().count()).unwrap_or(0);
        while lines() < 1 && begin.elapsed() < PATIENCE {
            std::thread::sleep(Duration::from_millis(5));
        }
        let first = std::fs::read_to_string(&log).unwrap_or_default();
        let q0 = emu.joints();
        while max_error(&emu.joints(), &q0) < 0.1 && begin.elapsed() < PATIENCE {
            std::thread::sleep(Duration::from_millis(2));
        }
        emu.inject_protective_stop();
        first
    });
    let (result, asked) = run_cell(&CellOptions { yes: true, objects: Some(2), ..options(&config, &out) }, "");
    let first = helper.join().unwrap();
    let text = result.unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("halted: arm fault: protective stop"), "{text}");
    assert!(asked.contains("(the gripper's account)") && !asked.contains("Type y"), "{asked}");

    let lines = std::fs::read_to_string(out.join("attempts.jsonl")).unwrap();
    assert!(!first.is_empty() && lines.starts_with(&first), "the line written before the fault is kept as written");
    let lines = attempts(&out);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert_eq!(lines[1]["end"]["end"], "execution_failed");
    assert!(lines[1]["end"]["reason"].as_str().unwrap().contains("protective stop"), "{}", lines[1]);
    let scenes: Vec<SceneResult> = read_lines(&out.join("scenes.jsonl")).unwrap();
    assert_eq!((scenes[0].attempts, scenes[0].successes, scenes[0].ended_by), (2, 1, TrialEnd::CellFault));
    // Nothing unlocked the stop: the controller is still in it and the arm stands still.
    assert!(c.emu().controller().safety_mode() == binpick::hw::rtde::SafetyMode::ProtectiveStop);
    let stopped = c.emu().joints();
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(c.emu().joints(), stopped);
}

#[test]
fn the_safety_wrapper_refuses_before_the_first_sample_and_the_joints_never_move() {
    let cell = cell();
    let home = home(&cell);
    let c = Controller::start(EmulatorConfig { initial_q: home, ..EmulatorConfig::cb3() });
    let model = RobotModel::from_cell(&cell).unwrap();
    let arm = UrArm::connect(UrArmConfig {
        client: ClientConfig { lost_after_periods: 25, ..ClientConfig::default() },
        program: ProgramParams { watchdog_s: 0.4, ..ProgramParams::default() },
        ..UrArmConfig::new(c.emu().addr(), c.emu().secondary_addr(), ArmLimits::from_model(&model))
    })
    .unwrap();
    let shipped = RealCell::load(&project_file("config/ur5_cell.yaml")).unwrap().config.safety;
    let mut arm = SafeArm::new(arm, SafetyLimits::new(&model, shipped));
    let (command, sequence) = (c.emu().input_int_register(24), c.emu().input_int_register(25));
    let timing = JointLimits::from_config(&cell, 1.0).unwrap();
    // Full speed under the shipped 25 % cap.
    let mut turned = home;
    turned[0] += 0.5;
    let fast = time_path(&[home, turned], &timing, &[]).unwrap();
    // Slow enough, but the shoulder lowers the TCP below the table top.
    let mut down = home;
    down[1] = 0.3;
    let low =
        time_path(&[home, down], &JointLimits::from_config(&shipped.plan_at_cap(&cell), 1.0).unwrap(), &[]).unwrap();
    for (trajectory, expected) in [(&fast, "joint 1 moves at"), (&low, "TCP's z")] {
        match arm.execute(trajectory, [0.0, trajectory.duration()]) {
            Err(ArmError::Refused(why)) => assert!(why.contains(expected) && why.contains("sample"), "{why}"),
            other => panic!("not refused: {other:?}"),
        }
    }
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(c.emu().joints(), home, "nothing moved");
    assert_eq!((c.emu().input_int_register(24), c.emu().input_int_register(25)), (command, sequence), "nothing sent");
    // A workspace that leaves out home refuses even the first sample.
    let tight = SafetyConfig { workspace: WorkspaceBox { min: [0.0, -1.0, 0.0], max: [1.0, 1.0, 1.0] }, ..shipped };
    let mut arm = SafeArm::new(arm.into_inner(), SafetyLimits::new(&model, tight));
    let slow =
        time_path(&[home, turned], &JointLimits::from_config(&tight.plan_at_cap(&cell), 1.0).unwrap(), &[]).unwrap();
    let why = arm.execute(&slow, [0.0, slow.duration()]).unwrap_err().to_string();
    assert!(why.contains("sample 0 (t = 0.000 s): the TCP's x = -0.48"), "{why}");
    assert_eq!(c.emu().joints(), home);
}

#[test]
fn the_shipped_config_loads_and_the_cell_fits_its_workspace() {
    let real = RealCell::load(&project_file("config/ur5_cell.yaml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(real.config.safety.max_speed_fraction, 0.25, "first runs are capped");
    assert!(!real.config.controller.power_on, "power-on is opt-in");
    let model = RobotModel::from_cell(&real.cell).unwrap();
    SafetyLimits::new(&model, real.config.safety).check_cell(&real.cell).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_real_cell_refuses_the_predictors_that_read_the_simulators_truth() {
    let out = tempfile::tempdir().unwrap();
    for name in ["ground-truth", "oracle"] {
        let args =
            ["cell", "--host", "127.0.0.1", "--dry-run", "--predictor", name, "--out", out.path().to_str().unwrap()];
        let (ok, _, err) = binpick(&args);
        assert!(!ok, "binpick cell --dry-run --predictor {name} was accepted");
        assert!(err.contains(name) && err.contains("ground truth") && err.contains("binpick trials"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0, "refused before anything was written");
}

#[test]
fn the_shipped_config_names_no_controller_and_every_cell_command_stops_before_contacting_one() {
    let shipped = RealCell::load(&project_file("config/ur5_cell.yaml")).unwrap();
    assert_eq!(shipped.config.controller.host, None, "the shipped config names no controller");
    let out = tempfile::tempdir().unwrap();
    let out_arg = out.path().to_str().unwrap();
    for args in
        [vec!["cell", "--dry-run"], vec!["cell"], vec!["cell", "calibrate", "--dry-run"], vec!["cell", "calibrate"]]
    {
        let (ok, text, err) = binpick(&[args.as_slice(), &["--out", out_arg]].concat());
        assert!(!ok, "{args:?} ran: {text}");
        // Stopped before the scanner (the shipped capture command is not installed here) and
        // before any connection: the error is the missing address, saying how to give one.
        assert!(
            err.contains("names no controller") && err.contains("--host") && err.contains("controller.host"),
            "{err}"
        );
        assert!(text.is_empty() && !err.contains("panicked"), "{args:?}: {text}{err}");
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0, "nothing was written");
}

#[test]
fn a_bad_config_is_a_clear_error_naming_the_file_the_field_and_the_value() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = std::fs::read_to_string(project_file("config/ur5_cell.yaml")).unwrap();
    let cell = project_file("config/sim.yaml").display().to_string();
    let shipped = shipped.replace("cell: sim.yaml", &format!("cell: {cell}"));
    let cases = [
        ("typo.yaml", shipped.replace("power_on:", "power_onn:"), vec!["typo.yaml", "power_onn"]),
        (
            "fast.yaml",
            shipped.replace("max_speed_fraction: 0.25", "max_speed_fraction: 1.5"),
            vec!["fast.yaml", "safety.max_speed_fraction", "1.5"],
        ),
        ("ports.yaml", shipped.replace("gripper_port: 63352", "gripper_port: 30004"), vec!["controller.gripper_port"]),
        ("force.yaml", shipped.replace("closed_position: 230", "closed_position: 0"), vec!["gripper.closed_position"]),
        ("nocell.yaml", shipped.replace(&cell, "missing.yaml"), vec!["missing.yaml", "cannot read"]),
        ("broken.yaml", "controller: [unclosed\n".into(), vec!["broken.yaml", "line"]),
    ];
    for (name, text, expected) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let (ok, _, err) = binpick(&["cell", "--config", path.to_str().unwrap(), "--dry-run"]);
        assert!(!ok, "{name} was accepted");
        for e in expected {
            assert!(err.contains(e), "{name}: expected `{e}` in {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    let (ok, _, err) = binpick(&["cell", "--yes"]);
    assert!(!ok && err.contains("--yes needs --objects"), "{err}");
}

fn addr(host: &str, port: u16) -> std::net::SocketAddr {
    use std::net::ToSocketAddrs;
    (host, port).to_socket_addrs().unwrap().next().unwrap()
}

/// The real robot's address, or `None` (the test then says so and passes).
fn real_options(host: &str, out: &Path) -> CellOptions {
    CellOptions { host: Some(host.into()), scene: "real-robot-test".into(), ..options(&real_cell_config(), out) }
}

#[test]
#[ignore = "needs a real UR controller at BINPICK_UR_HOST"]
fn real_robot_state_reads_over_rtde_and_the_dashboard() {
    let Some(host) = real_host() else { return };
    let q = read_joints(addr(&host, 30004), 125.0, Duration::from_secs(3)).unwrap();
    assert!(q.iter().all(|v| v.is_finite() && v.abs() < 7.0), "{q:?}");
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    runtime.block_on(async {
        let mut dashboard = DashboardClient::connect(addr(&host, 29999), Duration::from_secs(3)).await.unwrap();
        eprintln!(
            "robot mode {:?}, safety {:?}",
            dashboard.robot_mode().await.unwrap(),
            dashboard.safety_status().await.unwrap()
        );
    });
}

#[test]
#[ignore = "needs a real UR controller at BINPICK_UR_HOST and its scanner (BINPICK_CELL_CONFIG)"]
fn real_robot_dry_run_moves_nothing() {
    let Some(host) = real_host() else { return };
    let dir = tempfile::tempdir().unwrap();
    let addr = addr(&host, 30004);
    let before = read_joints(addr, 125.0, Duration::from_secs(3)).unwrap();
    let (result, _) = run_cell(&CellOptions { dry_run: true, ..real_options(&host, dir.path()) }, "");
    eprintln!("{}", result.unwrap());
    let after = read_joints(addr, 125.0, Duration::from_secs(3)).unwrap();
    assert!(max_error(&before, &after) < 1e-3, "the arm moved: {before:?} -> {after:?}");
}

#[test]
#[ignore = "moves a real UR5: BINPICK_UR_HOST, BINPICK_ALLOW_MOTION=1, BINPICK_OBJECTS (default 1)"]
fn real_robot_runs_one_scene() {
    let Some(host) = real_host() else { return };
    if std::env::var("BINPICK_ALLOW_MOTION").as_deref() != Ok("1") {
        eprintln!("BINPICK_ALLOW_MOTION=1 is not set: the arm is not moved");
        return;
    }
    let objects = std::env::var("BINPICK_OBJECTS").ok().and_then(|n| n.parse().ok()).unwrap_or(1);
    let dir = tempfile::tempdir().unwrap();
    let options = CellOptions { yes: true, objects: Some(objects), ..real_options(&host, dir.path()) };
    let (result, asked) = run_cell(&options, "");
    eprintln!("{asked}{}", result.unwrap());
    assert!(!attempts(dir.path()).is_empty());
}
