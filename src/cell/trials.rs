//! The pick-trial protocol: attempts on one scene until the bin is empty, the attempt budget
//! is spent, or too many attempts failed in a row; the referee (the simulator's ground
//! truth, or a person) says what each attempt removed. SR = successful attempts / attempts;
//! CR = objects removed to the drop zone / objects at the start.

use serde::{Deserialize, Serialize};

#[cfg(test)]
use super::attempt::GripperAccount;
use super::attempt::{AttemptEnd, AttemptPorts, AttemptReport, AttemptSetup, grasp_failed, run_attempt};
use crate::config::TrialsConfig;
use crate::grasp::Grasp;

/// Object labels by where the objects are after an attempt.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Census {
    /// Objects inside the bin.
    pub in_bin: Vec<u32>,
    /// Objects in the drop zone.
    pub in_drop_zone: Vec<u32>,
    /// Neither: on the table, on the floor, hanging in the gripper.
    pub elsewhere: Vec<u32>,
}

/// Who decides what an attempt achieved.
pub trait Referee {
    /// Where the objects are now.
    fn census(&mut self) -> Census;
    /// After an attempt: where the objects went; then those outside the bin are taken away
    /// and the bin comes to rest.
    fn clear_outside_bin(&mut self) -> Census;
}

/// The ports one scene runs on: an attempt's, and the referee.
pub struct TrialPorts<'a> {
    /// Scanner, predictor, arm and gripper.
    pub attempt: AttemptPorts<'a>,
    /// Says what each attempt removed.
    pub referee: &'a mut dyn Referee,
}

/// Which scene run an attempt belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey {
    /// Position in the campaign (scene sets in order, scenes in order, rounds in order).
    pub index: usize,
    /// The scene set's name (`cell` on a real cell).
    pub set: String,
    /// The scene's name.
    pub scene: String,
    /// Which repetition of the scene, from 0.
    pub round: u32,
    /// The run's seed, from which every attempt's seed derives.
    pub seed: u64,
}

/// One line of `attempts.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptRecord<'a> {
    /// The scene run it belongs to.
    #[serde(flatten)]
    pub run: &'a RunKey,
    /// The attempt's number in the run, from 0.
    pub attempt: u32,
    /// The predictor's name.
    pub predictor: &'a str,
    /// What the attempt did at the ports.
    #[serde(flatten)]
    pub report: &'a AttemptReport,
    /// The referee's truth: what the attempt did to the bin.
    pub outcome: Outcome,
    /// Ground truth: at least one object reached the drop zone.
    pub success: bool,
    /// Objects (library ids) that reached the drop zone, and that left the bin elsewhere.
    pub removed: Vec<String>,
    /// Objects (library ids) that left the bin but not into the drop zone.
    pub knocked_out: Vec<String>,
    /// Objects still in the bin after the attempt.
    pub left_in_bin: usize,
}

/// What an attempt achieved, by the referee (the simulator's ground truth, or a person): the
/// one outcome the trial counts. The gripper's own account sits beside it in the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// At least one object reached the drop zone.
    Delivered,
    /// Objects left the bin, none into the drop zone (dropped on the way, knocked out).
    KnockedOut,
    /// Every object is still in the bin.
    NothingRemoved,
}

impl Outcome {
    /// The outcome the census after an attempt shows.
    pub fn of(after: &Census) -> Self {
        if !after.in_drop_zone.is_empty() {
            Outcome::Delivered
        } else if !after.elsewhere.is_empty() {
            Outcome::KnockedOut
        } else {
            Outcome::NothingRemoved
        }
    }

    /// The outcome as the log writes it.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Delivered => "delivered",
            Outcome::KnockedOut => "knocked_out",
            Outcome::NothingRemoved => "nothing_removed",
        }
    }
}

/// Why a scene's trial ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialEnd {
    /// Every object left the bin.
    BinEmpty,
    /// The attempt budget (`trials.max_attempts`) is spent.
    AttemptBudget,
    /// `trials.max_consecutive_failures` attempts in a row delivered nothing.
    ConsecutiveFailures,
    /// The scanner, arm or gripper faulted: the cell stops safely rather than go on.
    CellFault,
}

