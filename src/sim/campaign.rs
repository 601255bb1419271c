//! `binpick trials` in simulation: builds the simulated adapters (scanner, arm, gripper,
//! referee) for every scene run of the campaign, drives the trial protocol over them, and
//! writes the run directory (logs, tables, the config used). Resumable and shardable. Every
//! predictor runs under the same protocol, the truth-reading ones (`ground-truth`, `oracle`,
//! see `sim::truth`) included.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::gripper::GripperSpec;
use super::referee::SimReferee;
use super::rig::SimRig;
use super::rig_scanner::SimScannerPort;
use super::settle::generate;
use super::truth::{CapturedPoses, PoseRecordingScanner, TruthKind, TruthPredictor};
use crate::assets::ObjectLibrary;
use crate::cell::attempt::{AttemptPorts, AttemptSetup};
use crate::cell::observer::{CellObserver, ObservedAttempt, ObservedObject};
use crate::cell::pictures::PictureSetup;
pub use crate::cell::predictors::PredictorKind;
use crate::cell::predictors::{PredictorFactory, check_options};
use crate::cell::safety::{SafeArm, SafetyConfig, SafetyLimits};
use crate::cell::trial_log::{ATTEMPTS_FILE, SCENES_FILE, TrialLog, TrialLogError, read_lines, read_raw_lines};
use crate::cell::trial_report::{PICTURES_DIR, THUMBNAILS_DIR, draw_attempt, what_happened, write_tables};
use crate::cell::trials::{RunKey, SceneResult, TrialPorts, run_scene};
use crate::cell::{Pictures, Scanner};
use crate::config::{CellConfig, ConfigError, project_file};
use crate::grasp::eval::EvalConfig;
use crate::grasp::eval::truth::SceneTruth;
use crate::grasp::predictor::GraspPredictor;
use crate::robot::model::RobotModel;
use crate::robot::plan::PickPlanner;
use crate::scene::{SceneSet, SceneSpec};

/// Campaign description written to (and checked against on resume) `campaign.json`.
const CAMPAIGN_FILE: &str = "campaign.json";

/// Why a simulated trial campaign (or a merge of its shards) stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CampaignError {
    /// A config or scene file is missing or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Reading or writing the run directory's log failed.
    #[error(transparent)]
    Log(#[from] TrialLogError),
    /// The object library, the planner, the predictor or a scene (named) could not be set up:
    /// its own error.
    #[error("{}{source}", scene.as_ref().map(|s| format!("scene `{s}`: ")).unwrap_or_default())]
    Setup {
        /// The scene whose setup failed, if it was one scene's.
        scene: Option<String>,
        /// What failed.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The cell config's evaluation section (which the truth predictors use) is invalid.
    #[error("evaluation config: {0}")]
    EvalConfig(crate::config::Invalid),
    /// The run directory holds a campaign run with other options.
    #[error("{dir}: holds a different campaign ({what}); resume with the same options or use another --out")]
    Mismatch {
        /// The run directory.
        dir: PathBuf,
        /// What differs.
        what: String,
    },
    /// `--shard` is not `I/N` with 0 <= I < N (the text given).
    #[error("--shard {0}: give I/N with 0 <= I < N")]
    BadShard(String),
    /// The shards cannot be merged: unreadable, or from different campaigns.
    #[error("merging: {0}")]
    Merge(String),
}

impl CampaignError {
    /// A setup error of the whole campaign, keeping `source`'s type.
    fn setup(source: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        CampaignError::Setup { scene: None, source: source.into() }
    }

    /// A setup error of one scene.
    fn scene_setup(scene: &str, source: Box<dyn std::error::Error + Send + Sync>) -> Self {
        CampaignError::Setup { scene: Some(scene.to_string()), source }
    }
}

/// What `binpick trials` does: merge shards, or run the campaign.
#[derive(Debug, Clone)]
pub struct TrialsOptions {
    /// `trials merge`: combine shards instead of running.
    pub merge: Option<TrialsCommand>,
    /// The campaign to run.
    pub run: RunOptions,
}

/// The subcommands of `binpick trials`.
#[derive(Debug, Clone)]
pub enum TrialsCommand {
    /// Combine the run directories of shards into one summary.
    Merge {
        /// Shard run directories.
        dirs: Vec<PathBuf>,
        /// The merged run directory.
        out: PathBuf,
    },
}

/// The campaign's options; `campaign.json` records those that decide the attempts.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunOptions {
    /// Cell config (default: the embedded config/sim.yaml).
    pub config: Option<PathBuf>,
    /// Scene set YAML; repeat for several (default: scenes/paper-novel.yaml).
    pub scenes: Vec<PathBuf>,
    /// Which grasp predictor proposes the grasps.
    pub predictor: PredictorKind,
    /// With `--predictor command`: the command line, run by `sh -c` with `{cloud}` (a PLY to
    /// read) and `{grasps}` (a .json or .npy to write) replaced by paths.
    pub command: Option<String>,
    /// With `--predictor granet`: the model folder (default: models/granet-6k-tuned).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Runs of every scene; round r > 0 drops the scene's objects again with seed + r.
    pub rounds: u32,
    /// Seed of scenes whose spec gives none (default: the config's seeds.scenes).
    pub seed: Option<u64>,
    /// Scenes per set at most.
    pub limit: Option<usize>,
    /// Also draw every attempt: `pictures/<scene>-r<round>-a<attempt>-<outcome>.png` in the run
    /// directory, the cloud the predictor saw with the chosen (or best rejected) grasp.
    #[serde(skip)]
    pub pictures: bool,
    /// Also write every attempt's physics trace (`binpick plan --trace`'s CSV):
    /// `traces/<scene>-r<round>-a<attempt>-<outcome>.csv` in the run directory.
    #[serde(skip)]
    pub traces: bool,
    /// Run only scene runs I, I+N, I+2N, ... of the campaign (0-based), e.g. `--shard 3/16`.
    #[serde(skip)]
    pub shard: Option<String>,
    /// The run directory (resumed when it holds the same campaign).
    #[serde(skip)]
    pub out: PathBuf,
}

