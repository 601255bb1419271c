//! `binpick calibrate scanner|bin` in simulation (issue 15, docs/calibration.md): the
//! simulated arm holds the sphere and the simulated scanner captures it, or the simulated
//! scanner scans the empty bin; the library (`calib`) solves; the result is printed, and with
//! `--out` written only when its verdict passes.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::Error;
use crate::calib::CalibrationConfig;
use crate::calib::bin::{BinEstimate, fit_bin, moved_bin};
use crate::calib::poses::{self, CalibrationPlan};
use crate::calib::run::{Progress, ScannerCalibration, calibrate_scanner};
use crate::config::{CellConfig, load_cell};
use crate::geometry::PoseSpec;
use crate::robot::ik::pose_error;
use crate::robot::model::RobotModel;
use crate::sim::SimScanner;
use crate::sim::calibration::{CalibrationSim, HeldSphere};

/// The sphere's centre in the simulated TCP frame, m: the truth the calibration solves for
/// (2 cm along the approach and a few millimetres aside, as in tests/it/calib.rs).
const SIM_SPHERE_IN_TCP: [f64; 3] = [0.004, -0.003, 0.02];
/// The seed of the simulated bin scan.
const BIN_SCAN_SEED: u64 = 7;

/// `binpick calibrate`: the cell calibration in simulation.
#[derive(clap::Subcommand)]
pub enum CalibrateCommand {
    /// Scanner-to-base (eye-to-hand) calibration in simulation: the simulated arm holds a sphere
    /// at the poses, the simulated scanner captures it, the solve gives `scanner_to_base`.
    Scanner(ScannerArgs),
    /// Bin localisation in simulation: one scan of the empty bin, its fitted pose and size
    /// against the config.
    Bin(BinArgs),
}

