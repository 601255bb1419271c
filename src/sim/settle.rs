//! Scene settling: choose objects, drop them into the bin (pile) or set them side by side
//! (packed), step rapier until at rest, re-drop or remove objects that left the bin; and
//! restoring a saved [`SceneState`] into a live world.

use std::collections::HashMap;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::{CellWorld, ScanObject, SimError};
use crate::assets::{AssetError, ObjectLibrary, ObjectModel, Split};
use crate::config::CellConfig;
use crate::scene::{Layout, LostObject, PlacedObject, SceneSpec, SceneState, SettleStats, capture_seed};

/// How many times an object that left the bin is dropped again before it is removed.
const MAX_REDROPS: u32 = 2;
/// How far above the rim an object's centre may rest (on top of others) and still count as in the bin.
pub const ABOVE_RIM_ALLOWANCE: f64 = 0.15;
/// Tries at a free spot on the floor for a packed object before it is dropped instead.
const PACKED_TRIES: usize = 60;

/// Why a scene could not be generated or restored.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// An object model could not be loaded from the library.
    #[error(transparent)]
    Asset(#[from] AssetError),
    /// An object could not be put into the physics world.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The scene draws from a split that has no objects in the library.
    #[error("scene `{scene}`: split `{split}` has no objects in the library")]
    EmptySplit {
        /// The scene's name.
        scene: String,
        /// The split it draws from.
        split: Split,
    },
}

/// A settled scene with its live physics world and the models of its objects (by label).
pub struct Scene {
    /// Where every object came to rest, and how the settle went.
    pub state: SceneState,
    /// The physics world, objects at rest.
    pub world: CellWorld,
    /// Each object's model, by label.
    pub models: HashMap<u32, Arc<ObjectModel>>,
}

impl Scene {
    /// Each object's surface mesh at its current pose, for the scanner.
    pub fn scan_objects(&self) -> Result<Vec<ScanObject<'_>>, SimError> {
        self.world
            .objects()
            .iter()
            .map(|o| {
                Ok(ScanObject {
                    mesh: &self.models[&o.label].mesh,
                    pose: self.world.object_pose(o.label)?,
                    label: o.label,
                })
            })
            .collect()
    }

    /// Seed of the scanner noise of capture `index` of this scene: the cell's scanner seed
    /// mixed with the scene seed, so scenes and captures get unrelated noise.
    pub fn capture_seed(&self, cell: &CellConfig, index: u64) -> u64 {
        capture_seed(cell.seeds.scanner, self.state.seed, index)
    }
}

impl Scene {
    /// Rebuilds a settled scene from its saved state (`binpick scene --out`): the same
    /// objects, labels and poses, without settling again.
    pub fn restore(cell: &CellConfig, library: &ObjectLibrary, state: SceneState) -> Result<Self, SceneError> {
        let mut world = CellWorld::new(cell);
        let mut models = HashMap::new();
        for o in &state.objects {
            let model = Arc::new(library.model(&o.id)?);
            world.insert_object(o.label, &model, &o.pose.isometry())?;
            models.insert(o.label, model);
        }
        Ok(Scene { state, world, models })
    }
}

/// Builds, drops and settles one scene. The same cell, library and spec give the same scene.
pub fn generate(cell: &CellConfig, library: &ObjectLibrary, spec: &SceneSpec) -> Result<Scene, SceneError> {
    let seed = spec.seed.unwrap_or(cell.seeds.scenes);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let ids = choose_objects(spec, library, &mut rng)?;
    let mut world = CellWorld::new(cell);
    let mut models = HashMap::new();
    let mut dropper = Dropper::new(cell);
    for id in &ids {
        let model = Arc::new(library.model(id)?);
        let pose = match spec.layout {
            Layout::Pile => dropper.pile_pose(&model, &mut rng),
            Layout::Packed => {
                dropper.packed_pose(&model, &mut rng).unwrap_or_else(|| dropper.pile_pose(&model, &mut rng))
            }
        };
        let label = world.add_object(&model, &pose)?;
        models.insert(label, model);
    }
    let mut settle = world.settle();
    let mut redrops = 0;
    let mut lost = Vec::new();
    for round in 0..=MAX_REDROPS {
        let outside = outside_bin(cell, &world)?;
        if outside.is_empty() {
            break;
        }
        if round == MAX_REDROPS {
            for label in outside {
                world.remove_object(label)?;
                let id = models.remove(&label).map(|m| m.info.id.clone()).unwrap_or_default();
                tracing::warn!(scene = %spec.name, %id, "object left the bin {MAX_REDROPS} times: removed");
                lost.push(LostObject { id, reason: format!("left the bin after {MAX_REDROPS} re-drops") });
            }
            break;
        }
        dropper.restart_above(&world);
        for label in outside {
            let pose = dropper.pile_pose(&models[&label], &mut rng);
            world.set_object_pose(label, &pose)?;
            redrops += 1;
        }
        let again = world.settle();
        settle = SettleStats { steps: settle.steps + again.steps, sim_time: settle.sim_time + again.sim_time, ..again };
    }
    let objects = world
        .objects()
        .iter()
        .map(|o| Ok(PlacedObject { label: o.label, id: o.id.clone(), pose: (&world.object_pose(o.label)?).into() }))
        .collect::<Result<_, SimError>>()?;
    let state = SceneState { name: spec.name.clone(), seed, layout: spec.layout, objects, lost, redrops, settle };
    Ok(Scene { state, world, models })
}

