//! Cell calibration (issue 15) end to end in simulation: the simulated arm holds a sphere, the
//! simulated scanner sees it through its ordinary capture, `calib::run::calibrate_scanner`
//! recovers the scanner's pose; the bin is found in a scan of it empty; and the refusals.
//! Print the measured errors with `cargo test --release --test it calib -- --nocapture`.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use binpick::calib::bin::{fit_bin, moved_bin};
use binpick::calib::hand_eye::MIN_POSES;
use binpick::calib::poses::{self, CalibrationPlan, PoseTarget};
use binpick::calib::run::{Progress, ScannerCalibration, calibrate_scanner};
use binpick::calib::{CalibError, CalibrationConfig};
use binpick::cell::{Capture, Scanner, ScannerError};
use binpick::config::{CellConfig, load_cell};
use binpick::geometry::PoseSpec;
use binpick::robot::ik::pose_error;
use binpick::robot::model::RobotModel;
use binpick::sim::SimScanner;
use binpick::sim::calibration::{CalibrationSim, HeldSphere};

/// The sphere as the simulated gripper holds it: 2 cm along the approach, a few mm aside.
const SPHERE: HeldSphere = HeldSphere { diameter: 0.04, centre_in_tcp: Vector3::new(0.004, -0.003, 0.02) };

fn home(cell: &CellConfig) -> [f64; 6] {
    cell.robot.home_deg.map(f64::to_radians)
}

/// `cell` with its scanner moved by `dxyz` (m) and turned by `drpy_deg` from where it is.
fn with_scanner_moved(cell: &CellConfig, dxyz: [f64; 3], drpy_deg: [f64; 3]) -> CellConfig {
    let [r, p, y] = drpy_deg.map(f64::to_radians);
    let pose =
        Isometry3::from_parts(Translation3::from(Vector3::from(dxyz)), UnitQuaternion::from_euler_angles(r, p, y))
            * cell.scanner.isometry();
    let mut moved = cell.clone();
    moved.scanner.pose = PoseSpec::from_isometry(&pose);
    moved
}

/// Runs the whole calibration with the scanner really in `real` and the calibration told
/// `told`'s scanner pose; the misses counted.
fn calibrate(
    real: &CellConfig,
    told: &CellConfig,
    sphere: HeldSphere,
    config: &CalibrationConfig,
) -> (Result<ScannerCalibration, CalibError>, usize) {
    let told_pose = told.scanner.isometry();
    let plan = poses::generate(told, &told_pose, config, &home(told)).unwrap();
    run_plan(real, &told_pose, sphere, config, &plan, |sim| sim)
}

fn run_plan(
    real: &CellConfig,
    told_pose: &Isometry3<f64>,
    sphere: HeldSphere,
    config: &CalibrationConfig,
    plan: &CalibrationPlan,
    adjust: impl FnOnce(CalibrationSim) -> CalibrationSim,
) -> (Result<ScannerCalibration, CalibError>, usize) {
    let sim = adjust(CalibrationSim::new(real, told_pose, sphere, plan.start).unwrap());
    let (mut arm, mut scanner) = sim.into_ports();
    let model = RobotModel::from_cell(real).unwrap();
    let mut missed = 0;
    let outcome = calibrate_scanner(&mut arm, &mut scanner, &model, plan, told_pose, config, &mut |p| {
        if let Progress::Missed { .. } = p {
            missed += 1;
        }
    });
    (outcome, missed)
}

fn report(name: &str, calibration: &ScannerCalibration, real: &CellConfig) -> (f64, f64) {
    let (dt, dr) = pose_error(&calibration.result.scanner_to_base, &real.scanner.isometry());
    let offset = (calibration.result.sphere_in_tcp - SPHERE.centre_in_tcp).norm();
    println!("{name}:\n{}", calibration.result);
    println!(
        "{name}: scanner pose error {:.4} mm, {:.5} deg; sphere offset error {:.4} mm",
        dt * 1e3,
        dr.to_degrees(),
        offset * 1e3
    );
    (dt, dr.to_degrees())
}

#[test]
fn calibration_recovers_the_configured_scanner_pose_in_simulation() {
    let cell = load_cell(None).unwrap();
    let config = CalibrationConfig::default();
    let (outcome, missed) = calibrate(&cell, &cell, SPHERE, &config);
    let calibration = outcome.unwrap();
    let (dt, dr) = report("configured scanner", &calibration, &cell);
    assert_eq!(missed, 0, "the sphere is seen at every generated pose");
    assert_eq!(calibration.records.len(), 12);
    assert!(dt <= 0.5e-3 && dr <= 0.1, "{:.4} mm, {dr:.4} deg", dt * 1e3);
    assert!((calibration.result.sphere_in_tcp - SPHERE.centre_in_tcp).norm() < 0.5e-3);
    assert!(calibration.result.verdict.pass, "{}", calibration.result);
    let snippet = calibration.config_snippet().unwrap();
    assert!(snippet.starts_with("scanner_to_base: { xyz: [0.5"), "{snippet}");
}

