//! Jerk-limited, time-synchronised timing of UR5 joint paths with Ruckig (`rsruckig`): a
//! trajectory through every waypoint in order, from rest to rest, stopping where asked, plus its
//! samples for the controller and a CSV dump (its PNG plot is `plot::TrajectoryPlot`).
//!
//! # Units
//! Joint angles in rad, velocities in rad/s, accelerations in rad/s^2, jerks in rad/s^3, times in
//! s. Only [`JointLimits::from_config`] reads degrees (the config's units).
//!
//! # How a path is timed
//! Each segment between consecutive waypoints is one state-to-state Ruckig problem with time
//! synchronisation (all six joints start and arrive together) and target acceleration 0. The
//! velocity at a waypoint is zero at the ends and where the caller asks for a stop; elsewhere it
//! is a pass-through velocity (see `pass_through_velocity`). Segments are chained: each starts at
//! exactly the waypoint and velocity the previous one was planned to reach (to Ruckig's 1e-8).

use std::io::Write;
use std::path::{Path, PathBuf};

use rsruckig::prelude::*;

use crate::config::CellConfig;

/// A joint vector of the UR5 (base to wrist 3).
pub type Joints = [f64; 6];

const ZERO: Joints = [0.0; 6];
/// Ruckig's documented numerical range: kinematic limits below 1e12.
const MAX_LIMIT: f64 = 1e12;
/// How far (rad) a joint may swing past the span of its two waypoints within a segment before
/// the pass-through velocities at that segment's ends are dropped to zero. Time-synchronised
/// segments that start or end moving can overshoot (a joint arrives too fast for a slow segment
/// and swings back); 1 mrad (~1 mm at the UR5's reach) keeps the motion inside the box the
/// planner checked.
const OVERSHOOT_TOLERANCE: f64 = 1e-3;
/// Pass-through speeds (rad/s) below which a waypoint is simply a stop: 0.06 deg/s saves no
/// time worth another retry.
const MIN_PASS_THROUGH: f64 = 1e-3;
/// A rest-to-rest profile's peak speed is between 1x (long cruise) and 2x (triangular) its mean
/// speed; passing a waypoint at up to twice the slower neighbour's mean speed makes the chained
/// path ~8 % faster than at the mean speed on the bench's pick path, and any overshoot that
/// causes is caught and retried slower.
const PASS_THROUGH_GAIN: f64 = 2.0;
/// Upper bound on [`TimedTrajectory::sample`]'s output (~1.5 GB): a guard against a rate typo.
const MAX_SAMPLES: f64 = 1e7;

/// Why a path could not be timed, or its samples not produced or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TimingError {
    /// A path needs two waypoints or more.
    #[error("a trajectory needs at least 2 waypoints, got {count}")]
    TooFewWaypoints {
        /// Waypoints given.
        count: usize,
    },
    /// A waypoint holds a NaN or infinite angle.
    #[error("waypoint {waypoint}: joint {} is {value}, not a finite angle", .joint + 1)]
    NonFiniteWaypoint {
        /// Index of the waypoint.
        waypoint: usize,
        /// Index of the joint, 0 to 5.
        joint: usize,
        /// The angle given.
        value: f64,
    },
    /// A joint limit is not finite, not positive or beyond Ruckig's numerical range.
    #[error("joint {}: {quantity} limit {value} must be finite, > 0 and < {MAX_LIMIT:e}", .joint + 1)]
    BadLimit {
        /// `velocity`, `acceleration` or `jerk`.
        quantity: &'static str,
        /// Index of the joint, 0 to 5.
        joint: usize,
        /// The limit given.
        value: f64,
    },
    /// A speed scale outside (0, 1].
    #[error("speed scale {value} is outside (0, 1]")]
    BadSpeedScale {
        /// The scale given.
        value: f64,
    },
    /// A stop index past the last waypoint.
    #[error("stop at waypoint {index}, but the path has only {count} waypoints")]
    StopOutOfRange {
        /// The stop index given.
        index: usize,
        /// Waypoints in the path.
        count: usize,
    },
    /// Ruckig could not plan a segment.
    #[error("segment {segment} (waypoint {segment} -> {}): Ruckig result code {code}: {detail}", .segment + 1)]
    Ruckig {
        /// Index of the segment, from waypoint `segment` to `segment + 1`.
        segment: usize,
        /// Ruckig's result code.
        code: i32,
        /// Ruckig's result or error message.
        detail: String,
    },
    /// A sample rate that is not positive or would give too many samples.
    #[error("sample rate {rate_hz} Hz must be finite, > 0 and give at most {MAX_SAMPLES:e} samples over {duration} s")]
    BadSampleRate {
        /// The rate asked for, Hz.
        rate_hz: f64,
        /// Duration of the trajectory, seconds.
        duration: f64,
    },
    /// The CSV file could not be written.
    #[error("{path}: {error}")]
    Io {
        /// The CSV file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
}