/// One scene run of the campaign.
struct Planned {
    key: RunKey,
    spec: SceneSpec,
}

/// `binpick trials`: returns the summary to print. `observer` watches every scene run and
/// attempt (a merge has none to show).
pub fn run(
    options: &TrialsOptions,
    pictures: &dyn Pictures,
    predictors: &dyn PredictorFactory,
    observer: &dyn CellObserver,
) -> Result<String, CampaignError> {
    match &options.merge {
        Some(TrialsCommand::Merge { dirs, out }) => merge(dirs, out, pictures),
        None => run_campaign(&options.run, pictures, predictors, observer),
    }
}

/// `--shard I/N` as (I, N); (0, 1) when absent.
pub fn parse_shard(text: Option<&str>) -> Result<(usize, usize), CampaignError> {
    let Some(text) = text else { return Ok((0, 1)) };
    let bad = || CampaignError::BadShard(text.into());
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || i >= n { Err(bad()) } else { Ok((i, n)) }
}

fn scene_sets(options: &RunOptions) -> Vec<PathBuf> {
    if options.scenes.is_empty() { vec![project_file("scenes/paper-novel.yaml")] } else { options.scenes.clone() }
}

/// Every scene run of the campaign, in order.
fn plan_campaign(options: &RunOptions, cell: &CellConfig) -> Result<Vec<Planned>, CampaignError> {
    let mut planned = Vec::new();
    for path in scene_sets(options) {
        let set = SceneSet::load(&path)?;
        let set_name = path.file_stem().map_or_else(|| "scenes".into(), |s| s.to_string_lossy().into_owned());
        let specs = set.expand(options.seed.unwrap_or(cell.seeds.scenes));
        for spec in specs.into_iter().take(options.limit.unwrap_or(usize::MAX)) {
            for round in 0..options.rounds {
                let seed = spec.seed.unwrap_or(cell.seeds.scenes).wrapping_add(u64::from(round));
                let key = RunKey { index: planned.len(), set: set_name.clone(), scene: spec.name.clone(), round, seed };
                planned.push(Planned { key, spec: SceneSpec { seed: Some(seed), ..spec.clone() } });
            }
        }
    }
    Ok(planned)
}

/// The campaign's predictor: one for every scene run, or the truth each scene run reads.
enum LoopPredictor {
    Shared(Box<dyn GraspPredictor>),
    Truth(TruthKind, Arc<SceneTruth>),
}

impl LoopPredictor {
    fn name(&self) -> &str {
        match self {
            LoopPredictor::Shared(p) => p.name(),
            LoopPredictor::Truth(kind, _) => kind.name(),
        }
    }

