//! Node selection: farthest point sampling (GraNet's FPS to 7000 and 2048 nodes), top-k by
//! score (the grasp points), and gathering rows of a matrix by index.
//!
//! FPS starts at point 0 and picks, at each step, the point farthest from all chosen so far,
//! ties to the smallest index: the same indices as `geometry::sampling::farthest_point_indices`
//! (and DGL's `farthest_point_sampler` with start 0), but the points live in k-d leaves of
//! at most 64 with their bounding boxes, and a step only revisits the leaves whose box lies
//! nearer the new point than their current farthest distance: far leaves cannot change.
//! Chosen points are never chosen again, so the indices are distinct even with duplicates.

use nalgebra::Point3;

use super::GranetError;

const LEAF: usize = 64;

struct Leaf {
    lo: [f32; 3],
    hi: [f32; 3],
    start: usize,
    end: usize,
    /// The largest distance in the leaf and its slot (ties: smallest original index).
    best: f32,
    best_slot: usize,
}

/// Indices of `count` points chosen by farthest point sampling from point 0 (see the module doc).
pub fn farthest_point_sample(points: &[Point3<f32>], count: usize) -> Result<Vec<u32>, GranetError> {
    if count > points.len() {
        return Err(GranetError::TooMany { what: "farthest point samples", count, len: points.len() });
    }
    if points.len() > u32::MAX as usize {
        return Err(GranetError::TooMany {
            what: "points for u32 indices",
            count: points.len(),
            len: u32::MAX as usize,
        });
    }
    if let Some(index) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(GranetError::NonFinite { what: "farthest point sampling points", index });
    }
    if count == 0 {
        return Ok(Vec::new());
    }
    // Slots: points reordered so that each leaf is a contiguous range.
    let mut order: Vec<u32> = (0..points.len() as u32).collect();
    let mut leaves = Vec::with_capacity(points.len() / LEAF * 2 + 1);
    split(points, &mut order, 0, &mut leaves);
    let xyz: Vec<[f32; 3]> = order.iter().map(|&i| points[i as usize].coords.into()).collect();
    let mut slot_of = vec![0_usize; points.len()];
    for (slot, &i) in order.iter().enumerate() {
        slot_of[i as usize] = slot;
    }
    let mut leaf_of = vec![0_u32; points.len()];
    for (l, leaf) in leaves.iter().enumerate() {
        leaf_of[leaf.start..leaf.end].fill(l as u32);
    }
    let mut distance = vec![f32::INFINITY; points.len()];
    let mut chosen = Vec::with_capacity(count);
    let mut next = 0_usize;
    for _ in 0..count {
        chosen.push(next as u32);
        let slot = slot_of[next];
        // A chosen point ranks below every unchosen one (distances are >= 0).
        distance[slot] = -1.0;
        rescan(&mut leaves[leaf_of[slot] as usize], &distance, &order);
        let q = xyz[slot];
        for leaf in leaves.iter_mut() {
            // Slightly shrunk so that rounding never skips a leaf a point of which would change.
            if box_distance_squared(leaf, &q) * 0.9999 >= leaf.best {
                continue;
            }
            for s in leaf.start..leaf.end {
                let p = xyz[s];
                let (dx, dy, dz) = (p[0] - q[0], p[1] - q[1], p[2] - q[2]);
                // Summed in the order nalgebra's norm_squared uses: the same floats as the reference.
                let d = dx * dx + dy * dy + dz * dz;
                if d < distance[s] {
                    distance[s] = d;
                }
            }
            rescan(leaf, &distance, &order);
        }
        let mut best: Option<&Leaf> = None;
        for leaf in &leaves {
            if best.is_none_or(|b| {
                leaf.best > b.best || (leaf.best == b.best && order[leaf.best_slot] < order[b.best_slot])
            }) {
                best = Some(leaf);
            }
        }
        next = order[best.expect("at least one leaf").best_slot] as usize;
    }
    Ok(chosen)
}

