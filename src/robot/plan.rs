//! Pick planning: from a grasp pose to a collision-checked, jerk-limited pick motion (pre-grasp,
//! straight approach, grasp, straight lift, drop, return), or the reason the grasp cannot be
//! executed.
//!
//! # Grasp convention
//! A grasp is the pose of the TCP (the pads' centre) at the grasp in the base frame: its z axis
//! is the approach direction into the object (GraspNet's x), its y axis the fingers' closing
//! direction (GraspNet's y); see [`super::collision`] for the gripper model.

use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::collision::{ArmCollision, CollisionError, HeldObject, Obstacle, SegmentContact};
use super::ik::{Ur5, solution_cost};
use super::model::{DOF, ModelError, RobotModel};
use super::timing::{JointLimits, TimedTrajectory, TimingError, time_path};
use crate::config::CellConfig;

/// Pre-grasp: the grasp backed off along the approach (m).
pub const PRE_GRASP_BACKOFF: f64 = 0.10;
/// Lift after closing, straight up (m).
pub const LIFT_HEIGHT: f64 = 0.15;
/// Spacing of the IK poses on straight Cartesian moves (m).
pub const CARTESIAN_STEP: f64 = 0.01;
/// Largest joint change (rad) between neighbouring poses of a Cartesian move: more means the
/// line passes a singularity or the IK changed branch.
pub const MAX_JOINT_JUMP: f64 = 0.2;
/// Height of the TCP above the drop zone's top face at the release (m): room for the object
/// hanging below the fingers.
pub const DROP_ABOVE: f64 = 0.10;
/// Largest joint swing (rad) of one timed segment of a joint-space move: longer moves get via
/// points, as a time-synchronised segment strays further from the straight path the longer it is.
pub const MAX_SWING: f64 = 2.0;
/// Midpoints a pick may gain where its timed trajectory strays into the cell.
pub const MAX_REFINEMENTS: usize = 6;
/// Controller rate the timed trajectory is verified at (a CB3's 125 Hz).
pub const VERIFY_RATE_HZ: f64 = 125.0;

/// Why a pick planner could not be built for the cell.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlannerError {
    /// The robot's URDF could not be loaded.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The collision model could not be built.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// The cell's joint limits are unusable.
    #[error(transparent)]
    Timing(#[from] TimingError),
}

/// What a waypoint of a pick is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaypointKind {
    /// The configuration the arm is in when the pick starts.
    Current,
    /// The grasp backed off along its approach by [`PRE_GRASP_BACKOFF`].
    PreGrasp,
    /// Step `k` of the straight approach (k cm from the pre-grasp).
    Approach(usize),
    /// The grasp: the TCP at the grasp pose, where the gripper closes.
    Grasp,
    /// Step `k` of the straight lift (k cm above the grasp).
    Lift(usize),
    /// The end of the straight lift, [`LIFT_HEIGHT`] above the grasp.
    Lifted,
    /// Over the drop zone, where the gripper opens.
    Drop,
    /// Back to the start configuration.
    Return,
    /// A midpoint of a joint-space segment, added to keep the timed motion near it.
    Via,
}

impl std::fmt::Display for WaypointKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WaypointKind::Current => write!(f, "current"),
            WaypointKind::PreGrasp => write!(f, "pre-grasp"),
            WaypointKind::Approach(k) => write!(f, "approach step {k} ({k} cm past the pre-grasp)"),
            WaypointKind::Grasp => write!(f, "grasp"),
            WaypointKind::Lift(k) => write!(f, "lift step {k} ({k} cm above the grasp)"),
            WaypointKind::Lifted => write!(f, "lifted"),
            WaypointKind::Drop => write!(f, "drop"),
            WaypointKind::Return => write!(f, "return"),
            WaypointKind::Via => write!(f, "via point"),
        }
    }
}

/// Where a collision was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Location {
    /// At a waypoint.
    Waypoint(WaypointKind),
    /// On the straight joint-space path, at fraction `s` of it.
    Segment {
        /// The waypoint the segment starts at.
        from: WaypointKind,
        /// The waypoint the segment ends at.
        to: WaypointKind,
        /// Fraction of the segment, 0 at its start, 1 at its end.
        s: f64,
    },
    /// On the timed trajectory at `t` s.
    Trajectory {
        /// Time from the start of the trajectory, seconds.
        t: f64,
    },
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Location::Waypoint(w) => write!(f, "at the {w} waypoint"),
            Location::Segment { from, to, s } => write!(f, "on the segment {from} -> {to} ({:.0} % along)", s * 100.0),
            Location::Trajectory { t } => write!(f, "on the timed trajectory at t = {t:.3} s"),
        }
    }
}

