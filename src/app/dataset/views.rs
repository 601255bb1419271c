//! The scanner poses of a dataset's views: view 0 the configured one, the others turned and
//! shifted, seeded per scene and view.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::app::Error;
use crate::config::{CellConfig, ConfigFile};
use crate::geometry::PoseSpec;
use crate::scene::capture_seed;

/// Views 1.. move the scanner by up to this much along each axis (m)...
pub const MAX_SHIFT: f64 = 0.04;
/// ...and turn it by up to this much (degrees) about a horizontal axis through the bin's
/// cavity, so it still looks at the bin.
pub const MAX_TILT_DEG: f64 = 12.0;
/// Draws of a view pose before giving up on one that sees the whole cavity.
const POSE_TRIES: usize = 50;

/// `cell` with the scanner of view `view` of the scene seeded `scene_seed`: the configured
/// pose for view 0; else turned by up to [`MAX_TILT_DEG`] about a random horizontal axis
/// through the bin's cavity centre and shifted by up to [`MAX_SHIFT`] per axis, drawn again
/// until the cell validates (the whole cavity in view and in range). Deterministic in
/// `(seed, scene_seed, view)`.
pub fn view_cell(cell: &CellConfig, seed: u64, scene_seed: u64, view: usize) -> Result<CellConfig, Error> {
    if view == 0 {
        return Ok(cell.clone());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(capture_seed(seed, scene_seed, view as u64));
    let (lo, hi) = cell.bin.inner_box();
    let pivot = cell.bin.isometry() * nalgebra::center(&lo, &hi);
    let base = cell.scanner.isometry();
    let mut last = String::new();
    for _ in 0..POSE_TRIES {
        let heading = rng.random_range(0.0..std::f64::consts::TAU);
        let axis = Unit::new_normalize(Vector3::new(heading.cos(), heading.sin(), 0.0));
        let tilt = UnitQuaternion::from_axis_angle(&axis, rng.random_range(0.0..MAX_TILT_DEG).to_radians());
        let shift = Vector3::from_fn(|_, _| rng.random_range(-MAX_SHIFT..MAX_SHIFT));
        // Turn about the pivot, then shift.
        let about_pivot = Isometry3::from_parts(Translation3::from(pivot.coords - tilt * pivot.coords + shift), tilt);
        let pose = about_pivot * base;
        let mut moved = cell.clone();
        moved.scanner.pose = PoseSpec::from_isometry(&pose);
        match moved.validate() {
            Ok(()) => return Ok(moved),
            Err(e) => last = e.to_string(),
        }
    }
    Err(Error::Option {
        option: "--views",
        reason: format!(
            "no scanner pose for view {view} of scene seed {scene_seed} in {POSE_TRIES} draws sees the bin ({last})"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_poses_are_seeded_moved_and_still_see_the_bin() {
        let cell = crate::config::load_cell(None).unwrap();
        assert_eq!(view_cell(&cell, 0, 7, 0).unwrap().scanner.pose, cell.scanner.pose);
        let a = view_cell(&cell, 0, 7, 1).unwrap();
        assert_eq!(a.scanner.pose, view_cell(&cell, 0, 7, 1).unwrap().scanner.pose, "seeded");
        assert_ne!(a.scanner.pose, view_cell(&cell, 0, 7, 2).unwrap().scanner.pose);
        assert_ne!(a.scanner.pose, view_cell(&cell, 1, 7, 1).unwrap().scanner.pose);
        for view in 1..20 {
            let moved = view_cell(&cell, 3, 11, view).unwrap().scanner.isometry();
            let base = cell.scanner.isometry();
            let angle = (moved.rotation.inverse() * base.rotation).angle().to_degrees();
            assert!(angle <= MAX_TILT_DEG + 1e-6, "view {view} turned {angle:.1} deg");
            assert!(angle > 0.0);
        }
    }
}
