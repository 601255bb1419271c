//! One pick attempt over the ports: capture, workspace crop, predict, collision filter, NMS,
//! plan the first executable grasp in score order, execute, and read the gripper. Every
//! failure ends the attempt with a reason; nothing here panics on what a port returns.

use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

use super::execute::{ExecuteError, PickExecution, execute_pick};
use super::ports::{Arm, Gripper, Scanner};
use crate::config::{CellConfig, ConfigError};
use crate::geometry::PointCloud;
use crate::grasp::collision::{CollisionFilter, CollisionRejection, filter_gripper};
use crate::grasp::gripper::JawGripper;
use crate::grasp::nms::within;
use crate::grasp::predictor::{GraspPredictor, Observation};
use crate::grasp::workspace::Workspace;
use crate::grasp::{Grasp, NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
use crate::robot::gripper_model::GripperGeometry;
use crate::robot::plan::PickPlanner;
use crate::robot::timing::TimedTrajectory;

/// What the loop needs besides the ports: the cell, its planner and the crop.
pub struct AttemptSetup<'a> {
    /// The cell: bin, gripper stroke, filter and trial settings.
    pub cell: &'a CellConfig,
    /// Plans the pick motion of a grasp.
    pub planner: &'a PickPlanner,
    /// The filter's gripper (see `CollisionFilter::from_cell`).
    pub gripper: JawGripper,
    /// The pads' reach past the TCP (`gripper.geometry`), for the grasp's TCP pose.
    pub fingertip_past_tcp: f64,
    /// The crop of the capture to the bin, and its sampling.
    pub workspace: Workspace,
    /// Grasps planned at most, best first, before the attempt gives up.
    pub plan_tries: usize,
}

impl<'a> AttemptSetup<'a> {
    /// Everything from the cell config: the filter's gripper, the pads' reach, the crop and
    /// the planning budget of `trials`.
    pub fn from_cell(cell: &'a CellConfig, planner: &'a PickPlanner) -> Result<Self, ConfigError> {
        let geometry = GripperGeometry::load(&cell.gripper.geometry)?;
        Ok(Self {
            cell,
            planner,
            gripper: filter_gripper(cell, &geometry),
            fingertip_past_tcp: geometry.fingertip_past_tcp,
            workspace: Workspace::from_config(&cell.trials),
            plan_tries: cell.trials.plan_tries,
        })
    }
}

/// The ports one attempt drives.
pub struct AttemptPorts<'a> {
    /// Captures the bin.
    pub scanner: &'a mut dyn Scanner,
    /// Proposes grasps in the capture.
    pub predictor: &'a dyn GraspPredictor,
    /// Runs the pick motion.
    pub arm: &'a mut dyn Arm,
    /// Closes on the object and releases it.
    pub gripper: &'a mut dyn Gripper,
}

/// How an attempt ended, as far as the ports can tell. What the attempt achieved is the
/// referee's to say (`trials::Outcome`); for an executed pick this holds only the gripper's
/// own account.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "end", rename_all = "snake_case")]
pub enum AttemptEnd {
    /// The pick ran to the end: approach, close, carry, release, return.
    Executed {
        /// What the gripper said of the pick.
        gripper: GripperAccount,
    },
    /// Nothing to plan: the predictor gave no grasp, or none survived the filter.
    NoGrasp {
        /// Grasps the predictor proposed.
        predicted: usize,
        /// Which stage left none, in words.
        reason: String,
    },
    /// No grasp of those tried gives an executable motion; the best one's reason.
    NoPlan {
        /// Grasps planned.
        tried: usize,
        /// Why the best one has no motion.
        reason: String,
    },
    /// The scanner gave no capture.
    ScannerFailed {
        /// The scanner's error.
        reason: String,
    },
    /// The predictor failed on the capture.
    PredictorFailed {
        /// The predictor's error.
        reason: String,
    },
    /// The arm or gripper faulted during the pick.
    ExecutionFailed {
        /// The port's error.
        reason: String,
    },
}

