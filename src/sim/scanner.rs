//! The simulated structured-light scanner: one camera ray per pixel against the table, the
//! bin and the objects; working-range clip, projector shadows, grazing-angle dropout and
//! seeded Gaussian depth noise; labelled points with camera-facing normals in the base frame.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use super::frustum_grid::{FrustumGrid, Ray, View};
use crate::config::CellConfig;
use crate::geometry::{BACKGROUND, PointCloud, TriMesh};

/// A scanned point: position, camera-facing unit normal, label.
type Sample = (Point3<f32>, Vector3<f32>, u32);
/// A world-space triangle tagged with its object's label.
type Tagged = ([Point3<f32>; 3], u32);

/// Depth noise is a Gaussian truncated (resampled) beyond this many sigma: real scanners
/// reject such outliers in decoding, and it bounds every point's distance to its surface.
const NOISE_TRUNCATION: f32 = 4.0;

/// Shadow rays start this far (metres) from the surface so they do not hit it again.
const SHADOW_OFFSET: f32 = 1e-4;

/// One object in front of the scanner: its surface mesh (object frame), pose and label.
#[derive(Debug, Clone, Copy)]
pub struct ScanObject<'a> {
    /// The surface mesh, object frame (m).
    pub mesh: &'a TriMesh,
    /// The object frame in the base frame.
    pub pose: Isometry3<f64>,
    /// Label its points get; must not be `BACKGROUND`.
    pub label: u32,
}

/// Why the simulated scanner refused a capture.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScanError {
    /// An object has the background's label, a non-finite pose or a defective mesh.
    #[error("scan object {index} (label {label}): {reason}")]
    BadObject {
        /// Its place in the object list, from 0.
        index: usize,
        /// Its label.
        label: u32,
        /// What is wrong with it.
        reason: String,
    },
}

/// Axis-aligned boxes that share one frame (`local = to_local * base + offset`).
#[derive(Debug, Clone)]
struct BoxFrame {
    to_local: Matrix3<f32>,
    offset: Vector3<f32>,
    boxes: Vec<(Vector3<f32>, Vector3<f32>)>,
}

impl BoxFrame {
    fn new(pose: &Isometry3<f64>, boxes: Vec<(Vector3<f32>, Vector3<f32>)>) -> Self {
        let inverse = pose.inverse().cast::<f32>();
        Self { to_local: inverse.rotation.to_rotation_matrix().into_inner(), offset: inverse.translation.vector, boxes }
    }
}

/// Slab test in a box's frame: (entry distance, entry axis, exit distance).
#[inline]
fn slabs(origin: &Vector3<f32>, inv: &Vector3<f32>, lo: &Vector3<f32>, hi: &Vector3<f32>) -> (f32, usize, f32) {
    let (mut near, mut axis, mut far) = (f32::NEG_INFINITY, 0, f32::INFINITY);
    for a in 0..3 {
        let t1 = (lo[a] - origin[a]) * inv[a];
        let t2 = (hi[a] - origin[a]) * inv[a];
        if t1.min(t2) > near {
            near = t1.min(t2);
            axis = a;
        }
        far = far.min(t1.max(t2));
    }
    (near, axis, far)
}

/// What a pixel's ray meets of the static geometry, fixed for the scanner's lifetime.
#[derive(Debug, Clone, Copy)]
struct StaticPixel {
    /// Distance to the static surface, `far` when there is none within range.
    t: f32,
    /// Index into `SimScanner::face_normals`, `NO_FACE` when nothing static is within range.
    face: u16,
    /// Whether the projector lights that static point, ignoring the objects.
    lit: bool,
}

const NO_FACE: u16 = u16::MAX;

/// The scanner and the static cell geometry it sees (table and bin, label `BACKGROUND`).
#[derive(Debug, Clone)]
pub struct SimScanner {
    width: u32,
    height: u32,
    /// The camera's pinhole, optical frame and centre.
    camera: View,
    projector: Vector3<f32>,
    near: f32,
    far: f32,
    sigma: f32,
    /// Cosine of the grazing limit: flatter views drop out.
    min_cos: f32,
    statics: Vec<BoxFrame>,
    /// Base-frame outward normal of face `6 * box + 2 * axis + (positive side)`, boxes
    /// numbered across frames.
    face_normals: Vec<Vector3<f32>>,
    /// The static part of every ray, row-major: a capture only traces the objects.
    static_pixels: Vec<StaticPixel>,
}