/// Why a grasp cannot be executed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanRejection {
    /// No IK solution within the joint limits reaches a waypoint's pose.
    #[error("no joint solution within the limits reaches the {waypoint} pose")]
    NoIk {
        /// The waypoint that cannot be reached.
        waypoint: WaypointKind,
    },
    /// A straight Cartesian move would make a joint jump: it passes a singularity or changes IK branch.
    #[error(
        "{waypoint}: joint {} would jump {jump:.3} rad from the previous step (limit {MAX_JOINT_JUMP} rad): the straight line passes a singularity",
        .joint + 1
    )]
    JointJump {
        /// The step where the jump happens.
        waypoint: WaypointKind,
        /// Index of the joint, 0 (base) to 5 (wrist 3).
        joint: usize,
        /// The joint change from the previous step, rad.
        jump: f64,
    },
    /// The arm, gripper or held object would collide with the cell.
    #[error("{at}: {link} collides with the {obstacle}")]
    Collision {
        /// Where on the pick the contact is.
        at: Location,
        /// The part that collides.
        link: String,
        /// What it collides with.
        obstacle: Obstacle,
    },
    /// The timed trajectory leaves the joint limits.
    #[error("timed trajectory at t = {t:.3} s: {error}")]
    OutOfLimits {
        /// Time of the first sample outside them, seconds.
        t: f64,
        /// The joint and limit exceeded.
        error: ModelError,
    },
    /// Ruckig could not time the path.
    #[error("timing failed: {0}")]
    Timing(#[from] TimingError),
}

/// An executable pick: waypoints, where the arm stops, and the verified timed trajectory.
#[derive(Debug, Clone)]
pub struct PickPlan {
    /// Joint configurations the trajectory passes through, rad, in order.
    pub waypoints: Vec<[f64; DOF]>,
    /// What each waypoint is, in the same order.
    pub kinds: Vec<WaypointKind>,
    /// Waypoint indices where the arm stops: the grasp (gripper closes) and the drop (opens).
    pub stops: Vec<usize>,
    /// The jerk-limited timing of the waypoints, verified collision-free.
    pub trajectory: TimedTrajectory,
    /// Wall time spent planning.
    pub plan_time: Duration,
}

impl PickPlan {
    /// The time (s) the trajectory reaches the first waypoint of this kind.
    pub fn time_of(&self, kind: WaypointKind) -> Option<f64> {
        let index = self.kinds.iter().position(|&k| k == kind)?;
        Some(self.trajectory.boundary_times()[index])
    }
}

/// The first executable grasp of a list, and why the ones before it were rejected.
#[derive(Debug)]
pub struct Picked {
    /// Index of the executed grasp in the list given.
    pub index: usize,
    /// Its pick plan.
    pub plan: PickPlan,
    /// The grasps tried before it, by index, and why each was rejected.
    pub rejected: Vec<(usize, PlanRejection)>,
}

/// Plans picks for one cell: IK, collision checks, timing.
pub struct PickPlanner {
    collision: ArmCollision,
    ur5: Ur5,
    limits: JointLimits,
    /// TCP position at the release.
    drop_point: Vector3<f64>,
}

impl PickPlanner {
    /// The cell's robot (at full configured speed), gripper and static obstacles.
    pub fn new(cell: &CellConfig) -> Result<Self, PlannerError> {
        let model = RobotModel::from_cell(cell)?;
        let ur5 = Ur5::new(model.joint_range());
        let collision = ArmCollision::new(model, cell)?;
        let limits = JointLimits::from_config(cell, 1.0)?;
        let d = &cell.drop_zone;
        let drop_point = Vector3::new(d.centre[0], d.centre[1], d.centre[2] + d.size[2] / 2.0 + DROP_ABOVE);
        Ok(Self { collision, ur5, limits, drop_point })
    }

    /// The collision model the plans are checked with.
    pub fn collision(&self) -> &ArmCollision {
        &self.collision
    }

    /// The robot model the plans are made for.
    pub fn model(&self) -> &RobotModel {
        self.collision.model()
    }