/// Options of `binpick calibrate scanner`.
#[derive(clap::Args)]
pub struct ScannerArgs {
    /// Cell config (default: the embedded config/sim.yaml); its scanner pose is what the
    /// calibration is told.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Calibration parameters (default: the built-in values of config/calibration.yaml).
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// Robot poses to visit (YAML `joints_deg:` or `tcp:`, or CSV of joint angles in degrees)
    /// instead of generated ones.
    #[arg(long)]
    pub poses: Option<PathBuf>,
    /// Put the simulated scanner this far from the config's pose, without telling the
    /// calibration: x y z (mm) roll pitch yaw (degrees), applied in the base frame (the turn
    /// is about the base origin, so it moves the scanner as well).
    #[arg(long, num_args = 6, allow_negative_numbers = true, value_names = ["X", "Y", "Z", "ROLL", "PITCH", "YAW"])]
    pub true_scanner_offset: Option<Vec<f64>>,
    /// Write calibration.yaml (the scanner_to_base line and the residuals) into this folder,
    /// only when the verdict passes.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Options of `binpick calibrate bin`.
#[derive(clap::Args)]
pub struct BinArgs {
    /// Cell config (default: the embedded config/sim.yaml): the bin the fit is compared with.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Put the simulated bin this far from the config's pose, without telling the fit: dx dy
    /// (mm) and a turn about its centre (degrees).
    #[arg(long, num_args = 3, allow_negative_numbers = true, value_names = ["DX", "DY", "DYAW"])]
    pub true_bin_offset: Option<Vec<f64>>,
    /// Write bin.yaml (the bin.pose line and the fit) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs a `binpick calibrate` command; returns what to print.
pub fn run(command: &CalibrateCommand) -> Result<String, Error> {
    match command {
        CalibrateCommand::Scanner(args) => scanner(args),
        CalibrateCommand::Bin(args) => bin(args),
    }
}

/// `cell` with its scanner moved by `offset` (x y z mm, roll pitch yaw deg) in the base frame.
fn with_scanner_moved(cell: &CellConfig, offset: &[f64]) -> CellConfig {
    let [r, p, y] = [offset[3], offset[4], offset[5]].map(f64::to_radians);
    let shift = Isometry3::from_parts(
        Translation3::from(Vector3::new(offset[0], offset[1], offset[2]) * 1e-3),
        UnitQuaternion::from_euler_angles(r, p, y),
    );
    let mut moved = cell.clone();
    moved.scanner.pose = PoseSpec::from_isometry(&(shift * cell.scanner.isometry()));
    moved
}

/// Refuses non-finite numbers on the command line.
fn finite(what: &'static str, values: &[f64]) -> Result<(), Error> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::NotFinite { what, value: *v }),
        None => Ok(()),
    }
}

fn scanner(args: &ScannerArgs) -> Result<String, Error> {
    let told = load_cell(args.config.as_deref())?;
    let config: CalibrationConfig = match &args.calibration {
        Some(path) => crate::config::load(path)?,
        None => CalibrationConfig::default(),
    };
    let real = match &args.true_scanner_offset {
        Some(offset) => {
            finite("--true-scanner-offset", offset)?;
            with_scanner_moved(&told, offset)
        }
        None => told.clone(),
    };
    let told_pose = told.scanner.isometry();
    let home = told.robot.home_deg.map(f64::to_radians);
    let plan = match &args.poses {
        Some(path) => {
            let targets = poses::load_pose_file(path)?;
            poses::plan_poses(&told, &config, &targets, &home)?
        }
        None => poses::generate(&told, &told_pose, &config, &home)?,
    };
    tracing::info!(
        "{} poses planned ({:.0} s of moves at {} of the joint limits)",
        plan.poses.len(),
        plan.duration(),
        config.poses.speed_scale
    );
    let sphere = HeldSphere { diameter: config.sphere_diameter, centre_in_tcp: Vector3::from(SIM_SPHERE_IN_TCP) };
    let calibration = run_sim(&real, &told_pose, sphere, &config, &plan)?;

    let mut text = String::new();
    let _ = writeln!(text, "scanner calibration in simulation, {} poses", plan.poses.len());
    let missed = calibration.misses();
    if !missed.is_empty() {
        let _ = writeln!(text, "{} poses without a sphere (skipped):\n{}", missed.len(), missed.join("\n"));
    }
    let result = &calibration.result;
    let outliers = result.used.iter().filter(|u| !**u).count();
    let _ = writeln!(text, "{result}");
    let _ = writeln!(text, "outliers rejected: {outliers}");
    let (dt, dr) = pose_error(&result.scanner_to_base, &real.scanner.isometry());
    let (dt0, dr0) = pose_error(&real.scanner.isometry(), &told_pose);
    let offset_error = (result.sphere_in_tcp - sphere.centre_in_tcp).norm();
    let _ = writeln!(
        text,
        "simulation's check (the simulated truth, unknown on a real cell): scanner {:.1} mm and {:.2} deg \
         from the config's pose; calibrated pose error {:.3} mm, {:.4} deg; sphere offset error {:.3} mm",
        dt0 * 1e3,
        dr0.to_degrees(),
        dt * 1e3,
        dr.to_degrees(),
        offset_error * 1e3
    );
    let file = match calibration.result_file("binpick calibrate scanner") {
        Ok(file) => file,
        Err(e) => {
            // The result is shown, nothing is written.
            print!("{text}");
            return Err(e.into());
        }
    };
    let _ = write!(text, "for config/ur5_cell.yaml, scanner section:\n  {}", calibration.config_snippet()?);
    if let Some(dir) = &args.out {
        let path = write_file(dir, "calibration.yaml", &file)?;
        let _ = writeln!(text, "wrote {}", path.display());
    }
    Ok(text)
}

/// Runs the plan on the simulated cell with a progress bar.
fn run_sim(
    real: &CellConfig,
    told_pose: &Isometry3<f64>,
    sphere: HeldSphere,
    config: &CalibrationConfig,
    plan: &CalibrationPlan,
) -> Result<ScannerCalibration, Error> {
    let (mut arm, mut scanner) = CalibrationSim::new(real, told_pose, sphere, plan.start)?.into_ports();
    let model = RobotModel::from_cell(real)?;
    let style = ProgressStyle::with_template("{bar:40} {pos}/{len} poses {elapsed} {msg}")?;
    let bar = ProgressBar::new(plan.poses.len() as u64).with_style(style);
    let outcome = calibrate_scanner(&mut arm, &mut scanner, &model, plan, told_pose, config, &mut |p| match p {
        Progress::Moving { index, total } => bar.set_message(format!("moving to pose {}/{total}", index + 1)),
        Progress::Captured { points, .. } => bar.set_message(format!("{points} points")),
        Progress::Found { index, fit } => {
            let c = fit.centre.coords * 1e3;
            tracing::info!("pose {index}: sphere at [{:.1}, {:.1}, {:.1}] mm (scanner frame)", c.x, c.y, c.z);
            bar.inc(1);
        }
        Progress::Missed { index, error } => {
            tracing::warn!("pose {index}: no sphere, skipped: {error}");
            bar.inc(1);
        }
        Progress::Solving { usable } => bar.set_message(format!("solving over {usable} poses")),
    });
    bar.finish_and_clear();
    Ok(outcome?)
}

fn bin(args: &BinArgs) -> Result<String, Error> {
    let cell = load_cell(args.config.as_deref())?;
    let mut real = cell.clone();
    if let Some(o) = &args.true_bin_offset {
        finite("--true-bin-offset", o)?;
        real.bin = moved_bin(&cell.bin, o[0] * 1e-3, o[1] * 1e-3, o[2]);
    }
    let cloud = SimScanner::new(&real).capture(&[], BIN_SCAN_SEED)?;
    tracing::info!("scanned the empty bin: {} points", cloud.len());
    let fit = fit_bin(&cloud, &cell.bin)?;
    let mut text = format!("bin fitted in one simulated scan of the empty bin:\n{fit}\n");
    let truth = BinEstimate::of_config(&real.bin);
    let m = &fit.measured;
    let yaw = (m.yaw_deg - truth.yaw_deg + 90.0).rem_euclid(180.0) - 90.0;
    let _ = writeln!(
        text,
        "simulation's check (the simulated bin, unknown on a real cell): x {:+.2} mm, y {:+.2} mm, yaw {:+.3} deg, \
         floor {:+.2} mm, length {:+.2} mm, width {:+.2} mm",
        (m.xy[0] - truth.xy[0]) * 1e3,
        (m.xy[1] - truth.xy[1]) * 1e3,
        yaw,
        (m.floor_z - truth.floor_z) * 1e3,
        (m.inner_size[0] - truth.inner_size[0]) * 1e3,
        (m.inner_size[1] - truth.inner_size[1]) * 1e3,
    );
    let line = fit.bin_pose_yaml();
    let _ = write!(text, "for the cell config, bin section:\n  {line}");
    if let Some(dir) = &args.out {
        let body = format!("# binpick calibrate bin: paste pose into the bin section of the cell config\n{line}");
        let path = write_file(dir, "bin.yaml", &body)?;
        let _ = writeln!(text, "wrote {}", path.display());
    }
    Ok(text)
}

/// Writes `name` into `dir` (made if missing).
fn write_file(dir: &Path, name: &str, body: &str) -> Result<PathBuf, Error> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Create { path: dir.to_path_buf(), source })?;
    let path = dir.join(name);
    std::fs::write(&path, body).map_err(|source| Error::Writing { path: path.clone(), source })?;
    Ok(path)
}
