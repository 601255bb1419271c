//! The contact patch a compliant pad makes on an object, and what friction it can carry.
//!
//! # Model
//! The pad is an elastic foundation (a Winkler bed; K. L. Johnson, *Contact Mechanics*,
//! 1985, section 5.8): a rubber layer of thickness `t` and Young's modulus `E` on a rigid
//! finger, each patch of its face pushed back by `c` carrying pressure `p = E c / t`.
//! Pressed against an object with force `F`, the pad's rigid back advances until the pressure
//! over the face sums to `F`: where the object's surface lies closer to the face, the rubber
//! compresses more. That gives the patch (where `c > 0`), its pressure centre, and so:
//! - the tangential friction it can carry, `mu F` (Coulomb);
//! - the torsional friction about the pad's normal through the pressure centre,
//!   `mu * sum(p |r - c| dA)`: a flat face pressed flat carries `mu F` times the mean radius of
//!   the face; a sphere's small patch carries `8/15 mu F a` (the paraboloidal pressure of this
//!   model on a patch of radius `a`), and a point would carry nothing.
//!
//! Tangential and torsional loads share the same friction: the limit surface is taken as the
//! ellipsoid `(f / f_max)^2 + (tau / tau_max)^2 <= 1` (R. D. Howe and M. R. Cutkosky,
//! "Practical force-motion models for sliding manipulation", IJRR 15(6), 1996).
//!
//! # Frame
//! Pad coordinates: `u` across the finger (the TCP's x), `v` along it (the TCP's z, towards the
//! fingertip), the normal pointing from the pad into the grip.

use nalgebra::Vector2;

/// A sample of the pad's face: its place on the pad and the gap to the object's surface along
/// the pad's normal (negative where the object reaches into the undeformed face).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceSample {
    /// Place on the pad, (u, v) (m).
    pub at: Vector2<f64>,
    /// Gap to the object's surface along the pad's normal (m).
    pub gap: f64,
}

/// The pad's rubber: compliance and friction limits come from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadRubber {
    /// Young's modulus, Pa.
    pub modulus: f64,
    /// Thickness of the compliant layer, m.
    pub thickness: f64,
}

impl PadRubber {
    /// Pressure per metre of compression, Pa/m (the foundation modulus `E / t`).
    pub fn foundation_modulus(&self) -> f64 {
        self.modulus / self.thickness
    }
}

/// The patch one pad makes at one normal force.
#[derive(Debug, Clone, PartialEq)]
pub struct Patch {
    /// The normal force on these samples, N.
    pub force: f64,
    /// Face samples in contact.
    pub samples: usize,
    /// Contact area, m^2.
    pub area: f64,
    /// Pressure centre on the pad, m.
    pub centre: Vector2<f64>,
    /// Pressure-weighted mean distance from the centre, m: torsional friction is `mu F` times it.
    pub torsion_arm: f64,
    /// Deepest compression of the rubber, m; more than the layer's thickness means the object
    /// reaches the rigid finger behind it.
    pub max_compression: f64,
}

/// How far the pad's rigid back advances past the undeformed face when `samples` (each
/// standing for `sample_area` of the face) are pressed with `force`: the pad's whole face is
/// one foundation, so everything it meets shares the force. `None` when no sample meets
/// anything (every gap infinite) or the force is not positive.
pub fn advance(samples: &[FaceSample], sample_area: f64, rubber: &PadRubber, force: f64) -> Option<f64> {
    let mut gaps: Vec<f64> = samples.iter().map(|s| s.gap).filter(|g| g.is_finite()).collect();
    if gaps.is_empty() || force.is_nan() || force <= 0.0 {
        return None;
    }
    gaps.sort_by(f64::total_cmp);
    // F(d) = k A sum_i max(0, d - g_i) is piecewise linear and increasing in the advance d:
    // find the piece where it reaches F.
    let target = force / (rubber.foundation_modulus() * sample_area);
    let mut sum = 0.0;
    for (n, g) in gaps.iter().enumerate() {
        let next = gaps.get(n + 1).copied().unwrap_or(f64::INFINITY);
        sum += g;
        // With the n + 1 smallest gaps in contact: sum_{i<=n} (d - g_i) = target.
        let d = (target + sum) / (n + 1) as f64;
        if d <= next {
            return Some(d);
        }
    }
    None
}

