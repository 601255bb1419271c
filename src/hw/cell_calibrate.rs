//! `binpick cell calibrate`: the scanner's hand-eye calibration on the real cell (and, with
//! `--bin`, the bin's pose), with the library's procedure (`calib::run::calibrate_scanner`)
//! over the real adapters, opened as `binpick cell` opens them (`hw::real_cell`: the config,
//! the controller's address, the confirmation, power-on, `UrArm` behind `SafeArm`).
//!
//! - The poses (generated in the view of the configured `scanner_to_base`, or `--poses`) are
//!   planned from the arm's joints, read over RTDE (outputs only), at the calibration's
//!   `speed_scale` but no faster than the safety cap; every move, and the one back, is checked
//!   against the safety limits before anything moves.
//! - `--dry-run` plans and checks, captures once (with `--bin`, fits the bin in that capture),
//!   writes `calibration-plan.json` into `--out` and moves nothing.
//! - A run shows what will run and waits for `y` (unless `--yes`), needs the arm at home, then
//!   visits the poses; the arm returns to where it started.
//! - Only a passing result is written: `calibration.yaml` (and `bin.yaml`) into `--out`, and
//!   with `--update-config` the config's `scanner_to_base` line. A bad pose file, a capture
//!   without points, an arm or scanner fault, a failed verdict or a bin not found end with the
//!   error and write nothing.

use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::Serialize;

use crate::calib::CalibrationConfig;
use crate::calib::bin::{BinFit, fit_bin};
use crate::calib::poses::{self, CalibrationPlan};
use crate::calib::run::{Progress, ScannerCalibration, calibrate_scanner};
use crate::cell::Scanner;
use crate::cell::safety::SafetyLimits;
use crate::config::CellConfig;
use crate::geometry::{PointCloud, PoseSpec};
use crate::hw::ply_scanner::ScannerAdapter;
use crate::hw::real_cell::{
    Controller, DRY_RUN_RTDE_TIMEOUT, RealCell, RealCellConfig, RealCellError, check_home, confirm,
};
use crate::robot::model::RobotModel;
use crate::robot::timing::Joints;

/// The options of `binpick cell calibrate`.
#[derive(Debug, Clone, Default)]
pub struct CalibrateOptions {
    /// Real-cell config (default: config/ur5_cell.yaml).
    pub config: Option<PathBuf>,
    /// Controller host, instead of the config's `controller.host`.
    pub host: Option<String>,
    /// Calibration parameters (default: the built-in values of config/calibration.yaml).
    pub calibration: Option<PathBuf>,
    /// Robot poses to visit instead of generated ones (see `calib::poses::load_pose_file`).
    pub poses: Option<PathBuf>,
    /// Also fit the bin (it must be empty) in one capture at the end.
    pub bin: bool,
    /// Plan and check every pose, capture once, write the plan; move nothing.
    pub dry_run: bool,
    /// Start without asking.
    pub yes: bool,
    /// Where the results (or the dry run's plan) are written.
    pub out: PathBuf,
    /// On a pass, also replace the `scanner_to_base` line of the real-cell config.
    pub update_config: bool,
}

/// One planned pose as the dry run writes it.
#[derive(Serialize)]
struct PlannedPose {
    q_deg: Joints,
    tcp: PoseSpec,
    /// Where the sphere should be, base frame, m (the offset guess at the TCP).
    sphere_expected: [f64; 3],
    /// The move there, s.
    move_s: f64,
}

/// `calibration-plan.json`: what a run would do.
#[derive(Serialize)]
struct PlanRecord<'a> {
    /// Where the plan starts: the arm's joints, or home when the controller did not answer.
    start_from: &'a str,
    start_deg: Joints,
    speed_scale: f64,
    poses: Vec<PlannedPose>,
    back_s: f64,
    motion_s: f64,
    safety: &'static str,
    capture_points: usize,
    /// With --bin: the bin's `pose` line fitted in the capture (through the configured pose),
    /// or why it was not found.
    bin_pose: Option<String>,
}

