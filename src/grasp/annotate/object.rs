//! Annotating one object mesh: grasp points by farthest-point sampling on a dense surface
//! sample, and for each point every (view, angle, depth) candidate closed along its grasp y
//! with [`MeshShape::close_fingers`] and scored with [`friction_level`].
//!
//! The closing line of a candidate runs through `point + depth * approach`: the grasp point
//! is the grasp frame's origin and the fingertips reach `depth` beyond it (GraspNet's
//! convention), so the fingers close `depth` deep along the approach.

use indicatif::ProgressBar;
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::AnnotateError;
use super::grid::{LabelParams, ObjectLabels, quantise_width};
use crate::geometry::TriMesh;
use crate::geometry::sampling::{farthest_point_indices, sample_surface};
use crate::grasp::contact::{MeshShape, friction_level};
use crate::grasp::views::{approach_frame, grasp_angle, grasp_views};

/// Dense surface samples per grasp point that farthest-point sampling chooses from.
const DENSE_PER_POINT: usize = 16;
/// Fewest dense samples, so small objects still get well-spread points.
const DENSE_MIN: usize = 2000;

/// Per view the grasp frame at angle 0 (`[approach, y0, z0]`), per angle its (sin, cos).
pub(crate) struct GridFrames {
    pub views: Vec<[Vector3<f64>; 3]>,
    pub angles: Vec<(f64, f64)>,
}

impl GridFrames {
    pub fn new(params: &LabelParams) -> Self {
        let views = grasp_views(params.views).iter().map(|v| approach_frame(&-v)).collect();
        let angles = (0..params.angles).map(|j| grasp_angle(j, params.angles).sin_cos()).collect();
        Self { views, angles }
    }
}

/// The grasp points of `mesh`: `params.point_count(area)` of them by farthest-point sampling.
pub fn grasp_points(mesh: &TriMesh, params: &LabelParams) -> Vec<Point3<f32>> {
    let count = params.point_count(mesh.surface_area());
    let dense = sample_surface(mesh, (count * DENSE_PER_POINT).max(DENSE_MIN), params.seed);
    farthest_point_indices(&dense, count).into_iter().map(|i| dense[i]).collect()
}

/// Fills one grasp point's candidates (`levels`, `widths`: `params.per_point()` long each).
pub(crate) fn annotate_point(
    shape: &MeshShape,
    point: &Point3<f32>,
    frames: &GridFrames,
    params: &LabelParams,
    levels: &mut [u8],
    widths: &mut [u8],
) {
    let p = point.cast::<f64>();
    let mut i = 0;
    for [approach, y0, z0] in &frames.views {
        for &(s, c) in &frames.angles {
            let closing = y0 * c + z0 * s;
            for &depth in &params.depths {
                let centre = p + approach * depth;
                let label = shape.close_fingers(&centre, &closing, params.max_width).and_then(|pair| {
                    let width = pair.width();
                    let level = friction_level(pair.min_friction(), &params.friction)?;
                    (width <= params.max_width).then(|| (level as u8 + 1, quantise_width(width)))
                });
                (levels[i], widths[i]) = label.unwrap_or((0, 0));
                i += 1;
            }
        }
    }
}