    /// The first grasp (in the given order: best score first) that gives an executable plan,
    /// with the reasons the earlier ones were rejected; every reason when none does.
    pub fn plan_first(
        &self,
        grasps: &[Isometry3<f64>],
        current: &[f64; DOF],
    ) -> Result<Picked, Vec<(usize, PlanRejection)>> {
        let mut rejected = Vec::new();
        for (index, grasp) in grasps.iter().enumerate() {
            match self.plan(grasp, current) {
                Ok(plan) => return Ok(Picked { index, plan, rejected }),
                Err(reason) => {
                    tracing::debug!(grasp = index, %reason, "grasp rejected");
                    rejected.push((index, reason));
                }
            }
        }
        Err(rejected)
    }

    /// Plans the pick of the grasp with TCP pose `grasp_tcp` (see the module's convention),
    /// starting from and returning to `current`. Every IK solution of the pre-grasp is tried,
    /// cheapest (see [`solution_cost`]) first; when none works, the reason is the one of the
    /// solution that got furthest along the pick.
    pub fn plan(&self, grasp_tcp: &Isometry3<f64>, current: &[f64; DOF]) -> Result<PickPlan, PlanRejection> {
        self.plan_holding(grasp_tcp, current, None)
    }

    /// [`Self::plan`], with `held` (see [`ArmCollision::hold`]) checked from the grasp to the
    /// release as part of the gripper.
    pub fn plan_holding(
        &self,
        grasp_tcp: &Isometry3<f64>,
        current: &[f64; DOF],
        held: Option<&HeldObject>,
    ) -> Result<PickPlan, PlanRejection> {
        let started = Instant::now();
        let approach = grasp_tcp.rotation * Vector3::z();
        let pre_grasp = shifted(grasp_tcp, &(-PRE_GRASP_BACKOFF * approach));
        let mut candidates = self.ur5.inverse(&self.tool0(&pre_grasp), current).as_slice().to_vec();
        let cost = |q: &[f64; DOF]| solution_cost(q, current, &self.ur5.margins);
        candidates.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
        let mut furthest: Option<(usize, PlanRejection)> = None;
        for q_pre in candidates {
            let mut path = Path { waypoints: vec![*current], kinds: vec![WaypointKind::Current], held: None };
            match self.plan_through(&mut path, grasp_tcp, &pre_grasp, q_pre, held) {
                Ok((stops, trajectory)) => {
                    let (waypoints, kinds, plan_time) = (path.waypoints, path.kinds, started.elapsed());
                    return Ok(PickPlan { waypoints, kinds, stops, trajectory, plan_time });
                }
                Err(reason) => {
                    // Timing and verification failures come after every waypoint was reached.
                    let reached = path.waypoints.len()
                        + matches!(
                            reason,
                            PlanRejection::Collision { at: Location::Trajectory { .. }, .. }
                                | PlanRejection::OutOfLimits { .. }
                                | PlanRejection::Timing(_)
                        ) as usize;
                    // Between equally far branches, a gripper collision says what is wrong with
                    // the grasp itself; an arm collision only what is wrong with that branch.
                    let better = furthest.as_ref().is_none_or(|(n, previous)| {
                        reached > *n || (reached == *n && blames_gripper(&reason) && !blames_gripper(previous))
                    });
                    if better {
                        furthest = Some((reached, reason));
                    }
                }
            }
        }
        Err(furthest.map_or(PlanRejection::NoIk { waypoint: WaypointKind::PreGrasp }, |(_, reason)| reason))
    }

