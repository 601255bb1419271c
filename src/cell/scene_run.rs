//! One scene run on a real cell, whatever its adapters: the trial protocol over the given
//! ports, logged into a run directory exactly as `binpick trials` logs (`attempts.jsonl`,
//! `scenes.jsonl`, `scenes.csv`, `summary.md`, a picture per attempt), so SR and CR per scene
//! come out the same way; and the dry run, which runs one attempt over an arm and a gripper
//! that move nothing and writes what it would do.
//!
//! Every invocation appends one scene run to the directory (its index follows the finished
//! ones; its round counts earlier runs of the same scene). `TrialLog::open` drops the
//! attempts of a scene run that never finished (a killed process); on a real cell those are
//! real picks, so they are first copied to `attempts.interrupted.jsonl`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use super::attempt::{AttemptEnd, AttemptPorts, AttemptSetup, GraspCounts, StageTimes, run_attempt};
use super::doubles::{ArmCall, RecordingArm, RecordingGripper};
use super::pictures::{PictureError, PictureSetup, Pictures, Verdict};
use super::ports::{GripperState, ObjectStatus, Scanner};
use super::safety::{SafetyError, SafetyLimits};
use super::trial_log::{ATTEMPTS_FILE, LogDisk, SCENES_FILE, TrialLog, TrialLogError, read_lines, read_raw_lines};
use super::trial_report::{attempt_picture, draw_attempt, end_text, write_tables};
use super::trials::{RunKey, SceneResult, TrialEnd, TrialPorts, attempt_seed, run_scene};
use crate::atomic_file::write_bytes;
use crate::config::{ConfigError, TrialsConfig};
use crate::grasp::Grasp;
use crate::grasp::predictor::GraspPredictor;
use crate::robot::model::RobotModel;
use crate::robot::timing::{Joints, TimedTrajectory};

/// The scene set name of real-cell runs in the log.
pub const CELL_SET: &str = "cell";
/// Attempts of unfinished scene runs, kept when the log is reopened.
pub const INTERRUPTED_FILE: &str = "attempts.interrupted.jsonl";
/// One line per `binpick cell` run: the run's key and what the caller records (config, options).
pub const RUNS_FILE: &str = "cell_runs.jsonl";

/// Why a scene run on the cell (or a dry run) stopped; a fault of a port ends the run without
/// being an error.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CellRunError {
    /// Reading or writing the trial log failed.
    #[error(transparent)]
    Log(#[from] TrialLogError),
    /// Reading or writing a file of the run folder failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// Drawing or writing a picture or the trajectory failed.
    #[error("drawing {path}: {error}")]
    Picture {
        /// The file being written.
        path: PathBuf,
        /// The drawing's error.
        error: PictureError,
    },
    /// The gripper geometry file the cell names (for the pictures) is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CellRunError + '_ {
    move |error| CellRunError::Io { path: path.into(), error }
}

/// How a scene run on the cell went.
#[derive(Debug, Clone, PartialEq)]
pub struct CellOutcome {
    /// The scene run's row, as in `scenes.csv`.
    pub result: SceneResult,
    /// The fault that halted the run (`TrialEnd::CellFault`): the last attempt's reason.
    pub fault: Option<String>,
    /// `summary.md` over every scene run in the directory, with the mean rates.
    pub summary: String,
}

/// Copies the attempts of scene runs that never finished to [`INTERRUPTED_FILE`] (appending
/// through `disk`), since `TrialLog::open` drops them; returns how many.
fn keep_interrupted(dir: &Path, disk: &dyn LogDisk) -> Result<usize, CellRunError> {
    let finished: std::collections::BTreeSet<usize> =
        read_lines::<SceneResult>(&dir.join(SCENES_FILE))?.into_iter().map(|r| r.run.index).collect();
    let unfinished: Vec<String> = read_raw_lines(&dir.join(ATTEMPTS_FILE))?
        .into_iter()
        .filter(|line| serde_json::from_str::<RunKey>(line).map_or(true, |key| !finished.contains(&key.index)))
        .collect();
    if !unfinished.is_empty() {
        let path = dir.join(INTERRUPTED_FILE);
        let text: String = unfinished.iter().map(|l| format!("{l}\n")).collect();
        disk.append(&path, text.as_bytes()).map_err(io(&path))?;
        tracing::warn!(lines = unfinished.len(), file = %path.display(), "attempts of an unfinished run kept");
    }
    Ok(unfinished.len())
}

