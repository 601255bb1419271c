//! The cylinder crop of GraNet's grasp-pose head (graspnet-baseline's `CylinderQueryAndGroup`):
//! around each grasp point, the raw input points inside a cylinder along its approach, in
//! the grasp frame, one crop per gripper depth.
//!
//! # Convention (as the CUDA `query_cylinder_point_kernel`)
//! - Frame: `grasp::views::approach_frame(approach)` (in-plane angle 0): a point p becomes
//!   `R^T (p - c)`, so x runs along the approach, y and z across it; crops hold these local
//!   coordinates in metres, not normalised (`normalize_xyz = False` there).
//! - Inside: `y^2 + z^2 < radius^2` and `-behind < x < depth`, all strict.
//! - Points are taken in input order, the first `samples` inside; when fewer are inside,
//!   the remaining slots repeat the first point found (the kernel fills every slot with it
//!   first). When none is inside we use the grasp point itself (local (0, 0, 0), index
//!   `NO_POINT`): the kernel would leave index 0, an arbitrary scene point.
//! - Non-finite input points are skipped (never inside).

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::GranetError;
use crate::geometry::knn::KnnIndex;
use crate::grasp::views::approach_frame;

/// The index stored for a slot filled with the grasp point itself (an empty cylinder).
pub const NO_POINT: u32 = u32::MAX;

/// The cylinder's shape: `radius` around the approach axis, from `behind` behind the grasp
/// point to each of `depths` ahead of it, `samples` points per crop.
#[derive(Debug, Clone, PartialEq)]
pub struct CylinderCrop {
    /// Radius around the approach axis, metres.
    pub radius: f32,
    /// How far behind the grasp point the cylinder starts, metres (non-negative).
    pub behind: f32,
    /// Where each crop ends ahead of the grasp point along the approach, metres.
    pub depths: Vec<f32>,
    /// Slots per crop.
    pub samples: usize,
}

impl CylinderCrop {
    /// GraNet's and graspnet-baseline's crop: 64 samples, radius 0.05, from -0.02 to 0.01..0.04.
    pub fn paper() -> Self {
        Self { radius: 0.05, behind: 0.02, depths: vec![0.01, 0.02, 0.03, 0.04], samples: 64 }
    }

    fn validate(&self) -> Result<(), GranetError> {
        let bad = |reason: String| Err(GranetError::Invalid { what: "cylinder crop", reason });
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return bad(format!("radius = {} must be finite and positive", self.radius));
        }
        if !(self.behind.is_finite() && self.behind >= 0.0) {
            return bad(format!("behind = {} must be finite and non-negative", self.behind));
        }
        if self.depths.is_empty() || self.depths.iter().any(|d| !d.is_finite() || *d <= -self.behind) {
            return bad(format!("depths = {:?} must be finite, non-empty and beyond -behind", self.depths));
        }
        if self.samples == 0 {
            return bad("samples = 0 must be at least 1".into());
        }
        Ok(())
    }
}

/// Crops of `grasps` grasp points: slot `(g, d, s)` is at `(g * depths + d) * samples + s`.
#[derive(Debug, Clone, PartialEq)]
pub struct Crops {
    /// Grasp points cropped around.
    pub grasps: usize,
    /// Crops per grasp point, one per gripper depth.
    pub depths: usize,
    /// Slots per crop.
    pub samples: usize,
    /// Local coordinates, 3 per slot.
    pub points: Vec<f32>,
    /// Input index of each slot's point (`NO_POINT` for the grasp point itself).
    pub indices: Vec<u32>,
    /// Distinct input points found per (grasp, depth), at most `samples`.
    pub counts: Vec<u32>,
}

/// The crops' distinct contents: per grasp, each point its crops hold once (a point's local
/// coordinates are the same in all of a grasp's depths, and slots past a crop's count repeat
/// its first point), and which of these rows every slot holds.
#[derive(Debug, Clone, PartialEq)]
pub struct CropRows {
    /// Local coordinates, 3 per row; a grasp's rows together, in input order.
    pub points: Vec<f32>,
    /// Per slot, its row, sample-major: slot `(g, d, s)` at `s * grasps * depths + g * depths + d`
    /// (g counted from the first grasp of the range).
    pub slot_rows: Vec<u32>,
}

