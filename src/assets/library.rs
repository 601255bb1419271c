//! Reading the committed object library (`index.yaml`, `mesh/*.ply`, `convex/*.ply`).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::config::{self, ConfigError, ConfigFile, Invalid};
use crate::geometry::{TriMesh, ply};

/// Format version of `index.yaml`; bump when the layout changes.
pub const LIBRARY_VERSION: u32 = 1;

/// Why the object library or one of its objects could not be loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AssetError {
    /// `index.yaml` could not be read or is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An object's mesh or convex PLY could not be read.
    #[error(transparent)]
    Ply(#[from] ply::PlyError),
    /// No object of the library has this id.
    #[error("object library {root}: no object `{id}`")]
    UnknownObject {
        /// The library folder.
        root: PathBuf,
        /// The id asked for.
        id: String,
    },
    /// An object's convex PLY does not describe usable pieces.
    #[error("{path}: {message}")]
    BadModel {
        /// The convex PLY.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
}

/// Which split an object belongs to: GraspNet-1Billion's seen / similar / novel for
/// evaluation, and binpick's generated training shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Objects GraNet is trained on (GraspNet-1Billion's seen split).
    Seen,
    /// Objects like the seen ones, held out of training.
    Similar,
    /// Objects unlike any seen in training.
    Novel,
    /// Generated assemblies of primitive solids (`assets::shapes`), for training only: no
    /// evaluation scene holds one.
    Shapes,
}

impl std::fmt::Display for Split {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Split::Seen => "seen",
            Split::Similar => "similar",
            Split::Novel => "novel",
            Split::Shapes => "shapes",
        })
    }
}

/// One object's metadata. Its frame has the origin at the centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectInfo {
    /// Unique id, e.g. `ycb-025_mug`; prefixed by the source.
    pub id: String,
    /// Human-readable name.
    pub name: String,
    /// Package and version the mesh came from, and the file inside it.
    pub source: String,
    /// The licence the source mesh is distributed under.
    pub licence: String,
    /// The evaluation split the object belongs to.
    pub split: Split,
    /// Axis-aligned extent in the object frame, metres.
    pub size: [f64; 3],
    /// Smallest width across the object over its principal axes: what a gripper must span.
    pub min_width: f64,
    /// Enclosed volume, cubic metres.
    pub volume: f64,
    /// Density, kg/m^3 (the published mass over the volume for YCB objects).
    pub density: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Surface mesh for scanning and annotation, relative to the library folder.
    pub mesh: PathBuf,
    /// Convex pieces for physics (PLY with a per-vertex `piece` property).
    pub convex: PathBuf,
    /// Number of convex pieces in `convex`.
    pub pieces: usize,
    /// Number of triangles in `mesh`.
    pub triangles: usize,
}

/// The library's `index.yaml`: format version and every object's metadata.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LibraryIndex {
    /// Format version; must be [`LIBRARY_VERSION`].
    pub version: u32,
    /// The objects, in library order.
    pub objects: Vec<ObjectInfo>,
}

impl ConfigFile for LibraryIndex {
    fn validate(&self) -> Result<(), Invalid> {
        if self.version != LIBRARY_VERSION {
            return Err(Invalid::new("version", self.version, format!("this binpick reads version {LIBRARY_VERSION}")));
        }
        let mut seen = std::collections::HashSet::new();
        for (i, o) in self.objects.iter().enumerate() {
            if !seen.insert(&o.id) {
                return Err(Invalid::new(format!("objects[{i}].id"), &o.id, "appears twice"));
            }
            config::positive(&format!("objects[{i}].size"), &o.size)?;
            config::positive(&format!("objects[{i}].mass"), &[o.mass, o.volume, o.density])?;
        }
        Ok(())
    }
}

/// An object ready for the simulator: its metadata, surface mesh and convex pieces.
#[derive(Debug, Clone)]
pub struct ObjectModel {
    /// The object's metadata.
    pub info: ObjectInfo,
    /// Surface mesh, object frame, metres.
    pub mesh: TriMesh,
    /// Vertices of each convex piece (hull points), object frame.
    pub convex_pieces: Vec<Vec<Point3<f32>>>,
}

/// The object library: a folder with `index.yaml`, `mesh/` and `convex/`.
#[derive(Debug, Clone)]
pub struct ObjectLibrary {
    /// The library folder; the index's paths are relative to it.
    pub root: PathBuf,
    /// Every object's metadata, in index order.
    pub objects: Vec<ObjectInfo>,
}

impl ObjectLibrary {
    /// Path of the index file in library folder `root`.
    pub(crate) fn index_path(root: &Path) -> PathBuf {
        root.join("index.yaml")
    }

    /// Reads the index of the library in `root` (meshes are read by [`ObjectLibrary::model`]).
    pub fn load(root: &Path) -> Result<Self, AssetError> {
        let index: LibraryIndex = config::load(&Self::index_path(root))?;
        Ok(Self { root: root.into(), objects: index.objects })
    }

    /// The metadata of object `id`, or [`AssetError::UnknownObject`].
    pub fn get(&self, id: &str) -> Result<&ObjectInfo, AssetError> {
        self.objects
            .iter()
            .find(|o| o.id == id)
            .ok_or_else(|| AssetError::UnknownObject { root: self.root.clone(), id: id.into() })
    }

    /// Object ids of one split, in index order.
    pub fn ids_in(&self, split: Split) -> Vec<&str> {
        self.objects.iter().filter(|o| o.split == split).map(|o| o.id.as_str()).collect()
    }

    /// Loads an object's meshes.
    pub fn model(&self, id: &str) -> Result<ObjectModel, AssetError> {
        let info = self.get(id)?.clone();
        let (mesh, _) = ply::read_mesh(&self.root.join(&info.mesh))?;
        let convex_path = self.root.join(&info.convex);
        let (hulls, pieces) = ply::read_mesh(&convex_path)?;
        let bad = |message: String| AssetError::BadModel { path: convex_path.clone(), message };
        let pieces = pieces.ok_or_else(|| bad("no per-vertex `piece` property".into()))?;
        let count = pieces.iter().map(|&p| p as usize + 1).max().unwrap_or(0);
        let mut convex_pieces = vec![Vec::new(); count];
        for (v, &p) in hulls.vertices.iter().zip(&pieces) {
            convex_pieces[p as usize].push(*v);
        }
        if let Some(i) = convex_pieces.iter().position(|p| p.len() < 4) {
            return Err(bad(format!("convex piece {i} has {} vertices (a solid needs 4)", convex_pieces[i].len())));
        }
        Ok(ObjectModel { info, mesh, convex_pieces })
    }
}