impl SimScanner {
    /// The scanner of `cell` (expected validated) with the table and the bin slabs.
    pub fn new(cell: &CellConfig) -> Self {
        let s = &cell.scanner;
        let pose = s.isometry().cast::<f32>();
        let k = s.camera();
        let t = &cell.table;
        let table = (
            Vector3::new(t.centre_xy[0] - t.size[0] / 2.0, t.centre_xy[1] - t.size[1] / 2.0, t.top_z - t.thickness),
            Vector3::new(t.centre_xy[0] + t.size[0] / 2.0, t.centre_xy[1] + t.size[1] / 2.0, t.top_z),
        );
        let bin = cell.bin.slabs().into_iter().map(|(half, centre)| (centre.coords - half, centre.coords + half));
        let cast = |(lo, hi): (Vector3<f64>, Vector3<f64>)| (lo.cast::<f32>(), hi.cast::<f32>());
        let statics = vec![
            BoxFrame::new(&Isometry3::identity(), vec![cast(table)]),
            BoxFrame::new(&cell.bin.isometry(), bin.map(cast).collect()),
        ];
        let face_normals = statics
            .iter()
            .flat_map(|frame| {
                let to_base = frame.to_local.transpose();
                frame.boxes.iter().flat_map(move |_| {
                    (0..6).map(move |f| {
                        let mut local = Vector3::zeros();
                        local[f / 2] = if f % 2 == 1 { 1.0 } else { -1.0 };
                        to_base * local
                    })
                })
            })
            .collect();
        let mut scanner = Self {
            width: s.resolution[0],
            height: s.resolution[1],
            camera: View::new(
                pose.rotation.to_rotation_matrix().into_inner(),
                pose.translation.vector,
                [1.0 / k.fx, 1.0 / k.fy, k.cx, k.cy].map(|v| v as f32),
            ),
            projector: s.projector_position().coords.cast::<f32>(),
            near: s.range[0] as f32,
            far: s.range[1] as f32,
            sigma: s.depth_noise_sigma as f32,
            min_cos: (s.grazing_limit_deg.to_radians().cos() as f32).max(0.0),
            statics,
            face_normals,
            static_pixels: Vec::new(),
        };
        scanner.static_pixels = (0..scanner.height)
            .into_par_iter()
            .flat_map_iter(|row| (0..scanner.width).map(move |col| (col, row)))
            .map(|(col, row)| scanner.trace_static(&scanner.ray_dir(col, row)))
            .collect();
        scanner
    }