    fn settings(&self) -> Option<serde_json::Value> {
        match self {
            LoopPredictor::Shared(p) => p.settings(),
            LoopPredictor::Truth(..) => None,
        }
    }
}

fn make_predictor(
    options: &RunOptions,
    cell: &CellConfig,
    predictors: &dyn PredictorFactory,
) -> Result<LoopPredictor, CampaignError> {
    let (kind, command, model) = (options.predictor, options.command.as_deref(), options.model.as_deref());
    let Some(truth_kind) = TruthKind::of(kind) else {
        return predictors.make(kind, command, model).map(LoopPredictor::Shared).map_err(CampaignError::setup);
    };
    check_options(kind, command, model).map_err(CampaignError::setup)?;
    let config = EvalConfig::from_cell(cell);
    config.validate().map_err(CampaignError::EvalConfig)?;
    let truth = SceneTruth::new(cell, config);
    if truth_kind == TruthKind::GroundTruth {
        truth.label_params().map_err(CampaignError::setup)?;
    }
    Ok(LoopPredictor::Truth(truth_kind, Arc::new(truth)))
}

/// What `campaign.json` holds: the options that decide the results, the config used, and the
/// predictor's own settings (`GraspPredictor::settings`) where it has any.
#[derive(Debug, Serialize)]
struct CampaignRecord {
    options: RunOptions,
    config: CellConfig,
    #[serde(skip_serializing_if = "Option::is_none")]
    predictor: Option<serde_json::Value>,
}

