//! `binpick trials`: the simulated campaign (`sim::campaign`) with the pictures `render` draws.

use std::path::PathBuf;

use super::Error;
use super::args::{PredictorArgs, ShardArgs};
use super::predictors::Predictors;
use super::recording::{Recording, rerun_path};
use crate::cell::NoObserver;
use crate::render::CellPictures;
use crate::sim::campaign::{CampaignError, RunOptions, TrialsCommand, TrialsOptions};

/// Command-line options of `binpick trials`.
#[derive(Debug, Clone, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct TrialsArgs {
    /// `merge`, or none to run the campaign.
    #[command(subcommand)]
    pub merge: Option<TrialsSubcommand>,
    /// The campaign's options.
    #[command(flatten)]
    pub run: RunArgs,
}

/// The subcommands of `binpick trials`.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum TrialsSubcommand {
    /// Combine the run directories of shards into one summary.
    Merge {
        /// Shard run directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged run directory.
        #[arg(long, default_value = "runs/trials")]
        out: PathBuf,
    },
}

impl From<TrialsArgs> for TrialsOptions {
    fn from(a: TrialsArgs) -> Self {
        let merge = a.merge.map(|TrialsSubcommand::Merge { dirs, out }| TrialsCommand::Merge { dirs, out });
        Self { merge, run: a.run.into() }
    }
}

/// The campaign's options of `binpick trials`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Scene set YAML; repeat for several (default: scenes/paper-novel.yaml).
    #[arg(long)]
    pub scenes: Vec<PathBuf>,
    /// Which predictor proposes the grasps.
    #[command(flatten)]
    pub predictor: PredictorArgs,
    /// Runs of every scene; round r > 0 drops the scene's objects again with seed + r.
    #[arg(long, default_value_t = 1)]
    pub rounds: u32,
    /// Seed of scenes whose spec gives none (default: the config's seeds.scenes).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Scenes per set at most.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Also draw every attempt: `pictures/<scene>-r<round>-a<attempt>-<outcome>.png` in the run
    /// directory, the cloud the predictor saw with the chosen (or best rejected) grasp.
    #[arg(long)]
    pub pictures: bool,
    /// Also write every attempt's physics trace (`binpick plan --trace`'s CSV):
    /// `traces/<scene>-r<round>-a<attempt>-<outcome>.csv` in the run directory.
    #[arg(long)]
    pub traces: bool,
    /// Which part of the work this process does.
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Also write a Rerun recording of the run to this file (`run.rrd` in the run directory
    /// when no file is given): the cell, every capture, the grasps, the motions and the
    /// objects, one timeline per attempt (docs/rerun.md). Needs a build with `--features rerun`.
    #[arg(long, value_name = "RRD")]
    #[allow(clippy::option_option)]
    pub rerun: Option<Option<PathBuf>>,
    /// The run directory (an earlier run's directory with the same options resumes).
    #[arg(long, default_value = "runs/trials")]
    pub out: PathBuf,
}

impl From<RunArgs> for RunOptions {
    fn from(a: RunArgs) -> Self {
        Self {
            config: a.config,
            scenes: a.scenes,
            predictor: a.predictor.predictor.into(),
            command: a.predictor.command,
            model: a.predictor.model,
            rounds: a.rounds,
            seed: a.seed,
            limit: a.limit,
            pictures: a.pictures,
            traces: a.traces,
            shard: a.shard.shard,
            out: a.out,
        }
    }
}

/// Runs `binpick trials` (or `trials merge`); returns the summary to print.
pub fn run(options: &TrialsOptions) -> Result<String, CampaignError> {
    crate::sim::campaign::run(options, &CellPictures, &Predictors, &NoObserver)
}

/// Runs `binpick trials` as the command line gives it, with its Rerun recording when
/// `--rerun` asks for one; returns the summary to print.
pub fn run_args(args: TrialsArgs) -> Result<String, Error> {
    let path = rerun_path(&args.run.rerun, &args.run.out, "run.rrd");
    // Opened first: a build without Rerun, or a file that cannot be made, stops the run before it starts.
    let recording = Recording::open(path.as_deref(), "binpick trials")?;
    let summary = crate::sim::campaign::run(&args.into(), &CellPictures, &Predictors, recording.observer())?;
    Ok(match recording.finish()? {
        Some(path) => {
            format!("{summary}Rerun recording: {} (open it with `rerun {}`)\n", path.display(), path.display())
        }
        None => summary,
    })
}