/// Per-joint kinematic limits of a timed trajectory.
///
/// # Units
/// rad/s, rad/s^2, rad/s^3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Largest speed of each joint, rad/s.
    pub velocity: Joints,
    /// Largest acceleration of each joint, rad/s^2.
    pub acceleration: Joints,
    /// Largest jerk of each joint, rad/s^3.
    pub jerk: Joints,
}

impl JointLimits {
    /// The cell's robot limits (`robot.max_*_deg`, degrees) in radians, with velocity and
    /// acceleration scaled by `speed_scale` in (0, 1] (e.g. 0.25 for a first run on the real
    /// cell). Jerk is not scaled: it bounds the gearbox load, which a slower move does not raise.
    pub fn from_config(cell: &CellConfig, speed_scale: f64) -> Result<Self, TimingError> {
        let robot = &cell.robot;
        if !(speed_scale > 0.0 && speed_scale <= 1.0) {
            return Err(TimingError::BadSpeedScale { value: speed_scale });
        }
        let rad = |deg: Joints, scale: f64| deg.map(|d| d.to_radians() * scale);
        let limits = Self {
            velocity: rad(robot.max_velocity_deg, speed_scale),
            acceleration: rad(robot.max_acceleration_deg, speed_scale),
            jerk: rad(robot.max_jerk_deg, 1.0),
        };
        limits.validate()?;
        Ok(limits)
    }

    /// Every limit finite, positive and inside Ruckig's numerical range.
    pub fn validate(&self) -> Result<(), TimingError> {
        for (quantity, values) in
            [("velocity", &self.velocity), ("acceleration", &self.acceleration), ("jerk", &self.jerk)]
        {
            if let Some((joint, &value)) = values.iter().enumerate().find(|(_, v)| !(**v > 0.0 && **v < MAX_LIMIT)) {
                return Err(TimingError::BadLimit { quantity, joint, value });
            }
        }
        Ok(())
    }
}

/// One controller set point.
///
/// # Units
/// s, rad, rad/s, rad/s^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time from the start, seconds.
    pub t: f64,
    /// Joint angles, rad.
    pub q: Joints,
    /// Joint velocities, rad/s.
    pub qd: Joints,
    /// Joint accelerations, rad/s^2.
    pub qdd: Joints,
}

/// A timed path: one Ruckig trajectory per segment, chained end to start.
#[derive(Debug, Clone)]
pub struct TimedTrajectory {
    waypoints: Vec<Joints>,
    velocities: Vec<Joints>,
    times: Vec<f64>,
    segments: Vec<Trajectory<6>>,
}

