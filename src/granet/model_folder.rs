//! `GranetModel`: a network with its sizes, stored as a folder — `config.json` (format
//! version, `GraNetConfig`, free-form provenance such as the dataset and training log) and
//! `weights.bpk` (burn's burnpack record of every parameter and batch-norm statistic) — and
//! loaded back onto any device.

use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::prelude::*;
use serde::{Deserialize, Serialize};

use super::input::SceneInput;
use super::network::{GraNet, GraNetOutput, Guide};
use super::{GraNetConfig, GranetError};
use crate::atomic_file;
use crate::config::ConfigFile;

/// The model folder's manifest: format version, sizes and provenance (JSON).
pub const CONFIG_FILE: &str = "config.json";
/// The model folder's weights: burn's burnpack record of every parameter.
pub const WEIGHTS_FILE: &str = "weights.bpk";
/// Bumped when the network's layout changes so that old weights no longer fit it.
pub const FORMAT_VERSION: u32 = 1;

/// Why a model folder could not be created, written or loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelFolderError {
    /// The folder lacks one of its two files.
    #[error(
        "no GraNet model at {dir}: {missing} is missing (a model folder holds {CONFIG_FILE} and {WEIGHTS_FILE}; \
         train one with `binpick train`, or use `--predictor baseline`)"
    )]
    NotFound {
        /// The folder looked in.
        dir: PathBuf,
        /// The file it lacks ([`CONFIG_FILE`] or [`WEIGHTS_FILE`]).
        missing: &'static str,
    },
    /// `config.json` cannot be read, is not a manifest, has another format version or holds
    /// an invalid config.
    #[error("{path}: {reason}")]
    BadManifest {
        /// The manifest file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The weights file cannot be read or does not match the network the manifest describes.
    #[error("{path}: the weights do not fit the network of {config}: {reason}")]
    Weights {
        /// The weights file.
        path: PathBuf,
        /// The manifest whose network they were loaded into.
        config: PathBuf,
        /// burn's reason.
        reason: String,
    },
    /// Saving failed: the folder, the manifest or the weights could not be written.
    #[error("writing {path}: {reason}")]
    Write {
        /// The file or folder being written.
        path: PathBuf,
        /// Why it failed.
        reason: String,
    },
    /// The config is invalid or the network could not be built from it.
    #[error(transparent)]
    Granet(#[from] GranetError),
}

/// What `config.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The layout version the weights were saved with ([`FORMAT_VERSION`]).
    pub format: u32,
    /// The sizes of the network the weights belong to.
    pub config: GraNetConfig,
    /// Where the weights came from (dataset, seed, training log, metrics); not read back.
    #[serde(default)]
    pub provenance: serde_json::Value,
}

/// A network and the sizes it was built with.
#[derive(Debug, Clone)]
pub struct GranetModel {
    /// The sizes `network` was built with.
    pub config: GraNetConfig,
    /// The network's modules and weights.
    pub network: GraNet,
    /// Where the weights came from, written to the manifest as is (`Null` for a fresh model).
    pub provenance: serde_json::Value,
}

impl GranetModel {
    /// A freshly initialised model: `seed` seeds `device`'s generator first, so the same seed
    /// gives the same weights.
    pub fn new(config: GraNetConfig, device: &Device, seed: u64) -> Result<Self, ModelFolderError> {
        config.validate().map_err(|e| GranetError::Invalid { what: "granet config", reason: e.to_string() })?;
        device.seed(seed);
        let network = GraNet::init(&config, device)?;
        Ok(Self { config, network, provenance: serde_json::Value::Null })
    }

    /// One forward pass over `input` with the network's own sizes (see [`GraNet::forward`]).
    pub fn forward(&self, input: &SceneInput, guide: Guide) -> Result<GraNetOutput, GranetError> {
        self.network.forward(&self.config, input, guide)
    }

    /// Writes `dir/config.json` and `dir/weights.bpk` (each replaced whole, never half-written).
    pub fn save(&self, dir: &Path) -> Result<(), ModelFolderError> {
        let write_error = |path: &Path, reason: String| ModelFolderError::Write { path: path.to_path_buf(), reason };
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e.to_string()))?;
        let manifest =
            Manifest { format: FORMAT_VERSION, config: self.config.clone(), provenance: self.provenance.clone() };
        let json = serde_json::to_vec_pretty(&manifest).map_err(|e| write_error(dir, e.to_string()))?;
        let weights = dir.join(WEIGHTS_FILE);
        // burn writes the file itself: into a temporary name, then renamed over the old one.
        let partial = dir.join(format!(".{WEIGHTS_FILE}.partial"));
        self.network.clone().save_file(&partial).map_err(|e| write_error(&partial, e.to_string()))?;
        std::fs::rename(&partial, &weights).map_err(|e| write_error(&weights, e.to_string()))?;
        let config = dir.join(CONFIG_FILE);
        atomic_file::write_bytes(&config, &json).map_err(|e| write_error(&config, e.to_string()))
    }

    /// Loads a model folder written by `save` onto `device`.
    pub fn load(dir: &Path, device: &Device) -> Result<Self, ModelFolderError> {
        let (config_path, weights) = (dir.join(CONFIG_FILE), dir.join(WEIGHTS_FILE));
        for (path, missing) in [(&config_path, CONFIG_FILE), (&weights, WEIGHTS_FILE)] {
            if !path.is_file() {
                return Err(ModelFolderError::NotFound { dir: dir.to_path_buf(), missing });
            }
        }
        let bad = |reason: String| ModelFolderError::BadManifest { path: config_path.clone(), reason };
        let text = std::fs::read(&config_path).map_err(|e| bad(e.to_string()))?;
        let manifest: Manifest = serde_json::from_slice(&text).map_err(|e| bad(e.to_string()))?;
        if manifest.format != FORMAT_VERSION {
            return Err(bad(format!("format {} (this binpick reads format {FORMAT_VERSION})", manifest.format)));
        }
        manifest.config.validate().map_err(|e| bad(e.to_string()))?;
        let network = GraNet::init(&manifest.config, device)?.try_load_file(&weights).map_err(|e| {
            ModelFolderError::Weights { path: weights.clone(), config: config_path.clone(), reason: e.to_string() }
        })?;
        Ok(Self { config: manifest.config, network, provenance: manifest.provenance })
    }
}
