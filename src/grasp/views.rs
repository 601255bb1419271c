//! Approach views and grasp rotations exactly as graspnet-baseline defines them: the views
//! on a Fibonacci sphere (`generate_grasp_views`) and the grasp frame of a (view, in-plane
//! angle) pair (`batch_viewpoint_params_to_matrix(-view, angle)`). The ground-truth labels
//! and GraNet's approach and operation heads index candidates by these.
//!
//! # Convention
//! View `i` of `n` is the unit vector `(sqrt(1 - z^2) cos(2 pi i phi), sqrt(1 - z^2)
//! sin(2 pi i phi), z)` with `z = (2 i + 1) / n - 1` and `phi = (sqrt(5) - 1) / 2`; it points
//! from the grasp point towards the gripper, so the approach (grasp x) is `-view`. The grasp
//! rotation's columns are x = approach, y = (-x.y, x.x, 0) normalised (or (0, 1, 0) when
//! that is zero), z = x cross y, then turned by the in-plane angle about x: `R = [x y z]
//! Rx(angle)`. Angle `j` of `m` is `j pi / m` (a parallel-jaw grasp is symmetric under pi).

use nalgebra::{Matrix3, Rotation3, Vector3};

/// graspnet-baseline's number of views.
pub const GRASPNET_VIEWS: usize = 300;
/// graspnet-baseline's number of in-plane angles.
pub const GRASPNET_ANGLES: usize = 12;