/// Times a jerk-limited path through `waypoints` in order, from rest to rest, stopping (velocity
/// 0) at the waypoint indices in `stops` as well as at both ends. Identical consecutive
/// waypoints are allowed: they become a stop with a zero-length segment.
///
/// # Units
/// Waypoints in rad, limits as in [`JointLimits`].
pub fn time_path(waypoints: &[Joints], limits: &JointLimits, stops: &[usize]) -> Result<TimedTrajectory, TimingError> {
    let n = waypoints.len();
    if n < 2 {
        return Err(TimingError::TooFewWaypoints { count: n });
    }
    limits.validate()?;
    for (waypoint, q) in waypoints.iter().enumerate() {
        if let Some((joint, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TimingError::NonFiniteWaypoint { waypoint, joint, value });
        }
    }
    let mut stop = vec![false; n];
    (stop[0], stop[n - 1]) = (true, true);
    for &index in stops {
        *stop.get_mut(index).ok_or(TimingError::StopOutOfRange { index, count: n })? = true;
    }

    let mut planner = SegmentPlanner::new(limits);
    // Rest-to-rest timings: the durations the pass-through heuristic needs, and the final
    // segment wherever both ends turn out to be at rest.
    let rest = (0..n - 1)
        .map(|k| planner.plan(k, &waypoints[k], &ZERO, &waypoints[k + 1], &ZERO))
        .collect::<Result<Vec<_>, _>>()?;
    let mut velocities: Vec<Joints> = (0..n)
        .map(|i| match stop[i] {
            true => ZERO,
            false => pass_through_velocity(
                [&waypoints[i - 1], &waypoints[i], &waypoints[i + 1]],
                [rest[i - 1].get_duration(), rest[i].get_duration()],
                &limits.velocity,
            ),
        })
        .collect();

    let segments = chain(&mut planner, waypoints, &mut velocities, &rest);
    let times = std::iter::once(0.0)
        .chain(segments.iter().scan(0.0, |t, s| {
            *t += s.get_duration();
            Some(*t)
        }))
        .collect();
    Ok(TimedTrajectory { waypoints: waypoints.to_vec(), velocities, times, segments })
}

/// The segments through `waypoints` with the given waypoint velocities. Where Ruckig cannot plan
/// a segment, or it swings a joint past its waypoints (see `OVERSHOOT_TOLERANCE`), the
/// velocities at both its ends are halved and it is planned again, down to a stop;
/// `velocities` is updated to what was used. `rest` holds the rest-to-rest segments, which need
/// no check: a synchronised rest-to-rest profile is monotonic in every joint. Each retry halves
/// a non-zero velocity and [`slower`] ends at zero, so the loop ends.
fn chain(
    planner: &mut SegmentPlanner,
    waypoints: &[Joints],
    velocities: &mut [Joints],
    rest: &[Trajectory<6>],
) -> Vec<Trajectory<6>> {
    let mut segments = Vec::with_capacity(rest.len());
    while segments.len() < rest.len() {
        let k = segments.len();
        let (v0, v1) = (velocities[k], velocities[k + 1]);
        if v0 == ZERO && v1 == ZERO {
            segments.push(rest[k].clone());
            continue;
        }
        let planned = planner.plan(k, &waypoints[k], &v0, &waypoints[k + 1], &v1).map(|mut trajectory| {
            let inside = stays_within_span(&mut trajectory, &waypoints[k], &waypoints[k + 1]);
            (trajectory, inside)
        });
        match planned {
            Ok((trajectory, true)) => segments.push(trajectory),
            outcome => {
                // The previous segment ends at waypoint k, so it is planned again.
                tracing::debug!(segment = k, failed = outcome.is_err(), "pass-through velocities halved");
                velocities[k] = slower(&velocities[k]);
                velocities[k + 1] = slower(&velocities[k + 1]);
                segments.pop();
            }
        }
    }
    segments
}

/// The velocity to pass waypoint `w[1]` with, between segments `w[0] -> w[1]` and
/// `w[1] -> w[2]` whose rest-to-rest durations are `durations`.
///
/// Heuristic: per joint, the mean velocity of each neighbouring rest-to-rest segment
/// (displacement / duration); a joint that reverses or stands still on either side gets 0 (it
/// must stop there to stay within its waypoints), otherwise `PASS_THROUGH_GAIN` times the
/// smaller of the two mean speeds, in the common direction, capped at the velocity limit (so
/// the target state is always within Ruckig's limits). Taking the slower side keeps the joint
/// from arriving faster than the synchronised neighbour can absorb; what still overshoots is
/// caught by [`chain`]. A zero-length neighbour (duplicate waypoint) means a stop.
fn pass_through_velocity(w: [&Joints; 3], durations: [f64; 2], max_velocity: &Joints) -> Joints {
    if durations.iter().any(|&d| d <= 0.0) {
        return ZERO;
    }
    std::array::from_fn(|j| {
        let before = (w[1][j] - w[0][j]) / durations[0];
        let after = (w[2][j] - w[1][j]) / durations[1];
        if before * after > 0.0 {
            before.signum() * (PASS_THROUGH_GAIN * before.abs().min(after.abs())).min(max_velocity[j])
        } else {
            0.0
        }
    })
}

