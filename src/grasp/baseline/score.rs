//! The score of a grasp: weighted antipodality, support, approach alignment and clearance.

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion};

use super::{BaselineConfig, Grasp};

/// A grasp at `point` with frame `rotation`, scored by the weighted antipodality, support and
/// approach alignment (`parts`) plus the clearance the opening leaves the jaw.
pub(super) fn scored_grasp(
    c: &BaselineConfig,
    point: &Point3<f64>,
    rotation: &Rotation3<f64>,
    width: f64,
    depth: f64,
    parts: [f64; 3],
) -> Grasp {
    let [wa, ws, wv, wc] = c.weights;
    let [antipodal, support, alignment] = parts;
    Grasp {
        pose: Isometry3::from_parts(Translation3::from(point.coords), UnitQuaternion::from_rotation_matrix(rotation)),
        width,
        height: c.height,
        depth,
        score: wa * antipodal + ws * support + wv * alignment + wc * (1.0 - width / c.max_opening),
        object: None,
    }
}
