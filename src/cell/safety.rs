//! Safety limits as an `Arm` wrapper, the same for the simulated and the real cell: before a
//! trajectory's first span moves, [`SafeArm`] checks the whole trajectory, sampled at 500 Hz
//! and at every waypoint: every joint finite and within the URDF's limits, every joint speed
//! within `max_speed_fraction` of the URDF's speed limit, and the TCP (forward kinematics of the
//! robot model) inside the configured workspace box. A trajectory that fails is refused with
//! `ArmError::Refused` naming the sample, the joint or axis and the value, and nothing reaches
//! the arm underneath.
//!
//! # Why refuse rather than retime
//! A trajectory that is too fast is refused, not slowed down here. Retiming with lower limits
//! (`robot::timing::time_path`) would give another motion than the one the planner checked for
//! collisions: Ruckig's time-synchronised segments leave the straight joint path differently at
//! other limits, and the pass-through speeds at via points change. So the wrapper never alters
//! a motion; whoever plans for a capped cell plans at the cap ([`SafetyConfig::plan_at_cap`]
//! scales the cell's velocity and acceleration limits, as the controller's speed slider does),
//! and the planner's collision checks hold for exactly what runs. The cap in the wrapper is
//! then the independent backstop against a planner or config mistake.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::ports::{Arm, ArmError};
use crate::config::{CellConfig, Invalid};
use crate::robot::model::RobotModel;
use crate::robot::plan::DROP_ABOVE;
use crate::robot::timing::{Joints, TimedTrajectory};

/// Rate (Hz) a trajectory is checked at: an e-Series controller's cycle (a CB3 runs at 125 Hz).
/// At the UR5's full joint speed the TCP moves about 6 mm between two checks.
pub const CHECK_RATE_HZ: f64 = 500.0;
/// Most samples one check takes (about 5.5 hours at 500 Hz): a guard against a bad duration.
const MAX_SAMPLES: f64 = 1e7;
/// Relative slack on the speed cap: Ruckig meets its limits to rounding, not exactly.
const SPEED_SLACK: f64 = 1e-6;
/// How far (m) the simulated cell's default workspace reaches from the base, sideways and up:
/// the UR5 stretched out (0.425 + 0.392 m of arm, 0.18 m of wrist, 0.09 m of shoulder up) with a
/// 0.15 m TCP. The simulated cell needs no tighter box: the planner checks the cell's geometry.
const SIM_REACH: f64 = 1.2;
const SIM_REACH_UP: f64 = 1.3;

fn axis_name(axis: &usize) -> &'static str {
    ["x", "y", "z"].get(*axis).copied().unwrap_or("?")
}

/// An axis-aligned box of the base frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceBox {
    /// Lowest x, y, z (m).
    pub min: [f64; 3],
    /// Highest x, y, z (m).
    pub max: [f64; 3],
}

impl WorkspaceBox {
    /// The first axis (0 x, 1 y, 2 z) on which `p` lies outside.
    pub fn outside_axis(&self, p: &Point3<f64>) -> Option<usize> {
        (0..3).find(|&i| !(self.min[i]..=self.max[i]).contains(&p[i]))
    }
}

/// The safety limits of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyConfig {
    /// The TCP stays inside this box (base frame, m) on every sample.
    pub workspace: WorkspaceBox,
    /// Joint speeds stay within this fraction of the URDF's speed limits (0.25 for first runs
    /// on a real cell; 1 leaves only the limits themselves).
    pub max_speed_fraction: f64,
}

impl SafetyConfig {
    /// The simulated cell's limits: full speed, and the TCP within the arm's reach of the base
    /// in x and y, from the table top up to the reach above it.
    pub fn around_cell(cell: &CellConfig) -> SafetyConfig {
        let (reach, top) = (SIM_REACH, cell.table.top_z);
        SafetyConfig {
            workspace: WorkspaceBox { min: [-reach, -reach, top], max: [reach, reach, top + SIM_REACH_UP] },
            max_speed_fraction: 1.0,
        }
    }

