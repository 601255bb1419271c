//! `binpick eval`: for every scene of the given scene sets, generate (or restore) it, capture
//! clouds with the simulated scanner, predict, and evaluate with graspnetAPI's protocol;
//! scenes run in parallel. Writes `scenes.jsonl`, `table.md`, `table.json` and the predicted
//! grasps as graspnetAPI `.npy` dumps (`grasps/<set>/<scene>/<capture>.npy`), which
//! `--grasps` reads back.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Point3;
use rayon::prelude::*;

use super::args::PredictorArgs;
use crate::assets::ObjectLibrary;
use crate::atomic_file::{WriteError, write_atomically, write_bytes};
use crate::cell::predictors::{PredictorKind, check_options};
use crate::config::{self, CellConfig};
use crate::grasp::collision::CollisionFilter;
use crate::grasp::eval::report::{
    EvalReport, ObjectRecord, SceneRecord, ViewRecord, markdown, scene_split, split_grasps, split_rows,
};
use crate::grasp::eval::truth::{SceneTruth, TruthObject};
use crate::grasp::eval::{EvalConfig, EvalError, SceneModel, evaluate_scene};
use crate::grasp::gripper::JawGripper;
use crate::grasp::predictor::{GraspPredictor, Observation};
use crate::grasp::workspace::Workspace;
use crate::grasp::{Grasp, read_npy, write_npy};
use crate::scene::{SceneSet, SceneSpec, SceneState};
use crate::sim::Scene;
use crate::sim::SimScanner;

/// Command-line options of `binpick eval`.
#[derive(Debug, Clone, clap::Args)]
pub struct EvalOptions {
    /// Scene set YAML; repeat for several (e.g. seen, similar, novel).
    #[arg(long, required = true)]
    pub scenes: Vec<PathBuf>,
    /// The predictor, as in `binpick trials`: every one sees the capture cropped as the pick
    /// loop crops it. `ground-truth` is the scene's labels (one grasp per annotated point;
    /// objects missing from the label cache are annotated first, which takes a while) and
    /// `oracle` grasps built from the true models and poses: the protocol's ceiling checks.
    #[command(flatten)]
    pub predictor: PredictorArgs,
    /// Evaluate dumped grasps instead of predicting: `<DIR>/<set>/<scene>/<capture>.npy`
    /// (graspnetAPI's 17-float rows, as this command writes them under `--out`/grasps). They
    /// pass the same collision filter as a live predictor's grasps.
    #[arg(long)]
    pub grasps: Option<PathBuf>,
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Folder of the AP tables and the dumped grasps.
    #[arg(long, default_value = "out/eval")]
    pub out: PathBuf,
    /// Evaluate only the first N scenes of each set.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Folder of settled scenes (`binpick scene --all --out DIR`): `<DIR>/<scene>.yaml` is
    /// restored instead of generated when it exists.
    #[arg(long)]
    pub saved: Option<PathBuf>,
    /// Captures (views) per scene, each with its own scanner noise (graspnetAPI: 256 views).
    #[arg(long, default_value_t = 1)]
    pub captures: u64,
    /// Voxel of the object model points, metres (graspnetAPI: 0.008).
    #[arg(long, default_value_t = 0.008)]
    pub model_voxel: f64,
    /// Evaluate the grasps (predicted or dumped) as they come, without graspnet-baseline's
    /// model-free collision detector (0.01 x 0.06 m fingers, 0.05 m approach corridor, the
    /// cropped cloud only) that its test script and GraNet's run before evaluation.
    #[arg(long)]
    pub no_collision_filter: bool,
}

enum Source {
    Predictor(Box<dyn GraspPredictor>),
    Oracle,
    GroundTruth,
    Dumped(PathBuf),
}

impl Source {
    fn name(&self) -> String {
        match self {
            Source::Predictor(p) => p.name().to_string(),
            Source::Oracle => "oracle".into(),
            Source::GroundTruth => "ground truth".into(),
            Source::Dumped(dir) => format!("dumped grasps from {}", dir.display()),
        }
    }
}

/// What every scene's evaluation shares.
struct Context<'a> {
    cell: &'a CellConfig,
    library: &'a ObjectLibrary,
    scanner: SimScanner,
    config: EvalConfig,
    /// Evaluation models, labels and the truth grasps built from them.
    truth: SceneTruth,
    source: Source,
    /// The pick loop's crop of every capture.
    workspace: Workspace,
    options: &'a EvalOptions,
}