#[test]
fn calibration_recovers_a_scanner_that_is_not_where_the_config_says() {
    let told = load_cell(None).unwrap();
    // 2 cm and about 2 degrees away from the configured pose.
    let real = with_scanner_moved(&told, [0.012, -0.010, 0.012], [1.2, -1.0, 1.1]);
    let (dt0, dr0) = pose_error(&real.scanner.isometry(), &told.scanner.isometry());
    println!("perturbation: {:.1} mm, {:.2} deg", dt0 * 1e3, dr0.to_degrees());
    assert!(dt0 > 0.019 && dr0.to_degrees() > 1.9);
    let (outcome, missed) = calibrate(&real, &told, SPHERE, &CalibrationConfig::default());
    let calibration = outcome.unwrap();
    let (dt, dr) = report("perturbed scanner", &calibration, &real);
    assert_eq!(missed, 0);
    assert!(dt <= 0.5e-3 && dr <= 0.1, "{:.4} mm, {dr:.4} deg", dt * 1e3);
    assert!(calibration.result.verdict.pass);
}

#[test]
fn too_few_poses_are_refused() {
    let cell = load_cell(None).unwrap();
    let mut config = CalibrationConfig::default();
    config.poses.count = MIN_POSES - 2;
    let (outcome, _) = calibrate(&cell, &cell, SPHERE, &config);
    let err = outcome.unwrap_err();
    assert!(matches!(err, CalibError::TooFewPoses { usable: 4, required: MIN_POSES }), "{err}");
}

#[test]
fn poses_of_one_tool_orientation_are_refused() {
    let cell = load_cell(None).unwrap();
    let config = CalibrationConfig::default();
    let generated = poses::generate(&cell, &cell.scanner.isometry(), &config, &home(&cell)).unwrap();
    // The generated sphere centres, every one in one orientation (that of the generated pose
    // that lets the arm reach most of them without collision), in order.
    let offset = Vector3::from(config.sphere_offset_guess);
    let targets = generated
        .poses
        .iter()
        .map(|pose| {
            let rotation = pose.tcp.rotation;
            let mut targets: Vec<PoseTarget> = Vec::new();
            for p in &generated.poses {
                let tcp =
                    Isometry3::from_parts(Translation3::from(p.expected_centre.coords - rotation * offset), rotation);
                targets.push(PoseTarget::Tcp(tcp));
                if poses::plan_poses(&cell, &config, &targets, &home(&cell)).is_err() {
                    targets.pop();
                }
            }
            targets
        })
        .max_by_key(Vec::len)
        .unwrap();
    assert!(targets.len() >= MIN_POSES, "{} poses of one orientation", targets.len());
    let plan = poses::plan_poses(&cell, &config, &targets, &home(&cell)).unwrap();
    let (outcome, missed) = run_plan(&cell, &cell.scanner.isometry(), SPHERE, &config, &plan, |s| s);
    assert_eq!(missed, 0);
    let err = outcome.unwrap_err();
    println!("{} poses of one orientation: {err}", targets.len());
    let CalibError::Degenerate { reason, .. } = &err else { panic!("{err}") };
    assert!(reason.contains("same tool orientation"), "{err}");
}

#[test]
fn a_sphere_of_another_size_is_not_found_and_nothing_is_solved() {
    let cell = load_cell(None).unwrap();
    let small = HeldSphere { diameter: 0.025, ..SPHERE };
    let (outcome, missed) = calibrate(&cell, &cell, small, &CalibrationConfig::default());
    assert_eq!(missed, 12, "no pose shows a 40 mm sphere");
    let err = outcome.unwrap_err();
    assert!(matches!(err, CalibError::TooFewPoses { usable: 0, .. }), "{err}");
}

#[test]
fn an_arm_fault_mid_calibration_ends_it_with_the_pose() {
    let cell = load_cell(None).unwrap();
    let config = CalibrationConfig::default();
    let plan = poses::generate(&cell, &cell.scanner.isometry(), &config, &home(&cell)).unwrap();
    let (outcome, _) = run_plan(&cell, &cell.scanner.isometry(), SPHERE, &config, &plan, |s| s.fault_after(3));
    let err = outcome.unwrap_err();
    assert!(matches!(err, CalibError::Arm { index: 3, .. }), "{err}");
}

