//! A compact bounding volume hierarchy over world-space triangles for the scanner's ray
//! casts: binned SAH build, flattened 32-byte nodes, Möller–Trumbore triangle tests,
//! closest-hit and any-hit queries on a clipped ray interval.

use nalgebra::{Point3, Vector3};

/// SAH bins per axis.
const BINS: usize = 12;
/// Ranges this small always become leaves.
const MIN_LEAF: usize = 2;
/// Deepest node the build makes; traversal stacks are sized from it.
const MAX_DEPTH: usize = 60;
/// Barycentric slack: rays through a shared edge hit at least one of its triangles, so
/// shadow rays cannot leak through the cracks of a closed mesh.
const EDGE_SLACK: f32 = 1e-5;

/// A triangle as its first corner and two edges, in traversal order.
#[derive(Debug, Clone, Copy)]
struct Tri {
    v0: Vector3<f32>,
    e1: Vector3<f32>,
    e2: Vector3<f32>,
}

/// Interior node: `count == 0`, left child at `index + 1`, right child at `start`.
/// Leaf: triangles `start..start + count`.
#[derive(Debug, Clone, Copy)]
struct Node {
    lo: Vector3<f32>,
    start: u32,
    hi: Vector3<f32>,
    count: u32,
}

/// A ray with its precomputed reciprocal direction.
#[derive(Debug, Clone, Copy)]
pub struct Ray {
    pub origin: Vector3<f32>,
    pub dir: Vector3<f32>,
    inv: Vector3<f32>,
}

impl Ray {
    pub fn new(origin: Vector3<f32>, dir: Vector3<f32>) -> Self {
        Self { origin, dir, inv: reciprocal(&dir) }
    }

    /// Entry distance into the box if the ray meets it within `[t_lo, t_hi]`.
    #[inline]
    fn enter(&self, lo: &Vector3<f32>, hi: &Vector3<f32>, t_lo: f32, t_hi: f32) -> Option<f32> {
        let (mut near, mut far) = (t_lo, t_hi);
        for a in 0..3 {
            let t1 = (lo[a] - self.origin[a]) * self.inv[a];
            let t2 = (hi[a] - self.origin[a]) * self.inv[a];
            near = near.max(t1.min(t2));
            far = far.min(t1.max(t2));
        }
        (near <= far).then_some(near)
    }
}

/// Component-wise 1 / v for slab tests, zeros replaced by a tiny value of the same sign: an
/// infinite reciprocal times a zero offset would make NaN for a ray in a box's face plane.
pub fn reciprocal(v: &Vector3<f32>) -> Vector3<f32> {
    v.map(|c| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c })
}

/// Closest triangle hit: distance along the ray and the triangle's tag and unit normal.
#[derive(Debug, Clone, Copy)]
pub struct TriHit {
    pub t: f32,
    pub tag: u32,
    pub normal: Vector3<f32>,
}

#[derive(Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    tris: Vec<Tri>,
    tags: Vec<u32>,
}

/// Per-triangle build data.
struct Prim {
    lo: Vector3<f32>,
    hi: Vector3<f32>,
    centre: Vector3<f32>,
}

#[derive(Clone, Copy)]
struct Bin {
    lo: Vector3<f32>,
    hi: Vector3<f32>,
    count: usize,
}

impl Bin {
    const EMPTY: Bin = Bin {
        lo: Vector3::new(f32::INFINITY, f32::INFINITY, f32::INFINITY),
        hi: Vector3::new(f32::NEG_INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY),
        count: 0,
    };

    fn grow(&mut self, lo: &Vector3<f32>, hi: &Vector3<f32>, count: usize) {
        self.lo = self.lo.inf(lo);
        self.hi = self.hi.sup(hi);
        self.count += count;
    }

    fn half_area(&self) -> f32 {
        if self.count == 0 {
            return 0.0;
        }
        let d = self.hi - self.lo;
        d.x * d.y + d.y * d.z + d.z * d.x
    }
}

