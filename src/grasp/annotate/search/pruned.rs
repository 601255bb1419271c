//! The fast collision search: the bits of [`super::reference`], found with far fewer tests.
//!
//! # Same bits
//! - The same points: a grasp point's neighbourhood ([`PointCells::neighbourhood`]) keeps
//!   exactly the model points the reference keeps, by the same `norm_squared <= radius^2`.
//! - The same test: a point's grasp-frame coordinates come from the same expressions
//!   (`x = off . approach`, `u`, `w` on the view's y0, z0, then `y = cos u + sin w`,
//!   `z = cos w - sin u`) and [`EvaluationGripper::region`](crate::config::EvaluationGripper)
//!   decides, at the same opening.
//! - A candidate's bit is an OR over the points, so the order they are tried in is free.
//! - A point, or a cell of points, is skipped only where a bound shows it cannot lie in the
//!   fingers or bottom of any candidate still open.
//!
//! # Bounds
//! A finger point has `-base_depth < x` and `|y| > a`, `a` half the candidate's opening; a
//! bottom point has `x < -base_depth`. So a point with `x >= -base_depth` (the finger side)
//! cannot hit an angle's open candidates when its `|y| <= a_min`, the smallest open `a` at
//! that angle, nor any angle's when its distance from the approach axis `sqrt(u^2 + w^2)`,
//! which bounds `|y|` at every angle, is below the smallest `a_min` of the view (tested as
//! `u^2 + w^2 < a_min^2 (1 - 1e-9)`, a margin far above the few ulps `|y|` can exceed that
//! distance by). A neighbourhood cell's points lie in a sphere of radius `r` about its
//! centre `c`; the projections are rigid, so every point's `x`, axis distance, `y` and `z`
//! are within `r` of `c`'s, and the cell is skipped when those intervals miss what a hit
//! needs. Spheres are widened by [`MARGIN`] (1e-9 m), far above the rounding of the sums.
//!
//! # Order
//! Most valid candidates collide (99.6 % in the benchmark's pile), so the work is finding a
//! hit for each quickly. The points that set bits in the previous view (its witnesses, up
//! to [`WITNESSES`] with older ones) are tried first, and the views are walked along a path
//! that keeps consecutive views near each other, so one view's witnesses mostly finish the
//! next; then the cells nearest first.

use nalgebra::{Isometry3, Vector3};

use super::cells::{Cluster, MARGIN, Neighbourhood, PointCells};
use super::{GraspPointJob, SearchScene, set};
use crate::grasp::annotate::WIDTH_STEP;
use crate::grasp::gripper::Region;

/// Edge of the neighbourhood cells, metres (on the benchmark's pile 10 and 15 mm were about
/// equally fast, 7 and 20 mm slower; the bits do not depend on it).
pub const CELL_EDGE: f64 = 0.01;
/// The witness list is topped up to this many with older witnesses (all of the last view's
/// are kept, however many).
pub const WITNESSES: usize = 24;

/// A valid candidate of the view being searched.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    cell: u32,
    /// The tested opening and its half.
    width: f64,
    half: f64,
    depth: f64,
    open: bool,
}

/// An in-plane angle of the view with valid candidates: `candidates[start..end]`.
#[derive(Debug, Clone, Copy)]
struct Angle {
    sin: f64,
    cos: f64,
    start: usize,
    end: usize,
    open: usize,
    /// The smallest half opening among the open candidates (infinite when none is).
    half_min: f64,
}

/// One thread's buffers, reused from grasp point to grasp point.
#[derive(Default)]
pub(crate) struct Scratch {
    hood: Neighbourhood,
    candidates: Vec<Candidate>,
    angles: Vec<Angle>,
    witnesses: Vec<u32>,
    hits: Vec<u32>,
    /// Per neighbourhood point the view that last put it on the witness list.
    listed: Vec<u32>,
}

/// The pruned search over a scene: its model points in cells and the path through the views.
pub(crate) struct PrunedSearch<'a> {
    scene: &'a SearchScene<'a>,
    cells: PointCells,
    path: Vec<usize>,
}

impl<'a> PrunedSearch<'a> {
    pub fn new(scene: &'a SearchScene<'a>) -> Self {
        let approaches: Vec<Vector3<f64>> = scene.frames.views.iter().map(|[x, _, _]| *x).collect();
        Self {
            cells: PointCells::new(&scene.model.points, CELL_EDGE, scene.radius),
            path: view_path(&approaches),
            scene,
        }
    }

