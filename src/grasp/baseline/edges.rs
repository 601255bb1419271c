//! Edge grasps: contacts inferred where a surface seen from above drops away, and where to seed them.

use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};

use super::profile::profile;
use super::score::scored_grasp;
use super::{BaselinePredictor, Candidate};
use crate::geometry::knn::KnnIndex;

/// How far past the widest opening an edge grasp looks for the surface beyond an edge, m.
pub(super) const LOOK_PAST_EDGE: f64 = 0.03;
/// A drop this deep past an edge is a clear edge (full quality; half at half of it), m.
const CLEAR_DROP: f64 = 0.04;
/// Cell of the grid that tells edge seeds with a deeper surface in reach from the rest, m.
const DROP_GRID_CELL: f32 = 0.01;

impl BaselinePredictor {
    /// Edge grasps at seed `i`: for each closing direction perpendicular to the view ray, the
    /// profile of the cloud along the closing line (a strip as tall as the fingers) is
    /// followed from the seed both ways while it stays one surface (no gap over `edge_gap`,
    /// no depth step over `edge_step`). Where it ends by dropping away or going unseen, a
    /// finger can pass; where it ends by rising, the finger would hit it and the direction
    /// is dropped. The ends are the inferred contacts; the jaw comes down the view ray.
    pub(super) fn edge_grasps_at(
        &self,
        points: &[Point3<f32>],
        index: &KnnIndex,
        viewpoint: &Point3<f64>,
        i: usize,
    ) -> Vec<Candidate> {
        let c = &self.config;
        let seed = points[i].cast::<f64>();
        let Some(approach) = (seed - viewpoint).try_normalize(1e-9) else { return Vec::new() };
        let e1 = approach
            .cross(&Vector3::x())
            .try_normalize(1e-3)
            .unwrap_or_else(|| approach.cross(&Vector3::y()).normalize());
        let e2 = approach.cross(&e1);
        let max_width = c.max_opening - c.width_margin;
        // (depth along the approach, e1, e2) of every point the jaw could span from the seed,
        // and a margin beyond, where the surface past an edge (across a shadow) is seen.
        let radius = max_width + LOOK_PAST_EDGE;
        let near: Vec<[f64; 3]> = index
            .within(&points[i], radius as f32)
            .into_iter()
            .map(|k| {
                let d = points[k].cast::<f64>() - seed;
                [d.dot(&approach), d.dot(&e1), d.dot(&e2)]
            })
            .collect();
        // A narrow profile (a few voxels) so a surface tilted across it reads as one depth.
        let half_h = (1.5 * c.voxel).min(c.height / 2.0);
        // Profiles this far to either side give the silhouette's direction at each end.
        let offset = 2.0 * half_h;
        let cos_cone = 1.0 / (1.0 + c.friction * c.friction).sqrt();
        let mut out = Vec::new();
        for a in 0..c.edge_angles {
            let angle = std::f64::consts::PI * a as f64 / c.edge_angles as f64;
            let (sin, cos) = angle.sin_cos();
            let strip = profile(&near, cos, sin, 0.0, half_h, c.voxel, radius);
            // Follow the surface both ways from the seed's bin (the seed sits at 0).
            let Some(start) = strip.iter().position(|&(y, _)| (y / c.voxel).round() == 0.0) else { continue };
            let Some([(lo, lo_drop), (hi, hi_drop)]) = self.follow(&strip, start) else { continue };
            let span = strip[hi].0 - strip[lo].0;
            if span < c.edge_min_width || span > max_width {
                continue;
            }
            // The same surface on the parallel profiles, from beside the run's middle.
            let middle = (strip[lo].0 + strip[hi].0) / 2.0;
            let depth_at_middle = strip[lo..=hi]
                .iter()
                .min_by(|p, q| (p.0 - middle).abs().total_cmp(&(q.0 - middle).abs()))
                .map_or(0.0, |p| p.1);
            let ends_beside = |side: f64| -> Option<[f64; 2]> {
                let beside = profile(&near, cos, sin, side * offset, half_h, c.voxel, radius);
                let start = beside
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| (p.1 - depth_at_middle).abs() <= c.edge_step && (p.0 - middle).abs() <= c.edge_gap)
                    .min_by(|(_, p), (_, q)| (p.0 - middle).abs().total_cmp(&(q.0 - middle).abs()))?
                    .0;
                let [(l, _), (h, _)] = self.follow(&beside, start)?;
                Some([beside[l].0, beside[h].0])
            };
            let (Some(left), Some(right)) = (ends_beside(-1.0), ends_beside(1.0)) else { continue };
            // Cosine between each end's silhouette normal (in the plane across the approach)
            // and the closing line: the 2D friction-cone test on the unseen sides.
            let end_cos = |d: f64| 1.0 / (1.0 + (d / (2.0 * offset)).powi(2)).sqrt();
            let q = end_cos(right[0] - left[0]).min(end_cos(right[1] - left[1]));
            if q < cos_cone {
                continue;
            }
            let fit = (q - cos_cone) / (1.0 - cos_cone);
            let quality = |drop: f64| (drop / CLEAR_DROP).min(1.0);
            let antipodal = c.edge_antipodal * fit * (quality(lo_drop) + quality(hi_drop)) / 2.0;
            let run = &strip[lo..=hi];
            let top = run.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let bottom = run.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            // The fingertips reach `edge_min_depth` past the lower of the two edges at least, and
            // `edge_depth` below the top and `reach` past the run's lowest point where there is
            // room: they stay `edge_clearance` above the surface beyond either edge (the floor
            // under a low object, a lower neighbour). Depths below the top, along the view ray.
            let needed = strip[lo].1.max(strip[hi].1) - top + c.edge_min_depth;
            let room = (strip[lo].1 + lo_drop).min(strip[hi].1 + hi_drop) - top - c.edge_clearance;
            let wanted = (bottom - top + c.reach).max(c.edge_depth).max(needed);
            let closing = e1 * cos + e2 * sin;
            let point = seed + approach * top + closing * middle;
            let [min_depth, max_depth] = c.depth_range;
            let contact = |(y, x): (f64, f64)| seed + approach * x + closing * y;
            let support = (run.len() as f64 / c.support_points as f64).min(1.0);
            let depth = wanted.min(room).clamp(min_depth, max_depth);
            if depth < needed - 1e-9 || depth > room + 1e-9 {
                continue;
            }
            // Tilted approaches turn about the closing line through the fingertips: the tips
            // stay where the view-ray grasp puts them while fingers and palm lean away (from a
            // bin wall beside the object, say); the fingers' lower edges, half the grasp height
            // off the tip line, dip by that much times the tilt's sine.
            let tips = point + approach * depth;
            let axis = Unit::new_unchecked(closing);
            for tilt in &c.approach_angles_deg {
                let (sin_t, cos_t) = tilt.to_radians().sin_cos();
                if depth + c.height / 2.0 * sin_t.abs() > room + 1e-9 {
                    continue;
                }
                let tilted = Rotation3::from_axis_angle(&axis, tilt.to_radians()) * approach;
                let point = tips - tilted * depth;
                let binormal = tilted.cross(&closing);
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[tilted, closing, binormal]));
                // The approach's cosine with the view ray through the seed.
                let alignment = cos_t.max(0.0);
                let grasp =
                    scored_grasp(c, &point, &rotation, span + c.width_margin, depth, [antipodal, support, alignment]);
                out.push(Candidate {
                    grasp,
                    contacts: [contact(strip[lo]), contact(strip[hi])],
                    antipodal,
                    support,
                    alignment,
                    edge: true,
                });
            }
        }
        out
    }
}

