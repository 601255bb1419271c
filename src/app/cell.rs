//! `binpick cell`: the real UR5 cell (`hw::ur_cell`) with the pictures `render` draws, and
//! `binpick cell calibrate` (`hw::cell_calibrate`).

use std::io::{BufRead, Write};
use std::path::PathBuf;

use super::args::PredictorArgs;
use super::predictors::Predictors;

use crate::hw::cell_calibrate::CalibrateOptions;
use crate::hw::real_cell::RealCellError;
use crate::hw::ur_cell::CellOptions;
use crate::render::CellPictures;

/// Options of `binpick cell`.
#[derive(Debug, Clone, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct CellArgs {
    /// `calibrate`, or none for a scene run.
    #[command(subcommand)]
    pub action: Option<CellAction>,
    /// Which real cell.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Capture, predict, filter and plan one attempt; write dry-run.png and dry-run.json into
    /// --out; move nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Start without asking, and take the gripper's account of every attempt as the referee's
    /// answer (needs --objects).
    #[arg(long)]
    pub yes: bool,
    /// The run folder: the attempt log, the pictures, the report.
    #[arg(long, default_value = "runs/cell")]
    pub out: PathBuf,
    /// Which predictor proposes the grasps.
    #[command(flatten)]
    pub predictor: PredictorArgs,
    /// The scene's name in the log.
    #[arg(long, default_value = "bin")]
    pub scene: String,
    /// Objects in the bin at the start (default: asked).
    #[arg(long)]
    pub objects: Option<usize>,
    /// Seed of the workspace samples (default: the cell config's seeds.scenes).
    #[arg(long)]
    pub seed: Option<u64>,
}

/// `--config` and `--host`: which real cell, shared by `binpick cell` and `cell calibrate`.
#[derive(Debug, Clone, clap::Args)]
pub struct ControllerArgs {
    /// Real-cell config (default: config/ur5_cell.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Controller host name or IP address (needed unless your config sets `controller.host`).
    #[arg(long)]
    pub host: Option<String>,
}

/// What `binpick cell` does other than a scene run.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum CellAction {
    /// Calibrate the scanner on the real cell: the arm holds a matte sphere at planned poses, the
    /// scanner captures it, the solve gives `scanner_to_base`; --bin also fits the empty bin.
    Calibrate(CalibrateArgs),
}

/// Options of `binpick cell calibrate`.
#[derive(Debug, Clone, clap::Args)]
pub struct CalibrateArgs {
    /// Which real cell.
    #[command(flatten)]
    pub controller: ControllerArgs,
    /// Calibration parameters (default: the built-in values of config/calibration.yaml).
    #[arg(long)]
    pub calibration: Option<PathBuf>,
    /// Robot poses to visit (YAML `joints_deg:` or `tcp:`, or CSV of joint angles in degrees)
    /// instead of generated ones.
    #[arg(long)]
    pub poses: Option<PathBuf>,
    /// Also fit the bin's pose in one capture at the end (the bin must be empty).
    #[arg(long)]
    pub bin: bool,
    /// Plan and check every pose against the safety limits, capture once, write
    /// calibration-plan.json into --out; move nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Start without asking.
    #[arg(long)]
    pub yes: bool,
    /// Where calibration.yaml (and bin.yaml) are written, only when the verdict passes.
    #[arg(long, default_value = "runs/cell-calibration")]
    pub out: PathBuf,
    /// On a pass, also replace the scanner_to_base line of the real-cell config.
    #[arg(long, conflicts_with = "dry_run")]
    pub update_config: bool,
}

impl From<CellArgs> for CellOptions {
    fn from(a: CellArgs) -> Self {
        Self {
            config: a.controller.config,
            host: a.controller.host,
            dry_run: a.dry_run,
            yes: a.yes,
            out: a.out,
            predictor: a.predictor.predictor.into(),
            command: a.predictor.command,
            model: a.predictor.model,
            scene: a.scene,
            objects: a.objects,
            seed: a.seed,
        }
    }
}

impl From<CalibrateArgs> for CalibrateOptions {
    fn from(a: CalibrateArgs) -> Self {
        Self {
            config: a.controller.config,
            host: a.controller.host,
            calibration: a.calibration,
            poses: a.poses,
            bin: a.bin,
            dry_run: a.dry_run,
            yes: a.yes,
            out: a.out,
            update_config: a.update_config,
        }
    }
}

/// Runs the command line's `binpick cell [calibrate]` on stdin and stdout.
pub fn command(mut args: CellArgs, input: &mut dyn BufRead, output: &mut dyn Write) -> Result<String, RealCellError> {
    match args.action.take() {
        Some(CellAction::Calibrate(calibrate_args)) => calibrate(&calibrate_args.into(), input, output),
        None => run(&args.into(), input, output),
    }
}

/// Runs `binpick cell`: questions go to `output`, answers come from `input`; returns the
/// summary to print.
pub fn run(options: &CellOptions, input: &mut dyn BufRead, output: &mut dyn Write) -> Result<String, RealCellError> {
    crate::hw::ur_cell::run(options, input, output, &CellPictures, &Predictors)
}

/// Runs `binpick cell calibrate`: questions and progress go to `output`, answers come from
/// `input`; returns what to print.
pub fn calibrate(
    options: &CalibrateOptions,
    input: &mut dyn BufRead,
    output: &mut dyn Write,
) -> Result<String, RealCellError> {
    crate::hw::cell_calibrate::run(options, input, output)
}