impl Bvh {
    /// Builds the hierarchy over `(corners, tag)` triangles. Degenerate triangles are kept
    /// (they never report a hit).
    pub fn build(triangles: &[([Point3<f32>; 3], u32)]) -> Self {
        if triangles.is_empty() {
            return Self::default();
        }
        let prims: Vec<Prim> = triangles
            .iter()
            .map(|([a, b, c], _)| {
                let lo = a.coords.inf(&b.coords).inf(&c.coords);
                let hi = a.coords.sup(&b.coords).sup(&c.coords);
                Prim { lo, hi, centre: (lo + hi) * 0.5 }
            })
            .collect();
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * triangles.len() / MIN_LEAF + 1);
        split(&prims, &mut order, 0, &mut nodes, 0);
        let tris = order
            .iter()
            .map(|&i| {
                let [a, b, c] = triangles[i as usize].0;
                Tri { v0: a.coords, e1: b - a, e2: c - a }
            })
            .collect();
        let tags = order.iter().map(|&i| triangles[i as usize].1).collect();
        Self { nodes, tris, tags }
    }

    /// The nearest triangle the ray meets in `(t_lo, t_hi)`.
    pub fn closest(&self, ray: &Ray, t_lo: f32, t_hi: f32) -> Option<TriHit> {
        let root = self.nodes.first()?;
        let mut best = t_hi;
        let mut hit = None;
        let mut stack = [(0u32, 0f32); MAX_DEPTH + 4];
        let mut sp = 0;
        let t_root = ray.enter(&root.lo, &root.hi, t_lo, best)?;
        stack[sp] = (0, t_root);
        sp += 1;
        while sp > 0 {
            sp -= 1;
            let (mut index, t_entry) = stack[sp];
            if t_entry > best {
                continue;
            }
            loop {
                let node = &self.nodes[index as usize];
                if node.count > 0 {
                    for i in node.start..node.start + node.count {
                        if let Some(t) = intersect(&self.tris[i as usize], ray, t_lo, best) {
                            best = t;
                            hit = Some(i);
                        }
                    }
                    break;
                }
                let (left, right) = (index + 1, node.start);
                let (l, r) = (&self.nodes[left as usize], &self.nodes[right as usize]);
                match (ray.enter(&l.lo, &l.hi, t_lo, best), ray.enter(&r.lo, &r.hi, t_lo, best)) {
                    (Some(tl), Some(tr)) => {
                        let (near, far, t_far) = if tl <= tr { (left, right, tr) } else { (right, left, tl) };
                        stack[sp] = (far, t_far);
                        sp += 1;
                        index = near;
                    }
                    (Some(_), None) => index = left,
                    (None, Some(_)) => index = right,
                    (None, None) => break,
                }
            }
        }
        hit.map(|i| {
            let tri = &self.tris[i as usize];
            TriHit { t: best, tag: self.tags[i as usize], normal: tri.e1.cross(&tri.e2).normalize() }
        })
    }

    /// Whether any triangle meets the ray in `(t_lo, t_hi)`.
    pub fn occluded(&self, ray: &Ray, t_lo: f32, t_hi: f32) -> bool {
        let Some(root) = self.nodes.first() else { return false };
        if ray.enter(&root.lo, &root.hi, t_lo, t_hi).is_none() {
            return false;
        }
        let mut stack = [0u32; MAX_DEPTH + 4];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let mut index = stack[sp];
            loop {
                let node = &self.nodes[index as usize];
                if node.count > 0 {
                    let range = node.start as usize..(node.start + node.count) as usize;
                    if self.tris[range].iter().any(|tri| intersect(tri, ray, t_lo, t_hi).is_some()) {
                        return true;
                    }
                    break;
                }
                let (left, right) = (index + 1, node.start);
                let (l, r) = (&self.nodes[left as usize], &self.nodes[right as usize]);
                match (ray.enter(&l.lo, &l.hi, t_lo, t_hi).is_some(), ray.enter(&r.lo, &r.hi, t_lo, t_hi).is_some()) {
                    (true, true) => {
                        stack[sp] = right;
                        sp += 1;
                        index = left;
                    }
                    (true, false) => index = left,
                    (false, true) => index = right,
                    (false, false) => break,
                }
            }
        }
        false
    }
}

/// Builds the node for `order[start..start + len]` (the slice is that range) and returns its index.
fn split(prims: &[Prim], order: &mut [u32], start: usize, nodes: &mut Vec<Node>, depth: usize) -> u32 {
    let index = nodes.len();
    let mut bounds = Bin::EMPTY;
    let mut centres = Bin::EMPTY;
    for &i in order.iter() {
        let p = &prims[i as usize];
        bounds.grow(&p.lo, &p.hi, 1);
        centres.grow(&p.centre, &p.centre, 0);
    }
    let leaf = Node { lo: bounds.lo, start: start as u32, hi: bounds.hi, count: order.len() as u32 };
    nodes.push(leaf);
    if order.len() <= MIN_LEAF || depth >= MAX_DEPTH {
        return index as u32;
    }
    let Some((axis, cut)) = best_cut(prims, order, &centres, &bounds) else { return index as u32 };
    let extent = centres.hi[axis] - centres.lo[axis];
    let bin_of = |i: u32| bin_index(prims[i as usize].centre[axis], centres.lo[axis], extent);
    let mid = partition(order, |&i| bin_of(i) < cut);
    if mid == 0 || mid == order.len() {
        return index as u32;
    }
    let (left, right) = order.split_at_mut(mid);
    split(prims, left, start, nodes, depth + 1);
    let right_index = split(prims, right, start + mid, nodes, depth + 1);
    nodes[index] = Node { start: right_index, count: 0, ..leaf };
    index as u32
}

