//! The straightforward collision search, the oracle [`super::pruned`] is tested against.
//! Per grasp point the scene model points within `SearchScene::radius` are found once (a
//! uniform grid) and sorted nearest first; per view each is projected onto the view's frame
//! (approach, y0, z0) and dropped when outside the approach range or the reachable y-z disc;
//! then each angle is a 2-D rotation, and every valid candidate not yet known to collide is
//! tested. A view stops at the first point after which all its valid candidates collide.

use nalgebra::Vector3;

use super::{GraspPointJob, SearchScene, is_set, set};
use crate::grasp::annotate::WIDTH_STEP;
use crate::grasp::annotate::scene_points::{PointGrid, offsets};
use crate::grasp::gripper::Region;

/// One thread's buffers, reused from grasp point to grasp point.
#[derive(Default)]
pub(crate) struct Scratch {
    ids: Vec<u32>,
    offsets: Vec<Vector3<f64>>,
    /// Per open angle: first candidate index, sin, cos, open candidates.
    open: Vec<(usize, f64, f64, usize)>,
}

/// The reference search over a scene: its model points in a grid of cells `radius` wide.
pub(crate) struct ReferenceSearch<'a> {
    scene: &'a SearchScene<'a>,
    grid: PointGrid,
}

impl<'a> ReferenceSearch<'a> {
    pub fn new(scene: &'a SearchScene<'a>) -> Self {
        Self { grid: PointGrid::new(&scene.model.points, scene.radius), scene }
    }

    /// Sets the collision bits of one grasp point's valid candidates.
    pub fn point(&self, job: GraspPointJob, s: &mut Scratch) {
        let GraspPointJob { pose, centre, levels, widths, bits } = job;
        let scene = self.scene;
        let g = &scene.gripper;
        let depths = scene.depths;
        let (angles, d) = (scene.frames.angles.len(), depths.len());
        let (half_height, disc) = (scene.half_height, scene.disc);
        self.grid.within(&scene.model.points, &centre, scene.radius, &mut s.ids);
        offsets(&scene.model.points, &s.ids, &centre, &mut s.offsets);
        // Nearest first: the surface around the grasp point is what most fingers hit, so
        // colliding views stop early.
        s.offsets.sort_unstable_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()));
        for (v, frame) in scene.frames.views.iter().enumerate() {
            let view_cells = v * angles * d..(v + 1) * angles * d;
            if levels[view_cells].iter().all(|&l| l == 0) {
                continue;
            }
            let [a, y0, z0] = frame.map(|axis| pose.rotation * axis);
            // The view's angles with valid candidates not yet known to collide, and how many.
            s.open.clear();
            for (j, &(sin, cos)) in scene.frames.angles.iter().enumerate() {
                let base = (v * angles + j) * d;
                let open = (base..base + d).filter(|&c| levels[c] > 0 && !is_set(bits, c)).count();
                if open > 0 {
                    s.open.push((base, sin, cos, open));
                }
            }
            let mut left: usize = s.open.iter().map(|o| o.3).sum();
            // Most valid candidates collide: testing point by point stops as soon as all have.
            for off in &s.offsets {
                if left == 0 {
                    break;
                }
                let x = off.dot(&a);
                if x <= scene.x_range.0 || x >= scene.x_range.1 {
                    continue;
                }
                let (u, w) = (off.dot(&y0), off.dot(&z0));
                if u * u + w * w >= disc {
                    continue;
                }
                for slot in s.open.iter_mut().filter(|slot| slot.3 > 0) {
                    let (base, sin, cos, _) = *slot;
                    // Grasp y = cos y0 + sin z0, z = cos z0 - sin y0 (R = [x y0 z0] Rx(angle)).
                    let z = cos * w - sin * u;
                    if z.abs() >= half_height {
                        continue;
                    }
                    let p = Vector3::new(x, cos * u + sin * w, z);
                    for (k, &depth) in depths.iter().enumerate() {
                        let cell = base + k;
                        if levels[cell] == 0 || is_set(bits, cell) {
                            continue;
                        }
                        let width = scene.opening.of(f64::from(widths[cell]) * WIDTH_STEP);
                        if matches!(g.region(&p, width, depth), Region::Finger | Region::Bottom) {
                            set(bits, cell);
                            slot.3 -= 1;
                            left -= 1;
                        }
                    }
                }
            }
        }
    }
}