    /// Sets the collision bits of one grasp point's valid candidates.
    pub fn point(&self, job: GraspPointJob, s: &mut Scratch) {
        let GraspPointJob { pose, centre, levels, widths, bits } = job;
        let scene = self.scene;
        let per_view = scene.frames.angles.len() * scene.depths.len();
        self.cells.neighbourhood(&scene.model.points, &centre, &mut s.hood);
        let Scratch { hood, candidates, angles, witnesses, hits, listed } = s;
        witnesses.clear();
        listed.clear();
        listed.resize(hood.offsets.len(), u32::MAX);
        for &v in &self.path {
            let cells = v * per_view..(v + 1) * per_view;
            if levels[cells.clone()].iter().all(|&l| l == 0) {
                continue;
            }
            let mut view = View::open(scene, pose, v, cells.start, levels, widths, candidates, angles);
            hits.clear();
            for &i in witnesses.iter() {
                if view.left == 0 {
                    break;
                }
                if view.test(&hood.offsets[i as usize], bits) {
                    hits.push(i);
                }
            }
            for cluster in &hood.clusters {
                if view.left == 0 {
                    break;
                }
                if !view.may_hit(cluster) {
                    continue;
                }
                for i in cluster.start..cluster.end {
                    if view.left == 0 {
                        break;
                    }
                    if view.test(&hood.offsets[i as usize], bits) {
                        hits.push(i);
                    }
                }
            }
            if !hits.is_empty() {
                // This view's witnesses, then the older ones not among them.
                for &h in hits.iter() {
                    listed[h as usize] = v as u32;
                }
                for &w in witnesses.iter() {
                    if hits.len() >= WITNESSES {
                        break;
                    }
                    if listed[w as usize] != v as u32 {
                        listed[w as usize] = v as u32;
                        hits.push(w);
                    }
                }
                std::mem::swap(witnesses, hits);
            }
        }
    }
}

/// The view being searched: its axes in the scene and its open candidates.
struct View<'s> {
    scene: &'s SearchScene<'s>,
    /// Approach, y0, z0 in the scene frame.
    axes: [Vector3<f64>; 3],
    candidates: &'s mut [Candidate],
    angles: &'s mut [Angle],
    /// Open candidates in all.
    left: usize,
    /// Smallest `half_min` of the angles.
    half_min: f64,
}

impl<'s> View<'s> {
    /// View `v` of a grasp point of an object at `pose`, its candidates from index `first`.
    #[allow(clippy::too_many_arguments)]
    fn open(
        scene: &'s SearchScene<'s>,
        pose: &Isometry3<f64>,
        v: usize,
        first: usize,
        levels: &[u8],
        widths: &[u8],
        candidates: &'s mut Vec<Candidate>,
        angles: &'s mut Vec<Angle>,
    ) -> Self {
        candidates.clear();
        angles.clear();
        let d = scene.depths.len();
        for (j, &(sin, cos)) in scene.frames.angles.iter().enumerate() {
            let start = candidates.len();
            let mut half_min = f64::INFINITY;
            for (k, &depth) in scene.depths.iter().enumerate() {
                let cell = first + j * d + k;
                if levels[cell] == 0 {
                    continue;
                }
                let width = scene.opening.of(f64::from(widths[cell]) * WIDTH_STEP);
                let half = width / 2.0;
                half_min = half_min.min(half);
                candidates.push(Candidate { cell: cell as u32, width, half, depth, open: true });
            }
            let end = candidates.len();
            if end > start {
                angles.push(Angle { sin, cos, start, end, open: end - start, half_min });
            }
        }
        let half_min = angles.iter().map(|a| a.half_min).fold(f64::INFINITY, f64::min);
        Self {
            scene,
            axes: scene.frames.views[v].map(|axis| pose.rotation * axis),
            left: candidates.len(),
            candidates,
            angles,
            half_min,
        }
    }