/// Runs the whole evaluation and writes its files; the report is also returned.
pub fn run(options: &EvalOptions) -> Result<EvalReport, super::Error> {
    let cell = config::load_cell(options.config.as_deref())?;
    let library = ObjectLibrary::load(&cell.objects)?;
    let PredictorArgs { predictor, command, model } = &options.predictor;
    let kind = PredictorKind::from(*predictor);
    check_options(kind, command.as_deref(), model.as_deref()).map_err(super::predictors::PredictorError::from)?;
    let source = match (&options.grasps, kind) {
        (Some(dir), _) => Source::Dumped(dir.clone()),
        (None, PredictorKind::Oracle) => Source::Oracle,
        (None, PredictorKind::GroundTruth) => {
            // The label grid is checked before any scene runs.
            crate::grasp::annotate::LabelParams::from_config(&cell.grasping.annotation)?;
            Source::GroundTruth
        }
        (None, kind) => Source::Predictor(super::predictors::make(kind, command.as_deref(), model.as_deref())?),
    };
    run_with(options, &cell, &library, source)
}

/// [`run`] with any predictor (tests hand in doubles).
pub fn run_with_predictor(
    options: &EvalOptions,
    cell: &CellConfig,
    library: &ObjectLibrary,
    predictor: Box<dyn GraspPredictor>,
) -> Result<EvalReport, super::Error> {
    run_with(options, cell, library, Source::Predictor(predictor))
}