    /// `field` names this section in errors (`safety` in `config/ur5_cell.yaml`).
    pub fn validate(&self, field: &str) -> Result<(), Invalid> {
        let w = &self.workspace;
        let finite = w.min.iter().chain(&w.max).all(|v| v.is_finite());
        if !finite || (0..3).any(|i| w.min[i] >= w.max[i]) {
            return Err(Invalid::new(format!("{field}.workspace"), w, "min and max must be finite with min < max"));
        }
        let f = self.max_speed_fraction;
        if !(f > 0.0 && f <= 1.0) {
            return Err(Invalid::new(format!("{field}.max_speed_fraction"), f, "must be in (0, 1]"));
        }
        Ok(())
    }

    /// The cell to plan with under this cap: the robot's velocity and acceleration limits
    /// scaled by `max_speed_fraction` (jerk is left, as `JointLimits::from_config` does).
    pub fn plan_at_cap(&self, cell: &CellConfig) -> CellConfig {
        let mut capped = cell.clone();
        let f = self.max_speed_fraction;
        capped.robot.max_velocity_deg = cell.robot.max_velocity_deg.map(|v| v * f);
        capped.robot.max_acceleration_deg = cell.robot.max_acceleration_deg.map(|a| a * f);
        capped
    }
}

/// Why a trajectory was refused. Samples count from 0 at t = 0; joints from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SafetyError {
    /// A joint is NaN or infinite.
    #[error("sample {sample} (t = {t:.3} s): joint {} is {value}, not finite", .joint + 1)]
    NonFinite {
        /// Sample index, from 0 at t = 0.
        sample: usize,
        /// Time in the trajectory (s).
        t: f64,
        /// The joint, 0-based (shown from 1).
        joint: usize,
        /// Its value.
        value: f64,
    },
    /// A joint is outside the URDF's position limits.
    #[error("sample {sample} (t = {t:.3} s): joint {} at {value:.4} rad is outside its limits [{lower:.4}, {upper:.4}]", .joint + 1)]
    JointLimit {
        /// Sample index, from 0 at t = 0.
        sample: usize,
        /// Time in the trajectory (s).
        t: f64,
        /// The joint, 0-based (shown from 1).
        joint: usize,
        /// Its position (rad).
        value: f64,
        /// Its lower limit (rad).
        lower: f64,
        /// Its upper limit (rad).
        upper: f64,
    },
    /// A joint moves faster than `max_speed_fraction` of its URDF speed limit.
    #[error(
        "sample {sample} (t = {t:.3} s): joint {} moves at {speed:.3} rad/s, over the cap {cap:.3} rad/s ({:.0} % of its {limit:.3} rad/s limit)",
        .joint + 1, .fraction * 100.0
    )]
    Speed {
        /// Sample index, from 0 at t = 0.
        sample: usize,
        /// Time in the trajectory (s).
        t: f64,
        /// The joint, 0-based (shown from 1).
        joint: usize,
        /// Its speed (rad/s).
        speed: f64,
        /// The cap: `fraction * limit` (rad/s).
        cap: f64,
        /// `max_speed_fraction`.
        fraction: f64,
        /// The URDF's speed limit (rad/s).
        limit: f64,
    },
    /// The TCP leaves the workspace box.
    #[error("sample {sample} (t = {t:.3} s): the TCP's {} = {value:.4} m is outside the workspace [{lower}, {upper}] m", axis_name(.axis))]
    Workspace {
        /// Sample index, from 0 at t = 0.
        sample: usize,
        /// Time in the trajectory (s).
        t: f64,
        /// The axis, 0 x, 1 y, 2 z.
        axis: usize,
        /// The TCP's coordinate on it (m, base frame).
        value: f64,
        /// The box's lower bound on it (m).
        lower: f64,
        /// The box's upper bound on it (m).
        upper: f64,
    },
    /// The span asked for is not a finite, ordered interval within the trajectory.
    #[error("span [{from}, {to}] s is not a finite, ordered interval within the trajectory's [0, {duration}] s")]
    BadSpan {
        /// Span start (s).
        from: f64,
        /// Span end (s).
        to: f64,
        /// The trajectory's duration (s).
        duration: f64,
    },
    /// The trajectory's duration is not finite or needs too many samples (the duration, as text).
    #[error("the trajectory cannot be sampled: {0}")]
    Sampling(String),
    /// A point the cell's picks must reach (home, the bin, the drop zone) lies outside the workspace box.
    #[error("{what}: the TCP's {} = {value:.4} m is outside the workspace [{lower}, {upper}] m", axis_name(.axis))]
    CellOutside {
        /// Which point.
        what: String,
        /// The axis, 0 x, 1 y, 2 z.
        axis: usize,
        /// The point's coordinate on it (m, base frame).
        value: f64,
        /// The box's lower bound on it (m).
        lower: f64,
        /// The box's upper bound on it (m).
        upper: f64,
    },
}