    /// Scans the cell with `objects` in it. Points (base frame) come in row-major pixel
    /// order with camera-facing unit normals and labels; the noise is a function of `seed`
    /// alone, whatever the thread count.
    pub fn capture(&self, objects: &[ScanObject], seed: u64) -> Result<PointCloud, ScanError> {
        // Shadow rays all end at the projector: a view from there, oriented like the camera.
        let projector = self.camera.moved_to(self.projector);
        let grid = FrustumGrid::build(&world_triangles(objects)?, self.camera, self.width, self.height, projector);
        let rows: Vec<Vec<Sample>> =
            (0..self.height).into_par_iter().map(|row| self.scan_row(&grid, row, seed)).collect();
        let n = rows.iter().map(Vec::len).sum();
        let (mut points, mut normals, mut labels) =
            (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        for (p, normal, label) in rows.into_iter().flatten() {
            points.push(p);
            normals.push(normal);
            labels.push(label);
        }
        Ok(PointCloud { points, normals: Some(normals), labels: Some(labels) })
    }

    /// Unit base-frame direction of the ray through the centre of pixel `(col, row)`.
    #[inline]
    fn ray_dir(&self, col: u32, row: u32) -> Vector3<f32> {
        self.camera.ray_dir(col, row)
    }

    fn scan_row(&self, grid: &FrustumGrid, row: u32, seed: u64) -> Vec<Sample> {
        // One ChaCha stream per row: the same noise whichever thread scans the row.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(row as u64);
        let mut out = Vec::with_capacity(self.width as usize);
        let statics = &self.static_pixels[(row * self.width) as usize..][..self.width as usize];
        for (col, sp) in (0..self.width).zip(statics) {
            let dir = self.ray_dir(col, row);
            let origin = self.camera.origin;
            let ray = Ray::new(origin, dir);
            // The static hit clips the object search: only nearer triangles matter.
            let (t, normal, label, static_lit) = match grid.closest(col, row, &ray, sp.t) {
                Some(hit) => {
                    let normal = if hit.normal.dot(&dir) > 0.0 { -hit.normal } else { hit.normal };
                    (hit.t, normal, hit.tag, None)
                }
                None if sp.face == NO_FACE => continue,
                None => (sp.t, self.face_normals[sp.face as usize], BACKGROUND, Some(sp.lit)),
            };
            if t < self.near || -normal.dot(&dir) < self.min_cos {
                continue;
            }
            let hit = origin + dir * t;
            let lit = static_lit.unwrap_or_else(|| self.lit_by_statics(&hit, &normal));
            if !lit || self.shadowed_by_objects(grid, &hit) {
                continue;
            }
            let noise = truncated_normal(&mut rng);
            out.push((Point3::from(origin + dir * (t + self.sigma * noise)), normal, label));
        }
        out
    }

    /// Nearest static surface within `far` along a camera ray, and whether it is lit.
    fn trace_static(&self, dir: &Vector3<f32>) -> StaticPixel {
        let mut best = StaticPixel { t: self.far, face: NO_FACE, lit: false };
        let mut box_index = 0;
        for frame in &self.statics {
            let origin = frame.to_local * self.camera.origin + frame.offset;
            let local_dir = frame.to_local * dir;
            let inv = reciprocal(&local_dir);
            for (lo, hi) in &frame.boxes {
                let (near, axis, far) = slabs(&origin, &inv, lo, hi);
                if near <= far && near > 0.0 && near < best.t {
                    // The entry face is the one whose outward normal opposes the ray.
                    let positive = local_dir[axis] < 0.0;
                    best = StaticPixel {
                        t: near,
                        face: (6 * box_index + 2 * axis + positive as usize) as u16,
                        lit: false,
                    };
                }
                box_index += 1;
            }
        }
        if best.face != NO_FACE {
            let hit = self.camera.origin + dir * best.t;
            best.lit = self.lit_by_statics(&hit, &self.face_normals[best.face as usize]);
        }
        best
    }

    /// Whether the projector lights `point` (on a surface with camera-facing `normal`) as far
    /// as the static geometry goes.
    fn lit_by_statics(&self, point: &Vector3<f32>, normal: &Vector3<f32>) -> bool {
        let (ray, distance) = self.shadow_ray(point);
        // The projector behind the surface the camera sees: shadowed by that surface itself.
        if normal.dot(&ray.dir) <= 0.0 {
            return false;
        }
        self.statics.iter().all(|frame| {
            let origin = frame.to_local * ray.origin + frame.offset;
            let inv = reciprocal(&(frame.to_local * ray.dir));
            frame.boxes.iter().all(|(lo, hi)| {
                let (near, _, far) = slabs(&origin, &inv, lo, hi);
                near.max(SHADOW_OFFSET) > far.min(distance)
            })
        })
    }

    fn shadowed_by_objects(&self, grid: &FrustumGrid, point: &Vector3<f32>) -> bool {
        let (ray, distance) = self.shadow_ray(point);
        grid.occluded(&ray, SHADOW_OFFSET, distance)
    }

    /// The ray from `point` to the projector, and its length.
    fn shadow_ray(&self, point: &Vector3<f32>) -> (Ray, f32) {
        let to_projector = self.projector - point;
        let distance = to_projector.norm();
        (Ray::new(*point, to_projector / distance), distance)
    }
}

/// Component-wise 1 / v for slab tests, zeros replaced by a tiny value of the same sign: an
/// infinite reciprocal times a zero offset would make NaN for a ray in a box's face plane.
fn reciprocal(v: &Vector3<f32>) -> Vector3<f32> {
    v.map(|c| 1.0 / if c.abs() < 1e-30 { 1e-30f32.copysign(c) } else { c })
}

/// The objects' triangles in the base frame, tagged with their labels.
fn world_triangles(objects: &[ScanObject]) -> Result<Vec<Tagged>, ScanError> {
    let mut triangles = Vec::with_capacity(objects.iter().map(|o| o.mesh.triangles.len()).sum());
    for (index, object) in objects.iter().enumerate() {
        let bad = |reason: String| ScanError::BadObject { index, label: object.label, reason };
        if object.label == BACKGROUND {
            return Err(bad(format!("label {BACKGROUND} is reserved for the background")));
        }
        let (t, q) = (&object.pose.translation.vector, &object.pose.rotation.coords);
        if !t.iter().chain(q.iter()).all(|c| c.is_finite()) {
            return Err(bad(format!("pose is not finite (translation {t:?}, quaternion {q:?})")));
        }
        if let Some(defect) = object.mesh.defect() {
            return Err(bad(defect));
        }
        let pose = object.pose.cast::<f32>();
        let vertices: Vec<Point3<f32>> = object.mesh.vertices.iter().map(|v| pose * v).collect();
        triangles.extend(object.mesh.triangles.iter().map(|t| (t.map(|i| vertices[i as usize]), object.label)));
    }
    Ok(triangles)
}

/// A standard normal sample within +-NOISE_TRUNCATION.
fn truncated_normal(rng: &mut ChaCha8Rng) -> f32 {
    loop {
        let n: f32 = rng.sample(StandardNormal);
        if n.abs() <= NOISE_TRUNCATION {
            return n;
        }
    }
}