fn run_with(
    options: &EvalOptions,
    cell: &CellConfig,
    library: &ObjectLibrary,
    source: Source,
) -> Result<EvalReport, super::Error> {
    if options.captures == 0 || options.captures > 256 {
        return Err(super::Error::BadOption {
            option: "captures",
            value: options.captures.to_string(),
            reason: "must be 1..=256",
        });
    }
    let config = EvalConfig { model_voxel: options.model_voxel, ..EvalConfig::from_cell(cell) };
    config.validate().map_err(EvalError::Config)?;
    let mut jobs: Vec<(String, SceneSpec)> = Vec::new();
    let mut set_names = Vec::new();
    for path in &options.scenes {
        let set = SceneSet::load(path)?;
        let specs = set.expand(cell.seeds.scenes);
        let take = options.limit.unwrap_or(specs.len());
        jobs.extend(specs.into_iter().take(take).map(|s| (set.name.clone(), s)));
        set_names.push(set.name);
    }
    if jobs.is_empty() {
        let sets = options.scenes.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ");
        return Err(super::Error::NoScenes(sets));
    }
    std::fs::create_dir_all(&options.out).map_err(|error| WriteError { path: options.out.clone(), error })?;
    let ctx = Context {
        cell,
        library,
        scanner: SimScanner::new(cell),
        truth: SceneTruth::new(cell, config.clone()),
        config,
        source,
        workspace: Workspace::from_config(&cell.trials),
        options,
    };
    let bar = ProgressBar::new(jobs.len() as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let records: Vec<SceneRecord> = jobs
        .par_iter()
        .map(|(set, spec)| {
            let record = evaluate_spec(&ctx, set, spec);
            bar.set_message(spec.name.clone());
            bar.inc(1);
            record
        })
        .collect();
    bar.finish_and_clear();
    for r in records.iter().filter(|r| r.error.is_some()) {
        tracing::warn!(scene = %r.scene, error = r.error.as_deref().unwrap_or_default(), "scene left out");
    }
    let predict_errors = records.iter().flat_map(|r| &r.views).filter(|v| v.predict_error.is_some()).count();
    let rows = split_rows(&records, &ctx.config.friction);
    let report = EvalReport {
        predictor: ctx.source.name(),
        scene_sets: set_names,
        grasps: split_grasps(&records, &rows),
        rows,
        failed_scenes: records.iter().filter(|r| r.error.is_some()).map(|r| format!("{}/{}", r.set, r.scene)).collect(),
        predict_errors,
        config: ctx.config.clone(),
    };
    let out = &options.out;
    write_atomically(&out.join("scenes.jsonl"), |w| {
        for r in &records {
            serde_json::to_writer(&mut *w, r).map_err(std::io::Error::other)?;
            w.write_all(b"\n")?;
        }
        Ok(())
    })?;
    write_bytes(&out.join("table.md"), markdown(&report).as_bytes())?;
    write_atomically(&out.join("table.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &report).map_err(std::io::Error::other)
    })?;
    Ok(report)
}

/// The grasp dump of one view: `<root>/<set>/<scene>/<capture>.npy`.
fn dump_path(root: &Path, set: &str, scene: &str, capture: u64) -> PathBuf {
    root.join(set).join(scene).join(format!("{capture:04}.npy"))
}

/// One scene, every capture; failures end up in the record, never as a panic.
fn evaluate_spec(ctx: &Context, set: &str, spec: &SceneSpec) -> SceneRecord {
    let mut record = SceneRecord {
        set: set.into(),
        scene: spec.name.clone(),
        seed: spec.seed.unwrap_or(ctx.cell.seeds.scenes),
        split: String::new(),
        objects: Vec::new(),
        views: Vec::new(),
        error: None,
    };
    if let Err(e) = fill_record(ctx, spec, &mut record) {
        record.error = Some(e.chain());
    }
    record
}

fn load_scene(ctx: &Context, spec: &SceneSpec) -> Result<Scene, super::Error> {
    let saved = ctx.options.saved.as_ref().map(|d| d.join(format!("{}.yaml", spec.name))).filter(|p| p.exists());
    match saved {
        Some(path) => {
            let state: SceneState = config::load(&path)?;
            Ok(Scene::restore(ctx.cell, ctx.library, state)?)
        }
        None => Ok(crate::sim::settle::generate(ctx.cell, ctx.library, spec)?),
    }
}

fn fill_record(ctx: &Context, spec: &SceneSpec, record: &mut SceneRecord) -> Result<(), super::Error> {
    let scene = load_scene(ctx, spec)?;
    record.seed = scene.state.seed;
    let scan_objects = scene.scan_objects()?;
    let truth_objects: Vec<TruthObject> = scan_objects
        .iter()
        .map(|so| TruthObject { label: so.label, id: &scene.models[&so.label].info.id, mesh: so.mesh, pose: so.pose })
        .collect();
    for (o, so) in truth_objects.iter().zip(&scan_objects) {
        let info = &scene.models[&so.label].info;
        record.objects.push(ObjectRecord { label: o.label, id: o.id.into(), split: info.split.to_string() });
    }
    let (objects, model): (_, SceneModel) = ctx.truth.scene_model(&truth_objects)?;
    record.split = scene_split(&record.objects);
    let viewpoint = Point3::from(ctx.cell.scanner.isometry().translation.vector);
    // Ground truth depends on the scene only, not on the capture.
    let truth = match &ctx.source {
        Source::GroundTruth => Some(ctx.truth.ground_truth(&truth_objects).map_err(|e| super::Error::from(e).chain())),
        _ => None,
    };
    for capture in 0..ctx.options.captures {
        let capture_seed = scene.capture_seed(ctx.cell, capture);
        let full = ctx.scanner.capture(&scan_objects, capture_seed)?;
        // What the pick loop hands every predictor (`cell::attempt`).
        let cloud = ctx.workspace.crop(&full, &ctx.cell.bin, capture_seed);
        let started = Instant::now();
        let predicted: Result<Vec<Grasp>, String> = match &ctx.source {
            Source::Predictor(p) => p.predict(&Observation::new(&cloud, viewpoint)).map_err(|e| e.to_string()),
            Source::Oracle => Ok(ctx.truth.oracle_on(&model, &objects, record.seed ^ capture)),
            Source::GroundTruth => truth.clone().unwrap_or_else(|| Ok(Vec::new())),
            Source::Dumped(dir) => read_npy(&dump_path(dir, &record.set, &record.scene, capture))
                .map_err(|e| super::Error::from(e).chain()),
        };
        // Predicted and dumped grasps alike, as graspnet-baseline's and GraNet's test scripts
        // filter before dumping; the truth-built ones are the protocol's own.
        let reads_cloud = matches!(ctx.source, Source::Predictor(_) | Source::Dumped(_));
        let predicted = match reads_cloud && !ctx.options.no_collision_filter {
            true => predicted.map(|g| {
                CollisionFilter::new(&cloud, JawGripper::graspnet(), &ctx.cell.grasping.filter, None).filter(g).kept
            }),
            false => predicted,
        };
        let predict_ms = started.elapsed().as_secs_f64() * 1e3;
        let (grasps, predict_error) = match predicted {
            Ok(g) => (g, None),
            Err(e) => (Vec::new(), Some(e)),
        };
        if !matches!(ctx.source, Source::Dumped(_)) && predict_error.is_none() {
            let path = dump_path(&ctx.options.out.join("grasps"), &record.set, &record.scene, capture);
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(|source| super::Error::Create { path: dir.into(), source })?;
            }
            write_npy(&path, &grasps)?;
        }
        let result = evaluate_scene(&model, &objects, &grasps, &ctx.config)?;
        if result.non_finite > 0 {
            tracing::warn!(scene = %record.scene, capture, count = result.non_finite, "non-finite grasps dropped");
        }
        record.views.push(ViewRecord { capture, points: cloud.len(), predict_ms, predict_error, result });
    }
    Ok(())
}
