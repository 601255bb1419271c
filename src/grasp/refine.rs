//! Turning a grasp about its approach to the narrowest cut of the cloud between its fingers,
//! and centring it there: a model-free refinement of a predictor's in-plane angle and position.
//!
//! Seen along the approach, the fingers close across a band as tall as the fingers. The part of
//! the cloud in that band that is contiguous with the grasp point (gaps shorter than
//! [`GAP`]) is what the fingers will meet; its extent along the closing axis is the opening
//! the grasp needs. Across a box, a lying cylinder or any elongated part, that extent is least
//! when the closing axis is square to the sides, where the contacts' normals oppose: the
//! narrowest cut is the antipodal one. Each grasp is turned, within `range` of its own angle,
//! to the angle of the narrowest cut (kept where no angle beats its own by [`MIN_GAIN`]),
//! and optionally moved along its closing axis to the middle of that cut; a tip clearance also
//! cuts the depth back where the open fingers would come down on a lower surface (the floor).

use nalgebra::{Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rayon::prelude::*;

use super::Grasp;
use super::gripper::JawGripper;
use crate::geometry::knn::KnnIndex;

/// Largest gap between neighbouring points along the cut that still counts as one surface, metres.
const GAP: f64 = 0.006;
/// Angle step of the search, degrees.
const STEP_DEG: f64 = 2.5;
/// How much narrower (metres) a turned cut must be than the grasp's own to replace it.
const MIN_GAIN: f64 = 0.002;
/// How far behind the grasp point (against the approach) the band starts, metres.
const BEHIND: f64 = 0.01;
/// How far beyond the grasp point the band reaches, metres: the surface at the grasp point,
/// not the floor below a low object.
const CUT_DEPTH: f64 = 0.01;
/// The shallowest depth a clearance cuts back to, metres.
const MIN_DEPTH: f64 = 0.005;

/// How grasps are refined.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Refinement {
    /// Largest turn about the approach, degrees (0: the angle is kept).
    pub range_deg: f64,
    /// Whether the grasp is moved along its closing axis to the middle of its cut.
    pub centre: bool,
    /// When set, the depth is cut back so the fingertips stop this far (metres) short of the
    /// first surface under the fingers beyond the cut (the floor beside a low object).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_clearance: Option<f64>,
}

/// The extent `(low, high)` along `closing` of the points in the band (`|q . height| <
/// half_height`, `-BEHIND < q . approach < depth`) contiguous with the grasp point, `None` when
/// the band holds nothing within `reach` of it.
fn cut(
    local: &[Vector3<f64>],
    approach: &Vector3<f64>,
    closing: &Vector3<f64>,
    height: &Vector3<f64>,
    half_height: f64,
    depth: f64,
    reach: f64,
) -> Option<(f64, f64)> {
    let mut along: Vec<f64> = local
        .iter()
        .filter(|q| {
            let a = q.dot(approach);
            a > -BEHIND && a < depth && q.dot(height).abs() < half_height
        })
        .map(|q| q.dot(closing))
        .filter(|s| s.abs() <= reach)
        .collect();
    if along.is_empty() {
        return None;
    }
    along.sort_by(f64::total_cmp);
    // Start from the point nearest the grasp point and grow while the gaps stay small.
    let start = along.iter().enumerate().min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?.0;
    if along[start].abs() > GAP {
        return None;
    }
    let (mut lo, mut hi) = (start, start);
    while lo > 0 && along[lo] - along[lo - 1] <= GAP {
        lo -= 1;
    }
    while hi + 1 < along.len() && along[hi + 1] - along[hi] <= GAP {
        hi += 1;
    }
    Some((along[lo], along[hi]))
}

