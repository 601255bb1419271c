//! Reading the committed object library (`index.yaml`, `mesh/*.ply`, `convex/*.ply`).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::config::{self, ConfigError, ConfigFile, Invalid};
use crate::geometry::{TriMesh, ply};

/// Format version of `index.yaml`; bump when the layout changes.
pub const LIBRARY_VERSION: u32 = 1;

#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Ply(#[from] ply::PlyError),
    #[error("object library {root}: no object `{id}`")]
    UnknownObject { root: PathBuf, id: String },
    #[error("{path}: {message}")]
    BadModel { path: PathBuf, message: String },
}

/// Which evaluation split an object belongs to (GraspNet-1Billion's seen / similar / novel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    Seen,
    Similar,
    Novel,
}

impl std::fmt::Display for Split {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Split::Seen => "seen",
            Split::Similar => "similar",
            Split::Novel => "novel",
        })
    }
}

/// One object's metadata. Its frame has the origin at the centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectInfo {
    pub id: String,
    pub name: String,
    /// Package and version the mesh came from, and the file inside it.
    pub source: String,
    pub licence: String,
    pub split: Split,
    /// Axis-aligned extent in the object frame, metres.
    pub size: [f64; 3],
    /// Smallest width across the object over its principal axes: what a gripper must span.
    pub min_width: f64,
    pub volume: f64,
    pub density: f64,
    pub mass: f64,
    /// Surface mesh for scanning and annotation, relative to the library folder.
    pub mesh: PathBuf,
    /// Convex pieces for physics (PLY with a per-vertex `piece` property).
    pub convex: PathBuf,
    pub pieces: usize,
    pub triangles: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LibraryIndex {
    pub version: u32,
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
    pub info: ObjectInfo,
    pub mesh: TriMesh,
    /// Vertices of each convex piece (hull points), object frame.
    pub convex_pieces: Vec<Vec<Point3<f32>>>,
}

#[derive(Debug, Clone)]
pub struct ObjectLibrary {
    pub root: PathBuf,
    pub objects: Vec<ObjectInfo>,
}

impl ObjectLibrary {
    pub fn index_path(root: &Path) -> PathBuf {
        root.join("index.yaml")
    }

    pub fn load(root: &Path) -> Result<Self, AssetError> {
        let index: LibraryIndex = config::load(&Self::index_path(root))?;
        Ok(Self { root: root.into(), objects: index.objects })
    }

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