/// What the gripper said of an executed pick (the Robotiq's OBJ at the grasp and over the
/// drop zone): its own account, which the referee's outcome may contradict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GripperAccount {
    /// It stopped on something at the grasp and still held it over the drop zone.
    HeldToDrop,
    /// It closed on nothing.
    ClosedOnNothing,
    /// It stopped on something at the grasp and had closed fully by the drop zone.
    LostOnTheWay,
}

/// Wall time per stage, seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTimes {
    /// Capture and workspace crop.
    pub scan: f64,
    /// Grasp prediction.
    pub predict: f64,
    /// Width check, collision filter, NMS.
    pub filter: f64,
    /// Motion planning, over every grasp tried.
    pub plan: f64,
    /// The pick's motion and gripper, over the ports.
    pub execute: f64,
}

/// Grasps at each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct GraspCounts {
    /// Points of the capture left by the workspace crop.
    pub cloud_points: usize,
    /// Grasps the predictor proposed.
    pub predicted: usize,
    /// Grasps wider than the gripper's stroke, dropped.
    pub too_wide: usize,
    /// Grasps the collision filter kept.
    pub collision_free: usize,
    /// Grasps left by NMS, capped at the planning budget.
    pub after_nms: usize,
    /// Grasps the planner rejected before the chosen one.
    pub plan_rejected: usize,
    /// Grasps (after NMS) moved to the back of the queue: within the NMS distance of a grasp
    /// that failed earlier on the same, unchanged bin (`trials.avoid_repeated_failures`).
    pub moved_back: usize,
}

/// Everything one attempt did: how it ended, the grasps, the counts and the stage times.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptReport {
    /// How the attempt ended.
    pub end: AttemptEnd,
    /// The grasp executed, in GraspNet's convention.
    pub chosen: Option<Grasp>,
    /// The best grasp that reached the planner (the chosen one, or the first rejected).
    pub best_candidate: Option<Grasp>,
    /// Grasps at each stage.
    pub counts: GraspCounts,
    /// Wall time per stage.
    pub times: StageTimes,
    /// The scanner's whole capture, at full resolution (for pictures; not logged).
    #[serde(skip)]
    pub capture: Option<PointCloud>,
    /// Candidates turned down, for pictures (not logged): those the planner rejected before
    /// the chosen one (all it tried when none worked), or, when the collision filter left
    /// none, the best [`REJECTED_KEPT`] of those it rejected.
    #[serde(skip)]
    pub rejected: Vec<Grasp>,
    /// Every grasp the predictor proposed, for a recording (not logged).
    #[serde(skip)]
    pub predicted: Vec<Grasp>,
    /// The chosen grasp's planned, timed motion, for a recording (not logged).
    #[serde(skip)]
    pub trajectory: Option<TimedTrajectory>,
}

/// Collision-rejected grasps an attempt keeps for its picture at most.
pub const REJECTED_KEPT: usize = 20;

fn seconds(since: Instant) -> f64 {
    Duration::as_secs_f64(&since.elapsed())
}

/// Runs one attempt. `seed` picks the workspace sample; candidates near one of
/// `earlier_failures` (grasps that failed on this bin as it is now) are planned last.
pub fn run_attempt(
    setup: &AttemptSetup,
    ports: &mut AttemptPorts,
    seed: u64,
    earlier_failures: &[Grasp],
) -> AttemptReport {
    let mut report = AttemptReport {
        end: AttemptEnd::Executed { gripper: GripperAccount::HeldToDrop },
        chosen: None,
        best_candidate: None,
        counts: GraspCounts::default(),
        times: StageTimes::default(),
        capture: None,
        rejected: Vec::new(),
        predicted: Vec::new(),
        trajectory: None,
    };
    report.end = match attempt(setup, ports, seed, earlier_failures, &mut report) {
        Ok(end) | Err(end) => end,
    };
    report
}

