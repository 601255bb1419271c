//! `binpick cell calibrate` in-process against the RTDE and dashboard emulators, through the
//! real adapters (`UrArm` behind `SafeArm`, the PLY scanner adapter): the scanner command waits
//! for a stand-in scanner that simulates a capture of the sphere held at the emulated arm's
//! joints (`sim::calibration`), in the scanner's frame and in millimetres, as a PhoXi saves it.
//! The config's `scanner_to_base` is off by about 2 cm and 1.2 degrees; the calibration recovers
//! where the simulated scanner really is, and the bin, moved from where the cell config says.
//! The dry run moves nothing; a bad pose file, a capture without points, a protective stop
//! mid-calibration and a failed verdict end with their error, write nothing and leave the
//! config as it was. The real-robot tests are `#[ignore]`d.

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use super::emulated_cell::{Controller, scanner_command, write_config};
use super::{real_cell_config, real_host};
use binpick::app::cell::calibrate;
use binpick::calib::bin::{BinEstimate, moved_bin};
use binpick::config::{CellConfig, load_cell};
use binpick::geometry::{PointCloud, PoseSpec};
use binpick::hw::cell_calibrate::CalibrateOptions;
use binpick::hw::real_cell::RealCell;
use binpick::hw::rtde::{Emulator, EmulatorConfig, RobotMode};
use binpick::robot::ik::pose_error;
use binpick::sim::calibration::{CalibrationSim, HeldSphere};

/// The sphere the simulated gripper holds: a 40 mm ball, 2 cm along the approach, a few mm aside.
const SPHERE: HeldSphere = HeldSphere { diameter: 0.04, centre_in_tcp: Vector3::new(0.004, -0.003, 0.02) };
/// How far the config's `scanner_to_base` is from the simulated scanner: mm, then degrees.
const TOLD_OFFSET: ([f64; 3], [f64; 3]) = ([8.0, -6.0, 7.0], [0.8, -0.6, 0.7]);
/// Generous: the test machine is loaded and none of these tests is about timing.
const PATIENCE: Duration = Duration::from_secs(60);

fn cell() -> CellConfig {
    load_cell(None).unwrap()
}

fn home(cell: &CellConfig) -> [f64; 6] {
    cell.robot.home_deg.map(f64::to_radians)
}

/// What the stand-in scanner does wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Flaw {
    None,
    /// The sphere is not where the arm's joints say: each capture sees it at joints off by up
    /// to this much (rad), as a sphere loose in the fingers or a badly mastered arm would.
    JointError(f64),
    /// The capture with this index has no points.
    EmptyAt(usize),
}

