//! `binpick dataset generate`: GraNet training samples from the seeded scenes of a scene set —
//! per scene its labels once, then per view a capture from a perturbed scanner pose, cropped
//! to the workspace as the pick loop crops it, labelled and written as one sample file.
//! Resumable (samples that read back are kept), shardable like `trials`, and deterministic:
//! a sample's bytes follow from `dataset.json` (options and cell config) alone, whatever the
//! thread count, shard or interruption.
//!
//! - [`plan`]: the options and config, from the command line, a spec file or a `dataset.json`.
//! - [`samples`]: one scene's samples, timed by stage.
//! - [`views`]: the scanner poses of the views.

pub mod plan;
pub mod samples;
pub mod views;

pub use plan::{DatasetOptions, DatasetSpecFile, Plan};
pub use views::{MAX_SHIFT, MAX_TILT_DEG, view_cell};

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

use rayon::prelude::*;

use super::args::ShardArgs;
use crate::assets::ObjectLibrary;
use crate::granet::dataset::{DatasetError, SAMPLE_EXTENSION, Sample, read_sample};
use crate::grasp::annotate::LabelParams;
use crate::scene::SceneSpec;
use crate::sim::settle::generate;
use samples::{Stages, Written};

/// The subcommands of `binpick dataset`.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum DatasetCommand {
    /// Build training samples: per scene its labels once, then V captures from perturbed
    /// scanner poses, each cropped to the workspace and labelled (`<scene>-v<view>.bpds`).
    Generate(GenerateOptions),
}

/// The scene sets shipped in `scenes/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SceneSplit {
    /// scenes/train.yaml: 1000 seeded scenes of seen objects.
    Train,
    /// scenes/seen.yaml (evaluation scenes: for a held-out set, not for training).
    Seen,
    /// scenes/similar.yaml.
    Similar,
    /// scenes/novel.yaml.
    Novel,
}

impl SceneSplit {
    /// The set's file name in `scenes/`, without `.yaml`.
    pub fn name(self) -> &'static str {
        match self {
            SceneSplit::Train => "train",
            SceneSplit::Seen => "seen",
            SceneSplit::Similar => "similar",
            SceneSplit::Novel => "novel",
        }
    }
}