/// One line of `scenes.jsonl`: a finished scene run, with counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneResult {
    /// Which scene run.
    #[serde(flatten)]
    pub run: RunKey,
    /// The predictor's name.
    pub predictor: String,
    /// Objects in the bin at the start.
    pub objects: usize,
    /// Attempts made.
    pub attempts: u32,
    /// Attempts that delivered an object.
    pub successes: u32,
    /// Objects removed to the drop zone.
    pub removed: usize,
    /// Objects that left the bin anywhere else.
    pub knocked_out: usize,
    /// Why the run ended.
    pub ended_by: TrialEnd,
}

impl SceneResult {
    /// SR: successful attempts over attempts, 0 to 1 (0 with no attempt).
    pub fn success_rate(&self) -> f64 {
        if self.attempts == 0 { 0.0 } else { f64::from(self.successes) / f64::from(self.attempts) }
    }

    /// CR: objects removed to the drop zone over objects at the start, 0 to 1 (1 for an empty bin).
    pub fn completion_rate(&self) -> f64 {
        if self.objects == 0 { 1.0 } else { self.removed as f64 / self.objects as f64 }
    }
}

/// Seed of attempt `attempt` of a run: its workspace sample.
pub fn attempt_seed(run: &RunKey, attempt: u32) -> u64 {
    run.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (u64::from(run.round) << 32) ^ u64::from(attempt)
}

