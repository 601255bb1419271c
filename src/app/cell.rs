//! `binpick cell`: the real UR5 cell (`hw::ur_cell`) with the pictures `render` draws.

use std::io::{BufRead, Write};
use std::path::PathBuf;

use super::args::PredictorArg;
use super::predictors::Predictors;

use crate::hw::ur_cell::{CellOptions, RealCellError};
use crate::render::CellPictures;

#[derive(Debug, Clone, clap::Args)]
pub struct CellArgs {
    /// Real-cell config (default: config/ur5_cell.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Controller host, instead of the config's `controller.host`.
    #[arg(long)]
    pub host: Option<String>,
    /// Capture, predict, filter and plan one attempt; write dry-run.png and dry-run.json into
    /// --out; move nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Start without asking, and take the gripper's account of every attempt as the referee's
    /// answer (needs --objects).
    #[arg(long)]
    pub yes: bool,
    #[arg(long, default_value = "runs/cell")]
    pub out: PathBuf,
    #[arg(long, value_enum, default_value_t)]
    pub predictor: PredictorArg,
    /// With `--predictor command`: the command line (see `binpick trials --help`).
    #[arg(long)]
    pub command: Option<String>,
    /// With `--predictor granet`: the model folder (default: models/granet-cpu).
    #[arg(long)]
    pub model: Option<PathBuf>,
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

impl From<CellArgs> for CellOptions {
    fn from(a: CellArgs) -> Self {
        Self {
            config: a.config,
            host: a.host,
            dry_run: a.dry_run,
            yes: a.yes,
            out: a.out,
            predictor: a.predictor.into(),
            command: a.command,
            model: a.model,
            scene: a.scene,
            objects: a.objects,
            seed: a.seed,
        }
    }
}

/// Runs `binpick cell`: questions go to `output`, answers come from `input`; returns the
/// summary to print.
pub fn run(options: &CellOptions, input: &mut dyn BufRead, output: &mut dyn Write) -> Result<String, RealCellError> {
    crate::hw::ur_cell::run(options, input, output, &CellPictures, &Predictors)
}