/// The patch of `samples` (some or all of a pad's face) once the pad has advanced by
/// `advance`; `None` when none of them is pressed.
pub fn patch(samples: &[FaceSample], sample_area: f64, rubber: &PadRubber, advance: f64) -> Option<Patch> {
    let pressed: Vec<(Vector2<f64>, f64)> =
        samples.iter().filter(|s| s.gap < advance).map(|s| (s.at, advance - s.gap)).collect();
    if pressed.is_empty() {
        return None;
    }
    let total: f64 = pressed.iter().map(|(_, c)| c).sum();
    let centre = pressed.iter().map(|(at, c)| at * *c).sum::<Vector2<f64>>() / total;
    let torsion_arm = pressed.iter().map(|(at, c)| (at - centre).norm() * c).sum::<f64>() / total;
    Some(Patch {
        force: rubber.foundation_modulus() * sample_area * total,
        samples: pressed.len(),
        area: pressed.len() as f64 * sample_area,
        centre,
        torsion_arm,
        max_compression: pressed.iter().map(|(_, c)| *c).fold(0.0, f64::max),
    })
}

/// The friction a two-pad grip can carry: tangential force and torque about the closing line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripCapacity {
    /// Largest tangential force, N (both pads).
    pub force: f64,
    /// Largest torque about the closing line, N m (both pads).
    pub torque: f64,
}

impl GripCapacity {
    /// Both pads' patches at friction `mu`.
    pub fn of(patches: &[Patch; 2], mu: f64) -> Self {
        Self {
            force: patches.iter().map(|p| mu * p.force).sum(),
            torque: patches.iter().map(|p| mu * p.force * p.torsion_arm).sum(),
        }
    }