/// Options of `binpick dataset generate`.
#[derive(Debug, Clone, clap::Args)]
pub struct GenerateOptions {
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long, conflicts_with = "from")]
    pub config: Option<PathBuf>,
    /// Dataset spec file (scene set, scenes, views, seed), e.g. config/dataset-train.yaml.
    #[arg(long, conflicts_with_all = ["split", "scenes_file", "scenes", "views", "seed", "from"])]
    pub spec: Option<PathBuf>,
    /// Make the dataset an earlier folder's dataset.json describes (its options and cell
    /// config), e.g. to regenerate it elsewhere.
    #[arg(long, conflicts_with_all = ["split", "scenes_file", "scenes", "views", "seed"])]
    pub from: Option<PathBuf>,
    /// Scene set by name: `scenes/<split>.yaml`.
    #[arg(long, value_enum, required_unless_present_any = ["scenes_file", "spec", "from"], conflicts_with = "scenes_file")]
    pub split: Option<SceneSplit>,
    /// Scene set YAML instead of --split.
    #[arg(long)]
    pub scenes_file: Option<PathBuf>,
    /// Use the first N scenes of the set.
    #[arg(long, required_unless_present_any = ["spec", "from"])]
    pub scenes: Option<usize>,
    /// Captures per scene: view 0 from the configured scanner pose, the others perturbed.
    #[arg(long, default_value_t = 2)]
    pub views: usize,
    /// Seed of the view perturbations.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Which part of the work this process does.
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Folder of the samples and `dataset.json` (an earlier run's folder resumes).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `binpick dataset`; returns the report to print.
pub fn run(command: &DatasetCommand) -> Result<String, super::Error> {
    match command {
        DatasetCommand::Generate(options) => generate_dataset(options),
    }
}

/// One scene's work: its spec and the views still to write.
struct Job {
    spec: SceneSpec,
    views: Vec<usize>,
}

fn parse_shard(text: Option<&str>) -> Result<(usize, usize), super::Error> {
    crate::sim::campaign::parse_shard(text).map_err(|e| super::Error::Shard(Box::new(e)))
}

/// Samples read back to time loading, at most.
const TIMED_READS: usize = 50;

fn generate_dataset(options: &GenerateOptions) -> Result<String, super::Error> {
    let started = Instant::now();
    let (shard, shards) = parse_shard(options.shard.shard.as_deref())?;
    let plan = Plan::new(options)?;
    let cell = &plan.cell;
    let library = ObjectLibrary::load(&cell.objects)?;
    let params = LabelParams::from_config(&cell.grasping.annotation)?;
    let out = &options.out;
    plan.check_folder(out)?;

    // Resume: a scene is done when every view reads back.
    let views = plan.options.views;
    let sample_path = |name: &str| out.join(format!("{name}.{SAMPLE_EXTENSION}"));
    let mine: Vec<SceneSpec> =
        plan.scenes().into_iter().enumerate().filter(|(i, _)| i % shards == shard).map(|(_, s)| s).collect();
    let jobs: Vec<Job> = mine
        .par_iter()
        .map(|spec| {
            let views = (0..views)
                .filter(|&v| match read_sample(&sample_path(&Sample::name_of(&spec.name, v))) {
                    Ok(_) => false,
                    Err(DatasetError::Io { error, .. }) if error.kind() == std::io::ErrorKind::NotFound => true,
                    Err(e) => {
                        tracing::warn!("{e}; making it again");
                        true
                    }
                })
                .collect();
            Job { spec: spec.clone(), views }
        })
        .filter(|job: &Job| !job.views.is_empty())
        .collect();
    let kept = mine.len() * views - jobs.iter().map(|j| j.views.len()).sum::<usize>();

    let bar = indicatif::ProgressBar::new(jobs.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let context =
        samples::Context { cell, params: &params, seed: plan.options.seed, out, base_scanner: OnceLock::new() };
    // Scenes in parallel, as rayon schedules them; annotating an object the label cache
    // lacks is one at a time (it is parallel itself, and two scenes must not write the same
    // cache file). A sample depends on its scene and view alone, so the order is free.
    let cache = Mutex::new(());
    let work_started = Instant::now();
    let results: Vec<(Vec<Written>, Stages)> = jobs
        .par_iter()
        .map(|job| {
            let mut stages = Stages::default();
            let scene = stages.time(|s| &mut s.settle, || generate(cell, &library, &job.spec))?;
            {
                let _one_at_a_time = cache.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                stages.time(|s| &mut s.label_grids, || samples::fill_cache(cell, &params, &scene))?;
            }
            let written = context.scene_samples(&scene, &job.views, &mut stages)?;
            bar.inc(1);
            Ok::<_, super::Error>((written, stages))
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let work_seconds = work_started.elapsed().as_secs_f64();
    let (mut written, mut stages, mut empty) = (Vec::new(), Stages::default(), Vec::new());
    for (job, (samples, scene_stages)) in jobs.iter().zip(results) {
        if samples.is_empty() {
            empty.push(job.spec.name.clone());
        }
        written.extend(samples);
        stages.add(&scene_stages);
    }
    let read_seconds = time_reads(&written)?;

    let samples = plan::count_samples(out)?;
    plan.write_info(out, samples)?;
    let run = RunSummary { plan: &plan, shard: (shard, shards), scenes: mine.len(), jobs: jobs.len(), kept, empty };
    Ok(run.report(options, &written, &stages, work_seconds, read_seconds, samples, started.elapsed().as_secs_f64()))
}

/// Seconds per sample to read back (and check) up to [`TIMED_READS`] of `written`.
fn time_reads(written: &[Written]) -> Result<Option<f64>, super::Error> {
    let some = &written[..written.len().min(TIMED_READS)];
    if some.is_empty() {
        return Ok(None);
    }
    let started = Instant::now();
    for w in some {
        read_sample(&w.path)?;
    }
    Ok(Some(started.elapsed().as_secs_f64() / some.len() as f64))
}

/// What a run did, for its report.
struct RunSummary<'a> {
    plan: &'a Plan,
    shard: (usize, usize),
    /// Scenes of this shard, and those that needed work.
    scenes: usize,
    jobs: usize,
    /// Samples an earlier run had written.
    kept: usize,
    /// Scenes that gave no sample.
    empty: Vec<String>,
}

impl RunSummary<'_> {
    #[allow(clippy::too_many_arguments)]
    fn report(
        &self,
        options: &GenerateOptions,
        written: &[Written],
        stages: &Stages,
        work_seconds: f64,
        read_seconds: Option<f64>,
        samples: usize,
        seconds: f64,
    ) -> String {
        let (shard, shards) = self.shard;
        let o = &self.plan.options;
        let mut report = String::new();
        let _ = writeln!(
            report,
            "{}: {} scenes x {} views of {} (shard {shard}/{shards}: {} scenes); {} samples written, {} kept from an earlier run",
            options.out.display(),
            o.scenes,
            o.views,
            self.plan.source,
            self.scenes,
            written.len(),
            self.kept
        );
        if !self.empty.is_empty() {
            let _ = writeln!(
                report,
                "{} scenes kept no object in the bin and gave no sample: {}",
                self.empty.len(),
                self.empty.join(", ")
            );
        }
        if !written.is_empty() {
            let n = written.len() as f64;
            let bytes: u64 = written.iter().map(|w| w.bytes).sum();
            let points: usize = written.iter().map(|w| w.points).sum();
            let objects: usize = written.iter().map(|w| w.object_points).sum();
            let _ = writeln!(
                report,
                "{:.2} s per scene, {:.2} s per sample on {} threads; {:.0} kB per sample ({:.1} MB in all); {:.0} points per sample, {:.1} % on objects",
                work_seconds / self.jobs.max(1) as f64,
                work_seconds / n,
                rayon::current_num_threads(),
                bytes as f64 / n / 1e3,
                bytes as f64 / 1e6,
                points as f64 / n,
                100.0 * objects as f64 / points.max(1) as f64
            );
            let _ = writeln!(report, "{}", stages.report(self.jobs, written.len()));
        }
        if let Some(read) = read_seconds {
            let _ = writeln!(report, "reading a sample back: {:.1} ms", read * 1e3);
        }
        let _ = writeln!(report, "{samples} samples in the folder; {seconds:.1} s in all");
        report
    }
}
