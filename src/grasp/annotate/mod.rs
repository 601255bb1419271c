//! Ground-truth grasp labels in the style of GraspNet-1Billion: per object a grid of
//! views x angles x depths candidates at points sampled on its surface, each with the
//! friction it needs (dex-net's force closure, see [`crate::grasp::contact`]) and its
//! width, cached on disk; per scene the same grids at the objects' poses with the
//! candidates whose evaluation gripper hits the scene marked as colliding; per cloud point
//! objectness, GraNet's value class (DoV) and per-view scores.
//!
//! - [`grid`]: the label grid of one object and its parameters.
//! - [`object`]: annotating one object mesh.
//! - [`cache`]: the on-disk cache (versioned, checksummed, lz4-compressed).
//! - [`scene_points`]: the scene's points (on every object and on the bin) and its radius grid.
//! - [`search`]: which candidates of a grasp point collide with the scene model.
//! - [`scene`]: collision labels of a scene.
//! - [`cloud`]: per cloud point labels for training.
//! - [`grasps`]: labels as [`crate::grasp::Grasp`]s.
//!
//! `binpick annotate` is `app::annotate`.

pub mod cache;
pub mod cloud;
pub mod grasps;
pub mod grid;
pub mod object;
pub mod scene;
pub mod scene_points;
pub mod search;

pub use cache::{CacheError, LoadedFrom, cache_path, load_or_annotate, read_labels, write_labels};
pub use cloud::{CloudLabels, DOV_CLASSES};
pub use grasps::scene_grasps;
pub use grid::{LabelParams, ObjectLabels, WIDTH_STEP};
pub use object::annotate_object;
pub use scene::{SceneLabelOptions, SceneLabels, SceneObject, SceneObjectLabels};
pub use search::CollisionSearch;

use std::path::PathBuf;

/// Everything that can go wrong while labelling.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AnnotateError {
    /// An annotation parameter is out of what the label format can store.
    #[error("annotation parameter {field} = {value}: {reason}")]
    Params {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: String,
        /// What it must be.
        reason: String,
    },
    /// An object's mesh has no surface to sample grasp points on.
    #[error("object `{id}`: {reason}")]
    Mesh {
        /// The object's library id.
        id: String,
        /// What is wrong with the mesh.
        reason: String,
    },
    /// An object's mesh cannot be ray cast.
    #[error("object `{id}`: {error}")]
    Shape {
        /// The object's library id.
        id: String,
        /// Why the mesh cannot be ray cast.
        error: crate::grasp::contact::MeshShapeError,
    },
    /// A label cache file is unusable.
    #[error(transparent)]
    Cache(#[from] CacheError),
    /// A label file could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    /// A file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The object library could not be read.
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    /// A config file could not be loaded.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// A scene cloud could not be read.
    #[error(transparent)]
    Ply(#[from] crate::geometry::ply::PlyError),
    /// A grasp array could not be built or written.
    #[error(transparent)]
    Grasp(#[from] crate::grasp::GraspError),
    /// The scene to label is unusable (no objects, bad poses or options).
    #[error("scene: {0}")]
    SceneInput(String),
    /// The cloud to label lacks labels or they do not match its points.
    #[error("cloud: {0}")]
    Cloud(String),
    /// A command-line option has an unusable value.
    #[error("option {option}: {reason}")]
    Option {
        /// The option's name.
        option: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}