/// The limits, resolved against a robot model.
#[derive(Debug, Clone, Copy)]
pub struct SafetyLimits<'m> {
    model: &'m RobotModel,
    config: SafetyConfig,
    lower: Joints,
    upper: Joints,
    /// The URDF's speed limits (rad/s).
    velocity: Joints,
}

impl<'m> SafetyLimits<'m> {
    /// `config` resolved against `model`'s joint limits.
    pub fn new(model: &'m RobotModel, config: SafetyConfig) -> Self {
        let j = model.joints();
        SafetyLimits {
            model,
            config,
            lower: std::array::from_fn(|i| j[i].lower),
            upper: std::array::from_fn(|i| j[i].upper),
            velocity: std::array::from_fn(|i| j[i].velocity),
        }
    }

    /// The limits as configured.
    pub fn config(&self) -> &SafetyConfig {
        &self.config
    }

    /// Checks the whole trajectory at [`CHECK_RATE_HZ`] and at every waypoint, in time order;
    /// returns the number of samples checked.
    pub fn check(&self, trajectory: &TimedTrajectory) -> Result<usize, SafetyError> {
        let duration = trajectory.duration();
        if !(duration.is_finite() && duration * CHECK_RATE_HZ < MAX_SAMPLES) {
            return Err(SafetyError::Sampling(format!("duration {duration} s")));
        }
        let grid = (0u64..).map(|k| k as f64 / CHECK_RATE_HZ).take_while(|&t| t < duration);
        let mut times: Vec<f64> = grid.chain(trajectory.boundary_times().iter().copied()).collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        for (sample, &t) in times.iter().enumerate() {
            let (q, qd, _) = trajectory.state_at(t);
            self.check_sample(sample, t, &q, &qd)?;
        }
        Ok(times.len())
    }

    fn check_sample(&self, sample: usize, t: f64, q: &Joints, qd: &Joints) -> Result<(), SafetyError> {
        for joint in 0..6 {
            let (value, speed) = (q[joint], qd[joint]);
            if !value.is_finite() || !speed.is_finite() {
                let value = if value.is_finite() { speed } else { value };
                return Err(SafetyError::NonFinite { sample, t, joint, value });
            }
            let (lower, upper) = (self.lower[joint], self.upper[joint]);
            if !(lower..=upper).contains(&value) {
                return Err(SafetyError::JointLimit { sample, t, joint, value, lower, upper });
            }
            let (fraction, limit) = (self.config.max_speed_fraction, self.velocity[joint]);
            let cap = fraction * limit;
            if speed.abs() > cap * (1.0 + SPEED_SLACK) {
                return Err(SafetyError::Speed { sample, t, joint, speed: speed.abs(), cap, fraction, limit });
            }
        }
        let tcp = Point3::from(self.model.tcp(q).translation.vector);
        let w = &self.config.workspace;
        match w.outside_axis(&tcp) {
            Some(axis) => Err(SafetyError::Workspace {
                sample,
                t,
                axis,
                value: tcp[axis],
                lower: w.min[axis],
                upper: w.max[axis],
            }),
            None => Ok(()),
        }
    }

    /// The cell fits the workspace: the TCP at home, the bin's cavity and the release point
    /// over the drop zone lie inside it (else every pick would be refused at run time).
    pub fn check_cell(&self, cell: &CellConfig) -> Result<(), SafetyError> {
        let home = cell.robot.home_deg.map(f64::to_radians);
        let d = &cell.drop_zone;
        let release = Point3::new(d.centre[0], d.centre[1], d.centre[2] + d.size[2] / 2.0 + DROP_ABOVE);
        let points =
            std::iter::once(("the TCP at home".to_string(), Point3::from(self.model.tcp(&home).translation.vector)))
                .chain(cell.bin.inner_corners().into_iter().map(|c| ("a corner of the bin's cavity".to_string(), c)))
                .chain(std::iter::once(("the release point over the drop zone".to_string(), release)));
        let w = &self.config.workspace;
        for (what, p) in points {
            if let Some(axis) = w.outside_axis(&p) {
                let (lower, upper) = (w.min[axis], w.max[axis]);
                return Err(SafetyError::CellOutside { what, axis, value: p[axis], lower, upper });
            }
        }
        Ok(())
    }
}