impl Crops {
    /// The distinct points of the crops of grasps `grasps` (a range of `0..self.grasps`) and
    /// the row of each of their slots, groups numbered from the range's start.
    pub fn distinct_rows(&self, grasps: std::ops::Range<usize>) -> CropRows {
        let per_grasp = self.depths * self.samples;
        let groups = grasps.len() * self.depths;
        let mut out = CropRows { points: Vec::new(), slot_rows: vec![0; grasps.len() * per_grasp] };
        let mut order: Vec<(u32, u32)> = Vec::with_capacity(per_grasp);
        for (local, g) in grasps.enumerate() {
            order.clear();
            order.extend((0..per_grasp as u32).map(|slot| (self.indices[g * per_grasp + slot as usize], slot)));
            order.sort_unstable();
            let mut last = None;
            for &(index, slot) in &order {
                let slot = slot as usize;
                if last != Some(index) {
                    last = Some(index);
                    let at = (g * per_grasp + slot) * 3;
                    out.points.extend_from_slice(&self.points[at..at + 3]);
                }
                let (group, sample) = (local * self.depths + slot / self.samples, slot % self.samples);
                out.slot_rows[sample * groups + group] = (out.points.len() / 3 - 1) as u32;
            }
        }
        out
    }
}

/// Crops `cloud` (indexed by `index`, built on the same slice) around each of `centres`
/// along the matching `approaches` (directions the gripper moves in; need not be unit).
pub fn cylinder_crop(
    cloud: &[Point3<f32>],
    index: &KnnIndex,
    centres: &[Point3<f32>],
    approaches: &[Vector3<f32>],
    crop: &CylinderCrop,
) -> Result<Crops, GranetError> {
    crop.validate()?;
    if cloud.is_empty() {
        return Err(GranetError::Empty { what: "cylinder crop cloud" });
    }
    if index.len() > cloud.len() {
        return Err(GranetError::Invalid {
            what: "cylinder crop index",
            reason: format!("holds {} points, the cloud {}", index.len(), cloud.len()),
        });
    }
    if centres.len() != approaches.len() {
        return Err(GranetError::Shape {
            what: "grasp approaches",
            rows: centres.len(),
            width: 1,
            got: approaches.len(),
        });
    }
    if let Some(i) = centres.iter().position(|c| !c.coords.iter().all(|v| v.is_finite())) {
        return Err(GranetError::NonFinite { what: "grasp points", index: i });
    }
    if let Some(i) = approaches.iter().position(|a| !(a.iter().all(|v| v.is_finite()) && a.norm_squared() > 0.0)) {
        return Err(GranetError::Invalid {
            what: "grasp approaches",
            reason: format!("approach {i} is zero or not finite"),
        });
    }
    let (depths, samples) = (crop.depths.len(), crop.samples);
    let far = crop.depths.iter().fold(crop.behind, |m, d| m.max(d.abs()));
    // The ball around the grasp point that holds the longest cylinder.
    let reach = (crop.radius * crop.radius + far * far).sqrt() * 1.0001;
    let radius2 = crop.radius * crop.radius;
    let hmin = -crop.behind;
    let mut out = Crops {
        grasps: centres.len(),
        depths,
        samples,
        points: vec![0.0; centres.len() * depths * samples * 3],
        indices: vec![NO_POINT; centres.len() * depths * samples],
        counts: vec![0; centres.len() * depths],
    };
    out.points
        .par_chunks_mut(depths * samples * 3)
        .zip(out.indices.par_chunks_mut(depths * samples))
        .zip(out.counts.par_chunks_mut(depths))
        .enumerate()
        .for_each(|(g, ((points, indices), counts))| {
            let c = centres[g];
            let [x, y, z] = approach_frame(&approaches[g].cast::<f64>()).map(|a| a.cast::<f32>());
            // The points inside the longest cylinder, in local coordinates, then in input
            // order as the kernel scans them (sorting after the filter sorts fewer).
            let mut local: Vec<(u32, [f32; 3])> = index
                .within(&c, reach)
                .into_iter()
                .filter_map(|i| {
                    let d = cloud[i] - c;
                    let l = [x.dot(&d), y.dot(&d), z.dot(&d)];
                    (l[1] * l[1] + l[2] * l[2] < radius2 && l[0] > hmin).then_some((i as u32, l))
                })
                .collect();
            local.sort_unstable_by_key(|&(i, _)| i);
            for (d, &hmax) in crop.depths.iter().enumerate() {
                let slots = d * samples..(d + 1) * samples;
                let (pts, idx) = (&mut points[slots.start * 3..slots.end * 3], &mut indices[slots]);
                let mut count = 0;
                for &(i, l) in local.iter().filter(|(_, l)| l[0] < hmax).take(samples) {
                    idx[count] = i;
                    pts[count * 3..count * 3 + 3].copy_from_slice(&l);
                    count += 1;
                }
                counts[d] = count as u32;
                if count > 0 {
                    let (first, first_point) = (idx[0], [pts[0], pts[1], pts[2]]);
                    for s in count..samples {
                        idx[s] = first;
                        pts[s * 3..s * 3 + 3].copy_from_slice(&first_point);
                    }
                }
            }
        });
    Ok(out)
}
