//! UR5 analytic kinematics in the Denavit–Hartenberg convention: forward kinematics, all (up
//! to 8) inverse-kinematics solutions after K. Hawkins (2013), joint-limit wrapping, and the
//! choice of the solution nearest the current configuration and away from singularities.
//!
//! # Frames and units
//! Radians and metres. `forward` maps joint angles to the pose of the DH flange frame in the
//! DH base frame. These are the URDF's `base` and `tool0` frames (the controller's base and
//! flange; `tests/it/robot/kinematics.rs` checks it against the shipped URDF), the frames of the cell.

use std::f64::consts::{PI, TAU};

use nalgebra::{Isometry3, Vector3};

/// Below this, a sine or a distance counts as zero (a singular configuration).
const ZERO: f64 = 1e-9;

/// Standard DH parameters of a UR arm (the a1, alpha and other zero terms are implied:
/// alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhParams {
    /// Shoulder height: base to shoulder axis along z, metres.
    pub d1: f64,
    /// Upper arm length, metres (negative in the UR convention).
    pub a2: f64,
    /// Forearm length, metres (negative in the UR convention).
    pub a3: f64,
    /// Offset along the joint 4 axis (the wrist 1 link's sideways offset), metres.
    pub d4: f64,
    /// Offset along the joint 5 axis (wrist 1 to wrist 2), metres.
    pub d5: f64,
    /// Offset along the joint 6 axis (wrist 2 to the flange), metres.
    pub d6: f64,
}

/// The UR5 (CB3) values.
pub const UR5: DhParams = DhParams { d1: 0.089159, a2: -0.425, a3: -0.39225, d4: 0.10915, d5: 0.09465, d6: 0.0823 };

/// Up to eight joint vectors, without allocating.
#[derive(Debug, Clone, Copy, Default)]
pub struct Solutions {
    q: [[f64; 6]; 8],
    len: usize,
}

impl Solutions {
    fn push(&mut self, q: [f64; 6]) {
        if self.len < 8 {
            self.q[self.len] = q;
            self.len += 1;
        }
    }

    /// Number of solutions found, 0 to 8.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no solution was found.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions, joint vectors in rad.
    pub fn as_slice(&self) -> &[[f64; 6]] {
        &self.q[..self.len]
    }
}

impl DhParams {
    /// Pose of the flange (DH frame 6) in the DH base frame.
    pub fn forward(&self, q: &[f64; 6]) -> Isometry3<f64> {
        let alpha = [PI / 2.0, 0.0, 0.0, PI / 2.0, -PI / 2.0, 0.0];
        let a = [0.0, self.a2, self.a3, 0.0, 0.0, 0.0];
        let d = [self.d1, 0.0, 0.0, self.d4, self.d5, self.d6];
        (0..6).fold(Isometry3::identity(), |t, i| {
            // T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)
            t * Isometry3::rotation(Vector3::z() * q[i])
                * Isometry3::translation(a[i], 0.0, d[i])
                * Isometry3::rotation(Vector3::x() * alpha[i])
        })
    }

    /// Every joint vector (angles in [-pi, pi)) whose flange pose is `pose`; empty when the
    /// pose is out of reach. In a wrist singularity (q5 = 0 or pi) q6 is free: `q6_hint` is used.
    pub fn inverse(&self, pose: &Isometry3<f64>, q6_hint: f64) -> Solutions {
        let mut out = Solutions::default();
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let p = pose.translation.vector;
        if !(r.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())) {
            return out;
        }
        let DhParams { d1, a2, a3, d4, d5, d6 } = *self;
        // Shoulder pan: the wrist centre (frame 5's origin) lies d6 back along the flange z.
        let (a, b) = (d6 * r[(1, 2)] - p.y, d6 * r[(0, 2)] - p.x);
        let rho = (a * a + b * b).sqrt();
        if rho < d4.abs() - ZERO {
            return out; // wrist centre inside the cylinder of radius d4 about the base axis
        }
        let acos = clamp_unit(d4 / rho).acos();
        let atan = (-b).atan2(a);
        for q1 in [atan + acos, atan - acos] {
            let (s1, c1) = q1.sin_cos();
            // Wrist 2 from the flange position across the shoulder plane.
            let c5 = (p.x * s1 - p.y * c1 - d4) / d6;
            if c5.abs() > 1.0 + 1e-12 {
                continue;
            }
            let q5a = clamp_unit(c5).acos();
            for q5 in [q5a, -q5a] {
                let s5 = q5.sin();
                let q6 = if s5.abs() < ZERO {
                    q6_hint
                } else {
                    (-(r[(0, 1)] * s1 - r[(1, 1)] * c1) / s5).atan2((r[(0, 0)] * s1 - r[(1, 0)] * c1) / s5)
                };
                let (s6, c6) = q6.sin_cos();
                let c5 = q5.cos();
                // Planar RRR (joints 2-4): frame 1 to frame 3 position and frame 4's x direction.
                let x04x = -s5 * (r[(0, 2)] * c1 + r[(1, 2)] * s1)
                    - c5 * (s6 * (r[(0, 1)] * c1 + r[(1, 1)] * s1) - c6 * (r[(0, 0)] * c1 + r[(1, 0)] * s1));
                let x04y = c5 * (r[(2, 0)] * c6 - r[(2, 1)] * s6) - r[(2, 2)] * s5;
                let p13x = d5 * (s6 * (r[(0, 0)] * c1 + r[(1, 0)] * s1) + c6 * (r[(0, 1)] * c1 + r[(1, 1)] * s1))
                    - d6 * (r[(0, 2)] * c1 + r[(1, 2)] * s1)
                    + p.x * c1
                    + p.y * s1;
                let p13y = p.z - d1 - d6 * r[(2, 2)] + d5 * (r[(2, 1)] * c6 + r[(2, 0)] * s6);
                let c3 = (p13x * p13x + p13y * p13y - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
                if c3.abs() > 1.0 + 1e-12 {
                    continue;
                }
                let q3a = clamp_unit(c3).acos();
                for q3 in [q3a, -q3a] {
                    let s3 = q3.sin();
                    let (ka, kb) = (a2 + a3 * c3, a3 * s3);
                    let q2 = (ka * p13y - kb * p13x).atan2(ka * p13x + kb * p13y);
                    let (s23, c23) = (q2 + q3).sin_cos();
                    let q4 = (c23 * x04y - s23 * x04x).atan2(x04x * c23 + x04y * s23);
                    out.push([q1, q2, q3, q4, q5, q6].map(wrap_pi));
                }
            }
        }
        out
    }
}