/// A scanner that returns `cloud` instead of its capture.
struct Broken<S>(S, fn(&mut Capture));

impl<S: Scanner> Scanner for Broken<S> {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        let mut capture = self.0.capture()?;
        (self.1)(&mut capture);
        Ok(capture)
    }
}

#[test]
fn captures_with_nan_or_no_points_end_the_calibration() {
    let cell = load_cell(None).unwrap();
    let config = CalibrationConfig::default();
    let plan = poses::generate(&cell, &cell.scanner.isometry(), &config, &home(&cell)).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    for (breakage, expected) in [
        ((|c: &mut Capture| c.cloud.points[10].x = f32::NAN) as fn(&mut Capture), "non-finite"),
        (|c: &mut Capture| c.cloud.points.clear(), "no points"),
    ] {
        let (mut arm, scanner) =
            CalibrationSim::new(&cell, &cell.scanner.isometry(), SPHERE, plan.start).unwrap().into_ports();
        let mut scanner = Broken(scanner, breakage);
        let err =
            calibrate_scanner(&mut arm, &mut scanner, &model, &plan, &cell.scanner.isometry(), &config, &mut |_| {})
                .unwrap_err();
        assert!(err.to_string().contains(expected), "{err}");
        assert!(matches!(err, CalibError::NonFinitePoints { .. } | CalibError::EmptyCloud), "{err}");
    }
}

#[test]
fn bad_pose_files_are_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let cell = load_cell(None).unwrap();
    let config = CalibrationConfig::default();
    let nan = dir.path().join("nan.yaml");
    std::fs::write(&nan, "joints_deg:\n  - [0, -90, 90, -90, -90, 0]\n  - [0, -90, .nan, -90, -90, 0]\n").unwrap();
    let err = poses::load_pose_file(&nan).unwrap_err();
    assert!(matches!(err, CalibError::BadPoseFile { .. }) && err.to_string().contains("pose 1"), "{err}");
    let short = dir.path().join("short.csv");
    std::fs::write(&short, "0,-90,90,-90,-90,0\n0,-90,90\n").unwrap();
    let err = poses::load_pose_file(&short).unwrap_err();
    assert!(err.to_string().contains("line 2") && err.to_string().contains("3 values"), "{err}");
    let far = dir.path().join("far.yaml");
    std::fs::write(&far, "tcp:\n  - { xyz: [0.5, 0.0, 0.4], rpy_deg: [180, 0, 0] }\n  - { xyz: [2.5, 0.0, 0.4] }\n")
        .unwrap();
    let targets = poses::load_pose_file(&far).unwrap();
    let err = poses::plan_poses(&cell, &config, &targets, &home(&cell)).unwrap_err();
    assert!(matches!(err, CalibError::Unreachable { index: 1, .. }), "{err}");
}

#[test]
fn a_moved_and_turned_bin_is_recovered_from_one_scan() {
    let cell = load_cell(None).unwrap();
    let mut real = cell.clone();
    real.bin = moved_bin(&cell.bin, 0.032, -0.024, 3.5);
    let cloud = SimScanner::new(&real).capture(&[], 7).unwrap();
    let fit = fit_bin(&cloud, &cell.bin).unwrap();
    println!("bin moved by (32, -24) mm and 3.5 deg:\n{fit}");
    let truth = binpick::calib::bin::BinEstimate::of_config(&real.bin);
    let m = &fit.measured;
    let (ex, ey) = (m.xy[0] - truth.xy[0], m.xy[1] - truth.xy[1]);
    let eyaw = m.yaw_deg - truth.yaw_deg;
    let efloor = m.floor_z - truth.floor_z;
    println!(
        "bin error: x {:+.3} mm, y {:+.3} mm, yaw {:+.4} deg, floor {:+.3} mm, size {:?} mm",
        ex * 1e3,
        ey * 1e3,
        eyaw,
        efloor * 1e3,
        std::array::from_fn::<f64, 3, _>(|i| (m.inner_size[i] - truth.inner_size[i]) * 1e3)
    );
    assert!(ex.abs() <= 2e-3 && ey.abs() <= 2e-3 && eyaw.abs() <= 0.5 && efloor.abs() <= 2e-3);
    assert!(m.inner_size.iter().zip(&truth.inner_size).all(|(a, b)| (a - b).abs() <= 3e-3), "{fit}");
    let ([dx, dy], dyaw, _, _) = fit.differences();
    assert!((dx - 0.032).abs() < 2e-3 && (dy + 0.024).abs() < 2e-3 && (dyaw - 3.5).abs() < 0.5);
}
