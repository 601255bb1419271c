//! Settled scenes as data: the objects at rest with their poses, those lost, how the settle
//! ended (`binpick scene --out` writes a [`SceneState`]; `sim::settle` makes and restores them).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::spec::Layout;
use crate::config::{ConfigFile, Invalid};
use crate::geometry::BACKGROUND;

/// A pose as written to scene files: translation and unit quaternion (x, y, z, w).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseRecord {
    /// Translation in metres.
    pub xyz: [f64; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub quat_xyzw: [f64; 4],
}

impl From<&Isometry3<f64>> for PoseRecord {
    fn from(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion();
        Self { xyz: [t.x, t.y, t.z], quat_xyzw: [q.i, q.j, q.k, q.w] }
    }
}

impl PoseRecord {
    /// The rigid transform, renormalising a quaternion that is not unit.
    pub fn isometry(&self) -> Isometry3<f64> {
        let [x, y, z, w] = self.quat_xyzw;
        let q = Quaternion::new(w, x, y, z);
        // Quaternions this module wrote are unit to f32 precision: keep them bit for bit, so a
        // saved scene restores exactly; renormalise anything else.
        let rotation = if (q.norm() - 1.0).abs() < 1e-6 {
            UnitQuaternion::new_unchecked(q)
        } else {
            UnitQuaternion::from_quaternion(q)
        };
        Isometry3::from_parts(Translation3::new(self.xyz[0], self.xyz[1], self.xyz[2]), rotation)
    }
}

/// An object at rest in the bin. `label` is what the scanner writes on its points.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacedObject {
    /// Label of the object's points in scans (object instance index + 1, never `BACKGROUND`).
    pub label: u32,
    /// Library id of the object.
    pub id: String,
    /// Pose of the object's mesh frame in the base frame.
    pub pose: PoseRecord,
}

/// An object that would not stay in the bin and was taken out of the scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LostObject {
    /// Library id of the object.
    pub id: String,
    /// Why it was taken out.
    pub reason: String,
}

/// The settled scene as data.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneState {
    /// Name of the scene it was settled from.
    pub name: String,
    /// Seed the scene was settled with.
    pub seed: u64,
    /// How the objects were put into the bin.
    pub layout: Layout,
    /// The objects at rest in the bin.
    pub objects: Vec<PlacedObject>,
    /// Objects taken out because they would not stay in the bin.
    pub lost: Vec<LostObject>,
    /// How many objects were dropped again after landing outside the bin.
    pub redrops: u32,
    /// How the final settle ended.
    pub settle: SettleStats,
}

/// How a settle ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettleStats {
    /// Physics steps taken.
    pub steps: u32,
    /// Simulated time, seconds.
    pub sim_time: f64,
    /// False when the time cap ended it before everything came to rest.
    pub at_rest: bool,
    /// Fastest object at the end: (linear m/s, angular rad/s).
    pub residual_speed: [f64; 2],
}

/// Seed of the scanner noise of capture `index` of the scene seeded `scene_seed`.
pub fn capture_seed(scanner_seed: u64, scene_seed: u64, index: u64) -> u64 {
    let mut rng = ChaCha8Rng::seed_from_u64(scanner_seed);
    rng.set_stream(scene_seed);
    rng.set_word_pos(u128::from(index) * 2);
    rng.random()
}

impl ConfigFile for SceneState {
    fn validate(&self) -> Result<(), Invalid> {
        let mut labels = std::collections::HashSet::new();
        for (i, o) in self.objects.iter().enumerate() {
            if o.label == BACKGROUND || !labels.insert(o.label) {
                return Err(Invalid::new(format!("objects[{i}].label"), o.label, "must be 1 or more and unique"));
            }
            let PoseRecord { xyz, quat_xyzw } = o.pose;
            let norm = quat_xyzw.iter().map(|q| q * q).sum::<f64>().sqrt();
            let unit = (norm - 1.0).abs() < 1e-3; // false for NaN too
            if !xyz.iter().all(|v| v.is_finite()) || !unit {
                return Err(Invalid::new(
                    format!("objects[{i}].pose"),
                    o.pose,
                    "needs finite xyz and a unit quaternion",
                ));
            }
        }
        Ok(())
    }
}