    /// The pick through the pre-grasp configuration `q_pre`, appended to `path` (which holds
    /// the start): the stops and the verified trajectory.
    fn plan_through<'a>(
        &self,
        path: &mut Path<'a>,
        grasp_tcp: &Isometry3<f64>,
        pre_grasp: &Isometry3<f64>,
        q_pre: [f64; DOF],
        held: Option<&'a HeldObject>,
    ) -> Result<(Vec<usize>, TimedTrajectory), PlanRejection> {
        let current = path.waypoints[0];
        self.push_joint_move(path, WaypointKind::PreGrasp, q_pre)?;
        let steps = (PRE_GRASP_BACKOFF / CARTESIAN_STEP).round() as usize;
        let offset = grasp_tcp.translation.vector - pre_grasp.translation.vector;
        self.cartesian(path, pre_grasp, &offset, steps, WaypointKind::Approach)?;
        *path.kinds.last_mut().expect("the approach has steps") = WaypointKind::Grasp;
        let grasp = path.waypoints.len() - 1;

        path.held = held;
        let steps = (LIFT_HEIGHT / CARTESIAN_STEP).round() as usize;
        self.cartesian(path, grasp_tcp, &(LIFT_HEIGHT * Vector3::z()), steps, WaypointKind::Lift)?;
        *path.kinds.last_mut().expect("the lift has steps") = WaypointKind::Lifted;

        let lifted = *path.waypoints.last().expect("lifted");
        let q_drop =
            self.drop_configuration(grasp_tcp, &lifted).ok_or(PlanRejection::NoIk { waypoint: WaypointKind::Drop })?;
        self.push_joint_move(path, WaypointKind::Drop, q_drop)?;
        let drop = path.waypoints.len() - 1;
        path.held = None;
        self.push_joint_move(path, WaypointKind::Return, current)?;

        let mut stops = vec![grasp, drop];
        // A timed segment leaves the straight joint path (within its joint box); where that
        // hits the cell, the checked path's midpoint becomes a waypoint and it is timed again.
        for _ in 0..MAX_REFINEMENTS {
            let trajectory = time_path(&path.waypoints, &self.limits, &stops)?;
            match self.verify(&trajectory, held, &stops) {
                Err(PlanRejection::Collision { at: Location::Trajectory { t }, .. }) => {
                    let k =
                        trajectory.boundary_times().partition_point(|&b| b <= t).clamp(1, path.waypoints.len() - 1) - 1;
                    let (a, b) = (path.waypoints[k], path.waypoints[k + 1]);
                    path.waypoints.insert(k + 1, std::array::from_fn(|j| (a[j] + b[j]) / 2.0));
                    path.kinds.insert(k + 1, WaypointKind::Via);
                    stops.iter_mut().filter(|i| **i > k).for_each(|i| *i += 1);
                }
                Err(other) => return Err(other),
                Ok(()) => return Ok((stops, trajectory)),
            }
        }
        let trajectory = time_path(&path.waypoints, &self.limits, &stops)?;
        self.verify(&trajectory, held, &stops)?;
        Ok((stops, trajectory))
    }

    fn tool0(&self, tcp: &Isometry3<f64>) -> Isometry3<f64> {
        tcp * self.model().flange_to_tcp().inverse()
    }

    /// Appends `q` as waypoint `kind` after checking the straight segment to it.
    fn push_segment(&self, path: &mut Path, kind: WaypointKind, q: [f64; DOF]) -> Result<(), PlanRejection> {
        let (from, a) = (*path.kinds.last().expect("a start"), *path.waypoints.last().expect("a start"));
        if let Some(SegmentContact { s, contact, .. }) = self.collision.first_collision_holding(path.held, &a, &q) {
            let at = match s {
                s if s <= 0.0 => Location::Waypoint(from),
                s if s >= 1.0 => Location::Waypoint(kind),
                s => Location::Segment { from, to: kind, s },
            };
            return Err(PlanRejection::Collision { at, link: contact.link, obstacle: contact.obstacle });
        }
        path.waypoints.push(q);
        path.kinds.push(kind);
        Ok(())
    }

    /// A joint-space move to `q` (checked like [`Self::push_segment`]), with via points on the
    /// straight path every [`MAX_SWING`] rad of the most-moving joint so the timed motion
    /// stays near the checked path.
    fn push_joint_move(&self, path: &mut Path, kind: WaypointKind, q: [f64; DOF]) -> Result<(), PlanRejection> {
        let a = *path.waypoints.last().expect("a start");
        self.push_segment(path, kind, q)?;
        let swing = (0..DOF).map(|j| (q[j] - a[j]).abs()).fold(0.0, f64::max);
        let parts = (swing / MAX_SWING).ceil().max(1.0) as usize;
        let end = path.waypoints.len() - 1;
        for k in 1..parts {
            let s = k as f64 / parts as f64;
            path.waypoints.insert(end + k - 1, std::array::from_fn(|j| a[j] + s * (q[j] - a[j])));
            path.kinds.insert(end + k - 1, WaypointKind::Via);
        }
        Ok(())
    }

    /// A straight TCP move by `offset` from `start` (the pose of the path's last waypoint) in
    /// `steps` equal steps, each solved by IK nearest the step before.
    fn cartesian(
        &self,
        path: &mut Path,
        start: &Isometry3<f64>,
        offset: &Vector3<f64>,
        steps: usize,
        kind: fn(usize) -> WaypointKind,
    ) -> Result<(), PlanRejection> {
        for k in 1..=steps {
            let waypoint = kind(k);
            let pose = shifted(start, &(offset * (k as f64 / steps as f64)));
            let previous = *path.waypoints.last().expect("a start");
            let solutions = self.ur5.inverse(&self.tool0(&pose), &previous);
            let jump = |q: &[f64; DOF]| {
                (0..DOF).map(|j| (j, (q[j] - previous[j]).abs())).max_by(|a, b| a.1.total_cmp(&b.1)).expect("6 joints")
            };
            let (q, (joint, jump)) = solutions
                .as_slice()
                .iter()
                .map(|q| (*q, jump(q)))
                .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
                .ok_or(PlanRejection::NoIk { waypoint })?;
            if jump > MAX_JOINT_JUMP {
                return Err(PlanRejection::JointJump { waypoint, joint, jump });
            }
            self.push_segment(path, waypoint, q)?;
        }
        Ok(())
    }

    /// The release configuration: TCP above the drop zone pointing down, closing axis at the
    /// grasp's yaw (either sense: the gripper is symmetric, so the one nearer `lifted`).
    fn drop_configuration(&self, grasp_tcp: &Isometry3<f64>, lifted: &[f64; DOF]) -> Option<[f64; DOF]> {
        let down = -Vector3::z();
        let flat = |v: Vector3<f64>| Vector3::new(v.x, v.y, 0.0).try_normalize(1e-6);
        let closing = flat(grasp_tcp.rotation * Vector3::y())
            .or_else(|| flat(grasp_tcp.rotation * Vector3::x()).map(|x| down.cross(&x)))
            .unwrap_or_else(Vector3::y);
        [closing, -closing]
            .into_iter()
            .filter_map(|y| {
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[y.cross(&down), y, down]));
                let pose = Isometry3::from_parts(
                    Translation3::from(self.drop_point),
                    UnitQuaternion::from_rotation_matrix(&rotation),
                );
                self.ur5.best(&self.tool0(&pose), lifted)
            })
            .min_by(|a, b| {
                let cost = |q| solution_cost(q, lifted, &self.ur5.margins);
                cost(a).total_cmp(&cost(b))
            })
    }

    /// Checks the trajectory's samples at [`VERIFY_RATE_HZ`] against the joint limits and the
    /// cell (see [`ArmCollision::first_collision_in`]), with `held` between the grasp and the
    /// release (`stops`: their waypoint indices).
    fn verify(
        &self,
        trajectory: &TimedTrajectory,
        held: Option<&HeldObject>,
        stops: &[usize],
    ) -> Result<(), PlanRejection> {
        let samples = trajectory.sample(VERIFY_RATE_HZ)?;
        for sample in &samples {
            self.model().check_limits(&sample.q).map_err(|error| PlanRejection::OutOfLimits { t: sample.t, error })?;
        }
        let configurations: Vec<[f64; DOF]> = samples.iter().map(|s| s.q).collect();
        let carried = match (held, stops) {
            (Some(_), [grasp, drop, ..]) => {
                let times = trajectory.boundary_times();
                let (from, to) = (times[*grasp], times[*drop]);
                let first = samples.partition_point(|s| s.t < from);
                let last = samples.partition_point(|s| s.t <= to);
                self.collision
                    .first_collision_in_holding(held, &configurations[first..last])
                    .map(|(i, c)| (first + i, c))
            }
            _ => None,
        };
        match carried.or_else(|| self.collision.first_collision_in(&configurations)) {
            Some((index, contact)) => Err(PlanRejection::Collision {
                at: Location::Trajectory { t: samples[index].t },
                link: contact.link,
                obstacle: contact.obstacle,
            }),
            None => Ok(()),
        }
    }
}

/// Waypoints under construction, and the object carried on the segments now added.
struct Path<'a> {
    waypoints: Vec<[f64; DOF]>,
    kinds: Vec<WaypointKind>,
    held: Option<&'a HeldObject>,
}

/// `pose` moved by `offset` (base frame), same orientation.
fn shifted(pose: &Isometry3<f64>, offset: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(pose.translation.vector + offset), pose.rotation)
}
/// Whether a rejection is the gripper's own collision (as opposed to the arm's).
fn blames_gripper(reason: &PlanRejection) -> bool {
    matches!(reason, PlanRejection::Collision { link, .. } if link.starts_with("gripper"))
}