/// `grasp` turned and centred by `how` on the points near it (`local`: points minus the grasp
/// point, in the cloud's frame), with fingers `finger` thick.
fn refine_one(grasp: &Grasp, local: &[Vector3<f64>], how: Refinement, finger: f64) -> Grasp {
    let reach = grasp.width / 2.0 + finger;
    let rotation = grasp.pose.rotation.to_rotation_matrix();
    let (approach, closing, height) = (rotation * Vector3::x(), rotation * Vector3::y(), rotation * Vector3::z());
    let half_height = grasp.height / 2.0;
    let steps = (how.range_deg / STEP_DEG).floor() as i32;
    let turned = |k: i32| {
        let angle = (f64::from(k) * STEP_DEG).to_radians();
        let (s, c) = angle.sin_cos();
        (angle, closing * c + height * s, height * c - closing * s)
    };
    let width_at = |k: i32| {
        let (_, y, z) = turned(k);
        cut(local, &approach, &y, &z, half_height, grasp.depth.min(CUT_DEPTH), reach)
    };
    let Some(own) = width_at(0) else { return *grasp };
    let span = |(low, high): (f64, f64)| high - low;
    let mut best = (0, own);
    for k in (-steps..=steps).filter(|&k| k != 0) {
        if let Some(extent) = width_at(k) {
            let margin = if best.0 == 0 { MIN_GAIN } else { 0.0 };
            if span(extent) < span(best.1) - margin {
                best = (k, extent);
            }
        }
    }
    let (angle, y, z) = turned(best.0);
    let mut pose = grasp.pose;
    let turn = Rotation3::from_axis_angle(&Unit::new_normalize(approach), angle);
    pose.rotation = UnitQuaternion::from_rotation_matrix(&(turn * rotation));
    let (low, high) = best.1;
    let middle = if how.centre { (low + high) / 2.0 } else { 0.0 };
    pose.translation = Translation3::from(pose.translation.vector + y * middle);
    let depth = match how.tip_clearance {
        None => grasp.depth,
        Some(clearance) => {
            // The first surface beyond the grasp point in the open fingers' columns.
            let inner = grasp.width / 2.0;
            let floor = local
                .iter()
                .filter(|q| q.dot(&z).abs() < half_height)
                .filter(|q| {
                    let off = (q.dot(&y) - middle).abs();
                    off > inner && off < inner + finger
                })
                .map(|q| q.dot(&approach))
                .filter(|&a| a > 0.0)
                .fold(f64::INFINITY, f64::min);
            grasp.depth.min((floor - clearance).max(MIN_DEPTH))
        }
    };
    Grasp { pose, depth, ..*grasp }
}

