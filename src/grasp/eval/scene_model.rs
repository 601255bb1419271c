//! The scene model graspnetAPI evaluates against: every object's model points (its surface,
//! voxel-averaged at 0.008 m) at its pose, and the bin's floor and walls as a solid grid of
//! points standing in for graspnetAPI's table points.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use super::EvalError;
use crate::config::BinConfig;
use crate::geometry::TriMesh;
use crate::geometry::sampling::{sample_surface, voxel_down_sample};
use crate::grasp::contact::MeshShape;

/// Surface samples per voxel face (voxel / 5 apart): dense enough that every voxel the
/// surface crosses is hit, like graspnetAPI's dense model clouds before `voxel_sample_points`.
const SAMPLES_PER_VOXEL_EDGE: f64 = 5.0;
const MAX_SURFACE_SAMPLES: usize = 400_000;

/// What the evaluation needs of one library object: its model points and its mesh for the
/// finger contacts. Built once per object and shared by every scene holding it.
pub struct ObjectEvalModel {
    /// The object's library id.
    pub id: String,
    /// Voxel-averaged surface points, object frame.
    pub points: Vec<Point3<f64>>,
    /// The surface mesh, ready for the finger contacts' ray casts.
    pub shape: MeshShape,
    /// The surface mesh, object frame.
    pub mesh: TriMesh,
}

impl ObjectEvalModel {
    /// Samples the surface of `mesh` (object frame) and voxel-averages it at `voxel` metres.
    pub fn new(id: &str, mesh: &TriMesh, voxel: f64) -> Result<Self, EvalError> {
        let bad = |message: String| EvalError::Model { id: id.into(), message };
        let shape = MeshShape::new(mesh).map_err(|error| EvalError::Shape { id: id.into(), error })?;
        let spacing = voxel / SAMPLES_PER_VOXEL_EDGE;
        let count = ((mesh.surface_area() / (spacing * spacing)).ceil() as usize).clamp(1000, MAX_SURFACE_SAMPLES);
        let dense = sample_surface(mesh, count, 0);
        let points: Vec<Point3<f64>> =
            voxel_down_sample(&dense, voxel as f32).iter().map(|p| p.cast::<f64>()).collect();
        if points.is_empty() {
            return Err(bad("the mesh has no surface to sample".into()));
        }
        Ok(Self { id: id.into(), points, shape, mesh: mesh.clone() })
    }
}

/// One object of a scene: its scene label, pose (object to base frame) and model.
#[derive(Clone)]
pub struct EvalObject {
    /// The object's scene label.
    pub label: u32,
    /// Object frame in the scene frame.
    pub pose: Isometry3<f64>,
    /// The object's evaluation model.
    pub model: Arc<ObjectEvalModel>,
}

/// Every object's model points in the scene frame, which object each belongs to, and the
/// static points (bin) that take part in collision checks only.
#[derive(Debug, Clone)]
pub struct SceneModel {
    /// Every object's model points, scene frame.
    pub object_points: Vec<Point3<f64>>,
    /// Index (into the objects the model was built from) of each object point.
    pub owner: Vec<usize>,
    /// Axis-aligned bounds of each object's points in the scene frame.
    pub bounds: Vec<(Point3<f64>, Point3<f64>)>,
    /// Points of the bin, scene frame: in collision checks, never assigned a grasp.
    pub environment: Vec<Point3<f64>>,
}

impl SceneModel {
    /// The model of `objects` at their poses, with the static `environment` points.
    pub fn new(objects: &[EvalObject], environment: Vec<Point3<f64>>) -> Self {
        let mut object_points = Vec::new();
        let mut owner = Vec::new();
        let mut bounds = Vec::with_capacity(objects.len());
        for (i, o) in objects.iter().enumerate() {
            let start = object_points.len();
            object_points.extend(o.model.points.iter().map(|p| o.pose * p));
            owner.resize(object_points.len(), i);
            let placed = &object_points[start..];
            let lo = placed.iter().fold(Point3::from([f64::INFINITY; 3]), |a, p| a.inf(p));
            let hi = placed.iter().fold(Point3::from([f64::NEG_INFINITY; 3]), |a, p| a.sup(p));
            bounds.push((lo, hi));
        }
        Self { object_points, owner, bounds, environment }
    }

    /// Number of objects.
    pub fn object_count(&self) -> usize {
        self.bounds.len()
    }