fn attempt(
    setup: &AttemptSetup,
    ports: &mut AttemptPorts,
    seed: u64,
    earlier_failures: &[Grasp],
    report: &mut AttemptReport,
) -> Result<AttemptEnd, AttemptEnd> {
    let started = Instant::now();
    let capture = ports.scanner.capture().map_err(|e| AttemptEnd::ScannerFailed { reason: e.to_string() })?;
    let cloud = setup.workspace.crop(&capture.cloud, &setup.cell.bin, seed);
    report.counts.cloud_points = cloud.len();
    report.times.scan = seconds(started);
    let viewpoint = capture.viewpoint;
    report.capture = Some(capture.cloud);

    let started = Instant::now();
    let observation = Observation::new(&cloud, viewpoint);
    let predicted =
        ports.predictor.predict(&observation).map_err(|e| AttemptEnd::PredictorFailed { reason: e.to_string() })?;
    report.counts.predicted = predicted.len();
    report.times.predict = seconds(started);
    report.predicted = predicted.clone();

    // The gripper opens fully before every grasp: test the fingers where they will be.
    let started = Instant::now();
    let stroke = setup.cell.gripper.stroke;
    let opened: Vec<Grasp> =
        predicted.iter().filter(|g| g.width <= stroke).map(|g| Grasp { width: stroke, ..*g }).collect();
    report.counts.too_wide = predicted.len() - opened.len();
    let filter = CollisionFilter::new(&cloud, setup.gripper, &setup.cell.grasping.filter, Some(setup.cell));
    let filtered = filter.filter(opened);
    report.counts.collision_free = filtered.kept.len();
    let mut candidates = nms(&filtered.kept, NMS_TRANSLATION, NMS_ROTATION_DEG);
    report.counts.moved_back = move_back_repeats(&mut candidates, earlier_failures);
    candidates.truncate(setup.plan_tries);
    report.counts.after_nms = candidates.len();
    report.best_candidate = candidates.first().copied();
    report.times.filter = seconds(started);
    if candidates.is_empty() {
        let mut turned_down: Vec<Grasp> = filtered.rejected.iter().map(|(g, _)| *g).collect();
        turned_down.sort_by(|a, b| b.score.total_cmp(&a.score));
        turned_down.truncate(REJECTED_KEPT);
        report.rejected = turned_down;
        let reason = no_grasp_reason(report.counts, filtered.rejected.first().map(|(_, why)| why));
        return Err(AttemptEnd::NoGrasp { predicted: predicted.len(), reason });
    }

    let started = Instant::now();
    let current = ports.arm.configuration().map_err(|e| AttemptEnd::ExecutionFailed { reason: e.to_string() })?;
    let tcp_poses: Vec<_> = candidates.iter().map(|g| g.tcp_pose(setup.fingertip_past_tcp)).collect();
    let picked = setup.planner.plan_first(&tcp_poses, &current);
    report.times.plan = seconds(started);
    let tried = |rejected: &[(usize, _)]| rejected.iter().filter_map(|(i, _)| candidates.get(*i).copied()).collect();
    let picked = picked.map_err(|rejected| {
        report.rejected = tried(&rejected);
        AttemptEnd::NoPlan {
            tried: rejected.len(),
            reason: rejected.first().map_or_else(|| "no grasp tried".into(), |(_, why)| why.to_string()),
        }
    })?;
    report.counts.plan_rejected = picked.rejected.len();
    report.rejected = tried(&picked.rejected);
    report.chosen = Some(candidates[picked.index]);
    report.trajectory = Some(picked.plan.trajectory.clone());

    let started = Instant::now();
    let execution = execute_pick(ports.arm, ports.gripper, &picked.plan);
    report.times.execute = seconds(started);
    Ok(match execution {
        Err(e @ (ExecuteError::Arm(_) | ExecuteError::Gripper(_))) => {
            AttemptEnd::ExecutionFailed { reason: e.to_string() }
        }
        Ok(run) => end_of(&run),
    })
}