/// The key of the next scene run after `finished`: the next index, and the round after the
/// earlier runs of `scene`.
pub fn next_run_key<'a>(finished: impl IntoIterator<Item = &'a SceneResult>, scene: &str, seed: u64) -> RunKey {
    let (mut index, mut round) = (0, 0);
    for r in finished {
        index = index.max(r.run.index + 1);
        round += u32::from(r.run.scene == scene);
    }
    RunKey { index, set: CELL_SET.into(), scene: scene.into(), round, seed }
}

/// Runs the trial protocol on the cell's ports as scene run `scene` (seed `seed`: the
/// workspace samples) in `dir`, flushing every attempt as it ends (lines are appended through
/// `disk`); `record` (the config and options used) goes into [`RUNS_FILE`] with the run's key
/// first.
#[allow(clippy::too_many_arguments)]
pub fn run_cell_scene(
    setup: &AttemptSetup,
    protocol: &TrialsConfig,
    dir: &Path,
    scene: &str,
    seed: u64,
    ports: TrialPorts,
    record: &impl Serialize,
    pictures: &dyn Pictures,
    disk: Arc<dyn LogDisk>,
) -> Result<CellOutcome, CellRunError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    keep_interrupted(dir, disk.as_ref())?;
    let mut log = TrialLog::open_on(dir, disk)?;
    let key = next_run_key(log.finished.values(), scene, seed);
    log.append(RUNS_FILE, &format!("{}\n", serde_json::json!({ "run": &key, "record": record })))?;
    let picture_setup = PictureSetup::from_cell(setup.cell)?;
    let mut last_end = None;
    let result = run_scene(setup, protocol, &key, ports, &|label| format!("object-{label}"), |record| {
        log.attempt(record)?;
        last_end = Some(record.report.end.clone());
        draw_attempt(dir, record, &picture_setup, pictures);
        Ok::<(), TrialLogError>(())
    })?;
    let fault = match (&result.ended_by, last_end) {
        (TrialEnd::CellFault, Some(AttemptEnd::ExecutionFailed { reason } | AttemptEnd::ScannerFailed { reason })) => {
            Some(reason)
        }
        _ => None,
    };
    log.scene(result.clone())?;
    let all: Vec<SceneResult> = log.finished.values().cloned().collect();
    let summary = write_tables(dir, &all, pictures)?;
    Ok(CellOutcome { result, fault, summary })
}

/// What a dry run found.
#[derive(Debug, Clone, Serialize)]
pub struct DryRun {
    /// The configuration planned from (rad) and where it came from.
    pub start: Joints,
    /// Where `start` came from (the controller, or home), in words.
    pub start_from: String,
    /// How the attempt ends before the arm would move; `None` when it would run `plan`.
    pub stops_before_motion: Option<AttemptEnd>,
    /// The grasp planned, in GraspNet's convention.
    pub chosen: Option<Grasp>,
    /// The best grasp that reached the planner.
    pub best_candidate: Option<Grasp>,
    /// Grasps at each stage.
    pub counts: GraspCounts,
    /// Wall time per stage.
    pub times: StageTimes,
    /// The pick that would run, when one was planned.
    pub plan: Option<DryPlan>,
    /// Why the safety limits would refuse the plan: `None` when they accept it.
    pub refused: Option<String>,
    /// The files written.
    #[serde(skip)]
    pub files: Vec<PathBuf>,
}

/// The planned pick of a dry run.
#[derive(Debug, Clone, Serialize)]
pub struct DryPlan {
    /// The trajectory's duration (s).
    pub duration: f64,
    /// The spans the arm would run, s: to the grasp, lift and carry to the drop, return.
    pub spans: Vec<[f64; 2]>,
    /// The trajectory's waypoints, in time order.
    pub waypoints: Vec<DryWaypoint>,
}

/// One waypoint of a dry run's plan.
#[derive(Debug, Clone, Serialize)]
pub struct DryWaypoint {
    /// Its time in the trajectory (s).
    pub t: f64,
    /// The joints there (degrees).
    pub q_deg: Joints,
    /// The TCP's position in the base frame (m).
    pub tcp: [f64; 3],
}