/// Runs `binpick cell calibrate`; returns what to print. Questions, progress and a failed
/// result go to `output`, answers come from `input`.
pub fn run(
    options: &CalibrateOptions,
    input: &mut dyn BufRead,
    output: &mut dyn Write,
) -> Result<String, RealCellError> {
    let (real, controller) = RealCell::open(options.config.as_deref(), options.host.as_deref())?;
    let RealCell { path, config, cell } = &real;
    let mut calibration: CalibrationConfig = match &options.calibration {
        Some(file) => crate::config::load(file)?,
        None => CalibrationConfig::default(),
    };
    // The cap is a fraction of the same joint limits: moves timed faster would be refused.
    let speed = &mut calibration.poses.speed_scale;
    *speed = speed.min(config.safety.max_speed_fraction);
    let targets = options.poses.as_deref().map(poses::load_pose_file).transpose()?;
    let model = RobotModel::from_cell(cell).map_err(|e| RealCellError::Setup(e.into()))?;
    let limits = SafetyLimits::new(&model, config.safety);
    limits.check_cell(cell)?;
    let told = config.scanner.scanner_to_base.isometry();
    let home = cell.robot.home_deg.map(f64::to_radians);

    let (start, start_from) = match controller.read_joints(DRY_RUN_RTDE_TIMEOUT) {
        Ok(q) => (q, format!("the arm's joints, read from {}", controller.host)),
        Err(e) if options.dry_run => (home, format!("home: the controller at {} did not answer: {e}", controller.host)),
        Err(e) => {
            return Err(RealCellError::NotReady(format!("reading the arm's joints from {}: {e}", controller.host)));
        }
    };
    let plan = match &targets {
        Some(targets) => poses::plan_poses(cell, &calibration, targets, &start)?,
        None => poses::generate(cell, &told, &calibration, &start)?,
    };
    for (index, trajectory) in plan.moves.iter().chain([&plan.back]).enumerate() {
        limits.check(trajectory).map_err(|error| RealCellError::MoveRefused { index, error })?;
    }
    let mut scanner = ScannerAdapter::new(&config.scanner)?;

    if options.dry_run {
        return dry_run(options, &plan, &calibration, &start_from, &mut scanner, cell);
    }
    check_home(&start, &home)?;
    let summary = what_will_run(options, &controller, config, path, &calibration, &plan);
    if !confirm(&summary, options.yes, input, output)? {
        return Ok("not started\n".into());
    }
    let mut arm = controller.connect_arm(&model, limits)?;
    let total = plan.poses.len();
    let calibrated = calibrate_scanner(&mut arm, &mut scanner, &model, &plan, &told, &calibration, &mut |p| {
        // Progress on the terminal; a failed write there must not stop the arm mid-plan.
        let _ = match p {
            Progress::Found { index, fit } => {
                let c = fit.centre.coords * 1e3;
                let (x, y, z, n) = (c.x, c.y, c.z, fit.inliers);
                writeln!(
                    output,
                    "pose {index:2} ({} of {total}): sphere at [{x:.1}, {y:.1}, {z:.1}] mm, {n} points",
                    index + 1
                )
            }
            Progress::Missed { index, error } => {
                writeln!(output, "pose {index:2} ({} of {total}): no sphere, skipped: {error}", index + 1)
            }
            _ => Ok(()),
        };
    })?;
    let mut text = describe(&calibrated);
    let result = calibrated.result_file("binpick cell calibrate").map_err(RealCellError::from).and_then(|file| {
        let bin = options.bin.then(|| fit_bin_calibrated(&mut scanner, &told, &calibrated, cell)).transpose()?;
        Ok((file, bin))
    });
    let (file, bin) = match result {
        Ok(done) => done,
        Err(e) => {
            // The result is shown, nothing is written.
            output.write_all(text.as_bytes()).map_err(RealCellError::Terminal)?;
            return Err(e);
        }
    };
    let snippet = calibrated.config_snippet()?;
    text += &format!("for the scanner section of {}:\n  {snippet}", path.display());
    let updated = if options.update_config { Some(with_scanner_to_base(path, &snippet, &calibrated)?) } else { None };
    let written = write_result(&options.out, "calibration.yaml", &file)?;
    text += &format!("wrote {}\n", written.display());
    if let Some(fit) = &bin {
        let line = fit.bin_pose_yaml();
        text += &format!(
            "bin fitted in one capture of the empty bin:\n{fit}\nfor the bin section of {}:\n  {line}",
            config.cell.display()
        );
        let body =
            format!("# binpick cell calibrate --bin: paste pose into the bin section of the cell config\n{line}");
        text += &format!("wrote {}\n", write_result(&options.out, "bin.yaml", &body)?.display());
    }
    if let Some(updated) = updated {
        crate::atomic_file::write_bytes(path, updated.as_bytes())?;
        text += &format!("updated scanner_to_base in {}\n", path.display());
    }
    Ok(text)
}