fn choose_objects(spec: &SceneSpec, library: &ObjectLibrary, rng: &mut ChaCha8Rng) -> Result<Vec<String>, SceneError> {
    let Some(rule) = spec.sample else {
        for id in &spec.objects {
            library.get(id)?;
        }
        return Ok(spec.objects.clone());
    };
    let pool = library.ids_in(rule.split);
    if pool.is_empty() {
        return Err(SceneError::EmptySplit { scene: spec.name.clone(), split: rule.split });
    }
    let n = rng.random_range(rule.count[0]..=rule.count[1]);
    // Without replacement while the split is large enough, so scenes hold distinct objects.
    let picks: Vec<usize> = if n <= pool.len() {
        rand::seq::index::sample(rng, pool.len(), n).into_vec()
    } else {
        (0..n).map(|_| rng.random_range(0..pool.len())).collect()
    };
    Ok(picks.into_iter().map(|i| pool[i].to_string()).collect())
}

/// Labels of objects whose centre of mass is not in the bin's cavity.
fn outside_bin(cell: &CellConfig, world: &CellWorld) -> Result<Vec<u32>, SimError> {
    let mut out = Vec::new();
    for o in world.objects() {
        if !cell.bin.contains(&world.object_position(o.label)?, 0.0, ABOVE_RIM_ALLOWANCE) {
            out.push(o.label);
        }
    }
    Ok(out)
}

/// Picks start poses: a column of drops above the bin, or free spots on its floor.
struct Dropper {
    bin: Isometry3<f64>,
    half_inner: Vector3<f64>,
    floor_z: f64,
    next_drop_z: f64,
    rim_drop_z: f64,
    /// Floor discs taken by packed objects: (centre x, y in the bin frame, radius).
    discs: Vec<(f64, f64, f64)>,
}

impl Dropper {
    fn new(cell: &CellConfig) -> Self {
        let (lo, hi) = cell.bin.inner_box();
        let rim_drop_z = hi.z + cell.physics.drop_height;
        Self {
            bin: cell.bin.isometry(),
            half_inner: (hi - lo) / 2.0,
            floor_z: lo.z,
            next_drop_z: rim_drop_z,
            rim_drop_z,
            discs: Vec::new(),
        }
    }

    /// Starts the drop column above everything now in the world.
    fn restart_above(&mut self, world: &CellWorld) {
        let top =
            world.objects().iter().filter_map(|o| world.object_position(o.label).ok()).map(|p| p.z).fold(0.0, f64::max);
        self.next_drop_z = self.rim_drop_z.max(self.bin.inverse_transform_point(&Point3::new(0.0, 0.0, top)).z + 0.1);
    }

    /// A random orientation over the bin, above the previous drop so bodies start apart.
    fn pile_pose(&mut self, model: &ObjectModel, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
        let radius = bounding_radius(model);
        let q = Quaternion::new(
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        let rotation = UnitQuaternion::from_quaternion(q);
        let x = uniform_within(rng, self.half_inner.x, radius);
        let y = uniform_within(rng, self.half_inner.y, radius);
        let z = self.next_drop_z + radius;
        self.next_drop_z = z + radius + 0.01;
        self.bin * Isometry3::from_parts(Translation3::new(x, y, z), rotation)
    }

    /// Upright (the mesh's own orientation) with a random yaw, on a free spot of the floor.
    fn packed_pose(&mut self, model: &ObjectModel, rng: &mut ChaCha8Rng) -> Option<Isometry3<f64>> {
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rng.random_range(0.0..std::f64::consts::TAU));
        let (lo, hi) = model.mesh.bounds();
        let radius = (hi.x - lo.x).hypot(hi.y - lo.y) as f64 / 2.0;
        for _ in 0..PACKED_TRIES {
            let x = uniform_within(rng, self.half_inner.x, radius);
            let y = uniform_within(rng, self.half_inner.y, radius);
            if self.discs.iter().all(|&(cx, cy, r)| (x - cx).hypot(y - cy) > r + radius) {
                self.discs.push((x, y, radius));
                let z = self.floor_z - lo.z as f64 + 0.002;
                return Some(self.bin * Isometry3::from_parts(Translation3::new(x, y, z), yaw));
            }
        }
        None
    }
}

