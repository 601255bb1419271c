//! `binpick dataset generate`: GraNet training samples from the seeded scenes of a scene set —
//! per scene its labels once (the expensive part), then per view a capture from a perturbed
//! scanner pose, cropped to the workspace as the pick loop crops it, labelled and written as
//! one sample file. Resumable (samples that read back are kept) and shardable like `trials`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::annotate::scene_objects;
use crate::assets::ObjectLibrary;
use crate::config::{CellConfig, ConfigFile, project_file};
use crate::geometry::PoseSpec;
use crate::granet::dataset::{
    DATASET_FILE, DatasetError, DatasetInfo, FORMAT_VERSION, SAMPLE_EXTENSION, Sample, read_info, read_sample,
    write_sample,
};
use crate::granet::targets::SceneTargets;
use crate::grasp::annotate::{CloudLabels, LabelParams, SceneLabelOptions, SceneLabels, cache_path, load_or_annotate};
use crate::grasp::workspace::Workspace;
use crate::scene::{SceneSet, SceneSpec, capture_seed};
use crate::sim::settle::generate;
use crate::sim::{Scene, SimScanner};

/// Views 1.. move the scanner by up to this much along each axis (m)...
pub const MAX_SHIFT: f64 = 0.04;
/// ...and turn it by up to this much (degrees) about a horizontal axis through the bin's
/// cavity, so it still looks at the bin.
pub const MAX_TILT_DEG: f64 = 12.0;
/// Draws of a view pose before giving up on one that sees the whole cavity.
const POSE_TRIES: usize = 50;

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

#[derive(Debug, Clone, clap::Args)]
pub struct GenerateOptions {
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Scene set by name: scenes/<split>.yaml.
    #[arg(long, value_enum, required_unless_present = "scenes_file", conflicts_with = "scenes_file")]
    pub split: Option<SceneSplit>,
    /// Scene set YAML instead of --split.
    #[arg(long)]
    pub scenes_file: Option<PathBuf>,
    /// Use the first N scenes of the set.
    #[arg(long)]
    pub scenes: usize,
    /// Captures per scene: view 0 from the configured scanner pose, the others perturbed.
    #[arg(long, default_value_t = 2)]
    pub views: usize,
    /// Seed of the view perturbations.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Make only scenes I, I+N, I+2N, ... of the N asked (0-based), e.g. `--shard 3/16`.
    #[arg(long)]
    pub shard: Option<String>,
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

/// The options that decide the samples, as `dataset.json` records them.
#[derive(Debug, Serialize)]
struct RecordedOptions<'a> {
    scene_set: &'a str,
    scenes: usize,
    views: usize,
    seed: u64,
}

/// One scene's work: its spec and the views still to write.
struct Job {
    spec: SceneSpec,
    views: Vec<usize>,
}

/// What one written sample cost.
struct Written {
    bytes: u64,
    points: usize,
    object_points: usize,
}

fn parse_shard(text: Option<&str>) -> Result<(usize, usize), super::Error> {
    crate::sim::campaign::parse_shard(text).map_err(|e| super::Error::Shard(Box::new(e)))
}

