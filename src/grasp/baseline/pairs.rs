//! Observed pairs: the grasps of one antipodal contact pair, one per approach angle about the closing axis.

use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};

use super::score::scored_grasp;
use super::{BaselinePredictor, Candidate};
use crate::geometry::knn::KnnIndex;

impl BaselinePredictor {
    /// The grasps of one contact pair: one per approach angle about the closing axis.
    pub(super) fn grasps_for_pair(
        &self,
        points: &[Point3<f32>],
        index: &KnnIndex,
        viewpoint: &Point3<f64>,
        [i, j]: [usize; 2],
        quality: f32,
        cos_cone: f32,
    ) -> Vec<Candidate> {
        let c = &self.config;
        let (p1, p2) = (points[i].cast::<f64>(), points[j].cast::<f64>());
        let centre = nalgebra::center(&p1, &p2);
        let span = (p2 - p1).norm();
        let closing = (p2 - p1) / span;
        let width = span + c.width_margin;
        let Some(view) = (centre - viewpoint).try_normalize(1e-9) else { return Vec::new() };
        // The approach nearest the view ray that is perpendicular to the closing axis.
        let base = (view - closing * view.dot(&closing)).try_normalize(0.1).unwrap_or_else(|| {
            closing.cross(&Vector3::x()).try_normalize(1e-6).unwrap_or_else(|| closing.cross(&Vector3::y()))
        });
        let antipodal = ((quality - cos_cone) / (1.0 - cos_cone)).clamp(0.0, 1.0) as f64;
        let [min_depth, max_depth] = c.depth_range;
        let (half_w, half_h) = (width / 2.0, c.height / 2.0);
        // Everything the fingers could enclose at any depth, gathered once for all angles.
        let back = (max_depth - c.reach).max(c.finger_length - c.reach);
        let radius = (half_w * half_w + half_h * half_h + back.max(c.reach).powi(2)).sqrt();
        let near: Vec<Vector3<f64>> =
            index.within(&centre.cast(), radius as f32).into_iter().map(|k| points[k].cast::<f64>() - centre).collect();
        let axis = Unit::new_unchecked(closing);
        c.approach_angles_deg
            .iter()
            .map(|angle| {
                let approach = Rotation3::from_axis_angle(&axis, angle.to_radians()) * base;
                let binormal = approach.cross(&closing);
                // Grasp-frame coordinates about the contacts' centre (x approach, y closing).
                let local = |v: &Vector3<f64>| (v.dot(&approach), v.dot(&closing), v.dot(&binormal));
                let mut entry = 0.0_f64;
                let mut support = 0usize;
                for v in &near {
                    let (x, y, z) = local(v);
                    if z.abs() >= half_h || y.abs() >= span / 2.0 {
                        continue;
                    }
                    // The first surface the fingers meet along the approach, within reach.
                    if x < entry && x >= c.reach - max_depth {
                        entry = x;
                    }
                    if x <= c.reach && x >= c.reach - c.finger_length {
                        support += 1;
                    }
                }
                let depth = (c.reach - entry).clamp(min_depth, max_depth);
                let point = centre + approach * (c.reach - depth);
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[approach, closing, binormal]));
                let support = (support as f64 / c.support_points as f64).min(1.0);
                let alignment = approach.dot(&view).max(0.0);
                let grasp = scored_grasp(c, &point, &rotation, width, depth, [antipodal, support, alignment]);
                Candidate { grasp, contacts: [p1, p2], antipodal, support, alignment, edge: false }
            })
            .collect()
    }
}