    /// Tests the point at offset `off` from the grasp point against every open candidate;
    /// returns whether it collided with one.
    fn test(&mut self, off: &Vector3<f64>, bits: &mut [u64]) -> bool {
        let scene = self.scene;
        let g = &scene.gripper;
        let [a, y0, z0] = &self.axes;
        let x = off.dot(a);
        if x <= scene.x_range.0 || x >= scene.x_range.1 {
            return false;
        }
        let (u, w) = (off.dot(y0), off.dot(z0));
        let axis2 = u * u + w * w;
        if axis2 >= scene.disc {
            return false;
        }
        let finger_side = x >= -g.base_depth;
        if finger_side && axis2 < self.half_min * self.half_min * (1.0 - 1e-9) {
            return false;
        }
        let half_height = scene.half_height;
        let mut hit = false;
        for angle in self.angles.iter_mut() {
            if angle.open == 0 {
                continue;
            }
            let z = angle.cos * w - angle.sin * u;
            if z.abs() >= half_height {
                continue;
            }
            let y = angle.cos * u + angle.sin * w;
            if finger_side && y.abs() <= angle.half_min {
                continue;
            }
            let p = Vector3::new(x, y, z);
            let mut closed = false;
            for c in &mut self.candidates[angle.start..angle.end] {
                if c.open && matches!(g.region(&p, c.width, c.depth), Region::Finger | Region::Bottom) {
                    set(bits, c.cell as usize);
                    c.open = false;
                    angle.open -= 1;
                    self.left -= 1;
                    closed = true;
                }
            }
            if closed {
                let open = self.candidates[angle.start..angle.end].iter().filter(|c| c.open);
                angle.half_min = open.map(|c| c.half).fold(f64::INFINITY, f64::min);
                hit = true;
            }
        }
        if hit {
            self.half_min = self.angles.iter().map(|a| a.half_min).fold(f64::INFINITY, f64::min);
        }
        hit
    }

    /// False when no point of `cluster` can collide with an open candidate.
    fn may_hit(&self, cluster: &Cluster) -> bool {
        let scene = self.scene;
        let g = &scene.gripper;
        let [a, y0, z0] = &self.axes;
        let r = cluster.radius;
        let x = cluster.centre.dot(a);
        if x + r <= scene.x_range.0 || x - r >= scene.x_range.1 {
            return false;
        }
        let (u, w) = (cluster.centre.dot(y0), cluster.centre.dot(z0));
        let axis = (u * u + w * w).sqrt();
        if axis - r >= scene.disc.sqrt() + MARGIN {
            return false;
        }
        let finger_side = x - r >= -g.base_depth;
        if finger_side && axis + r <= self.half_min {
            return false;
        }
        let half_height = scene.half_height;
        self.angles.iter().any(|angle| {
            angle.open > 0
                && (angle.cos * w - angle.sin * u).abs() - r < half_height
                && !(finger_side && (angle.cos * u + angle.sin * w).abs() + r <= angle.half_min)
        })
    }
}

/// The views (approach directions) in an order that keeps consecutive ones close: bands of
/// the z component, each swept by azimuth, alternate bands backwards.
fn view_path(approaches: &[Vector3<f64>]) -> Vec<usize> {
    let bands = (approaches.len() as f64).sqrt().round().max(1.0) as usize;
    let band = |v: &Vector3<f64>| (((v.z + 1.0) / 2.0 * bands as f64) as usize).min(bands - 1);
    let mut path: Vec<usize> = (0..approaches.len()).collect();
    path.sort_by(|&i, &j| {
        let (a, b) = (&approaches[i], &approaches[j]);
        let (band_a, band_b) = (band(a), band(b));
        band_a.cmp(&band_b).then_with(|| {
            let (azimuth_a, azimuth_b) = (a.y.atan2(a.x), b.y.atan2(b.x));
            if band_a % 2 == 0 { azimuth_a.total_cmp(&azimuth_b) } else { azimuth_b.total_cmp(&azimuth_a) }
        })
    });
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::views::grasp_views;

    #[test]
    fn the_view_path_visits_every_view_once_in_short_steps() {
        let views = grasp_views(300);
        let path = view_path(&views);
        let mut sorted = path.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..300).collect::<Vec<_>>());
        let step = |order: &[usize]| {
            order.windows(2).map(|w| views[w[0]].angle(&views[w[1]])).sum::<f64>() / (order.len() - 1) as f64
        };
        let natural: Vec<usize> = (0..300).collect();
        // Consecutive Fibonacci views are ~137 degrees apart in azimuth; the path's are near neighbours.
        assert!(step(&path) < step(&natural) / 3.0, "{} vs {}", step(&path), step(&natural));
    }
}
