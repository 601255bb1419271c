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
//! - [`scene_model`]: the scene model (points on every object and on the bin) and its radius grid.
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
pub mod scene_model;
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
pub enum AnnotateError {
    #[error("annotation parameter {field} = {value}: {reason}")]
    Params { field: &'static str, value: String, reason: String },
    #[error("object `{id}`: {reason}")]
    Mesh { id: String, reason: String },
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    #[error("{path}: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    #[error(transparent)]
    Ply(#[from] crate::geometry::ply::PlyError),
    #[error(transparent)]
    Grasp(#[from] crate::grasp::GraspError),
    #[error("scene: {0}")]
    SceneInput(String),
    #[error("cloud: {0}")]
    Cloud(String),
    #[error("option {option}: {reason}")]
    Option { option: &'static str, reason: String },
}