/// Moves the candidates within the NMS distance of a failed grasp behind the others, each part
/// in its order; returns how many moved. A grasp turned half a turn about its approach is the
/// same grasp for a two-finger gripper (the fingers swap), so it counts as near too.
fn move_back_repeats(candidates: &mut Vec<Grasp>, failures: &[Grasp]) -> usize {
    if failures.is_empty() {
        return 0;
    }
    let swap = Isometry3::rotation(Vector3::x() * std::f64::consts::PI);
    let twins: Vec<Grasp> = failures.iter().flat_map(|f| [*f, Grasp { pose: f.pose * swap, ..*f }]).collect();
    let repeats = |g: &Grasp| twins.iter().any(|f| within(g, f, NMS_TRANSLATION, NMS_ROTATION_DEG));
    let (fresh, repeated): (Vec<Grasp>, Vec<Grasp>) = candidates.iter().partition(|g| !repeats(g));
    let moved = repeated.len();
    *candidates = fresh.into_iter().chain(repeated).collect();
    moved
}

/// Whether an attempt's chosen grasp failed on the bin: it was executed to the end (the
/// gripper closed on nothing, lost its object, or said it carried one) and, by the referee,
/// nothing reached the drop zone.
pub fn grasp_failed(report: &AttemptReport, success: bool) -> bool {
    !success && report.chosen.is_some() && matches!(report.end, AttemptEnd::Executed { .. })
}

fn end_of(run: &PickExecution) -> AttemptEnd {
    let gripper = if run.carried() {
        GripperAccount::HeldToDrop
    } else if run.at_grasp.object == super::ports::ObjectStatus::Holding {
        GripperAccount::LostOnTheWay
    } else {
        GripperAccount::ClosedOnNothing
    };
    AttemptEnd::Executed { gripper }
}