fn clamp_unit(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// An angle in [-pi, pi).
pub fn wrap_pi(x: f64) -> f64 {
    (x + PI).rem_euclid(TAU) - PI
}

/// Position limits of the six joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRange {
    /// Lower limit of each joint, rad.
    pub lower: [f64; 6],
    /// Upper limit of each joint, rad.
    pub upper: [f64; 6],
}

impl JointRange {
    /// `q` with every joint shifted by whole turns to the value within the limits nearest
    /// `near`, or `None` when some joint has no such value.
    pub fn nearest_within(&self, q: &[f64; 6], near: &[f64; 6]) -> Option<[f64; 6]> {
        let mut out = [0.0; 6];
        for j in 0..6 {
            let turns = ((near[j] - q[j]) / TAU).round();
            // The nearest representative, then the neighbours either side, first that fits.
            let candidates = [turns, turns - 1.0, turns + 1.0].map(|k| q[j] + k * TAU);
            let best = candidates
                .into_iter()
                .filter(|v| (self.lower[j]..=self.upper[j]).contains(v))
                .min_by(|a, b| (a - near[j]).abs().total_cmp(&(b - near[j]).abs()))?;
            out[j] = best;
        }
        Some(out)
    }
}

/// How close to a singularity a configuration may come before it is penalised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMargins {
    /// |sin q5| below this: the wrist (joints 4 and 6 aligned).
    pub wrist: f64,
    /// |sin q3| below this: the elbow (arm stretched or folded).
    pub elbow: f64,
}

impl Default for SingularityMargins {
    fn default() -> Self {
        Self { wrist: 0.1, elbow: 0.1 }
    }
}

/// A joint-space cost: the largest joint motion from `current` (radians, what the move's
/// duration follows) plus up to one radian per singularity margin entered, by how deep.
/// (The shoulder singularity, the wrist centre on the base axis, is a property of the target
/// pose shared by all its solutions, so it cannot tell them apart.)
pub fn solution_cost(q: &[f64; 6], current: &[f64; 6], margins: &SingularityMargins) -> f64 {
    let travel = q.iter().zip(current).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let depth = |value: f64, margin: f64| if value < margin { 1.0 - value / margin } else { 0.0 };
    travel + depth(q[4].sin().abs(), margins.wrist) + depth(q[2].sin().abs(), margins.elbow)
}

/// The UR5 with its joint limits and singularity margins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ur5 {
    /// The DH parameters (the UR5's).
    pub dh: DhParams,
    /// Position limits the solutions are wrapped into.
    pub limits: JointRange,
    /// Singularity margins of the solution choice.
    pub margins: SingularityMargins,
}

impl Ur5 {
    /// The UR5 with these joint limits and the default singularity margins.
    pub fn new(limits: JointRange) -> Self {
        Self { dh: UR5, limits, margins: SingularityMargins::default() }
    }

    /// Pose of the flange `tool0` in the base frame.
    pub fn tool0(&self, q: &[f64; 6]) -> Isometry3<f64> {
        self.dh.forward(q)
    }

    /// Every solution for a `tool0` pose, each wrapped into the joint limits nearest `near`
    /// (solutions no wrapping fits are dropped).
    pub fn inverse(&self, tool0: &Isometry3<f64>, near: &[f64; 6]) -> Solutions {
        let mut out = Solutions::default();
        for q in self.dh.inverse(tool0, near[5]).as_slice() {
            if let Some(q) = self.limits.nearest_within(q, near) {
                out.push(q);
            }
        }
        out
    }