/// Half of `v`, or zero once its fastest joint is under `MIN_PASS_THROUGH`.
fn slower(v: &Joints) -> Joints {
    if v.iter().all(|x| x.abs() < 2.0 * MIN_PASS_THROUGH) { ZERO } else { v.map(|x| 0.5 * x) }
}

/// Whether every joint stays within the span of its two waypoints, widened by
/// `OVERSHOOT_TOLERANCE`.
fn stays_within_span(trajectory: &mut Trajectory<6>, from: &Joints, to: &Joints) -> bool {
    let extrema = trajectory.get_position_extrema();
    (0..6).all(|j| {
        extrema[j].min >= from[j].min(to[j]) - OVERSHOOT_TOLERANCE
            && extrema[j].max <= from[j].max(to[j]) + OVERSHOOT_TOLERANCE
    })
}

/// One Ruckig instance and input, reused for every segment of a path.
struct SegmentPlanner {
    ruckig: Ruckig<6, IgnoreErrorHandler>,
    input: InputParameter<6>,
}

impl SegmentPlanner {
    fn new(limits: &JointLimits) -> Self {
        let mut input = InputParameter::new(None);
        input.synchronization = Synchronization::Time;
        input.max_velocity = DataArrayOrVec::Stack(limits.velocity);
        input.max_acceleration = DataArrayOrVec::Stack(limits.acceleration);
        input.max_jerk = DataArrayOrVec::Stack(limits.jerk);
        // Offline calculation only: no control cycle (it matters only to `Ruckig::update`).
        Self { ruckig: Ruckig::new(None, 0.0), input }
    }

    /// Segment `segment` from (`from`, `v0`) to (`to`, `v1`), both with acceleration 0. The
    /// inputs were validated before (finite, velocities within the limits), which is why the
    /// ignoring error handler is safe here and keeps Ruckig's result code for the error.
    fn plan(
        &mut self,
        segment: usize,
        from: &Joints,
        v0: &Joints,
        to: &Joints,
        v1: &Joints,
    ) -> Result<Trajectory<6>, TimingError> {
        self.input.current_position = DataArrayOrVec::Stack(*from);
        self.input.current_velocity = DataArrayOrVec::Stack(*v0);
        self.input.target_position = DataArrayOrVec::Stack(*to);
        self.input.target_velocity = DataArrayOrVec::Stack(*v1);
        let mut trajectory = Trajectory::new(None);
        match self.ruckig.calculate(&self.input, &mut trajectory) {
            Ok(RuckigResult::Working | RuckigResult::Finished) => Ok(trajectory),
            Ok(result) => Err(TimingError::Ruckig { segment, detail: format!("{result:?}"), code: result as i32 }),
            Err(error) => Err(TimingError::Ruckig {
                segment,
                code: RuckigResult::ErrorInvalidInput as i32,
                detail: error.to_string(),
            }),
        }
    }
}

/// Two trajectories are equal when they pass the same waypoints with the same velocities at
/// the same times: the segments between are timed from those alone.
impl PartialEq for TimedTrajectory {
    fn eq(&self, other: &Self) -> bool {
        self.waypoints == other.waypoints && self.velocities == other.velocities && self.times == other.times
    }
}