fn no_grasp_reason(counts: GraspCounts, first_rejection: Option<&CollisionRejection>) -> String {
    match (counts.predicted, counts.predicted - counts.too_wide, first_rejection) {
        (0, ..) => format!("the predictor found no grasp in {} points", counts.cloud_points),
        (n, 0, _) => format!("all {n} grasps are wider than the gripper's stroke"),
        (_, n, Some(why)) => format!("all {n} grasps collide; the best: {why}"),
        (_, n, None) => format!("none of {n} grasps is left"),
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Rotation3, Translation3, UnitQuaternion};

    use super::*;
    use crate::cell::doubles::{GripperCall, RecordingArm, RecordingGripper, RecordingScanner};
    use crate::cell::ports::{Capture, GripperState, ObjectStatus, ScannerError};
    use crate::config::load_cell;
    use crate::geometry::PointCloud;
    use crate::grasp::predictor::{PredictError, RecordingPredictor};

    struct Fixture {
        cell: CellConfig,
        planner: PickPlanner,
        home: [f64; 6],
    }

    impl Fixture {
        fn new() -> Self {
            let cell = load_cell(None).unwrap();
            let planner = PickPlanner::new(&cell).unwrap();
            let home = cell.robot.home_deg.map(f64::to_radians);
            Self { cell, planner, home }
        }

        fn setup(&self) -> AttemptSetup<'_> {
            AttemptSetup::from_cell(&self.cell, &self.planner).unwrap()
        }

        /// A small cube of points on the bin floor at the bin centre, seen from the scanner.
        fn capture(&self) -> Capture {
            let centre = self.cell.bin.isometry() * Point3::new(0.0, 0.0, self.cell.bin.inner_box().0.z);
            let points = (0..400)
                .map(|i| {
                    (centre + Vector3::new((i % 20) as f64 * 0.002 - 0.02, (i / 20) as f64 * 0.002 - 0.02, 0.04)).cast()
                })
                .collect();
            let viewpoint = self.cell.scanner.isometry().translation.vector.into();
            Capture { cloud: PointCloud::from_points(points), viewpoint }
        }

        /// A top-down grasp over the bin centre, `above` the floor.
        fn grasp(&self, above: f64, score: f64) -> Grasp {
            let at = self.cell.bin.isometry() * Point3::new(0.0, 0.0, self.cell.bin.inner_box().0.z + above);
            let x = -Vector3::z();
            let r = Rotation3::from_basis_unchecked(&[x, Vector3::y(), x.cross(&Vector3::y())]);
            let pose = Isometry3::from_parts(Translation3::from(at.coords), UnitQuaternion::from_rotation_matrix(&r));
            Grasp { pose, width: 0.05, height: 0.02, depth: 0.02, score, object: None }
        }
    }

    fn holding() -> RecordingGripper {
        RecordingGripper::closing_on(GripperState { opening: 0.04, object: ObjectStatus::Holding })
    }

    #[test]
    fn an_attempt_plans_the_best_grasp_and_carries_what_the_gripper_holds() {
        let f = Fixture::new();
        // The best grasp puts its fingertips into the bin floor: filtered; the next is taken.
        let predictor = RecordingPredictor::answering(vec![f.grasp(0.01, 0.9), f.grasp(0.04, 0.8)]);
        let (mut arm, mut gripper) = (RecordingArm::at(f.home), holding());
        let mut scanner = RecordingScanner::answering(Ok(f.capture()));
        let mut ports =
            AttemptPorts { scanner: &mut scanner, predictor: &predictor, arm: &mut arm, gripper: &mut gripper };
        let report = run_attempt(&f.setup(), &mut ports, 1, &[]);
        assert_eq!(report.end, AttemptEnd::Executed { gripper: GripperAccount::HeldToDrop }, "{report:?}");
        assert_eq!(report.chosen.map(|g| g.score), Some(0.8));
        assert_eq!(report.chosen.map(|g| g.width), Some(f.cell.gripper.stroke), "planned fully open");
        assert_eq!((report.counts.predicted, report.counts.collision_free), (2, 1));
        assert_eq!(gripper.calls, [GripperCall::Close, GripperCall::State, GripperCall::Open]);
        assert_eq!(predictor.observations()[0].cloud.len(), 400, "the predictor saw the cropped cloud");
        assert_eq!(scanner.captures, 1);
    }

    #[test]
    fn the_predictor_sees_points_and_normals_but_not_the_scans_labels() {
        let f = Fixture::new();
        let mut capture = f.capture();
        let n = capture.cloud.len();
        capture.cloud.normals = Some(vec![Vector3::z(); n]);
        capture.cloud.labels = Some((0..n as u32).map(|i| i % 3).collect());
        let predictor = RecordingPredictor::answering(vec![f.grasp(0.04, 0.8)]);
        let (mut arm, mut gripper) = (RecordingArm::at(f.home), holding());
        let mut scanner = RecordingScanner::answering(Ok(capture));
        let mut ports =
            AttemptPorts { scanner: &mut scanner, predictor: &predictor, arm: &mut arm, gripper: &mut gripper };
        let report = run_attempt(&f.setup(), &mut ports, 1, &[]);
        let seen = &predictor.observations()[0];
        assert_eq!(seen.cloud.labels, None, "the predictor was handed the simulator's labels");
        assert_eq!(
            seen.cloud.normals.as_ref().map(Vec::len),
            Some(seen.cloud.len()),
            "the scanner's normals go through"
        );
        let drawn = report.capture.expect("the attempt keeps its capture for pictures");
        assert_eq!(drawn.labels.map(|l| l.len()), Some(n), "pictures get the whole capture with its labels");
    }

    #[test]
    fn grasps_near_a_failure_go_to_the_back_in_their_order() {
        let f = Fixture::new();
        let at = |dx: f64, score: f64| Grasp {
            pose: Translation3::new(dx, 0.0, 0.0) * f.grasp(0.04, score).pose,
            ..f.grasp(0.04, score)
        };
        let failed = at(0.0, 0.9);
        let mut queue = vec![at(0.01, 0.9), at(0.1, 0.8), at(-0.02, 0.7), at(0.2, 0.6)];
        assert_eq!(move_back_repeats(&mut queue, &[failed]), 2);
        let scores: Vec<f64> = queue.iter().map(|g| g.score).collect();
        assert_eq!(scores, [0.8, 0.6, 0.9, 0.7]);
        // Turned half a turn about its approach the fingers swap: the same grasp.
        let swapped = Grasp { pose: failed.pose * Isometry3::rotation(Vector3::x() * 3.1), ..failed };
        let mut queue = vec![swapped, at(0.1, 0.5)];
        assert_eq!(move_back_repeats(&mut queue, &[failed]), 1);
        assert_eq!(queue[0].score, 0.5);
        // A quarter turn is another grasp; no failures, nothing moves.
        let turned = Grasp { pose: failed.pose * Isometry3::rotation(Vector3::x() * 1.6), ..failed };
        assert_eq!(move_back_repeats(&mut vec![turned], &[failed]), 0);
        assert_eq!(move_back_repeats(&mut vec![failed], &[]), 0);
    }

    #[test]
    fn every_failure_ends_the_attempt_with_its_reason() {
        let f = Fixture::new();
        let setup = f.setup();
        let run = |scanner: Result<Capture, ScannerError>,
                   predictor: &RecordingPredictor,
                   gripper: &mut RecordingGripper| {
            let (mut scanner, mut arm) = (RecordingScanner::answering(scanner), RecordingArm::at(f.home));
            run_attempt(&setup, &mut AttemptPorts { scanner: &mut scanner, predictor, arm: &mut arm, gripper }, 1, &[])
        };
        let none = run(Ok(f.capture()), &RecordingPredictor::answering(vec![]), &mut holding());
        assert!(matches!(&none.end, AttemptEnd::NoGrasp { predicted: 0, reason } if reason.contains("no grasp")));
        let wide = RecordingPredictor::answering(vec![Grasp { width: 0.12, ..f.grasp(0.04, 0.5) }]);
        let wide = run(Ok(f.capture()), &wide, &mut holding());
        assert!(matches!(&wide.end, AttemptEnd::NoGrasp { reason, .. } if reason.contains("wider")), "{wide:?}");
        let mut failing = RecordingPredictor::answering(vec![]);
        failing.fail_with = Some(PredictError::EmptyCloud);
        assert!(matches!(run(Ok(f.capture()), &failing, &mut holding()).end, AttemptEnd::PredictorFailed { .. }));
        let fault = run(Err(ScannerError::Fault("no frame".into())), &failing, &mut holding());
        assert!(matches!(&fault.end, AttemptEnd::ScannerFailed { reason } if reason.contains("no frame")));
        // A grasp 2 m off the table cannot be reached.
        let far = Grasp {
            pose: Isometry3::translation(3.0, 0.0, 0.05) * f.grasp(0.04, 0.5).pose.rotation,
            ..f.grasp(0.04, 0.5)
        };
        let far = run(Ok(f.capture()), &RecordingPredictor::answering(vec![far]), &mut holding());
        assert!(matches!(&far.end, AttemptEnd::NoPlan { tried: 1, .. }), "{far:?}");
        assert_eq!(far.rejected.len(), 1, "the grasp the planner turned down is kept for the picture");
        // Every grasp into the bin floor: the filter's rejections are kept for the picture.
        let floor = RecordingPredictor::answering(vec![f.grasp(0.01, 0.9), f.grasp(0.005, 0.7)]);
        let floor = run(Ok(f.capture()), &floor, &mut holding());
        assert!(matches!(&floor.end, AttemptEnd::NoGrasp { .. }), "{floor:?}");
        assert_eq!(floor.rejected.iter().map(|g| g.score).collect::<Vec<_>>(), [0.9, 0.7], "best first");
        let mut empty = RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
        let closed_on_nothing =
            run(Ok(f.capture()), &RecordingPredictor::answering(vec![f.grasp(0.04, 0.5)]), &mut empty);
        assert_eq!(closed_on_nothing.end, AttemptEnd::Executed { gripper: GripperAccount::ClosedOnNothing });
    }
}