/// The SAH-best cut along the widest centroid axis as (axis, first bin of the right side),
/// or `None` when a leaf is cheaper. One axis builds three times faster than all three and
/// traced the scanner's scenes as fast.
fn best_cut(prims: &[Prim], order: &[u32], centres: &Bin, bounds: &Bin) -> Option<(usize, usize)> {
    let axis = (centres.hi - centres.lo).imax();
    let extent = centres.hi[axis] - centres.lo[axis];
    if extent <= 0.0 {
        return None;
    }
    let mut bins = [Bin::EMPTY; BINS];
    for &i in order {
        let p = &prims[i as usize];
        bins[bin_index(p.centre[axis], centres.lo[axis], extent)].grow(&p.lo, &p.hi, 1);
    }
    let mut right_cost = [0f32; BINS];
    let mut acc = Bin::EMPTY;
    for b in (1..BINS).rev() {
        acc.grow(&bins[b].lo, &bins[b].hi, bins[b].count);
        right_cost[b] = acc.half_area() * acc.count as f32;
    }
    let mut best = (f32::INFINITY, 1);
    let mut acc = Bin::EMPTY;
    for cut in 1..BINS {
        acc.grow(&bins[cut - 1].lo, &bins[cut - 1].hi, bins[cut - 1].count);
        let cost = acc.half_area() * acc.count as f32 + right_cost[cut];
        if cost < best.0 {
            best = (cost, cut);
        }
    }
    // Relative costs: one node visit against one triangle test.
    let split_cost = 0.5 + best.0 / bounds.half_area().max(f32::MIN_POSITIVE);
    (split_cost < order.len() as f32).then_some((axis, best.1))
}

#[inline]
fn bin_index(c: f32, lo: f32, extent: f32) -> usize {
    (((c - lo) / extent * BINS as f32) as usize).min(BINS - 1)
}

/// Moves the elements satisfying `left` to the front; returns how many there are.
fn partition(items: &mut [u32], left: impl Fn(&u32) -> bool) -> usize {
    let mut mid = 0;
    for i in 0..items.len() {
        if left(&items[i]) {
            items.swap(i, mid);
            mid += 1;
        }
    }
    mid
}

/// Möller–Trumbore; the hit distance if it lies in `(t_lo, t_hi)`.
#[inline]
fn intersect(tri: &Tri, ray: &Ray, t_lo: f32, t_hi: f32) -> Option<f32> {
    let p = ray.dir.cross(&tri.e2);
    let det = tri.e1.dot(&p);
    if det.abs() < 1e-20 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - tri.v0;
    let u = s.dot(&p) * inv;
    if !(-EDGE_SLACK..=1.0 + EDGE_SLACK).contains(&u) {
        return None;
    }
    let q = s.cross(&tri.e1);
    let v = ray.dir.dot(&q) * inv;
    if v < -EDGE_SLACK || u + v > 1.0 + EDGE_SLACK {
        return None;
    }
    let t = tri.e2.dot(&q) * inv;
    (t > t_lo && t < t_hi).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of small triangles in the plane z = height, spanning [0, n) in x and y.
    fn grid(n: usize, height: f32) -> Vec<([Point3<f32>; 3], u32)> {
        let mut tris = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (i as f32, j as f32);
                let p = |dx: f32, dy: f32| Point3::new(x + dx, y + dy, height);
                let tag = (i * n + j) as u32;
                tris.push(([p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)], tag));
                tris.push(([p(0.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)], tag));
            }
        }
        tris
    }

    #[test]
    fn closest_matches_brute_force() {
        let mut tris = grid(16, 0.0);
        tris.extend(grid(8, 2.0).into_iter().map(|(c, t)| (c, t + 1000)));
        let bvh = Bvh::build(&tris);
        for k in 0..200 {
            let (x, y) = ((k * 37 % 160) as f32 * 0.1 + 0.03, (k * 53 % 160) as f32 * 0.1 + 0.07);
            let ray = Ray::new(Vector3::new(x, y, 5.0), Vector3::new(0.0, 0.0, -1.0));
            let hit = bvh.closest(&ray, 0.0, 100.0).expect("every ray over the grid hits");
            let expected_tag =
                if x < 8.0 && y < 8.0 { 1000 + x as u32 * 8 + y as u32 } else { x as u32 * 16 + y as u32 };
            assert_eq!(hit.tag, expected_tag, "ray at ({x}, {y})");
            let expected_t = if expected_tag >= 1000 { 3.0 } else { 5.0 };
            assert!((hit.t - expected_t).abs() < 1e-5 && hit.normal.z.abs() > 0.999);
            assert!(!bvh.occluded(&ray, 0.0, expected_t - 0.01));
            assert!(bvh.occluded(&ray, 0.0, expected_t + 0.01));
        }
    }

    #[test]
    fn shared_edges_do_not_leak() {
        let bvh = Bvh::build(&grid(4, 0.0));
        // Straight down the diagonals and grid lines, where only shared edges are.
        for k in 0..40 {
            let s = k as f32 * 0.1;
            for (x, y) in [(s, s), (1.0, s), (s, 2.0)] {
                let ray = Ray::new(Vector3::new(x, y, 1.0), Vector3::new(0.0, 0.0, -1.0));
                assert!(bvh.occluded(&ray, 0.0, 2.0), "ray at ({x}, {y}) leaked");
            }
        }
    }

    #[test]
    fn empty_hierarchy_hits_nothing() {
        let bvh = Bvh::build(&[]);
        let ray = Ray::new(Vector3::zeros(), Vector3::z());
        assert!(bvh.closest(&ray, 0.0, 10.0).is_none() && !bvh.occluded(&ray, 0.0, 10.0));
    }
}
