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

/// Why a config file could not be loaded; every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The config file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file is not valid YAML for this config, or has an unknown field.
    #[error("{path}: {error}")]
    Parse {
        /// The config file (or the name of embedded text).
        path: PathBuf,
        /// The YAML parser's error, with line and column.
        error: yaml_serde::Error,
    },
    /// A value is out of range or inconsistent with another.
    #[error("{path}: {field} = {value}: {reason}")]
    Invalid {
        /// The config file.
        path: PathBuf,
        /// Dotted path of the field, e.g. `bin.inner_size`.
        field: String,
        /// The value as written (Debug form).
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// The chosen data root lacks binpick's shipped files.
    #[error(
        "{path} ({origin}) does not hold binpick's data (config/, robots/, scenes/, models/): \
         pass --data DIR or set BINPICK_DATA to a checkout of the repository"
    )]
    DataRoot {
        /// The folder that was searched.
        path: PathBuf,
        /// How that folder was chosen.
        origin: DataOrigin,
    },
}

/// A value check that failed: which field, its value, and why it is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted path of the field, e.g. `scanner.range`.
    pub field: String,
    /// The offending value in Debug form.
    pub value: String,
    /// What the value must be.
    pub reason: String,
}

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

impl Invalid {
    /// A failed check of `field`, recording `value` in Debug form.
    pub fn new(field: impl Into<String>, value: impl std::fmt::Debug, reason: impl Into<String>) -> Self {
        Self { field: field.into(), value: format!("{value:?}"), reason: reason.into() }
    }
}

/// A config section that can check its own values and resolve its relative paths.
pub trait ConfigFile: DeserializeOwned {
    /// Makes every relative path absolute against `base` (the config file's folder).
    fn resolve_paths(&mut self, _base: &Path) {}
    /// Checks every value, naming the first field that is wrong.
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
    let mut value: T = yaml_serde::from_str(text).map_err(|e| ConfigError::Parse { path: origin.into(), error: e })?;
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
