//! Non-maximum suppression of grasps as graspnetAPI does it: best score first, a grasp is
//! dropped when a kept one lies within a translation and a rotation threshold of it.

use super::Grasp;

/// graspnetAPI's thresholds: 0.03 m and 30 degrees.
pub const NMS_TRANSLATION: f64 = 0.03;
/// graspnetAPI's NMS rotation threshold, degrees.
pub const NMS_ROTATION_DEG: f64 = 30.0;

/// The grasps that survive, best score first. NaN scores sort last.
pub fn nms(grasps: &[Grasp], translation: f64, rotation_deg: f64) -> Vec<Grasp> {
    let mut order: Vec<&Grasp> = grasps.iter().collect();
    order.sort_by(|a, b| b.score.partial_cmp(&a.score).unwrap_or_else(|| a.score.is_nan().cmp(&b.score.is_nan())));
    let mut kept: Vec<Grasp> = Vec::new();
    for g in order {
        if !kept.iter().any(|k| within(k, g, translation, rotation_deg)) {
            kept.push(*g);
        }
    }
    kept
}

/// Whether `a` and `b` are duplicates as NMS judges them: translations closer than
/// `translation` and rotations closer than `rotation_deg`.
pub fn within(a: &Grasp, b: &Grasp, translation: f64, rotation_deg: f64) -> bool {
    (a.pose.translation.vector - b.pose.translation.vector).norm() < translation
        && a.pose.rotation.angle_to(&b.pose.rotation) < rotation_deg.to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};

    fn grasp(xyz: [f64; 3], yaw_deg: f64, score: f64) -> Grasp {
        Grasp {
            pose: Isometry3::new(Vector3::from(xyz), Vector3::z() * yaw_deg.to_radians()),
            width: 0.05,
            height: 0.02,
            depth: 0.02,
            score,
            object: None,
        }
    }

    #[test]
    fn keeps_the_best_of_near_duplicates_and_distinct_grasps() {
        let grasps = [
            grasp([0.0, 0.0, 0.0], 0.0, 0.5),
            grasp([0.01, 0.0, 0.0], 10.0, 0.9), // near the first, better: it wins
            grasp([0.05, 0.0, 0.0], 0.0, 0.3),  // far enough
            grasp([0.0, 0.01, 0.0], 60.0, 0.4), // near, but turned 50-60 degrees away
            grasp([0.0, 0.0, 0.0], f64::NAN, f64::NAN),
        ];
        let kept = nms(&grasps[..4], NMS_TRANSLATION, NMS_ROTATION_DEG);
        let scores: Vec<f64> = kept.iter().map(|g| g.score).collect();
        assert_eq!(scores, [0.9, 0.4, 0.3]);
        assert_eq!(nms(&[], NMS_TRANSLATION, NMS_ROTATION_DEG).len(), 0);
        let with_nan = nms(&[grasps[4], grasps[0]], NMS_TRANSLATION, NMS_ROTATION_DEG);
        assert_eq!(with_nan[0].score, 0.5, "a NaN score never outranks a real one");
    }
}