/// Uniform in [-half + margin, half - margin], or the middle third when the margin leaves no room.
fn uniform_within(rng: &mut ChaCha8Rng, half: f64, margin: f64) -> f64 {
    let room = (half - margin).max(half / 3.0);
    rng.random_range(-room..=room)
}

/// Largest distance of a mesh vertex from the centre of mass.
fn bounding_radius(model: &ObjectModel) -> f64 {
    model.mesh.vertices.iter().map(|v| v.coords.norm() as f64).fold(0.0, f64::max)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::assets::{LIBRARY_VERSION, ObjectInfo, library::LibraryIndex};
    use crate::config::load_cell;
    use crate::geometry::{ply, shapes::cuboid};

    /// A library of `n` boxes of assorted sizes (split `novel`) in a temporary folder.
    pub(crate) fn box_library(n: usize) -> (tempfile::TempDir, ObjectLibrary) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("mesh")).unwrap();
        let mut objects = Vec::new();
        for i in 0..n {
            let half = [0.02 + 0.01 * (i % 3) as f32, 0.03, 0.015 + 0.01 * (i % 2) as f32];
            let mesh = cuboid(half, [0.0; 3]);
            let id = format!("box-{i}");
            let file = format!("mesh/{id}.ply");
            ply::write_mesh(&dir.path().join(&file), &mesh, Some(&[0; 8])).unwrap();
            let volume = mesh.signed_volume();
            objects.push(ObjectInfo {
                id,
                name: "box".into(),
                source: "test".into(),
                licence: "test".into(),
                split: Split::Novel,
                size: half.map(|h| 2.0 * h as f64),
                min_width: 2.0 * half.iter().cloned().fold(f32::MAX, f32::min) as f64,
                volume,
                density: 500.0,
                mass: 500.0 * volume,
                mesh: file.clone().into(),
                convex: file.into(),
                pieces: 1,
                triangles: 12,
            });
        }
        let index = LibraryIndex { version: LIBRARY_VERSION, objects };
        std::fs::write(ObjectLibrary::index_path(dir.path()), yaml_serde::to_string(&index).unwrap()).unwrap();
        let library = ObjectLibrary::load(dir.path()).unwrap();
        (dir, library)
    }

    fn spec(layout: Layout, seed: u64) -> SceneSpec {
        SceneSpec {
            name: "t".into(),
            seed: Some(seed),
            layout,
            objects: Vec::new(),
            sample: Some(crate::scene::SampleRule { split: Split::Novel, count: [5, 5] }),
        }
    }

    #[test]
    fn pile_settles_inside_the_bin_deterministically() {
        let cell = load_cell(None).unwrap();
        let (_dir, library) = box_library(6);
        let a = generate(&cell, &library, &spec(Layout::Pile, 3)).unwrap();
        assert!(a.state.settle.at_rest, "{:?}", a.state.settle);
        assert_eq!(a.state.objects.len() + a.state.lost.len(), 5);
        for o in &a.state.objects {
            let p = o.pose.isometry().translation.vector.into();
            assert!(cell.bin.contains(&p, 0.0, ABOVE_RIM_ALLOWANCE), "{} at {p}", o.id);
        }
        let b = generate(&cell, &library, &spec(Layout::Pile, 3)).unwrap();
        let poses = |s: &Scene| s.state.objects.iter().map(|o| (o.id.clone(), o.pose)).collect::<Vec<_>>();
        assert_eq!(poses(&a), poses(&b), "same seed, same settled poses to the bit");
        let c = generate(&cell, &library, &spec(Layout::Pile, 4)).unwrap();
        assert_ne!(poses(&a), poses(&c));
    }

    #[test]
    fn packed_objects_stand_on_the_floor() {
        let cell = load_cell(None).unwrap();
        let (_dir, library) = box_library(3);
        let scene = generate(&cell, &library, &spec(Layout::Packed, 8)).unwrap();
        let floor = cell.bin.inner_box().0.z;
        for o in &scene.state.objects {
            let half_z = library.get(&o.id).unwrap().size[2] / 2.0;
            let z = o.pose.xyz[2];
            // Boxes placed upright rest on the floor or on another box, never tilted into it.
            assert!(z >= floor + half_z - 0.003, "{} sinks to {z}", o.id);
        }
    }

    #[test]
    fn unknown_object_is_a_clear_error() {
        let cell = load_cell(None).unwrap();
        let (_dir, library) = box_library(1);
        let spec = SceneSpec { objects: vec!["nope".into()], sample: None, ..spec(Layout::Pile, 1) };
        let message = generate(&cell, &library, &spec).err().unwrap().to_string();
        assert!(message.contains("nope"), "{message}");
    }
}
