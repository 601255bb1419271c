//! Grasps constructed from the scene's own object models: antipodal closing lines through
//! each object that need at most the lowest friction level, with the approach turned
//! towards the scanner and kept only where the evaluation gripper fits. Not a predictor (it
//! sees the true poses): the ceiling check of the protocol, and the test fixture for "good
//! grasps score high AP".

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::protocol::{gripper_test, min_friction};
use super::{EvalConfig, EvalObject, SceneModel};
use crate::geometry::TriMesh;
use crate::grasp::Grasp;

/// Random closing lines tried per object before giving up on more grasps.
const TRIES_PER_OBJECT: usize = 600;
/// How far the fingertips reach past the jaws' centre line (graspnetAPI's depths: 0.01 .. 0.04).
const DEPTH: f64 = 0.02;
/// Extra opening beyond the contacts, so the fingers start clear of the surface.
const CLEARANCE: f64 = 0.01;
/// Distances into the object at which the jaws' centre is tried along a closing line.
const CENTRE_OFFSETS: [f64; 4] = [0.005, 0.015, 0.025, 0.04];

/// Area-weighted triangle sampling with face normals.
struct AreaSampler {
    cumulative: Vec<f64>,
}

impl AreaSampler {
    fn new(mesh: &TriMesh) -> Self {
        let mut total = 0.0;
        let cumulative = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.corners(t).map(|p| p.cast::<f64>());
                total += (b - a).cross(&(c - a)).norm() / 2.0;
                total
            })
            .collect();
        Self { cumulative }
    }

    /// A uniform surface point and its triangle's outward unit normal.
    fn sample(&self, mesh: &TriMesh, rng: &mut ChaCha8Rng) -> Option<(Point3<f64>, Vector3<f64>)> {
        let total = *self.cumulative.last()?;
        let target = rng.random::<f64>() * total;
        let t = self.cumulative.partition_point(|&c| c < target).min(self.cumulative.len() - 1);
        let [a, b, c] = mesh.corners(t).map(|p| p.cast::<f64>());
        let normal = (b - a).cross(&(c - a)).try_normalize(1e-15)?;
        let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        Some((a + (b - a) * u + (c - a) * v, normal))
    }
}

/// Up to `per_object` grasps per object that pass the evaluation's collision, empty and
/// force-closure (at the lowest friction level) tests on this scene model; confidences are
/// random in (0.5, 1). `up` is the direction the approach comes from (the scanner's side).
pub fn oracle_grasps(
    model: &SceneModel,
    objects: &[EvalObject],
    config: &EvalConfig,
    per_object: usize,
    up: &Vector3<f64>,
    seed: u64,
) -> Vec<Grasp> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let best_mu = config.friction.first().copied().unwrap_or(0.2);
    let mut out = Vec::new();
    for (i, o) in objects.iter().enumerate() {
        let points = model.points_near(i, config.outlier);
        let surface = AreaSampler::new(&o.model.mesh);
        let mut found = 0;
        for _ in 0..TRIES_PER_OBJECT {
            if found >= per_object {
                break;
            }
            // A surface point and its inward normal as the closing line; the jaws' centre is
            // tried at a few depths along it so that one of them lies between the two walls.
            let Some((point, normal)) = surface.sample(&o.model.mesh, &mut rng) else { break };
            let closing = -normal;
            let pair = CENTRE_OFFSETS
                .iter()
                .find_map(|&s| o.model.shape.close_fingers(&(point + closing * s), &closing, config.max_width));
            let Some(pair) = pair.filter(|p| p.min_friction() <= best_mu) else { continue };
            let y = o.pose.rotation * closing;
            // The approach comes from `up`'s side, perpendicular to the closing line, tilted at random.
            let Some(down) = (-up - y * y.dot(&-up)).try_normalize(0.3) else { continue };
            let x = Rotation3::from_axis_angle(&Unit::new_normalize(y), (rng.random::<f64>() - 0.5) * 1.0) * down;
            let rotation = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[x, y, x.cross(&y)]));
            let middle = o.pose * nalgebra::center(&pair.points[0], &pair.points[1]);
            let grasp = Grasp {
                pose: Isometry3::from_parts(Translation3::from(middle.coords - x * DEPTH), rotation),
                width: (pair.width() + CLEARANCE).min(config.max_width),
                height: config.gripper.height,
                depth: DEPTH,
                score: 0.5 + 0.5 * rng.random::<f64>(),
                object: Some(o.label),
            };
            let (collided, inner) = gripper_test(&grasp, &points, config);
            let closes = min_friction(&grasp, o).is_some_and(|mu| mu <= best_mu + 1e-9);
            let assigned = model.nearest_object(&Point3::from(grasp.pose.translation.vector)) == Some(i);
            if !collided && inner >= config.empty_threshold && closes && assigned {
                out.push(grasp);
                found += 1;
            }
        }
    }
    out
}