impl TimedTrajectory {
    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        *self.times.last().expect("at least two waypoints")
    }

    /// The time each waypoint is reached, s: `[0, ..., duration]`, one per waypoint.
    pub fn boundary_times(&self) -> &[f64] {
        &self.times
    }

    /// The waypoints, rad, in order.
    pub fn waypoints(&self) -> &[Joints] {
        &self.waypoints
    }

    /// The velocity each waypoint is passed with, rad/s: zero at the ends and at stops.
    pub fn waypoint_velocities(&self) -> &[Joints] {
        &self.velocities
    }

    /// Position, velocity and acceleration at time `t` (s), from Ruckig's analytic profiles.
    /// Before 0 (or NaN) it is the start; from the end on, the arm rests at the last waypoint.
    /// At a boundary time the segment starting there is evaluated, so the waypoint comes out
    /// exactly.
    pub fn state_at(&self, t: f64) -> (Joints, Joints, Joints) {
        let t = if t > 0.0 { t } else { 0.0 };
        if t >= self.duration() {
            return (*self.waypoints.last().expect("at least two waypoints"), ZERO, ZERO);
        }
        let k = (self.times.partition_point(|&b| b <= t) - 1).min(self.segments.len() - 1);
        let (mut q, mut qd, mut qdd) =
            (DataArrayOrVec::Stack(ZERO), DataArrayOrVec::Stack(ZERO), DataArrayOrVec::Stack(ZERO));
        self.segments[k].at_time(
            t - self.times[k],
            &mut Some(&mut q),
            &mut Some(&mut qd),
            &mut Some(&mut qdd),
            &mut None,
            &mut None,
        );
        let array = |d: &DataArrayOrVec<f64, 6>| std::array::from_fn(|j| d[j]);
        (array(&q), array(&qd), array(&qdd))
    }

    /// Set points every `1 / rate_hz` s from 0 (125 Hz for a CB3 controller, 500 Hz for an
    /// e-Series), the last exactly at the end (so the last interval may be shorter).
    pub fn sample(&self, rate_hz: f64) -> Result<Vec<Sample>, TimingError> {
        let duration = self.duration();
        if !(rate_hz > 0.0 && duration * rate_hz < MAX_SAMPLES) {
            return Err(TimingError::BadSampleRate { rate_hz, duration });
        }
        // A grid point within a billionth of a period of the end would be a duplicate of it.
        let times = (0u64..).map(|k| k as f64 / rate_hz).take_while(|&t| t < duration - 1e-9 / rate_hz);
        Ok(times
            .chain(std::iter::once(duration))
            .map(|t| {
                let (q, qd, qdd) = self.state_at(t);
                Sample { t, q, qd, qdd }
            })
            .collect())
    }

    /// The samples at `rate_hz` as CSV, header `t,q1..q6,qd1..qd6` (s, rad, rad/s), written
    /// through a temporary file so the file appears complete or not at all.
    pub fn write_csv(&self, path: &Path, rate_hz: f64) -> Result<(), TimingError> {
        let samples = self.sample(rate_hz)?;
        crate::atomic_file::write_atomically(path, |out| {
            let names = |p: &str| (1..=6).map(|j| format!("{p}{j}")).collect::<Vec<_>>().join(",");
            writeln!(out, "t,{},{}", names("q"), names("qd"))?;
            for s in &samples {
                let values: Vec<String> = s.q.iter().chain(&s.qd).map(f64::to_string).collect();
                writeln!(out, "{},{}", s.t, values.join(","))?;
            }
            Ok(())
        })
        .map_err(|e| TimingError::Io { path: e.path, error: e.error })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> JointLimits {
        JointLimits { velocity: [3.0; 6], acceleration: [5.0; 6], jerk: [50.0; 6] }
    }

    #[test]
    fn pass_through_keeps_direction_takes_the_slower_side_and_stops_on_reversal() {
        let w = [[0.0; 6], [1.0, 1.0, 1.0, 0.0, 1.0, 1.0], [3.0, 0.5, 1.0, 1.0, 2.0, 1.0]];
        let v = pass_through_velocity([&w[0], &w[1], &w[2]], [2.0, 4.0], &[2.0; 6]);
        // J1: 2 min(1/2, 2/4); J2 reverses; J3, J4, J6 stand still on one side; J5: 2 min(1/2, 1/4).
        assert_eq!(v, [1.0, 0.0, 0.0, 0.0, 0.5, 0.0]);
        let capped = pass_through_velocity([&w[0], &w[1], &w[2]], [2.0, 4.0], &[0.1; 6]);
        assert_eq!(capped[0], 0.1);
        assert_eq!(pass_through_velocity([&w[0], &w[1], &w[2]], [0.0, 4.0], &[0.4; 6]), ZERO);
    }

    #[test]
    fn limits_from_config_are_radians_and_scaled() {
        let cell = crate::config::load_cell(None).expect("embedded sim config loads");
        let robot = &cell.robot;
        let full = JointLimits::from_config(&cell, 1.0).unwrap();
        let half = JointLimits::from_config(&cell, 0.5).unwrap();
        for j in 0..6 {
            assert!((full.velocity[j] - robot.max_velocity_deg[j].to_radians()).abs() < 1e-15);
            assert_eq!(half.velocity[j], 0.5 * full.velocity[j]);
            assert_eq!(half.acceleration[j], 0.5 * full.acceleration[j]);
            assert_eq!(half.jerk[j], full.jerk[j]);
        }
        for bad in [0.0, -0.5, 1.5, f64::NAN] {
            assert!(matches!(JointLimits::from_config(&cell, bad), Err(TimingError::BadSpeedScale { .. })));
        }
    }

    #[test]
    fn collinear_waypoints_are_passed_without_stopping_and_faster_than_with_stops() {
        let w: Vec<Joints> = (0..4).map(|i| [0.3 * i as f64; 6]).collect();
        let through = time_path(&w, &limits(), &[]).unwrap();
        let stopping = time_path(&w, &limits(), &[1, 2]).unwrap();
        assert!(
            through.waypoint_velocities()[1..3].iter().flatten().all(|&v| v > 0.1),
            "{:?}",
            through.waypoint_velocities()
        );
        assert!(through.duration() < 0.9 * stopping.duration(), "{} vs {}", through.duration(), stopping.duration());
    }

    #[test]
    fn duplicate_waypoints_become_a_zero_length_stop() {
        let w = [[0.0; 6], [0.5; 6], [0.5; 6], [1.0; 6]];
        let t = time_path(&w, &limits(), &[]).unwrap();
        assert_eq!(t.boundary_times()[1], t.boundary_times()[2]);
        assert_eq!(t.waypoint_velocities()[1], ZERO);
        assert_eq!(t.state_at(t.boundary_times()[1]).0, [0.5; 6]);
    }

    #[test]
    fn a_pass_through_velocity_that_would_overshoot_is_slowed_until_it_fits() {
        // 3 rad/s into a 1 mrad segment: braking at 5 rad/s^2 takes ~0.9 rad, far past the span.
        let w = [[0.0; 6], [1.0; 6], [1.001; 6]];
        let limits = limits();
        let mut planner = SegmentPlanner::new(&limits);
        let rest: Vec<_> = (0..2).map(|k| planner.plan(k, &w[k], &ZERO, &w[k + 1], &ZERO).unwrap()).collect();
        let mut fast = planner.plan(1, &w[1], &[3.0; 6], &w[2], &ZERO).unwrap();
        assert!(!stays_within_span(&mut fast, &w[1], &w[2]), "the check would not tell");
        let mut velocities = vec![ZERO, [3.0; 6], ZERO];
        let mut segments = chain(&mut planner, &w, &mut velocities, &rest);
        // Braking within 1 mrad + 1 mrad from v needs v^2 / (2 * 5) <= 2e-3: v <= 0.14 rad/s.
        assert!(velocities[1][0] > 0.0 && velocities[1][0] <= 0.15, "{:?}", velocities[1]);
        assert_eq!(segments.len(), 2);
        assert!(segments.iter_mut().zip(w.windows(2)).all(|(s, w)| stays_within_span(s, &w[0], &w[1])));
    }
}