/// The result as printed: the misses, the solve (pose, offset, residuals, verdict), the outliers.
fn describe(calibration: &ScannerCalibration) -> String {
    let mut text = String::new();
    let missed = calibration.misses();
    if !missed.is_empty() {
        text += &format!("{} poses without a sphere (skipped):\n{}\n", missed.len(), missed.join("\n"));
    }
    let result = &calibration.result;
    let outliers = result.used.iter().filter(|u| !**u).count();
    text + &format!("{result}\noutliers rejected: {outliers}\n")
}

/// One capture of the empty bin (the arm back at its start), moved from the configured scanner
/// pose to the calibrated one, and the bin fitted in it.
fn fit_bin_calibrated(
    scanner: &mut ScannerAdapter,
    told: &Isometry3<f64>,
    calibration: &ScannerCalibration,
    cell: &CellConfig,
) -> Result<BinFit, RealCellError> {
    let capture = scanner.capture()?;
    let to_calibrated = (calibration.result.scanner_to_base * told.inverse()).cast::<f32>();
    let points = capture.cloud.points.iter().map(|p| to_calibrated * *p).collect();
    Ok(fit_bin(&PointCloud::from_points(points), &cell.bin)?)
}

/// What the dry run does after planning: one capture, the plan written.
fn dry_run(
    options: &CalibrateOptions,
    plan: &CalibrationPlan,
    calibration: &CalibrationConfig,
    start_from: &str,
    scanner: &mut ScannerAdapter,
    cell: &CellConfig,
) -> Result<String, RealCellError> {
    let capture = scanner.capture()?;
    // Through the configured scanner pose, which the calibration is to correct: a bin that is
    // not found is reported, not an error.
    let bin = options.bin.then(|| fit_bin(&capture.cloud, &cell.bin));
    let deg = |q: &Joints| q.map(f64::to_degrees);
    let poses = plan
        .poses
        .iter()
        .zip(&plan.moves)
        .map(|(pose, trajectory)| PlannedPose {
            q_deg: deg(&pose.q),
            tcp: PoseSpec::from_isometry(&pose.tcp),
            sphere_expected: pose.expected_centre.coords.into(),
            move_s: trajectory.duration(),
        })
        .collect();
    let record = PlanRecord {
        start_from,
        start_deg: deg(&plan.start),
        speed_scale: calibration.poses.speed_scale,
        poses,
        back_s: plan.back.duration(),
        motion_s: plan.duration(),
        safety: "every move accepted",
        capture_points: capture.cloud.len(),
        bin_pose: bin.as_ref().map(|fit| match fit {
            Ok(fit) => fit.bin_pose_yaml().trim_end().to_string(),
            Err(e) => format!("not fitted: {e}"),
        }),
    };
    let json = serde_json::to_string_pretty(&record).map_err(|e| RealCellError::Setup(e.into()))?;
    let file = write_result(&options.out, "calibration-plan.json", &json)?;
    let mut text = format!(
        "dry run of binpick cell calibrate, from {start_from}: {} poses and back, {:.0} s of motion at {:.0} % of the \
         joint limits; the safety limits accept every move; one capture of {} points\n",
        plan.poses.len(),
        plan.duration(),
        calibration.poses.speed_scale * 100.0,
        capture.cloud.len()
    );
    match &bin {
        Some(Ok(fit)) => {
            text += &format!("bin fitted in that capture (through the configured scanner_to_base):\n{fit}\n")
        }
        Some(Err(e)) => {
            text += &format!("bin not fitted in that capture (through the configured scanner_to_base): {e}\n")
        }
        None => {}
    }
    if check_home(&plan.start, &cell.robot.home_deg.map(f64::to_radians)).is_err() {
        text += "the arm is not at home: a real run would refuse to start\n";
    }
    Ok(text + &format!("wrote {}; nothing moved\n", file.display()))
}