/// An arm behind the safety limits: the first span of every new trajectory has the whole
/// trajectory checked before it is passed on; a refusal sends nothing.
pub struct SafeArm<'m, A: Arm> {
    inner: A,
    limits: SafetyLimits<'m>,
    /// The trajectory last checked (waypoints, their times and pass-through velocities: what
    /// determines its motion), so its later spans are not checked again.
    checked: Option<(Vec<Joints>, Vec<f64>, Vec<Joints>)>,
}

impl<'m, A: Arm> SafeArm<'m, A> {
    /// Wraps `inner`: every trajectory is checked against `limits` before it is sent.
    pub fn new(inner: A, limits: SafetyLimits<'m>) -> Self {
        SafeArm { inner, limits, checked: None }
    }

    /// The arm itself.
    pub fn inner(&self) -> &A {
        &self.inner
    }

    /// The arm itself, to configure it (its calls bypass the limits).
    pub fn inner_mut(&mut self) -> &mut A {
        &mut self.inner
    }

    /// Unwraps the arm.
    pub fn into_inner(self) -> A {
        self.inner
    }

    fn is_checked(&self, trajectory: &TimedTrajectory) -> bool {
        self.checked.as_ref().is_some_and(|(waypoints, times, velocities)| {
            waypoints == trajectory.waypoints()
                && times == trajectory.boundary_times()
                && velocities == trajectory.waypoint_velocities()
        })
    }
}