fn generate_dataset(options: &GenerateOptions) -> Result<String, super::Error> {
    let started = Instant::now();
    let (shard, shards) = parse_shard(options.shard.as_deref())?;
    if options.views == 0 {
        return Err(super::Error::Option { option: "--views", reason: "must be 1 or more".into() });
    }
    let cell = crate::config::load_cell(options.config.as_deref())?;
    let set_path = match (&options.scenes_file, options.split) {
        (Some(path), _) => path.clone(),
        (None, Some(split)) => {
            let name = clap::ValueEnum::to_possible_value(&split).map(|v| v.get_name().to_string()).unwrap_or_default();
            project_file(&format!("scenes/{name}.yaml"))
        }
        (None, None) => {
            return Err(super::Error::Option { option: "--split", reason: "give --split or --scenes-file".into() });
        }
    };
    let set = SceneSet::load(&set_path)?;
    let specs = set.expand(cell.seeds.scenes);
    if options.scenes == 0 || options.scenes > specs.len() {
        return Err(super::Error::Option {
            option: "--scenes",
            reason: format!("{}: {} has {} scenes", options.scenes, set_path.display(), specs.len()),
        });
    }
    let library = ObjectLibrary::load(&cell.objects)?;
    let params = LabelParams::from_config(&cell.grasping.annotation)?;
    let recorded =
        RecordedOptions { scene_set: &set.name, scenes: options.scenes, views: options.views, seed: options.seed };
    let out = &options.out;
    check_folder(out, &recorded, &cell)?;

    // Resume: a scene is done when every view reads back.
    let sample_path = |name: &str| out.join(format!("{name}.{SAMPLE_EXTENSION}"));
    let mine: Vec<SceneSpec> = specs
        .into_iter()
        .take(options.scenes)
        .enumerate()
        .filter(|(i, _)| i % shards == shard)
        .map(|(_, s)| s)
        .collect();
    let jobs: Vec<Job> = mine
        .par_iter()
        .map(|spec| {
            let views = (0..options.views)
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
    let kept = mine.len() * options.views - jobs.iter().map(|j| j.views.len()).sum::<usize>();

    let bar = indicatif::ProgressBar::new(jobs.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let context = Context { cell: &cell, params: &params, seed: options.seed, out };
    let mut written = Vec::new();
    let mut empty = Vec::new();
    let work_started = Instant::now();
    // Scenes in chunks of one per thread: settle them in parallel, fill the label cache for
    // their objects one object at a time (the annotation is parallel itself, and two scenes
    // must not write the same cache file), then label, scan and write them in parallel.
    for chunk in jobs.chunks(rayon::current_num_threads().max(1)) {
        bar.set_message(chunk[0].spec.name.clone());
        let scenes: Vec<Scene> =
            chunk.par_iter().map(|job| generate(&cell, &library, &job.spec)).collect::<Result<_, _>>()?;
        for scene in &scenes {
            fill_cache(&cell, &params, scene)?;
        }
        let results: Vec<Result<Vec<Written>, super::Error>> =
            chunk.par_iter().zip(&scenes).map(|(job, scene)| context.scene_samples(scene, &job.views)).collect();
        for (job, result) in chunk.iter().zip(results) {
            let samples = result?;
            if samples.is_empty() {
                empty.push(job.spec.name.clone());
            }
            written.extend(samples);
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    let work_seconds = work_started.elapsed().as_secs_f64();

    let samples = count_samples(out)?;
    write_info(out, &recorded, &cell, samples)?;
    let run =
        RunSummary { set_path: &set_path, shard: (shard, shards), scenes: mine.len(), jobs: jobs.len(), kept, empty };
    Ok(run.report(options, &written, work_seconds, samples, started.elapsed().as_secs_f64()))
}

/// What a run did, for its report.
struct RunSummary<'a> {
    set_path: &'a Path,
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
    fn report(
        &self,
        options: &GenerateOptions,
        written: &[Written],
        work_seconds: f64,
        samples: usize,
        seconds: f64,
    ) -> String {
        let (shard, shards) = self.shard;
        let mut report = String::new();
        let _ = writeln!(
            report,
            "{}: {} scenes x {} views of {} (shard {shard}/{shards}: {} scenes); {} samples written, {} kept from an earlier run",
            options.out.display(),
            options.scenes,
            options.views,
            self.set_path.display(),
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
        }
        let _ = writeln!(report, "{samples} samples in the folder; {seconds:.1} s in all");
        report
    }
}

/// Annotates (and caches) the objects of `scene` that the label cache lacks.
fn fill_cache(cell: &CellConfig, params: &LabelParams, scene: &Scene) -> Result<(), super::Error> {
    let dir = &cell.grasping.annotation.cache;
    for o in &scene.state.objects {
        let mesh = &scene.models[&o.label].mesh;
        if !cache_path(dir, &o.id, mesh, params).exists() {
            tracing::info!(object = %o.id, "not in the label cache: annotating");
            load_or_annotate(dir, &o.id, mesh, params, None)?;
        }
    }
    Ok(())
}

/// What every scene's samples share.
struct Context<'a> {
    cell: &'a CellConfig,
    params: &'a LabelParams,
    seed: u64,
    out: &'a Path,
}

impl Context<'_> {
    /// Labels `scene` and writes its samples of `views` (none when no object stayed in the bin).
    fn scene_samples(&self, scene: &Scene, views: &[usize]) -> Result<Vec<Written>, super::Error> {
        let cell = self.cell;
        if scene.state.objects.is_empty() {
            tracing::warn!(scene = %scene.state.name, "no object stayed in the bin: no samples");
            return Ok(Vec::new());
        }
        let objects = scene_objects(cell, scene, self.params, None)?;
        let labels =
            SceneLabels::new(objects, Some(&cell.bin), SceneLabelOptions::new(cell.grasping.evaluation_gripper))?;
        let scan_objects = scene.scan_objects()?;
        let workspace = Workspace::from_config(&cell.trials);
        let mut written = Vec::new();
        for &view in views {
            let name = Sample::name_of(&scene.state.name, view);
            let view_cell = view_cell(cell, self.seed, scene.state.seed, view)?;
            let capture = scene.capture_seed(cell, view as u64);
            let cloud = SimScanner::new(&view_cell).capture(&scan_objects, capture)?;
            let cloud = workspace.crop(&cloud, &cell.bin, capture);
            let cloud_labels = CloudLabels::new(&labels, &cloud)?;
            let targets = SceneTargets::from_labels(&cloud_labels, &labels).map_err(|error| DatasetError::Targets {
                scene: scene.state.name.clone(),
                view,
                error,
            })?;
            let viewpoint = Point3::from(view_cell.scanner.isometry().translation.vector.cast::<f32>());
            let object_points = targets.objectness.iter().filter(|&&o| o).count();
            let sample = Sample { name, points: cloud.points, viewpoint, targets };
            let path = self.out.join(format!("{}.{SAMPLE_EXTENSION}", sample.name));
            write_sample(&path, &sample)?;
            let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or_default();
            written.push(Written { bytes, points: sample.points.len(), object_points });
        }
        tracing::info!(scene = %scene.state.name, objects = scene.state.objects.len(), samples = written.len(), "scene done");
        Ok(written)
    }
}

/// `cell` with the scanner of view `view` of the scene seeded `scene_seed`: the configured
/// pose for view 0; else turned by up to [`MAX_TILT_DEG`] about a random horizontal axis
/// through the bin's cavity centre and shifted by up to [`MAX_SHIFT`] per axis, drawn again
/// until the cell validates (the whole cavity in view and in range). Deterministic in
/// `(seed, scene_seed, view)`.
pub fn view_cell(cell: &CellConfig, seed: u64, scene_seed: u64, view: usize) -> Result<CellConfig, super::Error> {
    if view == 0 {
        return Ok(cell.clone());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(capture_seed(seed, scene_seed, view as u64));
    let (lo, hi) = cell.bin.inner_box();
    let pivot = cell.bin.isometry() * nalgebra::center(&lo, &hi);
    let base = cell.scanner.isometry();
    let mut last = String::new();
    for _ in 0..POSE_TRIES {
        let heading = rng.random_range(0.0..std::f64::consts::TAU);
        let axis = Unit::new_normalize(Vector3::new(heading.cos(), heading.sin(), 0.0));
        let tilt = UnitQuaternion::from_axis_angle(&axis, rng.random_range(0.0..MAX_TILT_DEG).to_radians());
        let shift = Vector3::from_fn(|_, _| rng.random_range(-MAX_SHIFT..MAX_SHIFT));
        // Turn about the pivot, then shift.
        let about_pivot = Isometry3::from_parts(Translation3::from(pivot.coords - tilt * pivot.coords + shift), tilt);
        let pose = about_pivot * base;
        let mut moved = cell.clone();
        moved.scanner.pose = PoseSpec::from_isometry(&pose);
        match moved.validate() {
            Ok(()) => return Ok(moved),
            Err(e) => last = e.to_string(),
        }
    }
    Err(super::Error::Option {
        option: "--views",
        reason: format!(
            "no scanner pose for view {view} of scene seed {scene_seed} in {POSE_TRIES} draws sees the bin ({last})"
        ),
    })
}

fn info(recorded: &RecordedOptions, cell: &CellConfig, samples: usize) -> DatasetInfo {
    DatasetInfo {
        format_version: FORMAT_VERSION,
        options: serde_json::to_value(recorded).unwrap_or_default(),
        config: serde_json::to_value(cell).unwrap_or_default(),
        scenes: recorded.scenes,
        views: recorded.views,
        samples,
    }
}

/// Creates `dir` with its `dataset.json`, or checks that the one there has the same options
/// and config.
fn check_folder(dir: &Path, recorded: &RecordedOptions, cell: &CellConfig) -> Result<(), super::Error> {
    let now = info(recorded, cell, 0);
    match read_info(dir)? {
        Some(earlier) => {
            let mismatch = |what: String| Err(super::Error::Dataset(DatasetError::Mismatch { dir: dir.into(), what }));
            if earlier.format_version != FORMAT_VERSION {
                return mismatch(format!("format version {}", earlier.format_version));
            }
            if earlier.options != now.options {
                return mismatch(format!("options {}", earlier.options));
            }
            if earlier.config != now.config {
                return mismatch("another cell config".into());
            }
            Ok(())
        }
        None => {
            std::fs::create_dir_all(dir)
                .map_err(|error| super::Error::Dataset(DatasetError::Io { path: dir.into(), error }))?;
            write_info(dir, recorded, cell, count_samples(dir)?)
        }
    }
}

fn write_info(dir: &Path, recorded: &RecordedOptions, cell: &CellConfig, samples: usize) -> Result<(), super::Error> {
    let text = serde_json::to_string_pretty(&info(recorded, cell, samples)).unwrap_or_default();
    crate::atomic_file::write_bytes(&dir.join(DATASET_FILE), text.as_bytes())?;
    Ok(())
}

/// Sample files in `dir` (of every shard that writes there).
fn count_samples(dir: &Path) -> Result<usize, super::Error> {
    let entries =
        std::fs::read_dir(dir).map_err(|error| super::Error::Dataset(DatasetError::Io { path: dir.into(), error }))?;
    Ok(entries.flatten().filter(|e| e.path().extension().is_some_and(|x| x == SAMPLE_EXTENSION)).count())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_poses_are_seeded_moved_and_still_see_the_bin() {
        let cell = crate::config::load_cell(None).unwrap();
        assert_eq!(view_cell(&cell, 0, 7, 0).unwrap().scanner.pose, cell.scanner.pose);
        let a = view_cell(&cell, 0, 7, 1).unwrap();
        assert_eq!(a.scanner.pose, view_cell(&cell, 0, 7, 1).unwrap().scanner.pose, "seeded");
        assert_ne!(a.scanner.pose, view_cell(&cell, 0, 7, 2).unwrap().scanner.pose);
        assert_ne!(a.scanner.pose, view_cell(&cell, 1, 7, 1).unwrap().scanner.pose);
        for view in 1..20 {
            let moved = view_cell(&cell, 3, 11, view).unwrap().scanner.isometry();
            let base = cell.scanner.isometry();
            let angle = (moved.rotation.inverse() * base.rotation).angle().to_degrees();
            assert!(angle <= MAX_TILT_DEG + 1e-6, "view {view} turned {angle:.1} deg");
            assert!(angle > 0.0);
        }
    }
}