    /// Per-axis limits (two tangential axes, torsion) for the next step given the load of the
    /// last: on the limit ellipsoid each axis gets what the others leave of it, so a load inside
    /// is never clipped and a sliding grip resists only along its slip.
    pub fn limits(&self, load: [f64; 3]) -> [f64; 3] {
        let max = [self.force, self.force, self.torque];
        let u: [f64; 3] = std::array::from_fn(|i| if max[i] > 0.0 { load[i] / max[i] } else { 0.0 });
        let norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
        // A load outside the ellipsoid (the clip of a box-shaped step) is scaled onto it first.
        let u = if norm > 1.0 { u.map(|x| x / norm) } else { u };
        std::array::from_fn(|i| {
            let others: f64 = (0..3).filter(|&j| j != i).map(|j| u[j] * u[j]).sum();
            max[i] * (1.0 - others).max(0.0).sqrt()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUBBER: PadRubber = PadRubber { modulus: 2.0e6, thickness: 0.003 };

    /// The patch `samples` make when the pad presses them alone with `force`.
    fn press(samples: &[FaceSample], sample_area: f64, rubber: &PadRubber, force: f64) -> Option<Patch> {
        patch(samples, sample_area, rubber, advance(samples, sample_area, rubber, force)?)
    }

    /// A `width` x `length` face sampled every `step`, gaps from `gap(u, v)`.
    fn face(width: f64, length: f64, step: f64, gap: impl Fn(f64, f64) -> f64) -> Vec<FaceSample> {
        let (nu, nv) = ((width / step).round() as usize, (length / step).round() as usize);
        let mut out = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                let at = Vector2::new((i as f64 + 0.5) * step - width / 2.0, (j as f64 + 0.5) * step - length / 2.0);
                out.push(FaceSample { at, gap: gap(at.x, at.y) });
            }
        }
        out
    }

    #[test]
    fn a_flat_face_presses_evenly_and_carries_its_mean_radius() {
        let step = 2.5e-4;
        let samples = face(0.02, 0.02, step, |_, _| 0.0);
        let patch = press(&samples, step * step, &RUBBER, 60.0).unwrap();
        assert_eq!(patch.samples, samples.len());
        assert!((patch.area - 4e-4).abs() < 1e-9);
        // Uniform pressure: compression F / (k A).
        let expected = 60.0 / (RUBBER.foundation_modulus() * 4e-4);
        assert!((patch.max_compression - expected).abs() < 1e-9 * expected.max(1.0), "{}", patch.max_compression);
        assert!((patch.force - 60.0).abs() < 1e-9);
        // Mean distance from the centre of a square of side s: 0.3826 s.
        assert!((patch.torsion_arm - 0.3826 * 0.02).abs() < 2e-5, "{}", patch.torsion_arm);
        assert!(patch.centre.norm() < 1e-9);
    }

    #[test]
    fn a_sphere_makes_the_paraboloidal_patch_of_the_closed_form() {
        // Gap of a sphere of radius R: r^2 / 2R. Winkler: F = pi k R d^2, a = sqrt(2 R d),
        // mean arm 8a/15.
        let (r, force, step) = (0.03, 60.0, 1e-4);
        let samples = face(0.03, 0.03, step, |u, v| (u * u + v * v) / (2.0 * r));
        let patch = press(&samples, step * step, &RUBBER, force).unwrap();
        let d = (force / (std::f64::consts::PI * RUBBER.foundation_modulus() * r)).sqrt();
        let a = (2.0 * r * d).sqrt();
        assert!((patch.max_compression - d).abs() < 0.01 * d, "{} vs {d}", patch.max_compression);
        assert!((patch.torsion_arm - 8.0 * a / 15.0).abs() < 0.02 * a, "{} vs {}", patch.torsion_arm, 8.0 * a / 15.0);
        // More force, a larger patch and a longer arm: torsion grows faster than the force.
        let harder = press(&samples, step * step, &RUBBER, 4.0 * force).unwrap();
        assert!(harder.torsion_arm > 1.3 * patch.torsion_arm);
    }

    #[test]
    fn a_patch_off_the_face_centre_turns_about_its_own_centre_and_nothing_touching_is_none() {
        let step = 5e-4;
        let samples = face(0.02, 0.04, step, |_, v| if v > 0.01 { 0.0 } else { f64::INFINITY });
        let patch = press(&samples, step * step, &RUBBER, 30.0).unwrap();
        assert!((patch.centre.y - 0.015).abs() < 1e-9 && patch.centre.x.abs() < 1e-9);
        let none = face(0.02, 0.04, step, |_, _| f64::INFINITY);
        assert!(press(&none, step * step, &RUBBER, 30.0).is_none());
        assert!(press(&samples, step * step, &RUBBER, 0.0).is_none());
        assert!(press(&samples, step * step, &RUBBER, f64::NAN).is_none());
    }

    #[test]
    fn two_things_under_one_pad_share_its_force_by_how_far_they_reach_into_it() {
        // Half the face meets a surface level with it, the other half one 0.1 mm further off.
        let step = 5e-4;
        let samples = face(0.02, 0.02, step, |u, _| if u < 0.0 { 0.0 } else { 1e-4 });
        let d = advance(&samples, step * step, &RUBBER, 60.0).unwrap();
        let (near, far): (Vec<_>, Vec<_>) = samples.iter().partition(|s| s.at.x < 0.0);
        let near = patch(&near, step * step, &RUBBER, d).unwrap();
        let far = patch(&far, step * step, &RUBBER, d).unwrap();
        assert!((near.force + far.force - 60.0).abs() < 1e-6, "{} + {}", near.force, far.force);
        assert!(near.force > far.force && far.force > 0.0);
        // k A_half (d + (d - 1e-4)) = 60 N.
        let k_half = RUBBER.foundation_modulus() * 2e-4;
        assert!((k_half * (2.0 * d - 1e-4) - 60.0).abs() < 1e-6);
    }

    #[test]
    fn limits_never_clip_a_load_inside_the_ellipsoid_and_follow_a_slip() {
        let c = GripCapacity { force: 100.0, torque: 2.0 };
        assert_eq!(c.limits([0.0; 3]), [100.0, 100.0, 2.0]);
        for load in [[60.0, 0.0, 1.5], [-50.0, 50.0, 0.5], [0.0, -99.0, 0.1]] {
            let lim = c.limits(load);
            assert!((0..3).all(|i| lim[i] >= load[i].abs() - 1e-9), "{load:?} -> {lim:?}");
        }
        // Sliding along the first axis at full friction leaves nothing for the others.
        let lim = c.limits([100.0, 0.0, 0.0]);
        assert!(lim[1] < 1e-6 && lim[2] < 1e-6 && (lim[0] - 100.0).abs() < 1e-9);
        // A clipped step's load beyond the ellipsoid is scaled back onto it.
        let lim = c.limits([100.0, 100.0, 0.0]);
        assert!((lim[0] - 100.0 / 2f64.sqrt()).abs() < 1e-6 && (lim[1] - lim[0]).abs() < 1e-9);
    }
}