impl<A: Arm> Arm for SafeArm<'_, A> {
    fn configuration(&mut self) -> Result<Joints, ArmError> {
        self.inner.configuration()
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        let [from, to] = span;
        let duration = trajectory.duration();
        if !(from.is_finite() && to.is_finite() && 0.0 <= from && from <= to && to <= duration) {
            return Err(ArmError::Refused(SafetyError::BadSpan { from, to, duration }.to_string()));
        }
        if !self.is_checked(trajectory) {
            self.checked = None;
            let samples = self.limits.check(trajectory).map_err(|e| ArmError::Refused(e.to_string()))?;
            tracing::debug!(samples, duration, "trajectory within the safety limits");
            let t = trajectory;
            self.checked =
                Some((t.waypoints().to_vec(), t.boundary_times().to_vec(), t.waypoint_velocities().to_vec()));
        }
        self.inner.execute(trajectory, span)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::doubles::{ArmCall, RecordingArm};
    use crate::config::load_cell;
    use crate::robot::timing::{JointLimits, time_path};

    struct Fixture {
        cell: CellConfig,
        model: RobotModel,
        home: Joints,
    }

    fn fixture() -> Fixture {
        let cell = load_cell(None).unwrap();
        let model = RobotModel::from_cell(&cell).unwrap();
        let home = cell.robot.home_deg.map(f64::to_radians);
        Fixture { cell, model, home }
    }

    fn move_to(f: &Fixture, goal: Joints, speed_scale: f64) -> TimedTrajectory {
        time_path(&[f.home, goal], &JointLimits::from_config(&f.cell, speed_scale).unwrap(), &[]).unwrap()
    }

    fn refusal(arm: &mut SafeArm<RecordingArm>, t: &TimedTrajectory) -> String {
        match arm.execute(t, [0.0, t.duration()]) {
            Err(ArmError::Refused(why)) => why,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_capped_arm_runs_moves_planned_at_the_cap_and_refuses_faster_ones() {
        let f = fixture();
        let config = SafetyConfig { max_speed_fraction: 0.25, ..SafetyConfig::around_cell(&f.cell) };
        let mut arm = SafeArm::new(RecordingArm::at(f.home), SafetyLimits::new(&f.model, config));
        let mut goal = f.home;
        goal[0] += 1.0;
        let fast = move_to(&f, goal, 1.0);
        let why = refusal(&mut arm, &fast);
        assert!(why.contains("joint 1 moves at") && why.contains("25 %"), "{why}");
        assert!(arm.inner().calls.is_empty(), "nothing was sent");
        // Planned at the cap (as `plan_at_cap` does for the planner): accepted.
        let capped =
            time_path(&[f.home, goal], &JointLimits::from_config(&config.plan_at_cap(&f.cell), 1.0).unwrap(), &[])
                .unwrap();
        assert!(capped.duration() > 1.5 * fast.duration());
        arm.execute(&capped, [0.0, capped.duration()]).unwrap();
        assert_eq!(arm.inner().q, goal);
    }

    #[test]
    fn refusals_name_the_sample_the_joint_or_axis_and_the_value() {
        let f = fixture();
        let config = SafetyConfig::around_cell(&f.cell);
        let mut arm = SafeArm::new(RecordingArm::at(f.home), SafetyLimits::new(&f.model, config));
        // The shoulder lifted past horizontal and over: the TCP dips below the table top.
        let mut down = f.home;
        down[1] = 0.3;
        let why = refusal(&mut arm, &move_to(&f, down, 1.0));
        assert!(why.contains("sample") && why.contains("TCP's z = -") && why.contains("workspace"), "{why}");
        // Wrist 3 turns the TCP about its own axis: only its joint limit (2 pi) is crossed.
        let mut beyond = f.home;
        beyond[5] = 6.5;
        let why = refusal(&mut arm, &move_to(&f, beyond, 1.0));
        assert!(why.contains("joint 6 at 6.28") && why.contains("outside its limits [-6.2832, 6.2832]"), "{why}");
        let t = move_to(&f, f.home.map(|q| q + 0.1), 1.0);
        let bad_span = arm.execute(&t, [0.0, t.duration() + 1.0]).unwrap_err().to_string();
        assert!(bad_span.contains("not a finite, ordered interval"), "{bad_span}");
        assert!(arm.inner().calls.is_empty());
    }

    #[test]
    fn the_whole_trajectory_is_checked_before_its_first_span_and_only_once() {
        let f = fixture();
        let config = SafetyConfig::around_cell(&f.cell);
        let mut arm = SafeArm::new(RecordingArm::at(f.home), SafetyLimits::new(&f.model, config));
        let mut out = f.home;
        out[1] = 0.3;
        let mut mid = f.home;
        mid[0] += 0.5;
        let timing = JointLimits::from_config(&f.cell, 1.0).unwrap();
        // Fine up to the stop at `mid`, below the table after it: the first span is refused.
        let t = time_path(&[f.home, mid, out], &timing, &[1]).unwrap();
        let stop = t.boundary_times()[1];
        assert!(arm.execute(&t, [0.0, stop]).is_err());
        assert!(arm.inner().calls.is_empty());
        let t = time_path(&[f.home, mid, f.home], &timing, &[1]).unwrap();
        arm.execute(&t, [0.0, stop]).unwrap();
        arm.execute(&t, [stop, t.duration()]).unwrap();
        assert_eq!(arm.inner().calls.iter().filter(|c| matches!(c, ArmCall::Execute { .. })).count(), 2);
    }

    #[test]
    fn the_config_is_validated_and_the_cell_must_fit_the_workspace() {
        let f = fixture();
        let ok = SafetyConfig::around_cell(&f.cell);
        ok.validate("safety").unwrap();
        SafetyLimits::new(&f.model, ok).check_cell(&f.cell).unwrap();
        let flat = SafetyConfig { workspace: WorkspaceBox { max: [1.0, 1.0, 0.0], ..ok.workspace }, ..ok };
        assert_eq!(flat.validate("safety").unwrap_err().field, "safety.workspace");
        let why = SafetyLimits::new(&f.model, flat).check_cell(&f.cell).unwrap_err().to_string();
        assert!(why.contains("TCP at home") && why.contains("z ="), "{why}");
        for bad in [0.0, 1.5, f64::NAN] {
            let e = SafetyConfig { max_speed_fraction: bad, ..ok }.validate("safety").unwrap_err();
            assert_eq!(e.field, "safety.max_speed_fraction");
        }
    }
}