fn check_campaign(dir: &Path, record: &CampaignRecord) -> Result<(), CampaignError> {
    let path = dir.join(CAMPAIGN_FILE);
    let io = |e: std::io::Error| CampaignError::Log(TrialLogError::Io { path: path.clone(), error: e });
    let now = serde_json::to_value(record).unwrap_or_default();
    match std::fs::read_to_string(&path) {
        Ok(text) => {
            let earlier: serde_json::Value = serde_json::from_str(&text).map_err(|e| CampaignError::Mismatch {
                dir: dir.into(),
                what: format!("unreadable {CAMPAIGN_FILE}: {e}"),
            })?;
            if earlier["options"] != now["options"] {
                let what = format!("options {}", earlier["options"]);
                return Err(CampaignError::Mismatch { dir: dir.into(), what });
            }
            if earlier["config"] != now["config"] {
                return Err(CampaignError::Mismatch { dir: dir.into(), what: "another cell config".into() });
            }
            // The same options may name a predictor set up otherwise since (an edited model folder).
            if earlier["predictor"] != now["predictor"] {
                let what = format!("other predictor settings than {}'s then", record.options.predictor.name());
                return Err(CampaignError::Mismatch { dir: dir.into(), what });
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            std::fs::create_dir_all(dir).map_err(io)?;
            let text = serde_json::to_string_pretty(record).unwrap_or_default();
            crate::atomic_file::write_bytes(&path, text.as_bytes()).map_err(|e| io(e.error))
        }
        Err(e) => Err(io(e)),
    }
}

fn run_campaign(
    options: &RunOptions,
    pictures: &dyn Pictures,
    predictors: &dyn PredictorFactory,
    observer: &dyn CellObserver,
) -> Result<String, CampaignError> {
    let cell = crate::config::load_cell(options.config.as_deref())?;
    let (shard, shards) = parse_shard(options.shard.as_deref())?;
    let library = ObjectLibrary::load(&cell.objects).map_err(CampaignError::setup)?;
    let predictor = make_predictor(options, &cell, predictors)?;
    let record = CampaignRecord { options: options.clone(), config: cell.clone(), predictor: predictor.settings() };
    check_campaign(&options.out, &record)?;
    let planned: Vec<Planned> =
        plan_campaign(options, &cell)?.into_iter().filter(|p| p.key.index % shards == shard).collect();
    let mut log = TrialLog::open(&options.out)?;
    let planner = PickPlanner::new(&cell).map_err(CampaignError::setup)?;
    let setup = AttemptSetup::from_cell(&cell, &planner)?;
    let picture_setup = PictureSetup::from_cell(&cell)?;
    observer.cell(&cell, planner.model());
    let todo: Vec<&Planned> = planned.iter().filter(|p| !log.finished.contains_key(&p.key.index)).collect();
    let bar = indicatif::ProgressBar::new(todo.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scene runs {elapsed} (eta {eta}) {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    for p in todo {
        bar.set_message(format!("{} round {}", p.key.scene, p.key.round));
        let drawing = (&picture_setup, pictures);
        let result = run_one(&cell, &library, &setup, &predictor, p, &mut log, options, drawing, observer)?;
        tracing::info!(scene = %p.key.scene, round = p.key.round, sr = result.success_rate(), cr = result.completion_rate(), "scene done");
        log.scene(result)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let mine: Vec<SceneResult> = planned.iter().filter_map(|p| log.finished.get(&p.key.index).cloned()).collect();
    let summary = write_tables(&options.out, &mine, pictures)?;
    Ok(format!(
        "{summary}\npredictor: {}; {} scene runs in {:.1} s; run directory {}\n",
        predictor.name(),
        mine.len(),
        started.elapsed().as_secs_f64(),
        options.out.display()
    ))
}

fn run_one(
    cell: &CellConfig,
    library: &ObjectLibrary,
    setup: &AttemptSetup,
    predictor: &LoopPredictor,
    p: &Planned,
    log: &mut TrialLog,
    options: &RunOptions,
    (picture_setup, pictures): (&PictureSetup, &dyn Pictures),
    observer: &dyn CellObserver,
) -> Result<SceneResult, CampaignError> {
    let scene_error = |e| CampaignError::scene_setup(&p.key.scene, e);
    let scene = generate(cell, library, &p.spec).map_err(|e| scene_error(e.into()))?;
    let objects: Vec<ObservedObject> = (scene.state.objects.iter())
        .filter_map(|o| Some(ObservedObject { label: o.label, id: &o.id, mesh: &scene.models.get(&o.label)?.mesh }))
        .collect();
    observer.scene(&objects);
    let home = cell.robot.home_deg.map(f64::to_radians);
    let model = RobotModel::from_cell(cell).map_err(|e| scene_error(e.into()))?;
    let spec = GripperSpec::from_cell(cell)?;
    let mut rig = SimRig::new(scene.world, model, &home, spec).map_err(|e| scene_error(e.into()))?;
    if options.traces {
        rig = rig.with_trace();
    }
    if let Some(rate) = observer.step_rate() {
        rig = rig.with_steps(rate);
    }
    let (rig, arm, mut gripper) = rig.into_ports();
    let traced = rig.clone();
    // The real cell's checks, with the simulated cell's workspace and no speed cap.
    let mut arm = SafeArm::new(arm, SafetyLimits::new(setup.planner.model(), SafetyConfig::around_cell(cell)));
    let scan = SimScannerPort::new(rig.clone(), cell, scene.models.clone(), scene.state.seed);
    // A truth-reading predictor reads the poses the scanner scanned, attempt by attempt.
    let truth_predictor;
    let (mut scanner, predictor): (Box<dyn Scanner>, &dyn GraspPredictor) = match predictor {
        LoopPredictor::Shared(p) => (Box::new(scan), p.as_ref()),
        LoopPredictor::Truth(kind, truth) => {
            let poses = CapturedPoses::default();
            truth_predictor = TruthPredictor::new(*kind, truth.clone(), scene.models, poses.clone(), scene.state.seed);
            (Box::new(PoseRecordingScanner::new(scan, rig.clone(), poses)), &truth_predictor)
        }
    };
    let mut referee = SimReferee::new(rig, cell);
    let ids: std::collections::HashMap<u32, String> =
        scene.state.objects.iter().map(|o| (o.label, o.id.clone())).collect();
    let id_of = |label: u32| ids.get(&label).cloned().unwrap_or_else(|| format!("label {label}"));
    let attempt = AttemptPorts { scanner: scanner.as_mut(), predictor, arm: &mut arm, gripper: &mut gripper };
    let ports = TrialPorts { attempt, referee: &mut referee };
    let run_dir = log.dir().to_path_buf();
    let traces = log.dir().join("traces");
    Ok(run_scene(setup, &cell.trials, &p.key, ports, &id_of, |record| {
        log.attempt(record)?;
        if options.pictures {
            draw_attempt(&run_dir, record, picture_setup, pictures);
        }
        let steps = traced.borrow_mut().take_steps();
        let report = record.report;
        observer.attempt(&ObservedAttempt {
            timeline: &format!("{}-r{}-a{}", record.run.scene, record.run.round, record.attempt),
            summary: &what_happened(record),
            capture: report.capture.as_ref(),
            candidates: &report.predicted,
            chosen: report.chosen.as_ref(),
            trajectory: report.trajectory.as_ref(),
            steps: &steps,
        });
        if let Some(trace) = traced.borrow_mut().take_trace() {
            let name =
                format!("{}-r{}-a{}-{}", record.run.scene, record.run.round, record.attempt, record.outcome.name());
            // A trace is a diagnosis, not the log: failing to write one is logged and the run goes on.
            if let Err(e) = trace.write_csv(&traces, &format!("{name}.csv")) {
                tracing::warn!("{e}");
            }
        }
        Ok::<(), TrialLogError>(())
    })?)
}

/// Copies the files of `from` into `to` (creating it) with its folders: the attempt pictures,
/// their thumbnails.
fn copy_pictures(from: &Path, to: &Path) -> Result<(), CampaignError> {
    let failed = |path: &Path, e: std::io::Error| CampaignError::Merge(format!("{}: {e}", path.display()));
    // A shard run without --pictures has none.
    let Ok(entries) = std::fs::read_dir(from) else { return Ok(()) };
    std::fs::create_dir_all(to).map_err(|e| failed(to, e))?;
    for entry in entries {
        let path = entry.map_err(|e| failed(from, e))?.path();
        let target = to.join(path.file_name().unwrap_or_default());
        if path.is_dir() {
            copy_pictures(&path, &target)?;
        } else {
            std::fs::copy(&path, &target).map_err(|e| failed(&path, e))?;
        }
    }
    Ok(())
}

/// `binpick trials merge`: the union of the shards' finished scene runs and attempts, with
/// their pictures, tables and report.
fn merge(dirs: &[PathBuf], out: &Path, pictures: &dyn Pictures) -> Result<String, CampaignError> {
    let mut campaigns = Vec::new();
    let mut results: std::collections::BTreeMap<usize, SceneResult> = Default::default();
    let mut attempts: Vec<(usize, String)> = Vec::new();
    for dir in dirs {
        let text = std::fs::read_to_string(dir.join(CAMPAIGN_FILE))
            .map_err(|e| CampaignError::Merge(format!("{}: {e}", dir.join(CAMPAIGN_FILE).display())))?;
        campaigns.push(text);
        for r in read_lines::<SceneResult>(&dir.join(SCENES_FILE))? {
            if let Some(other) = results.get(&r.run.index).filter(|o| **o != r) {
                return Err(CampaignError::Merge(format!(
                    "scene run {} differs between shards: {other:?} vs {r:?}",
                    r.run.index
                )));
            }
            results.insert(r.run.index, r);
        }
        let path = dir.join(ATTEMPTS_FILE);
        for line in read_raw_lines(&path)? {
            let key: RunKey = serde_json::from_str(&line)
                .map_err(|e| CampaignError::Merge(format!("{}: a line without its scene run: {e}", path.display())))?;
            attempts.push((key.index, line));
        }
    }
    if campaigns.windows(2).any(|w| w[0] != w[1]) {
        return Err(CampaignError::Merge("the shards ran different campaigns (campaign.json differs)".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| CampaignError::Merge(format!("{}: {e}", out.display())))?;
    attempts.sort_by_key(|(index, _)| *index);
    let write = |name: &str, text: String| {
        let path = out.join(name);
        crate::atomic_file::write_bytes(&path, text.as_bytes())
            .map_err(|e| CampaignError::Log(TrialLogError::Io { path, error: e.error }))
    };
    write(CAMPAIGN_FILE, campaigns.first().cloned().unwrap_or_default())?;
    write(ATTEMPTS_FILE, attempts.iter().map(|(_, l)| format!("{l}\n")).collect())?;
    write(
        SCENES_FILE,
        results.values().map(|r| format!("{}\n", serde_json::to_string(r).unwrap_or_default())).collect(),
    )?;
    for dir in dirs {
        for folder in [PICTURES_DIR, THUMBNAILS_DIR] {
            copy_pictures(&dir.join(folder), &out.join(folder))?;
        }
    }
    let results: Vec<SceneResult> = results.into_values().collect();
    let summary = write_tables(out, &results, pictures)?;
    Ok(format!("{summary}\nmerged {} shards into {}\n", dirs.len(), out.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_bad_ones_are_named() {
        assert_eq!(parse_shard(Some("3/16")).unwrap(), (3, 16));
        assert_eq!(parse_shard(None).unwrap(), (0, 1));
        for bad in ["16/16", "1", "a/2", "0/0"] {
            assert!(parse_shard(Some(bad)).unwrap_err().to_string().contains(bad));
        }
    }
}