/// Whether each point has a point at least `drop` deeper than itself within about `radius`
/// across the view (depths along the view ray through the cloud's centroid) and lies at least
/// `border` inside the cloud's extent across the view: the deepest point of each cell of a grid
/// across the view, spread over a square window of half-side `radius` (a superset of the disc:
/// a seed is kept rather than lost).
pub(super) fn deeper_within(
    points: &[Point3<f32>],
    viewpoint: &Point3<f32>,
    radius: f32,
    drop: f32,
    border: f32,
) -> Vec<bool> {
    if points.is_empty() {
        return Vec::new();
    }
    let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / points.len() as f32;
    let down = (Point3::from(centroid) - viewpoint).try_normalize(1e-6).unwrap_or_else(|| -Vector3::z());
    let u = down.cross(&Vector3::x()).try_normalize(1e-3).unwrap_or_else(|| down.cross(&Vector3::y()).normalize());
    let w = down.cross(&u);
    let local: Vec<[f32; 3]> = points
        .iter()
        .map(|p| {
            let d = p - viewpoint;
            [d.dot(&u), d.dot(&w), d.dot(&down)]
        })
        .collect();
    let (lo, hi) = local.iter().fold(([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]), |(lo, hi), q| {
        ([lo[0].min(q[0]), lo[1].min(q[1])], [hi[0].max(q[0]), hi[1].max(q[1])])
    });
    // Coarser cells for clouds spread wider than a few metres: the grid stays small.
    let mut cell = DROP_GRID_CELL;
    let dims = loop {
        let dims = [0, 1].map(|k| ((hi[k] - lo[k]) / cell) as usize + 1);
        if dims[0] * dims[1] <= 1 << 20 {
            break dims;
        }
        cell *= 2.0;
    };
    let index = |q: &[f32; 3]| {
        let [a, b] = [0, 1].map(|k| (((q[k] - lo[k]) / cell) as usize).min(dims[k] - 1));
        a + dims[0] * b
    };
    let mut deepest = vec![f32::NEG_INFINITY; dims[0] * dims[1]];
    for q in &local {
        let slot = &mut deepest[index(q)];
        *slot = slot.max(q[2]);
    }
    // A separable running maximum: along a, then along b.
    let half = (radius / cell).ceil() as usize;
    let spread = |values: &[f32], stride: usize, len: usize, lines: usize, step: usize| {
        let mut out = values.to_vec();
        for line in 0..lines {
            let at = |k: usize| line * step + k * stride;
            for k in 0..len {
                let (from, to) = (k.saturating_sub(half), (k + half).min(len - 1));
                out[at(k)] = (from..=to).map(|j| values[at(j)]).fold(f32::NEG_INFINITY, f32::max);
            }
        }
        out
    };
    let along_a = spread(&deepest, 1, dims[0], dims[1], dims[0]);
    let around = spread(&along_a, dims[0], dims[1], dims[0], 1);
    let inside = |q: &[f32; 3]| (0..2).all(|k| q[k] - lo[k] >= border && hi[k] - q[k] >= border);
    local.iter().map(|q| inside(q) && around[index(q)] - q[2] >= drop).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PointCloud;
    use crate::grasp::baseline::BaselineConfig;
    use crate::grasp::predictor::Observation;

    /// A floor at z = 0 seen from 1 m above on a 4 mm grid, with a 4 cm block's top at z = 0.04
    /// on x, y in 0..0.04.
    fn floor_and_block() -> Vec<Point3<f32>> {
        let mut points = Vec::new();
        for i in -50..50 {
            for j in -50..50 {
                let (x, y) = (0.004 * i as f32, 0.004 * j as f32);
                let on_block = (0.0..0.04).contains(&x) && (0.0..0.04).contains(&y);
                points.push(Point3::new(x, y, if on_block { 0.04 } else { 0.0 }));
            }
        }
        points
    }

    #[test]
    fn edge_seeds_need_a_deeper_surface_in_reach_and_lie_inside_the_cloud() {
        let points = floor_and_block();
        let viewpoint = Point3::new(0.0, 0.0, 1.0);
        let deeper = deeper_within(&points, &viewpoint, 0.1, 0.007, 0.012);
        let at = |x: f32, y: f32| {
            let k = points.iter().position(|p| (p.x - x).abs() < 1e-4 && (p.y - y).abs() < 1e-4).unwrap();
            deeper[k]
        };
        assert!(at(0.02, 0.02), "the block's top has the floor in reach");
        assert!(!at(-0.1, -0.1) && !at(0.12, 0.0), "the floor has nothing deeper");
        // The block itself is no deeper surface for the floor beside it.
        assert!(!at(-0.008, 0.02));
        // A block top at the cloud's border (within 12 mm of its extent) is no seed either.
        let mut border = points.clone();
        border.iter_mut().filter(|p| p.x > 0.19).for_each(|p| p.z = 0.04);
        let deeper = deeper_within(&border, &viewpoint, 0.1, 0.007, 0.012);
        assert!(border.iter().zip(&deeper).all(|(p, d)| !(*d && p.x > 0.18)));
        assert!(deeper_within(&[], &viewpoint, 0.1, 0.007, 0.012).is_empty());
        // One point: nothing deeper, and no panic on a degenerate grid.
        assert_eq!(deeper_within(&[Point3::origin()], &viewpoint, 0.1, 0.0, 0.0), vec![true]);
    }

    #[test]
    fn edge_grasps_leave_the_floor_out_and_lean_about_the_fingertips() {
        let cloud = PointCloud::from_points(floor_and_block());
        let viewpoint = Point3::new(0.02, 0.02, 1.0);
        let config = BaselineConfig::default();
        let predictor = BaselinePredictor::new(config.clone()).unwrap();
        let (candidates, stats) = predictor.sample(&Observation::new(&cloud, viewpoint)).unwrap();
        // Only the block's top (100 voxels) is seeded, not the 10 000 of the floor.
        assert!(stats.edge_seeds > 0 && stats.edge_seeds <= 100, "{stats:?}");
        assert!(!candidates.is_empty());
        let tips = |c: &Candidate| c.grasp.pose.translation.vector + c.grasp.approach() * c.grasp.depth;
        for c in candidates.iter().filter(|c| c.edge) {
            // The fingertips stop edge_clearance above the floor, or higher.
            assert!(tips(c).z >= config.edge_clearance - 1e-3, "tips at {:?}", tips(c));
            // The view-ray grasp's point is on the block's top.
            if c.alignment > 0.999 {
                assert!(c.grasp.pose.translation.z > 0.039, "grasp point {:?}", c.grasp.pose.translation);
            }
        }
        // Each tilt of one chord keeps the fingertips where the view-ray grasp puts them.
        let upright = candidates.iter().find(|c| c.edge && c.alignment > 0.999).unwrap();
        let tilted: Vec<&Candidate> =
            candidates.iter().filter(|c| c.edge && c.contacts == upright.contacts && c.alignment < 0.99).collect();
        assert!(!tilted.is_empty(), "no tilted variant of {upright:?}");
        for c in tilted {
            assert!((tips(c) - tips(upright)).norm() < 1e-9);
            assert!(c.grasp.closing().dot(&upright.grasp.closing()) > 1.0 - 1e-9);
            assert!(c.grasp.score < upright.grasp.score, "a tilt scores below the view-ray grasp");
        }
    }
}