/// The scanner the capture command waits for: on each request (`want` appears in its folder)
/// it simulates the capture at the emulator's joints and saves it as `ready.ply`, which the
/// command moves to `{out}`.
struct StandInScanner {
    dir: PathBuf,
    captures: Arc<AtomicUsize>,
    run: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl StandInScanner {
    /// `real` is the cell as it really is (the scanner where the simulation puts it, the bin).
    fn start(dir: &Path, emu: Arc<Emulator>, real: CellConfig, flaw: Flaw) -> StandInScanner {
        let dir = dir.join("scanner");
        std::fs::create_dir_all(&dir).unwrap();
        let (captures, run) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicBool::new(true)));
        let (folder, count, running) = (dir.clone(), captures.clone(), run.clone());
        let thread = std::thread::spawn(move || {
            // Reported through the identity: the clouds stay in the scanner's own frame.
            let sim = CalibrationSim::new(&real, &Isometry3::identity(), SPHERE, emu.joints()).unwrap();
            let (_, mut scanner) = sim.into_ports();
            let (want, partial, ready) = (folder.join("want"), folder.join("ready.part"), folder.join("ready.ply"));
            while running.load(Ordering::SeqCst) {
                if std::fs::remove_file(&want).is_ok() {
                    let n = count.load(Ordering::SeqCst);
                    let mut q = emu.joints();
                    if let Flaw::JointError(e) = flaw {
                        q.iter_mut().enumerate().for_each(|(j, v)| *v += e * ((n * 6 + j) as f64 * 2.399).sin());
                    }
                    let mut cloud = match flaw {
                        Flaw::EmptyAt(k) if k == n => PointCloud::from_points(Vec::new()),
                        _ => scanner.capture_at(q).unwrap().cloud,
                    };
                    cloud.points.iter_mut().for_each(|p| *p *= 1000.0);
                    binpick::geometry::ply::write_scan(&partial, &cloud).unwrap();
                    std::fs::rename(&partial, &ready).unwrap();
                    count.fetch_add(1, Ordering::SeqCst);
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        });
        StandInScanner { dir, captures, run, thread: Some(thread) }
    }

    /// The config's `source:` line: ask, wait for the capture, hand it over.
    fn source(&self) -> (&'static str, String) {
        let d = self.dir.display();
        scanner_command(&format!(
            "touch {d}/want && until [ -e {d}/ready.ply ]; do sleep 0.01; done && mv {d}/ready.ply {{out}}"
        ))
    }

    fn captures(&self) -> usize {
        self.captures.load(Ordering::SeqCst)
    }
}

impl Drop for StandInScanner {
    fn drop(&mut self) {
        self.run.store(false, Ordering::SeqCst);
        let _ = self.thread.take().map(JoinHandle::join);
    }
}

/// The simulated scanner's pose and the one the config is told (`TOLD_OFFSET` away).
fn scanner_poses(cell: &CellConfig) -> (Isometry3<f64>, Isometry3<f64>) {
    let truth = cell.scanner.isometry();
    let ([x, y, z], [r, p, w]) = TOLD_OFFSET;
    let shift = Isometry3::from_parts(
        Translation3::new(x * 1e-3, y * 1e-3, z * 1e-3),
        UnitQuaternion::from_euler_angles(r.to_radians(), p.to_radians(), w.to_radians()),
    );
    (truth, shift * truth)
}

/// A cell whose config tells a scanner pose `TOLD_OFFSET` from the simulated one, and a
/// stand-in scanner with `flaw` looking at `real`.
struct Rig {
    c: Controller,
    scanner: StandInScanner,
    config: PathBuf,
    calibration: PathBuf,
    dir: tempfile::TempDir,
}

impl Rig {
    fn start(real: CellConfig, flaw: Flaw, poses: usize, robot_mode: RobotMode) -> Rig {
        let cell = cell();
        let c = Controller::start(EmulatorConfig {
            initial_q: home(&cell),
            initial_robot_mode: robot_mode,
            ..EmulatorConfig::cb3()
        });
        let dir = tempfile::tempdir().unwrap();
        let scanner = StandInScanner::start(dir.path(), c.shared(), real, flaw);
        let (_, told) = scanner_poses(&cell);
        let PoseSpec { xyz: [x, y, z], rpy_deg: [r, p, w] } = PoseSpec::from_isometry(&told);
        let lines = [
            scanner.source(),
            ("unit", "  unit: millimetres".into()),
            ("scanner_to_base", format!("  scanner_to_base: {{ xyz: [{x}, {y}, {z}], rpy_deg: [{r}, {p}, {w}] }}")),
            ("max_speed_fraction", "  max_speed_fraction: 1.0".into()),
            ("power_on", format!("  power_on: {}", robot_mode != RobotMode::Running)),
        ];
        let config = write_config(dir.path(), &c, &lines);
        // Full speed (the emulator moves in real time) and fewer poses where accuracy is not the point.
        let calibration = dir.path().join("calibration.yaml");
        std::fs::write(&calibration, format!("poses:\n  count: {poses}\n  speed_scale: 1.0\n")).unwrap();
        Rig { c, scanner, config, calibration, dir }
    }

    fn options(&self) -> CalibrateOptions {
        CalibrateOptions {
            config: Some(self.config.clone()),
            calibration: Some(self.calibration.clone()),
            out: self.out(),
            ..CalibrateOptions::default()
        }
    }

    fn out(&self) -> PathBuf {
        self.dir.path().join("result")
    }