/// The labels of one object mesh (object frame), grasp points in parallel. `id` names the
/// object in errors; `progress` advances by one per grasp point.
pub fn annotate_object(
    id: &str,
    mesh: &TriMesh,
    params: &LabelParams,
    progress: Option<&ProgressBar>,
) -> Result<ObjectLabels, AnnotateError> {
    params.check()?;
    let shape = MeshShape::new(mesh).map_err(|error| AnnotateError::Shape { id: id.into(), error })?;
    let area = mesh.surface_area();
    if !(area.is_finite() && area > 0.0) {
        return Err(AnnotateError::Mesh {
            id: id.into(),
            reason: format!("surface area {area} m^2 cannot be sampled"),
        });
    }
    let points = grasp_points(mesh, params);
    let n = params.per_point();
    let (mut levels, mut widths) = (vec![0u8; points.len() * n], vec![0u8; points.len() * n]);
    let frames = GridFrames::new(params);
    levels.par_chunks_mut(n).zip(widths.par_chunks_mut(n)).zip(&points).for_each(|((l, w), p)| {
        annotate_point(&shape, p, &frames, params, l, w);
        if let Some(bar) = progress {
            bar.inc(1);
        }
    });
    Ok(ObjectLabels { params: params.clone(), points, levels, widths })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    fn params() -> LabelParams {
        LabelParams {
            point_spacing: 0.01,
            max_points: 40,
            views: 40,
            angles: 6,
            depths: vec![0.01, 0.02, 0.03],
            max_width: 0.1,
            friction: (1..=12).map(|i| f64::from(i) / 10.0).collect(),
            seed: 3,
        }
    }

    /// A closed cylinder about z: `n` side facets, radius `r`, half height `h`.
    fn cylinder(r: f32, h: f32, n: u32) -> TriMesh {
        let mut vertices = vec![Point3::new(0.0, 0.0, -h), Point3::new(0.0, 0.0, h)];
        for i in 0..n {
            let a = std::f32::consts::TAU * i as f32 / n as f32;
            vertices.push(Point3::new(r * a.cos(), r * a.sin(), -h));
            vertices.push(Point3::new(r * a.cos(), r * a.sin(), h));
        }
        let (lo, hi) = (|i: u32| 2 + 2 * (i % n), |i: u32| 3 + 2 * (i % n));
        let mut triangles = Vec::new();
        for i in 0..n {
            triangles.extend([
                [lo(i), lo(i + 1), hi(i + 1)],
                [lo(i), hi(i + 1), hi(i)],
                [0, lo(i + 1), lo(i)],
                [1, hi(i), hi(i + 1)],
            ]);
        }
        TriMesh::new(vertices, triangles)
    }

    /// Walks every candidate of `labels` whose closing line's centre lies well inside the
    /// solid, with the closed-form exit (distance, outward normal) along a direction.
    fn check_candidates(
        labels: &ObjectLabels,
        inside: impl Fn(&Point3<f64>) -> bool,
        exit: impl Fn(&Point3<f64>, &Vector3<f64>) -> Option<(f64, Vector3<f64>)>,
        mu_slack: f64,
    ) -> (usize, usize) {
        let p = &labels.params;
        let frames = GridFrames::new(p);
        let (mut checked, mut valid) = (0, 0);
        for (i, point) in labels.points.iter().enumerate() {
            for (v, [a, y0, z0]) in frames.views.iter().enumerate() {
                for (j, &(s, c)) in frames.angles.iter().enumerate() {
                    let y = y0 * c + z0 * s;
                    for (k, &depth) in p.depths.iter().enumerate() {
                        let centre = point.cast::<f64>() + a * depth;
                        if !inside(&centre) {
                            continue;
                        }
                        let (Some((t1, n1)), Some((t2, n2))) = (exit(&centre, &y), exit(&centre, &-y)) else {
                            continue;
                        };
                        // Each finger starts max_width / 2 from the centre: one that starts inside grasps nothing.
                        let half = p.max_width / 2.0;
                        if (t1 - half).abs() < 1e-4 || (t2 - half).abs() < 1e-4 {
                            continue;
                        }
                        if t1 > half || t2 > half {
                            assert_eq!(labels.level(i, v, j, k), 0, "a finger starts inside: point {i} view {v}");
                            checked += 1;
                            continue;
                        }
                        // The smallest friction is tan of the larger angle between line and normal.
                        let alpha = n1.dot(&y).abs().min(n2.dot(&y).abs()).clamp(0.0, 1.0).acos();
                        let lo = (alpha - mu_slack).max(0.0).tan();
                        let hi = (alpha + mu_slack).min(1.5).tan();
                        let level = labels.level(i, v, j, k);
                        let allowed = [friction_level(lo, &p.friction), friction_level(hi, &p.friction)]
                            .map(|l| l.map_or(0, |l| l as u8 + 1));
                        let ok = if allowed[1] == 0 {
                            level == 0 || level >= allowed[0] && allowed[0] > 0
                        } else {
                            level >= allowed[0] && level <= allowed[1]
                        };
                        assert!(
                            ok,
                            "point {i} view {v} angle {j} depth {k}: level {level}, closed form {alpha} rad -> {allowed:?}"
                        );
                        if level > 0 {
                            valid += 1;
                            let w = labels.width(i, v, j, k);
                            assert!((w - (t1 + t2)).abs() <= 0.0006 + mu_slack * 0.01, "width {w} vs {}", t1 + t2);
                        }
                        checked += 1;
                    }
                }
            }
        }
        (checked, valid)
    }

    #[test]
    fn box_candidates_need_the_tangent_of_their_tilt_from_the_face_normal() {
        let half = [0.03, 0.02, 0.025];
        let labels = annotate_object("box", &cuboid(half, [0.0; 3]), &params(), None).unwrap();
        assert_eq!(labels.len(), 40);
        let h = Vector3::from(half).cast::<f64>();
        let inside = |c: &Point3<f64>| (0..3).all(|i| c[i].abs() < h[i] - 1e-4);
        // Slab exit: the face reached first; its normal is the axis.
        let exit = |c: &Point3<f64>, d: &Vector3<f64>| {
            (0..3)
                .filter(|&k| d[k].abs() > 1e-12)
                .map(|k| ((h[k] - d[k].signum() * c[k]) / d[k].abs(), Vector3::ith(k, d[k].signum())))
                .min_by(|a, b| a.0.total_cmp(&b.0))
        };
        let (checked, valid) = check_candidates(&labels, inside, exit, 1e-4);
        assert!(checked > 2000 && valid > 500, "only {checked} candidates checked, {valid} valid");
        // Some grasps need no friction (across parallel faces), some more than any level.
        assert!(labels.levels.contains(&1) && labels.levels.contains(&0));
    }

    #[test]
    fn cylinder_candidates_match_the_closed_form_within_the_facet_angle() {
        let (r, h, n) = (0.03f64, 0.04f64, 256);
        let labels = annotate_object("cylinder", &cylinder(r as f32, h as f32, n), &params(), None).unwrap();
        let inside = |c: &Point3<f64>| c.xy().coords.norm() < r - 2e-3 && c.z.abs() < h - 2e-3;
        let exit = |c: &Point3<f64>, d: &Vector3<f64>| {
            let (cxy, dxy) = (c.xy().coords, d.xy());
            let side = (dxy.norm_squared() > 1e-12).then(|| {
                let (qa, qb, qc) = (dxy.norm_squared(), 2.0 * cxy.dot(&dxy), cxy.norm_squared() - r * r);
                let t = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
                let at = cxy + dxy * t;
                (t, Vector3::new(at.x / r, at.y / r, 0.0))
            });
            let cap = (d.z.abs() > 1e-12).then(|| ((h - d.z.signum() * c.z) / d.z.abs(), Vector3::z() * d.z.signum()));
            let hit = match (side, cap) {
                (Some(s), Some(c)) => {
                    if s.0 < c.0 {
                        s
                    } else {
                        c
                    }
                }
                (s, c) => s.or(c)?,
            };
            // Too near the rim to say which surface a faceted finger meets.
            let z = c.z + d.z * hit.0;
            ((h - z.abs()) > 2e-3 || hit.1.z != 0.0).then_some(hit).filter(|_| {
                let at = c + d * hit.0;
                !(at.xy().coords.norm() > r - 2e-3 && (h - at.z.abs()) < 2e-3)
            })
        };
        let facet = std::f64::consts::PI / f64::from(n) + 1e-3;
        let (checked, valid) = check_candidates(&labels, inside, exit, facet);
        assert!(checked > 1000 && valid > 300, "only {checked} candidates checked, {valid} valid");
    }
}