/// Runs the protocol on one scene. `ids` names object labels for the log; `log` gets every
/// attempt as it ends (an error there stops the scene: the log must not lose attempts).
///
/// With `protocol.avoid_repeated_failures`, the grasps that failed (see
/// [`grasp_failed`]) since an object last left the bin go to each attempt, which plans the
/// candidates near them last; once an object leaves the bin they are forgotten.
pub fn run_scene<E>(
    setup: &AttemptSetup,
    protocol: &TrialsConfig,
    run: &RunKey,
    mut ports: TrialPorts,
    ids: &dyn Fn(u32) -> String,
    mut log: impl FnMut(&AttemptRecord) -> Result<(), E>,
) -> Result<SceneResult, E> {
    let start = ports.referee.census();
    let mut result = SceneResult {
        run: run.clone(),
        predictor: ports.attempt.predictor.name().to_string(),
        objects: start.in_bin.len(),
        attempts: 0,
        successes: 0,
        removed: 0,
        knocked_out: 0,
        ended_by: TrialEnd::BinEmpty,
    };
    let mut in_bin = start.in_bin.len();
    let mut failures_in_a_row = 0;
    // Grasps that failed on the bin as it is now.
    let mut failed: Vec<Grasp> = Vec::new();
    while in_bin > 0 {
        if result.attempts >= protocol.max_attempts {
            result.ended_by = TrialEnd::AttemptBudget;
            break;
        }
        if protocol.max_consecutive_failures > 0 && failures_in_a_row >= protocol.max_consecutive_failures {
            result.ended_by = TrialEnd::ConsecutiveFailures;
            break;
        }
        let seed = attempt_seed(run, result.attempts);
        let report = run_attempt(setup, &mut ports.attempt, seed, &failed);
        let after = ports.referee.clear_outside_bin();
        let outcome = Outcome::of(&after);
        let success = outcome == Outcome::Delivered;
        if !after.in_drop_zone.is_empty() || !after.elsewhere.is_empty() {
            failed.clear();
        } else if let Some(chosen) = report.chosen
            && protocol.avoid_repeated_failures
            && grasp_failed(&report, success)
        {
            failed.push(chosen);
        }
        let record = AttemptRecord {
            run,
            attempt: result.attempts,
            predictor: &result.predictor,
            report: &report,
            outcome,
            success,
            removed: after.in_drop_zone.iter().map(|&l| ids(l)).collect(),
            knocked_out: after.elsewhere.iter().map(|&l| ids(l)).collect(),
            left_in_bin: after.in_bin.len(),
        };
        log(&record)?;
        result.attempts += 1;
        result.successes += u32::from(success);
        result.removed += after.in_drop_zone.len();
        result.knocked_out += after.elsewhere.len();
        failures_in_a_row = if success { 0 } else { failures_in_a_row + 1 };
        in_bin = after.in_bin.len();
        if matches!(report.end, AttemptEnd::ScannerFailed { .. } | AttemptEnd::ExecutionFailed { .. }) {
            tracing::warn!(scene = %run.scene, end = ?report.end, "the cell faulted: the scene stops here");
            result.ended_by = TrialEnd::CellFault;
            break;
        }
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;
    use crate::cell::doubles::{RecordingArm, RecordingGripper, RecordingScanner};
    use crate::cell::ports::{Capture, GripperState, ObjectStatus, ScannerError};
    use crate::config::{CellConfig, load_cell};
    use crate::geometry::PointCloud;
    use crate::grasp::gripper::JawGripper;
    use crate::grasp::predictor::RecordingPredictor;
    use crate::grasp::workspace::Workspace;
    use crate::robot::plan::PickPlanner;

    /// Two objects that never leave the bin.
    struct Stubborn;

    impl Referee for Stubborn {
        fn census(&mut self) -> Census {
            Census { in_bin: vec![1, 2], ..Census::default() }
        }
        fn clear_outside_bin(&mut self) -> Census {
            self.census()
        }
    }

    fn run_with(cell: &CellConfig, protocol: TrialsConfig, scanner: Result<(), ScannerError>) -> (SceneResult, usize) {
        let planner = PickPlanner::new(cell).unwrap();
        let setup = AttemptSetup {
            cell,
            planner: &planner,
            gripper: JawGripper::graspnet(),
            fingertip_past_tcp: 0.01,
            workspace: Workspace::from_config(&cell.trials),
            plan_tries: 5,
        };
        let key = RunKey { index: 0, set: "s".into(), scene: "x".into(), round: 0, seed: 1 };
        let predictor = RecordingPredictor::answering(vec![]);
        let mut gripper = RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
        let cloud = PointCloud::from_points(vec![Point3::new(0.5, 0.0, 0.05); 10]);
        let capture = scanner.map(|()| Capture { cloud, viewpoint: Point3::new(0.5, 0.0, 1.0) });
        let (mut scanner, mut arm) = (RecordingScanner::answering(capture), RecordingArm::at([0.0; 6]));
        let attempt =
            AttemptPorts { scanner: &mut scanner, predictor: &predictor, arm: &mut arm, gripper: &mut gripper };
        let ports = TrialPorts { attempt, referee: &mut Stubborn };
        let mut lines = 0;
        let result = run_scene(&setup, &protocol, &key, ports, &|l| l.to_string(), |_| {
            lines += 1;
            Ok::<(), ()>(())
        });
        (result.unwrap(), lines)
    }

    /// Objects 1 and 2 in the bin; object 2 is knocked out of it by attempt `leaves_at`.
    struct Scripted {
        attempts: u32,
        leaves_at: Option<u32>,
        left: bool,
    }

    impl Referee for Scripted {
        fn census(&mut self) -> Census {
            Census { in_bin: if self.left { vec![1] } else { vec![1, 2] }, ..Census::default() }
        }
        fn clear_outside_bin(&mut self) -> Census {
            let attempt = self.attempts;
            self.attempts += 1;
            if self.leaves_at == Some(attempt) {
                self.left = true;
                return Census { in_bin: vec![1], elsewhere: vec![2], ..Census::default() };
            }
            self.census()
        }
    }

    /// Four attempts that all close on nothing, offered the same two grasps (scores 0.9 and
    /// 0.8, 5 cm apart over a patch of points at the bin's centre): per attempt the chosen
    /// grasp's score and how many grasps were moved back.
    fn choices(avoid_repeated_failures: bool, leaves_at: Option<u32>) -> Vec<(Option<f64>, usize)> {
        use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
        let cell = load_cell(None).unwrap();
        let planner = PickPlanner::new(&cell).unwrap();
        let setup = AttemptSetup::from_cell(&cell, &planner).unwrap();
        let protocol = TrialsConfig { max_attempts: 4, avoid_repeated_failures, ..cell.trials };
        let floor = cell.bin.isometry() * Point3::new(0.0, 0.0, cell.bin.inner_box().0.z);
        let points = (0..400)
            .map(|i| {
                (floor + Vector3::new((i % 20) as f64 * 0.002 - 0.02, (i / 20) as f64 * 0.002 - 0.02, 0.04)).cast()
            })
            .collect();
        let viewpoint = cell.scanner.isometry().translation.vector.into();
        let capture = Capture { cloud: PointCloud::from_points(points), viewpoint };
        let x = -Vector3::z();
        let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
            x,
            Vector3::y(),
            x.cross(&Vector3::y()),
        ]));
        let grasp = |dx: f64, score: f64| Grasp {
            pose: Isometry3::from_parts(Translation3::from(floor.coords + Vector3::new(dx, 0.0, 0.04)), r),
            width: 0.05,
            height: 0.02,
            depth: 0.02,
            score,
            object: None,
        };
        let predictor = RecordingPredictor::answering(vec![grasp(0.0, 0.9), grasp(0.05, 0.8)]);
        let mut gripper = RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
        let mut scanner = RecordingScanner::answering(Ok(capture));
        let mut arm = RecordingArm::at(cell.robot.home_deg.map(f64::to_radians));
        let attempt =
            AttemptPorts { scanner: &mut scanner, predictor: &predictor, arm: &mut arm, gripper: &mut gripper };
        let mut referee = Scripted { attempts: 0, leaves_at, left: false };
        let ports = TrialPorts { attempt, referee: &mut referee };
        let key = RunKey { index: 0, set: "s".into(), scene: "x".into(), round: 0, seed: 1 };
        let mut seen = Vec::new();
        let result = run_scene(&setup, &protocol, &key, ports, &|l| l.to_string(), |record| {
            assert_eq!(
                record.report.end,
                AttemptEnd::Executed { gripper: GripperAccount::ClosedOnNothing },
                "{record:?}"
            );
            assert_ne!(record.outcome, Outcome::Delivered, "nothing reaches the drop zone here");
            seen.push((record.report.chosen.map(|g| g.score), record.report.counts.moved_back));
            Ok::<(), ()>(())
        });
        assert_eq!(result.unwrap().attempts, 4);
        seen
    }

    #[test]
    fn a_failed_grasp_is_not_chosen_first_again_on_an_unchanged_bin() {
        // The second attempt takes the other grasp; once both failed, both go back, in order.
        let unchanged = choices(true, None);
        assert_eq!(unchanged, [(Some(0.9), 0), (Some(0.8), 1), (Some(0.9), 2), (Some(0.9), 2)]);
        // Object 2 leaves the bin in the second attempt: the bin changed, the first grasp is
        // allowed again.
        let changed = choices(true, Some(1));
        assert_eq!(changed, [(Some(0.9), 0), (Some(0.8), 1), (Some(0.9), 0), (Some(0.8), 1)]);
        // Turned off: the best grasp every time, as before.
        assert_eq!(choices(false, None), [(Some(0.9), 0); 4]);
    }

    #[test]
    fn scenes_end_by_budget_by_failures_in_a_row_or_by_a_fault() {
        let cell = load_cell(None).unwrap();
        let (r, lines) = run_with(&cell, cell.trials, Ok(()));
        assert_eq!((r.attempts, lines, r.ended_by, r.objects), (7, 7, TrialEnd::AttemptBudget, 2));
        assert_eq!((r.success_rate(), r.completion_rate()), (0.0, 0.0));
        let vgn = TrialsConfig { max_consecutive_failures: 2, ..cell.trials };
        let (r, _) = run_with(&cell, vgn, Ok(()));
        assert_eq!((r.attempts, r.ended_by), (2, TrialEnd::ConsecutiveFailures));
        let (r, lines) = run_with(&cell, cell.trials, Err(ScannerError::Fault("no frame".into())));
        assert_eq!((r.attempts, lines, r.ended_by), (1, 1, TrialEnd::CellFault));
    }

    #[test]
    fn the_outcome_is_the_census_not_the_gripper() {
        let census = |drop: Vec<u32>, elsewhere: Vec<u32>| Census { in_bin: vec![3], in_drop_zone: drop, elsewhere };
        assert_eq!(Outcome::of(&census(vec![1], vec![2])), Outcome::Delivered);
        assert_eq!(Outcome::of(&census(vec![], vec![2])), Outcome::KnockedOut);
        assert_eq!(Outcome::of(&census(vec![], vec![])), Outcome::NothingRemoved);
    }
}