/// Every grasp of `grasps` refined by `how` against `cloud` (finite points, the grasps' frame).
pub fn refine(grasps: &[Grasp], cloud: &[Point3<f32>], how: Refinement) -> Vec<Grasp> {
    let Ok(index) = KnnIndex::new(cloud) else { return grasps.to_vec() };
    // The fingers graspnet-baseline's filter and graspnetAPI's evaluation test.
    let finger = JawGripper::graspnet().finger_thickness;
    grasps
        .par_iter()
        .map(|g| {
            let reach = g.width / 2.0 + finger;
            let radius = (reach * reach + (g.depth + BEHIND).powi(2) + g.height * g.height).sqrt() + finger;
            let centre = g.pose.translation.vector;
            let query = Point3::from(centre.cast::<f32>());
            let local: Vec<Vector3<f64>> = index
                .within(&query, radius as f32)
                .into_iter()
                .map(|i| cloud[i].coords.cast::<f64>() - centre)
                .collect();
            refine_one(g, &local, how, finger)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Matrix3};

    /// The visible top of a `size` box (x, y extents) whose top is at `top`, and the floor
    /// around it at z = 0, as a scanner straight above sees them (2 mm grid).
    fn box_on_floor(size: [f32; 2], top: f32) -> Vec<Point3<f32>> {
        let mut cloud = Vec::new();
        for i in -50..=50 {
            for j in -50..=50 {
                let (x, y) = (i as f32 * 0.002, j as f32 * 0.002);
                let on_box = x.abs() <= size[0] / 2.0 && y.abs() <= size[1] / 2.0;
                cloud.push(Point3::new(x, y, if on_box { top } else { 0.0 }));
            }
        }
        cloud
    }

    /// A grasp from straight above at `at`, closing along the horizontal at `angle_deg` from x.
    fn top_down(at: [f64; 3], angle_deg: f64, depth: f64) -> Grasp {
        let (s, c) = angle_deg.to_radians().sin_cos();
        let (approach, closing) = (Vector3::new(0.0, 0.0, -1.0), Vector3::new(c, s, 0.0));
        let rotation =
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[approach, closing, approach.cross(&closing)]));
        Grasp {
            pose: Isometry3::from_parts(
                Translation3::new(at[0], at[1], at[2]),
                UnitQuaternion::from_rotation_matrix(&rotation),
            ),
            width: 0.05,
            height: 0.02,
            depth,
            score: 1.0,
            object: None,
        }
    }

    fn closing_angle_deg(g: &Grasp) -> f64 {
        let y = g.closing();
        y.y.atan2(y.x).to_degrees()
    }

    const TURN: Refinement = Refinement { range_deg: 15.0, centre: false, tip_clearance: None };

    #[test]
    fn a_grasp_across_a_bar_turns_square_to_its_sides() {
        let cloud = box_on_floor([0.03, 0.12], 0.03);
        for start in [-12.0, -7.5, 10.0] {
            let refined = refine(&[top_down([0.0, 0.0, 0.03], start, 0.02)], &cloud, TURN)[0];
            let angle = closing_angle_deg(&refined);
            assert!(angle.abs() <= STEP_DEG / 2.0 + 1e-9, "from {start} deg: {angle} deg");
            assert_eq!(refined.pose.translation, top_down([0.0, 0.0, 0.03], start, 0.02).pose.translation);
        }
        // Out of range: a grasp 40 deg off may turn at most 15 deg.
        let far = refine(&[top_down([0.0, 0.0, 0.03], 40.0, 0.02)], &cloud, TURN)[0];
        assert!(closing_angle_deg(&far) >= 25.0 - 1e-9, "{}", closing_angle_deg(&far));
    }

    #[test]
    fn a_round_top_keeps_the_predicted_angle() {
        // A disc's top in rings 1 mm apart, points 1 mm apart along each: as wide every way.
        let mut cloud: Vec<Point3<f32>> =
            box_on_floor([0.2, 0.2], 0.0).into_iter().filter(|p| p.x.hypot(p.y) > 0.021).collect();
        for ring in 0..=20 {
            let r = ring as f32 * 0.001;
            let count = ((std::f32::consts::TAU * r / 0.001).ceil() as usize).max(1);
            cloud.extend((0..count).map(|i| {
                let (s, c) = (std::f32::consts::TAU * i as f32 / count as f32).sin_cos();
                Point3::new(r * c, r * s, 0.03)
            }));
        }
        let grasp = top_down([0.0, 0.0, 0.03], 10.0, 0.02);
        let refined = refine(&[grasp], &cloud, TURN)[0];
        assert!((closing_angle_deg(&refined) - 10.0).abs() < 1e-9, "{}", closing_angle_deg(&refined));
    }

    #[test]
    fn centring_moves_an_off_centre_grasp_to_the_middle_of_the_cut() {
        let cloud = box_on_floor([0.03, 0.12], 0.03);
        let how = Refinement { centre: true, ..TURN };
        let refined = refine(&[top_down([0.008, 0.01, 0.03], 0.0, 0.02)], &cloud, how)[0];
        let t = refined.pose.translation.vector;
        assert!(t.x.abs() < 0.0015 && (t.y - 0.01).abs() < 1e-9 && (t.z - 0.03).abs() < 1e-9, "{t:?}");
        let kept = refine(&[top_down([0.008, 0.01, 0.03], 0.0, 0.02)], &cloud, TURN)[0];
        assert!((kept.pose.translation.vector.x - 0.008).abs() < 1e-9, "without centring it stays");
    }

    #[test]
    fn a_tip_clearance_cuts_back_only_depths_that_reach_the_floor() {
        let cloud = box_on_floor([0.03, 0.12], 0.03);
        let how = Refinement { tip_clearance: Some(0.005), ..TURN };
        // The floor is 0.03 below the top: a 0.04 depth stops 0.005 short of it, 0.02 stays.
        let deep = refine(&[top_down([0.0, 0.0, 0.03], 0.0, 0.04)], &cloud, how)[0];
        assert!((deep.depth - 0.025).abs() < 1e-6, "{}", deep.depth);
        let shallow = refine(&[top_down([0.0, 0.0, 0.03], 0.0, 0.02)], &cloud, how)[0];
        assert_eq!(shallow.depth, 0.02);
    }

    #[test]
    fn nothing_near_a_grasp_leaves_it_as_it_came() {
        let grasp = top_down([0.0, 0.0, 0.03], 10.0, 0.02);
        let how = Refinement { range_deg: 15.0, centre: true, tip_clearance: Some(0.005) };
        assert_eq!(refine(&[grasp], &[], how), vec![grasp]);
        assert_eq!(refine(&[grasp], &[Point3::new(1.0, 1.0, 1.0)], how), vec![grasp]);
    }
}