/// GraNet's FPS among the predicted object points (`batch_objectness_fps`): `count` indices
/// into `points`, chosen by FPS among those whose `mask` is set. With fewer object points
/// than `count`, all of them in order, then again from the first (GraNet repeats random ones;
/// cycling keeps the result a function of the input); with none, FPS over all points
/// (GraNet draws random points).
pub fn masked_farthest_point_sample(
    points: &[Point3<f32>],
    mask: &[bool],
    count: usize,
) -> Result<Vec<u32>, GranetError> {
    if mask.len() != points.len() {
        return Err(GranetError::Shape { what: "object mask", rows: points.len(), width: 1, got: mask.len() });
    }
    let selected: Vec<u32> = (0..points.len() as u32).filter(|&i| mask[i as usize]).collect();
    if selected.is_empty() {
        return farthest_point_sample(points, count);
    }
    if selected.len() < count {
        return Ok(selected.iter().cycle().take(count).copied().collect());
    }
    let subset = gather_points(points, &selected)?;
    Ok(farthest_point_sample(&subset, count)?.into_iter().map(|i| selected[i as usize]).collect())
}

/// Recursively splits `order[..]` (slots from `offset`) at the median of the widest axis.
fn split(points: &[Point3<f32>], order: &mut [u32], offset: usize, leaves: &mut Vec<Leaf>) {
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for &i in order.iter() {
        let p = points[i as usize];
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    if order.len() <= LEAF {
        leaves.push(Leaf { lo, hi, start: offset, end: offset + order.len(), best: f32::INFINITY, best_slot: offset });
        return;
    }
    let axis = (0..3).max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b]))).unwrap_or(0);
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| points[a as usize][axis].total_cmp(&points[b as usize][axis]));
    let (left, right) = order.split_at_mut(mid);
    split(points, left, offset, leaves);
    split(points, right, offset + mid, leaves);
}

fn rescan(leaf: &mut Leaf, distance: &[f32], order: &[u32]) {
    let mut best = (leaf.start, f32::NEG_INFINITY);
    for s in leaf.start..leaf.end {
        let d = distance[s];
        if d > best.1 || (d == best.1 && order[s] < order[best.0]) {
            best = (s, d);
        }
    }
    (leaf.best_slot, leaf.best) = best;
}

fn box_distance_squared(leaf: &Leaf, q: &[f32; 3]) -> f32 {
    (0..3).map(|a| (leaf.lo[a] - q[a]).max(q[a] - leaf.hi[a]).max(0.0).powi(2)).sum()
}

/// Indices of the `k` highest scores, highest first; equal scores go to the smaller index.
pub fn top_k(scores: &[f32], k: usize) -> Result<Vec<u32>, GranetError> {
    if k > scores.len() {
        return Err(GranetError::TooMany { what: "top-k selections", count: k, len: scores.len() });
    }
    if let Some(index) = scores.iter().position(|s| !s.is_finite()) {
        return Err(GranetError::NonFinite { what: "top-k scores", index });
    }
    let mut order: Vec<u32> = (0..scores.len() as u32).collect();
    let rank = |a: &u32, b: &u32| scores[*b as usize].total_cmp(&scores[*a as usize]).then(a.cmp(b));
    if k < order.len() && k > 0 {
        order.select_nth_unstable_by(k - 1, rank);
    }
    order.truncate(k);
    order.sort_unstable_by(rank);
    Ok(order)
}

/// Rows `indices` of the `rows x width` row-major `data`, in that order.
pub fn gather_rows<T: Copy>(data: &[T], width: usize, indices: &[u32]) -> Result<Vec<T>, GranetError> {
    if width == 0 || !data.len().is_multiple_of(width) {
        return Err(GranetError::Shape {
            what: "gathered matrix",
            rows: data.len() / width.max(1),
            width,
            got: data.len(),
        });
    }
    let rows = data.len() / width;
    let mut out = Vec::with_capacity(indices.len() * width);
    for &i in indices {
        let i = i as usize;
        if i >= rows {
            return Err(GranetError::IndexOutOfRange { what: "gathered rows", index: i, len: rows });
        }
        out.extend_from_slice(&data[i * width..(i + 1) * width]);
    }
    Ok(out)
}

/// Points `indices` of `points`, in that order.
pub fn gather_points(points: &[Point3<f32>], indices: &[u32]) -> Result<Vec<Point3<f32>>, GranetError> {
    indices
        .iter()
        .map(|&i| {
            points.get(i as usize).copied().ok_or(GranetError::IndexOutOfRange {
                what: "gathered points",
                index: i as usize,
                len: points.len(),
            })
        })
        .collect()
}
