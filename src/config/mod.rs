//! Configuration: the one YAML loader (file path in every error, unknown fields rejected,
//! relative paths resolved against the file, `validate()` before use) and the cell config.

mod cell;
mod data_root;
mod grasping;
mod trials;

pub use cell::{
    BinConfig, CellConfig, ContactModel, DropZoneConfig, GripperConfig, Obstacle, PhysicsConfig, ScannerConfig,
    SeedConfig, TableConfig,
};
pub use data_root::{DATA_ENV, DataOrigin, DataRoot, check_data_root, data_root, project_file, set_data_root};
pub use grasping::{AnnotationConfig, EvaluationGripper, FilterConfig, FilterGripper, GraspingConfig};
pub use trials::TrialsConfig;

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// The default simulated cell, embedded so that `binpick` runs with no file at hand.
pub const DEFAULT_SIM_YAML: &str = include_str!("../../config/sim.yaml");

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: cannot read: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: {field} = {value}: {reason}")]
    Invalid { path: PathBuf, field: String, value: String, reason: String },
    #[error(
        "{path} ({origin}) does not hold binpick's data (config/, robots/, scenes/, models/): \
         pass --data DIR or set BINPICK_DATA to a checkout of the repository"
    )]
    DataRoot { path: PathBuf, origin: DataOrigin },
}

/// A value check that failed: which field, its value, and why it is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    pub field: String,
    pub value: String,
    pub reason: String,
}

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

impl Invalid {
    pub fn new(field: impl Into<String>, value: impl std::fmt::Debug, reason: impl Into<String>) -> Self {
        Self { field: field.into(), value: format!("{value:?}"), reason: reason.into() }
    }
}

/// A config section that can check its own values and resolve its relative paths.
pub trait ConfigFile: DeserializeOwned {
    /// Makes every relative path absolute against `base` (the config file's folder).
    fn resolve_paths(&mut self, _base: &Path) {}
    fn validate(&self) -> Result<(), Invalid>;
}

/// Reads, parses, resolves and validates a YAML config file.
pub fn load<T: ConfigFile>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|error| ConfigError::Io { path: path.into(), error })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&text, path, &base)
}

/// Parses YAML text that came from `origin` (named in errors), resolving paths against `base`.
pub fn parse<T: ConfigFile>(text: &str, origin: &Path, base: &Path) -> Result<T, ConfigError> {
    let mut value: T =
        yaml_serde::from_str(text).map_err(|e| ConfigError::Parse { path: origin.into(), message: e.to_string() })?;
    value.resolve_paths(base);
    value.validate().map_err(|Invalid { field, value, reason }| ConfigError::Invalid {
        path: origin.into(),
        field,
        value,
        reason,
    })?;
    Ok(value)
}

/// Folder that relative paths of the embedded cell config resolve against.
pub fn embedded_base() -> PathBuf {
    project_file("config")
}

/// The cell config from `path`, or the embedded default when `path` is `None`.
pub fn load_cell(path: Option<&Path>) -> Result<CellConfig, ConfigError> {
    match path {
        Some(p) => load(p),
        None => parse(DEFAULT_SIM_YAML, Path::new("<embedded config/sim.yaml>"), &embedded_base()),
    }
}

/// Joins `path` to `base` unless it is already absolute, folding `..` lexically.
pub fn resolve(base: &Path, path: &mut PathBuf) {
    if path.is_relative() {
        let mut joined = PathBuf::new();
        for part in base.join(&*path).components() {
            match part {
                std::path::Component::ParentDir if joined.file_name().is_some() => {
                    joined.pop();
                }
                other => joined.push(other),
            }
        }
        *path = joined;
    }
}

/// Checks that every number is finite and positive, naming the first that is not.
pub fn positive(field: &str, values: &[f64]) -> Result<(), Invalid> {
    if values.iter().all(|v| v.is_finite() && *v > 0.0) {
        Ok(())
    } else {
        Err(Invalid::new(field, values, "must be finite and positive"))
    }
}

/// Checks `lo <= value <= hi` (and finiteness).
pub fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), Invalid> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Invalid::new(field, value, format!("must be in [{lo}, {hi}]")))
    }
}