impl DryPlan {
    fn of(trajectory: &TimedTrajectory, calls: &[ArmCall], model: &RobotModel) -> DryPlan {
        let waypoints = trajectory
            .waypoints()
            .iter()
            .zip(trajectory.boundary_times())
            .map(|(q, &t)| {
                let p = model.tcp(q).translation.vector;
                DryWaypoint { t, q_deg: q.map(f64::to_degrees), tcp: [p.x, p.y, p.z] }
            })
            .collect();
        let spans = calls.iter().filter_map(|c| if let ArmCall::Execute { span, .. } = c { Some(*span) } else { None });
        DryPlan { duration: trajectory.duration(), spans: spans.collect(), waypoints }
    }
}

/// One attempt exactly as the loop runs it (capture, crop, predict, filter, NMS, plan from
/// `start`), over an arm and a gripper that move nothing; the safety limits are checked on the
/// plan. It takes the seed of the first attempt of the next scene run `scene` in `dir`, so a
/// real run started next from the same cloud plans the same pick. Writes `dry-run.json` (the
/// report and the plan), `dry-run.png` (the attempt's picture, as `trials --pictures` draws
/// one) and, with a plan, `dry-run-trajectory.csv` (125 Hz) and `.png` into `dir`; the log
/// files are left alone.
#[allow(clippy::too_many_arguments)]
pub fn dry_run(
    setup: &AttemptSetup,
    scanner: &mut dyn Scanner,
    predictor: &dyn GraspPredictor,
    limits: &SafetyLimits,
    start: Joints,
    start_from: &str,
    (scene, seed): (&str, u64),
    dir: &Path,
    pictures: &dyn Pictures,
) -> Result<DryRun, CellRunError> {
    let finished = read_lines::<SceneResult>(&dir.join(SCENES_FILE))?;
    let seed = attempt_seed(&next_run_key(&finished, scene, seed), 0);
    let mut arm = RecordingArm::at(start);
    // The gripper's answers do not matter: `execute_pick` runs every span whatever it reads.
    let mut gripper = RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
    let mut ports = AttemptPorts { scanner, predictor, arm: &mut arm, gripper: &mut gripper };
    let report = run_attempt(setup, &mut ports, seed, &[]);
    let model = setup.planner.model();
    let plan = arm.last_trajectory.as_ref().map(|t| DryPlan::of(t, &arm.calls, model));
    let refused = arm.last_trajectory.as_ref().and_then(|t| limits.check(t).err().map(|e: SafetyError| e.to_string()));
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut files = Vec::new();
    if let Some(trajectory) = &arm.last_trajectory {
        let (csv, png) = (dir.join("dry-run-trajectory.csv"), dir.join("dry-run-trajectory.png"));
        trajectory.write_csv(&csv, 125.0).map_err(|e| CellRunError::Picture { path: csv.clone(), error: e.into() })?;
        pictures.trajectory(&png, trajectory).map_err(|error| CellRunError::Picture { path: png.clone(), error })?;
        files.extend([csv, png]);
    }
    let what = match &report.chosen {
        Some(_) => "would pick the grasp drawn (nothing moved)".to_string(),
        None => format!("would not move: {}", end_text(&report.end)),
    };
    let title = format!("dry run · {scene} · {}", predictor.name());
    if let Some(picture) = attempt_picture(&PictureSetup::from_cell(setup.cell)?, &report, title, what, Verdict::NotRun)
    {
        let path = dir.join("dry-run.png");
        pictures.attempt(&path, None, &picture).map_err(|error| CellRunError::Picture { path: path.clone(), error })?;
        files.push(path);
    }
    let path = dir.join("dry-run.json");
    files.insert(0, path.clone());
    let run = DryRun {
        start,
        start_from: start_from.into(),
        stops_before_motion: if plan.is_some() { None } else { Some(report.end) },
        chosen: report.chosen,
        best_candidate: report.best_candidate,
        counts: report.counts,
        times: report.times,
        plan,
        refused,
        files,
    };
    let text = serde_json::to_string_pretty(&run).unwrap_or_default();
    write_bytes(&path, text.as_bytes()).map_err(|e| CellRunError::Io { path: e.path, error: e.error })?;
    Ok(run)
}