/// The `n` views on the unit Fibonacci sphere (`generate_grasp_views(n)`), view `i` at index `i`.
pub fn grasp_views(n: usize) -> Vec<Vector3<f64>> {
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    (0..n)
        .map(|i| {
            let z = (2 * i + 1) as f64 / n as f64 - 1.0;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let a = 2.0 * std::f64::consts::PI * i as f64 * phi;
            Vector3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

/// In-plane angle `j` of `m`: `j pi / m`.
pub fn grasp_angle(j: usize, m: usize) -> f64 {
    j as f64 * std::f64::consts::PI / m as f64
}

/// The grasp frame's axes at in-plane angle 0 for the approach `towards` (need not be unit):
/// `[x, y, z]` as graspnet-baseline builds them.
pub fn approach_frame(towards: &Vector3<f64>) -> [Vector3<f64>; 3] {
    let x = towards.normalize();
    let mut y = Vector3::new(-towards.y, towards.x, 0.0);
    // graspnet-baseline tests the unnormalised y for exactly zero (approach along +-z).
    if y.norm() == 0.0 {
        y = Vector3::y();
    }
    let y = y.normalize();
    [x, y, x.cross(&y)]
}

/// `batch_viewpoint_params_to_matrix(towards, angle)` for one grasp: `[x y z] * Rx(angle)`.
pub fn viewpoint_params_to_matrix(towards: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let [x, y, z] = approach_frame(towards);
    let (s, c) = angle.sin_cos();
    Matrix3::from_columns(&[x, y * c + z * s, z * c - y * s])
}

/// The grasp rotation of `view` (pointing from the grasp point to the gripper) at `angle`:
/// `batch_viewpoint_params_to_matrix(-view, angle)`.
pub fn grasp_rotation(view: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(viewpoint_params_to_matrix(&-view, angle))
}

/// Index of the view nearest to the opposite of `approach` (the view the approach head
/// should score best for a grasp along `approach`).
pub fn nearest_view(views: &[Vector3<f64>], approach: &Vector3<f64>) -> Option<usize> {
    let towards_gripper = -approach;
    views
        .iter()
        .enumerate()
        .max_by(|(_, a), (_, b)| a.dot(&towards_gripper).total_cmp(&b.dot(&towards_gripper)))
        .map(|(i, _)| i)
}

/// Per view `u` of the `views` grasp views, the views whose scores it takes after
/// `rotation` (labels of an object-frame grid turned into the scene, or a scene turned by
/// augmentation): those the rotation carries nearest to `u`, or, where it carries none there
/// (the views are not spread evenly enough for the rotated ones to hit every view), the view
/// nearest to `rotation^-1 u`. Scores move as the maximum over a view's sources, so a row's
/// best score lands on the view nearest to where its best view turned; the plain `nearest to
/// R^-1 u` lookup gives about 3 % of the views no source and loses their rows' best scores.
pub fn view_sources(views: usize, rotation: &Rotation3<f64>) -> Vec<Vec<usize>> {
    let directions = grasp_views(views);
    let nearest = |d: &Vector3<f64>| nearest_direction(&directions, d);
    let mut sources = vec![Vec::new(); views];
    for (v, d) in directions.iter().enumerate() {
        sources[nearest(&(rotation * d))].push(v);
    }
    for (u, from) in sources.iter_mut().enumerate() {
        if from.is_empty() {
            from.push(nearest(&rotation.inverse_transform_vector(&directions[u])));
        }
    }
    sources
}

/// Index of the direction closest to `d` (ties to the smaller index).
fn nearest_direction(directions: &[Vector3<f64>], d: &Vector3<f64>) -> usize {
    directions.iter().enumerate().fold(0, |best, (i, v)| if v.dot(d) > directions[best].dot(d) { i } else { best })
}

/// The in-plane angle index (of `angles` over pi) at which `view`'s grasp frame comes
/// closest to `rotation`, a grasp frame whose approach is about `-view`: the angle of
/// `rotation`'s closing axis in the plane of `approach_frame(-view)`'s y and z, modulo pi
/// (the jaws are symmetric).
pub fn angle_index_in_view(rotation: &Rotation3<f64>, view: &Vector3<f64>, angles: usize) -> usize {
    let [_, y0, z0] = approach_frame(&-view);
    let closing = rotation * Vector3::y();
    let theta = closing.dot(&z0).atan2(closing.dot(&y0)).rem_euclid(std::f64::consts::PI);
    (theta / (std::f64::consts::PI / angles as f64)).round() as usize % angles.max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_indices_follow_turns_about_the_approach() {
        let views = grasp_views(GRASPNET_VIEWS);
        for (i, v) in views.iter().enumerate().step_by(11) {
            for a in [0, 5, 11] {
                let r = grasp_rotation(v, grasp_angle(a, 12));
                assert_eq!(angle_index_in_view(&r, v, 12), a, "view {i}");
                // A half turn about the approach swaps the jaws: the same grasp.
                let flipped = r * Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
                assert_eq!(angle_index_in_view(&flipped, v, 12), a, "view {i}, flipped");
            }
        }
    }

    #[test]
    fn view_sources_of_the_identity_are_the_views_and_a_turn_moves_them() {
        let sources = view_sources(300, &Rotation3::identity());
        assert!(sources.iter().enumerate().all(|(u, from)| from == &[u]));
        let views = grasp_views(300);
        let turn = Rotation3::from_euler_angles(0.3, -0.5, 1.1);
        let sources = view_sources(300, &turn);
        for v in (0..300).step_by(13) {
            let u = sources.iter().position(|from| from.contains(&v)).unwrap();
            assert!((turn * views[v]).dot(&views[u]) > 12f64.to_radians().cos(), "view {v} went to {u}");
        }
    }

    #[test]
    fn views_follow_the_fibonacci_formula_and_cover_the_sphere() {
        let views = grasp_views(GRASPNET_VIEWS);
        assert_eq!(views.len(), 300);
        // View 0 by hand: z = 1/300 - 1, angle 0.
        let z0: f64 = 1.0 / 300.0 - 1.0;
        assert!((views[0] - Vector3::new((1.0 - z0 * z0).sqrt(), 0.0, z0)).norm() < 1e-12);
        // View 1: z = 3/300 - 1, angle 2 pi phi = 3.883222077450933 rad.
        let (z1, a1): (f64, f64) = (3.0 / 300.0 - 1.0, 3.883_222_077_450_933);
        let r1 = (1.0 - z1 * z1).sqrt();
        assert!((views[1] - Vector3::new(r1 * a1.cos(), r1 * a1.sin(), z1)).norm() < 1e-12);
        assert!(views.iter().all(|v| (v.norm() - 1.0).abs() < 1e-12));
        // Evenly spread: every direction has a view within 10 degrees.
        for d in [Vector3::x(), -Vector3::y(), Vector3::new(1.0, 1.0, 1.0).normalize(), Vector3::z()] {
            let best = views.iter().map(|v| v.dot(&d)).fold(-1.0, f64::max);
            assert!(best > 10f64.to_radians().cos(), "{d:?}: {best}");
        }
    }

    #[test]
    fn rotations_match_hand_computed_graspnet_matrices() {
        // towards = +x, angle 0: x = (1,0,0), y = (0,1,0), z = (0,0,1).
        let r = viewpoint_params_to_matrix(&Vector3::x(), 0.0);
        assert!((r - Matrix3::identity()).abs().max() < 1e-12, "{r}");
        // towards = +y, angle pi/2: x = (0,1,0), y0 = (-1,0,0), z0 = (0,0,1); y = z0, z = -y0.
        let r = viewpoint_params_to_matrix(&Vector3::y(), std::f64::consts::FRAC_PI_2);
        let expected = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
        assert!((r - expected).abs().max() < 1e-12, "{r}");
        // towards = -z (top-down): the formula's y0 is zero, so y0 = (0,1,0) and z0 = x cross y0 = (1,0,0).
        let r = viewpoint_params_to_matrix(&-Vector3::z(), 0.0);
        let expected = Matrix3::from_columns(&[-Vector3::z(), Vector3::y(), Vector3::x()]);
        assert!((r - expected).abs().max() < 1e-12, "{r}");
        // towards = (1,1,0)/sqrt2, angle pi/6: y0 = (-1,1,0)/sqrt2, z0 = (0,0,1).
        let h = 0.5f64.sqrt();
        let (s, c) = (0.5, 3f64.sqrt() / 2.0);
        let r = viewpoint_params_to_matrix(&Vector3::new(1.0, 1.0, 0.0), std::f64::consts::FRAC_PI_6);
        let expected = Matrix3::from_columns(&[
            Vector3::new(h, h, 0.0),
            Vector3::new(-h * c, h * c, s),
            Vector3::new(h * s, -h * s, c),
        ]);
        assert!((r - expected).abs().max() < 1e-12, "{r}");
    }

    #[test]
    fn grasp_rotations_approach_against_the_view_and_are_rotations() {
        let views = grasp_views(GRASPNET_VIEWS);
        for (i, v) in views.iter().enumerate().step_by(7) {
            let r = grasp_rotation(v, grasp_angle(i % 12, 12));
            let m = r.matrix();
            assert!((m.transpose() * m - Matrix3::identity()).abs().max() < 1e-12);
            assert!((m.determinant() - 1.0).abs() < 1e-12);
            assert!((m.column(0) + v).norm() < 1e-12, "approach = -view");
            assert_eq!(nearest_view(&views, &(r * Vector3::x())), Some(i));
        }
        assert!((grasp_angle(6, 12) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