    /// The solution for `tool0` nearest `current`, away from singularities; `None` out of reach.
    pub fn best(&self, tool0: &Isometry3<f64>, current: &[f64; 6]) -> Option<[f64; 6]> {
        let solutions = self.inverse(tool0, current);
        solutions
            .as_slice()
            .iter()
            .map(|q| (solution_cost(q, current, &self.margins), *q))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, q)| q)
    }
}

/// Largest position and orientation difference between two poses (m, rad).
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dp: Vector3<f64> = a.translation.vector - b.translation.vector;
    (dp.norm(), a.rotation.angle_to(&b.rotation))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_q(rng: &mut ChaCha8Rng) -> [f64; 6] {
        std::array::from_fn(|_| rng.random_range(-PI..PI))
    }

    #[test]
    fn zero_configuration_matches_the_dh_geometry() {
        // At q = 0 the arm points along DH x: flange at (a2 + a3, -(d4 + d6), d1 - d5) with the
        // DH conventions' frame 6 z axis along -y.
        let t = UR5.forward(&[0.0; 6]);
        let p = t.translation.vector;
        let expected = Vector3::new(-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465);
        assert!((p - expected).norm() < 1e-12, "{p}");
        assert!((t.rotation * Vector3::z() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn every_solution_reproduces_the_pose() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 9];
        for _ in 0..5000 {
            let q = random_q(&mut rng);
            let pose = UR5.forward(&q);
            let solutions = UR5.inverse(&pose, q[5]);
            counts[solutions.len()] += 1;
            assert!(!solutions.is_empty(), "no solution for a reachable pose from {q:?}");
            for s in solutions.as_slice() {
                let (dp, dr) = pose_error(&UR5.forward(s), &pose);
                assert!(dp < 1e-9 && dr < 1e-9, "{s:?} misses by {dp} m / {dr} rad");
            }
            let found = solutions.as_slice().iter().any(|s| s.iter().zip(&q).all(|(a, b)| wrap_pi(a - b).abs() < 1e-7));
            assert!(found, "the generating configuration {q:?} is not among {:?}", solutions.as_slice());
        }
        // Solutions come in elbow pairs; near the edge of the workspace the other shoulder or
        // wrist branch can be out of reach, but most random poses have all eight.
        assert!(counts.iter().skip(1).step_by(2).all(|&c| c == 0), "odd solution counts: {counts:?}");
        assert!(counts[8] > 3000, "too few poses with 8 solutions: {counts:?}");
    }

    #[test]
    fn unreachable_poses_give_no_solution() {
        let far = Isometry3::translation(1.2, 0.0, 0.3);
        assert!(UR5.inverse(&far, 0.0).is_empty());
        let nan = Isometry3::translation(f64::NAN, 0.0, 0.3);
        assert!(UR5.inverse(&nan, 0.0).is_empty());
        // The wrist centre cannot come within d4 of the base axis.
        let inside = Isometry3::translation(0.0, 0.0, 0.5 + UR5.d6);
        assert!(UR5.inverse(&inside, 0.0).is_empty());
    }

    #[test]
    fn wrapping_respects_limits_and_prefers_the_nearest_turn() {
        let range = JointRange { lower: [-TAU; 6], upper: [TAU; 6] };
        let q = [3.0, -3.0, 0.5, 0.0, 1.0, -1.0];
        let near = [-3.0, 3.0, 0.5, 6.0, 1.0, -1.0];
        let w = range.nearest_within(&q, &near).unwrap();
        assert!((w[0] - (3.0 - TAU)).abs() < 1e-12 && (w[1] - (TAU - 3.0)).abs() < 1e-12 && (w[3] - TAU).abs() < 1e-12);
        let elbow = JointRange { lower: [-TAU, -TAU, -PI, -TAU, -TAU, -TAU], upper: [TAU, TAU, PI, TAU, TAU, TAU] };
        assert!(elbow.nearest_within(&[0.0, 0.0, 3.2, 0.0, 0.0, 0.0], &[0.0; 6]).is_some_and(|w| w[2] < -3.0));
        let tight = JointRange { lower: [-0.1; 6], upper: [0.1; 6] };
        assert!(tight.nearest_within(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], &[0.0; 6]).is_none());
    }

    #[test]
    fn best_prefers_the_nearest_and_avoids_the_wrist_singularity() {
        let ur5 = Ur5::new(JointRange { lower: [-TAU; 6], upper: [TAU; 6] });
        let current = [0.3, -1.4, 1.6, -1.8, -1.5, 0.4];
        let target = [0.35, -1.35, 1.55, -1.85, -1.45, 0.45];
        let best = ur5.best(&ur5.tool0(&target), &current).unwrap();
        assert!(best.iter().zip(&target).all(|(a, b)| (a - b).abs() < 1e-7), "{best:?}");
        let cost = |q: &[f64; 6]| solution_cost(q, &current, &SingularityMargins::default());
        let singular = [0.35, -1.35, 1.55, -1.85, 0.02, 0.45];
        assert!(cost(&singular) > cost(&target) + 0.5, "the wrist singularity costs");
    }
}