impl DryRun {
    /// What the cell would do, for a person.
    pub fn describe(&self) -> String {
        let deg = |q: &Joints| q.map(|v| format!("{:.1}", v.to_degrees())).join(", ");
        let c = &self.counts;
        let mut text = format!(
            "dry run from [{}] deg ({}): {} points, {} grasps predicted, {} collision-free, {} after NMS\n",
            deg(&self.start),
            self.start_from,
            c.cloud_points,
            c.predicted,
            c.collision_free,
            c.after_nms
        );
        match (&self.plan, &self.chosen) {
            (Some(plan), Some(grasp)) => {
                let p = grasp.pose.translation.vector;
                text += &format!(
                    "would pick the grasp of score {:.3} at ({:.3}, {:.3}, {:.3}) m ({} rejected by the planner before it): \
                     {} waypoints, {:.2} s of motion in {} spans\n",
                    grasp.score,
                    p.x,
                    p.y,
                    p.z,
                    c.plan_rejected,
                    plan.waypoints.len(),
                    plan.duration,
                    plan.spans.len()
                );
                text += &match &self.refused {
                    None => "the safety limits accept the plan\n".to_string(),
                    Some(why) => format!("the safety limits would REFUSE it: {why}\n"),
                };
            }
            _ => {
                let why = self.stops_before_motion.as_ref().map_or_else(String::new, |e| format!("{e:?}"));
                text += &format!("would not move: {why}\n");
            }
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::doubles::RecordingScanner;
    use crate::cell::operator::OperatorReferee;
    use crate::cell::ports::{Scanner, ScannerError};
    use crate::cell::trial_log::FileDisk;
    use crate::config::load_cell;
    use crate::grasp::predictor::RecordingPredictor;
    use crate::robot::plan::PickPlanner;
    use std::io::Write;

    #[test]
    fn runs_append_scene_runs_and_keep_the_attempts_of_an_interrupted_one() {
        let cell = load_cell(None).unwrap();
        let planner = PickPlanner::new(&cell).unwrap();
        let setup = AttemptSetup::from_cell(&cell, &planner).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let run = |scene: &str| {
            let mut scanner = RecordingScanner::answering(Err(ScannerError::Fault("no frame".into())));
            let predictor = RecordingPredictor::answering(vec![]);
            let mut arm = RecordingArm::at(cell.robot.home_deg.map(f64::to_radians));
            let mut gripper =
                RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
            let account = std::rc::Rc::default();
            let mut referee = OperatorReferee::new(None::<&[u8]>, Vec::new(), Some(3), account);
            let attempt = AttemptPorts {
                scanner: &mut scanner as &mut dyn Scanner,
                predictor: &predictor,
                arm: &mut arm,
                gripper: &mut gripper,
            };
            let ports = TrialPorts { attempt, referee: &mut referee };
            let (pictures, disk) = (&super::super::NoPictures, Arc::new(FileDisk));
            run_cell_scene(&setup, &cell.trials, dir.path(), scene, 5, ports, &"record", pictures, disk).unwrap()
        };
        let first = run("bin");
        assert_eq!(
            (first.result.run.index, first.result.run.round, first.result.ended_by),
            (0, 0, TrialEnd::CellFault)
        );
        assert_eq!(first.fault.as_deref(), Some("scanner fault: no frame"));
        // A run killed mid-scene left an attempt of scene run 1 behind.
        let stray = r#"{"index":1,"set":"cell","scene":"bin","round":1,"seed":5,"attempt":0}"#;
        let mut attempts = std::fs::OpenOptions::new().append(true).open(dir.path().join(ATTEMPTS_FILE)).unwrap();
        attempts.write_all(format!("{stray}\n").as_bytes()).unwrap();
        let second = run("bin");
        assert_eq!((second.result.run.index, second.result.run.round), (1, 1));
        let kept = std::fs::read_to_string(dir.path().join(INTERRUPTED_FILE)).unwrap();
        assert_eq!(kept.trim(), stray);
        let logged = read_raw_lines(&dir.path().join(ATTEMPTS_FILE)).unwrap();
        assert_eq!(logged.len(), 2, "one attempt per finished run, the stray one moved: {logged:?}");
        assert!(second.summary.contains("| cell | bin | 1 | 3 | 1 | 0 |"), "{}", second.summary);
        assert_eq!(read_raw_lines(&dir.path().join(RUNS_FILE)).unwrap().len(), 2);
    }
}