    fn config_text(&self) -> String {
        std::fs::read_to_string(&self.config).unwrap()
    }
}

/// Runs `binpick cell calibrate` in-process with `answers` on stdin; its result and what it
/// wrote to the terminal.
fn run(options: &CalibrateOptions, answers: &str) -> (Result<String, String>, String) {
    let mut input = Cursor::new(answers.as_bytes().to_vec());
    let mut terminal = Vec::new();
    let result = calibrate(options, &mut input, &mut terminal).map_err(|e| e.to_string());
    (result, String::from_utf8(terminal).unwrap())
}

fn max_error(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The fields of `calibration.yaml` the tests read.
#[derive(Deserialize)]
struct ResultFile {
    scanner_to_base: PoseSpec,
    sphere_in_tcp: [f64; 3],
    used: Vec<bool>,
    rms_mm: f64,
}

#[test]
fn a_dry_run_plans_and_checks_every_pose_captures_once_and_moves_nothing() {
    let rig = Rig::start(cell(), Flaw::None, 12, RobotMode::Running);
    let before = (rig.c.emu().joints(), rig.config_text());
    let options = CalibrateOptions { dry_run: true, bin: true, ..rig.options() };
    let (result, terminal) = run(&options, "");
    let text = result.unwrap_or_else(|e| panic!("{e}"));
    println!("{text}");
    assert!(
        text.contains("from the arm's joints, read from 127.0.0.1") && text.contains("12 poses and back"),
        "{text}"
    );
    assert!(text.contains("the safety limits accept every move") && text.contains("nothing moved"), "{text}");
    assert!(terminal.is_empty(), "a dry run asks nothing: {terminal}");
    assert_eq!((rig.c.emu().joints(), rig.config_text()), before, "nothing moved, the config is as it was");
    assert_eq!(rig.c.emu().uploaded_script(), None, "no program was uploaded");
    assert!(rig.c.dashboard().received().is_empty(), "the dashboard was not touched");
    assert_eq!(rig.scanner.captures(), 1, "one capture");
    let plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(rig.out().join("calibration-plan.json")).unwrap()).unwrap();
    let poses = plan["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 12);
    let motion = plan["motion_s"].as_f64().unwrap();
    let moves: f64 =
        poses.iter().map(|p| p["move_s"].as_f64().unwrap()).sum::<f64>() + plan["back_s"].as_f64().unwrap();
    assert!((motion - moves).abs() < 1e-9 && motion > 1.0, "{motion} s against {moves} s");
    assert!(plan["capture_points"].as_u64().unwrap() > 1000);
    // Seen through the configured pose, 1.2 degrees off, the bin's wall tops smear: refused, not
    // reported wrong.
    let bin = plan["bin_pose"].as_str().unwrap();
    assert!(
        bin.starts_with("not fitted: bin: the fitted cavity") && bin.contains("calibrate the scanner first"),
        "{bin}"
    );
    assert!(!rig.out().join("calibration.yaml").exists(), "a dry run writes no result");
}

#[test]
fn a_run_recovers_the_scanner_and_the_bin_through_the_real_adapters_and_updates_the_config() {
    let cell = cell();
    let (truth, told) = scanner_poses(&cell);
    let mut real = cell.clone();
    real.bin = moved_bin(&cell.bin, 0.012, -0.009, 1.5);
    // Powered off: the run powers the arm on through the dashboard (controller.power_on).
    let rig = Rig::start(real.clone(), Flaw::None, 12, RobotMode::PowerOff);
    let before = rig.config_text();
    let options = CalibrateOptions { bin: true, update_config: true, ..rig.options() };
    let begin = Instant::now();
    let (result, terminal) = run(&options, "y\n");
    let wall = begin.elapsed().as_secs_f64();
    let text = result.unwrap_or_else(|e| panic!("{e}\n{terminal}"));
    println!("{terminal}{text}");
    assert!(terminal.contains("Type y to start") && terminal.contains("12 poses and back"), "{terminal}");
    assert!(terminal.contains("pose 11 (12 of 12): sphere at"), "{terminal}");
    assert!(text.contains("verdict: PASS") && text.contains("updated scanner_to_base in"), "{text}");
    let sent = rig.c.dashboard().received();
    assert!(sent.iter().any(|l| l == "power on") && sent.iter().any(|l| l == "brake release"), "{sent:?}");
    assert_eq!(rig.scanner.captures(), 13, "one capture a pose and one of the bin");
    assert!(max_error(&rig.c.emu().joints(), &home(&cell)) < 2e-3, "the arm is back where it started");

    let file: ResultFile =
        yaml_serde::from_str(&std::fs::read_to_string(rig.out().join("calibration.yaml")).unwrap()).unwrap();
    let (dt, dr) = pose_error(&file.scanner_to_base.isometry(), &truth);
    let (dt0, dr0) = pose_error(&told, &truth);
    let offset = (Vector3::from(file.sphere_in_tcp) - SPHERE.centre_in_tcp).norm();
    println!(
        "emulated cell: config {:.1} mm, {:.2} deg off; calibrated {:.3} mm, {:.4} deg off; sphere offset {:.3} mm off; \
         RMS {:.3} mm over {} poses; {wall:.1} s wall",
        dt0 * 1e3,
        dr0.to_degrees(),
        dt * 1e3,
        dr.to_degrees(),
        offset * 1e3,
        file.rms_mm,
        file.used.iter().filter(|u| **u).count()
    );
    assert!(dt0 > 0.01 && dr0.to_degrees() > 1.0, "the config is told a pose well off");
    assert!(dt <= 0.5e-3 && dr.to_degrees() <= 0.1, "{:.3} mm, {:.4} deg", dt * 1e3, dr.to_degrees());
    assert!(offset < 0.5e-3);

    // The config now holds the calibrated pose, and only that line changed.
    let updated = RealCell::load(&rig.config).unwrap();
    let (dt, dr) = pose_error(&updated.config.scanner.scanner_to_base.isometry(), &truth);
    assert!(dt <= 0.5e-3 && dr.to_degrees() <= 0.1);
    let after = rig.config_text();
    let changed: Vec<_> = before.lines().zip(after.lines()).filter(|(a, b)| a != b).collect();
    assert_eq!((changed.len(), before.lines().count()), (1, after.lines().count()), "{changed:?}");
    assert!(changed[0].1.starts_with("  scanner_to_base: { xyz: ["), "{changed:?}");

    // The bin, through the calibrated pose.
    let truth = BinEstimate::of_config(&real.bin);
    let bin: yaml_serde::Value =
        yaml_serde::from_str(&std::fs::read_to_string(rig.out().join("bin.yaml")).unwrap()).unwrap();
    let pose: PoseSpec = yaml_serde::from_value(bin["pose"].clone()).unwrap();
    let (dx, dy) = (pose.xyz[0] - truth.xy[0], pose.xyz[1] - truth.xy[1]);
    let dyaw = pose.rpy_deg[2] - truth.yaw_deg;
    println!("bin: x {:+.2} mm, y {:+.2} mm, yaw {dyaw:+.3} deg", dx * 1e3, dy * 1e3);
    assert!(dx.abs() <= 2e-3 && dy.abs() <= 2e-3 && dyaw.abs() <= 0.5, "{pose:?} against {truth:?}");
}

/// Runs a calibration that must fail: the error, what the terminal showed; checks that nothing
/// was written and the config is as it was.
fn run_failing(rig: &Rig, options: CalibrateOptions) -> (String, String) {
    let before = rig.config_text();
    let (result, terminal) = run(&CalibrateOptions { yes: true, update_config: true, bin: true, ..options }, "");
    let error = result.expect_err("the calibration passed");
    println!("{terminal}error: {error}");
    assert_eq!(rig.config_text(), before, "the config was changed");
    assert!(!rig.out().exists(), "something was written into {}", rig.out().display());
    (error, terminal)
}

#[test]
fn a_protective_stop_mid_calibration_ends_it_with_the_pose_and_writes_nothing() {
    let rig = Rig::start(cell(), Flaw::None, 8, RobotMode::Running);
    // Three poses captured: stop the arm 0.05 rad into the move to the fourth.
    let emu = rig.c.shared();
    let captures = rig.scanner.captures.clone();
    let helper = std::thread::spawn(move || {
        let begin = Instant::now();
        while captures.load(Ordering::SeqCst) < 3 && begin.elapsed() < PATIENCE {
            std::thread::sleep(Duration::from_millis(2));
        }
        let q0 = emu.joints();
        while max_error(&emu.joints(), &q0) < 0.05 && begin.elapsed() < PATIENCE {
            std::thread::sleep(Duration::from_millis(2));
        }
        emu.inject_protective_stop();
    });
    let (error, _) = run_failing(&rig, rig.options());
    helper.join().unwrap();
    assert!(error.starts_with("pose 3: arm fault: protective stop"), "{error}");
    assert_eq!(rig.scanner.captures(), 3);
    let stopped = rig.c.emu().joints();
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(rig.c.emu().joints(), stopped, "the arm stands still");
}

#[test]
fn a_capture_without_points_ends_the_calibration_with_the_pose_and_writes_nothing() {
    let rig = Rig::start(cell(), Flaw::EmptyAt(2), 8, RobotMode::Running);
    let (error, _) = run_failing(&rig, rig.options());
    assert!(error.starts_with("pose 2: scanner fault:") && error.contains("no valid point"), "{error}");
}

#[test]
fn a_failed_verdict_shows_the_result_and_writes_nothing() {
    // The sphere is seen where joints up to 4 mrad off would put it: millimetres of residual.
    let rig = Rig::start(cell(), Flaw::JointError(0.004), 8, RobotMode::Running);
    let (error, terminal) = run_failing(&rig, rig.options());
    assert!(error.contains("the calibration failed its verdict, nothing written") && error.contains("RMS"), "{error}");
    assert!(terminal.contains("verdict: FAIL") && terminal.contains("pose  7: residual"), "{terminal}");
    assert_eq!(rig.scanner.captures(), 8, "every pose captured; the bin is not fitted after a fail");
}

#[test]
fn a_nan_pose_file_is_refused_before_the_controller_is_contacted() {
    let rig = Rig::start(cell(), Flaw::None, 8, RobotMode::Running);
    let poses = rig.dir.path().join("nan.yaml");
    std::fs::write(&poses, "joints_deg:\n  - [0, -90, 90, -90, -90, 0]\n  - [0, -90, .nan, -90, -90, 0]\n").unwrap();
    let (error, terminal) = run_failing(&rig, CalibrateOptions { poses: Some(poses), ..rig.options() });
    assert!(error.contains("nan.yaml") && error.contains("pose 1"), "{error}");
    assert!(terminal.is_empty(), "{terminal}");
    assert_eq!((rig.c.emu().accepted(), rig.scanner.captures()), (0, 0), "nothing was contacted");
}

#[test]
fn without_a_host_nothing_is_contacted() {
    let rig = Rig::start(cell(), Flaw::None, 8, RobotMode::Running);
    // The emulators' ports, but the shipped absence of a host.
    let lines = [rig.scanner.source(), ("host", "  host: null".into())];
    let config = write_config(rig.dir.path(), &rig.c, &lines);
    for dry_run in [true, false] {
        let options = CalibrateOptions { config: Some(config.clone()), dry_run, ..rig.options() };
        let (result, terminal) = run(&options, "y\n");
        let error = result.expect_err("ran without a host");
        assert!(error.contains("names no controller") && error.contains("--host"), "{error}");
        assert!(terminal.is_empty(), "{terminal}");
    }
    assert_eq!((rig.c.emu().accepted(), rig.scanner.captures()), (0, 0), "nothing was contacted");
    assert!(rig.c.dashboard().received().is_empty() && !rig.out().exists());
}

/// The real robot's address, or `None` (the test then says so and passes).
fn real_options(host: &str, out: &Path) -> CalibrateOptions {
    CalibrateOptions {
        config: Some(real_cell_config()),
        host: Some(host.into()),
        out: out.into(),
        ..CalibrateOptions::default()
    }
}

#[test]
#[ignore = "needs a real UR controller at BINPICK_UR_HOST and its scanner (BINPICK_CELL_CONFIG)"]
fn real_robot_calibration_dry_run_moves_nothing() {
    let Some(host) = real_host() else { return };
    let dir = tempfile::tempdir().unwrap();
    let options = CalibrateOptions { dry_run: true, ..real_options(&host, dir.path()) };
    let (_, controller) = RealCell::open(options.config.as_deref(), Some(&host)).unwrap();
    let before = controller.read_joints(Duration::from_secs(3)).unwrap();
    let (result, _) = run(&options, "");
    eprintln!("{}", result.unwrap());
    let after = controller.read_joints(Duration::from_secs(3)).unwrap();
    assert!(max_error(&before, &after) < 1e-3, "the arm moved: {before:?} -> {after:?}");
}

#[test]
#[ignore = "moves a real UR5 holding the sphere: BINPICK_UR_HOST, BINPICK_ALLOW_MOTION=1 (BINPICK_CELL_CONFIG)"]
fn real_robot_calibrates_the_scanner() {
    let Some(host) = real_host() else { return };
    if std::env::var("BINPICK_ALLOW_MOTION").as_deref() != Ok("1") {
        eprintln!("BINPICK_ALLOW_MOTION=1 is not set: the arm is not moved");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (result, terminal) = run(&CalibrateOptions { yes: true, ..real_options(&host, dir.path()) }, "");
    eprintln!("{terminal}");
    let text = result.unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{text}");
    assert!(text.contains("verdict: PASS") && dir.path().join("calibration.yaml").is_file());
}