    /// Index of the object owning the model point nearest to `p` (graspnetAPI's
    /// `compute_closest_points`); `None` when the scene has no object points.
    pub fn nearest_object(&self, p: &Point3<f64>) -> Option<usize> {
        let mut best = (f64::INFINITY, None);
        for (q, &i) in self.object_points.iter().zip(&self.owner) {
            let d = (q - p).norm_squared();
            if d < best.0 {
                best = (d, Some(i));
            }
        }
        best.1
    }

    /// Object and environment points strictly inside object `i`'s bounds grown by `outlier`:
    /// graspnetAPI's crop before the collision check.
    pub fn points_near(&self, i: usize, outlier: f64) -> Vec<Point3<f64>> {
        let (lo, hi) = self.bounds[i];
        let grow = Vector3::repeat(outlier);
        let (lo, hi) = (lo - grow, hi + grow);
        let inside = |p: &&Point3<f64>| (0..3).all(|k| lo[k] < p[k] && p[k] < hi[k]);
        self.object_points.iter().chain(&self.environment).filter(inside).copied().collect()
    }
}

/// A solid grid of points filling a box (half extents, centre, in the frame `pose` maps to
/// the scene), at most `spacing` apart on every axis and including the faces, like
/// graspnetAPI's `create_table_points` (which fills the table slab with a 0.008 m grid).
pub fn box_points(half: &Vector3<f64>, centre: &Point3<f64>, pose: &Isometry3<f64>, spacing: f64) -> Vec<Point3<f64>> {
    let steps = half.map(|h| ((2.0 * h / spacing).ceil() as usize).max(1));
    let mut out = Vec::with_capacity((steps.x + 1) * (steps.y + 1) * (steps.z + 1));
    let axis = |k: usize, i: usize| centre[k] - half[k] + 2.0 * half[k] * i as f64 / steps[k] as f64;
    for i in 0..=steps.x {
        for j in 0..=steps.y {
            for l in 0..=steps.z {
                out.push(pose * Point3::new(axis(0, i), axis(1, j), axis(2, l)));
            }
        }
    }
    out
}

/// The bin's floor and four walls as point grids in the base frame.
pub fn bin_points(bin: &BinConfig, spacing: f64) -> Vec<Point3<f64>> {
    let pose = bin.isometry();
    bin.slabs().iter().flat_map(|(half, centre)| box_points(half, centre, &pose, spacing)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    #[test]
    fn model_points_cover_the_surface_at_the_voxel_and_follow_the_pose() {
        let mesh = cuboid([0.05, 0.03, 0.02], [0.0; 3]);
        let model = Arc::new(ObjectEvalModel::new("box", &mesh, 0.008).unwrap());
        // Every point lies on (or, averaged in a voxel across an edge, just inside) the box.
        for p in &model.points {
            assert!(p.x.abs() <= 0.0501 && p.y.abs() <= 0.0301 && p.z.abs() <= 0.0201, "{p}");
        }
        let area = mesh.surface_area();
        let per_voxel = area / (0.008 * 0.008);
        assert!(
            (model.points.len() as f64) > 0.7 * per_voxel,
            "{} points for {per_voxel:.0} voxel faces",
            model.points.len()
        );
        let pose = Isometry3::translation(1.0, 0.0, 0.0);
        let scene = SceneModel::new(&[EvalObject { label: 3, pose, model: model.clone() }], Vec::new());
        assert_eq!(scene.nearest_object(&Point3::new(1.0, 0.0, 0.5)), Some(0));
        assert!((scene.bounds[0].0.x - 0.95).abs() < 0.005, "{:?}", scene.bounds[0]);
    }

    #[test]
    fn box_points_fill_the_slab_including_its_faces() {
        let pts =
            box_points(&Vector3::new(0.1, 0.05, 0.005), &Point3::new(0.0, 0.0, 0.005), &Isometry3::identity(), 0.008);
        let top = pts.iter().filter(|p| (p.z - 0.01).abs() < 1e-12).count();
        assert!(top > 0 && pts.iter().any(|p| p.z.abs() < 1e-12), "top and bottom faces");
        let max_x = pts.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        assert!((max_x - 0.1).abs() < 1e-12);
        // Neighbours along x are at most the spacing apart.
        let mut xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        assert!(xs.windows(2).all(|w| w[1] - w[0] <= 0.008 + 1e-12));
    }
}