/// What a run will do, shown before the operator confirms it.
fn what_will_run(
    options: &CalibrateOptions,
    controller: &Controller,
    config: &RealCellConfig,
    path: &Path,
    calibration: &CalibrationConfig,
    plan: &CalibrationPlan,
) -> String {
    let PoseSpec { xyz: [x, y, z], rpy_deg: [r, p, w] } = config.scanner.scanner_to_base;
    let [ox, oy, oz] = calibration.sphere_offset_guess.map(|v| v * 1e3);
    let mut writes = format!("{}/calibration.yaml", options.out.display());
    if options.bin {
        writes += &format!(" and {}/bin.yaml", options.out.display());
    }
    if options.update_config {
        writes += &format!(", and the scanner_to_base line of {}", path.display());
    }
    format!(
        "binpick cell calibrate: the scanner's pose from a sphere the gripper holds\n\
         {}\
         \x20 moves       {} poses and back, {:.0} s of motion at {:.0} % of the joint limits (safety cap {:.0} %)\n\
         \x20 sphere      {:.1} mm, matte, held by the gripper near [{ox:.0}, {oy:.0}, {oz:.0}] mm in the TCP frame: put it in first\n\
         \x20 scanner     configured at xyz [{x:.4}, {y:.4}, {z:.4}] m, rpy [{r:.2}, {p:.2}, {w:.2}] deg (the poses are aimed with it)\n\
         \x20 bin         {}\n\
         \x20 writes      {writes}, only when the verdict passes\n",
        controller.describe(),
        plan.poses.len(),
        plan.duration(),
        calibration.poses.speed_scale * 100.0,
        config.safety.max_speed_fraction * 100.0,
        calibration.sphere_diameter * 1e3,
        if options.bin { "fitted in one capture at the end: it must be empty" } else { "not fitted (--bin)" },
    )
}

/// The config at `path` with its one `scanner_to_base:` line replaced by `snippet` (its
/// indentation kept); checked to parse as a real-cell config with the calibrated pose.
fn with_scanner_to_base(path: &Path, snippet: &str, calibration: &ScannerCalibration) -> Result<String, RealCellError> {
    let fail = |reason: String| RealCellError::UpdateConfig { path: path.into(), reason };
    let text = std::fs::read_to_string(path).map_err(|e| fail(e.to_string()))?;
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let at: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].trim_start().starts_with("scanner_to_base:")).collect();
    let [index] = at[..] else {
        return Err(fail(format!("{} lines start with `scanner_to_base:`, not one", at.len())));
    };
    let line = &lines[index];
    let indent = line[..line.len() - line.trim_start().len()].to_string();
    lines[index] = format!("{indent}{}", snippet.trim_end());
    let updated = lines.join("\n") + "\n";
    let base = path.parent().unwrap_or(Path::new(""));
    let parsed: RealCellConfig = crate::config::parse(&updated, path, base).map_err(|e| fail(e.to_string()))?;
    let (written, wanted) = (parsed.scanner.scanner_to_base.isometry(), calibration.result.scanner_to_base);
    let (dt, dr) = crate::robot::ik::pose_error(&written, &wanted);
    if dt > 1e-5 || dr > 1e-5 {
        return Err(fail("the replaced line does not read back as the calibrated pose".into()));
    }
    Ok(updated)
}

/// Writes `name` into `dir` (made if missing) whole or not at all.
fn write_result(dir: &Path, name: &str, body: &str) -> Result<PathBuf, RealCellError> {
    std::fs::create_dir_all(dir).map_err(|error| RealCellError::Create { path: dir.into(), error })?;
    let path = dir.join(name);
    crate::atomic_file::write_bytes(&path, body.as_bytes())?;
    Ok(path)
}
