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

pub const CONFIG_FILE: &str = "config.json";
pub const WEIGHTS_FILE: &str = "weights.bpk";
/// Bumped when the network's layout changes so that old weights no longer fit it.
pub const FORMAT_VERSION: u32 = 1;

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(
        "no GraNet model at {dir}: {missing} is missing (a model folder holds {CONFIG_FILE} and {WEIGHTS_FILE}; \
         train one with `binpick train`, or use `--predictor baseline`)"
    )]
    NotFound { dir: PathBuf, missing: &'static str },
    #[error("{path}: {reason}")]
    BadManifest { path: PathBuf, reason: String },
    #[error("{path}: the weights do not fit the network of {config}: {reason}")]
    Weights { path: PathBuf, config: PathBuf, reason: String },
    #[error("writing {path}: {reason}")]
    Write { path: PathBuf, reason: String },
    #[error(transparent)]
    Granet(#[from] GranetError),
}

/// What `config.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: u32,
    pub config: GraNetConfig,
    /// Where the weights came from (dataset, seed, training log, metrics); not read back.
    #[serde(default)]
    pub provenance: serde_json::Value,
}

/// A network and the sizes it was built with.
#[derive(Debug, Clone)]
pub struct GranetModel {
    pub config: GraNetConfig,
    pub network: GraNet,
    pub provenance: serde_json::Value,
}

impl GranetModel {
    /// A freshly initialised model: `seed` seeds `device`'s generator first, so the same seed
    /// gives the same weights.
    pub fn new(config: GraNetConfig, device: &Device, seed: u64) -> Result<Self, ModelError> {
        config.validate().map_err(|e| GranetError::Invalid { what: "granet config", reason: e.to_string() })?;
        device.seed(seed);
        let network = GraNet::init(&config, device)?;
        Ok(Self { config, network, provenance: serde_json::Value::Null })
    }

    pub fn forward(&self, input: &SceneInput, guide: Guide) -> Result<GraNetOutput, GranetError> {
        self.network.forward(&self.config, input, guide)
    }

    /// Writes `dir/config.json` and `dir/weights.bpk` (each replaced whole, never half-written).
    pub fn save(&self, dir: &Path) -> Result<(), ModelError> {
        let write_error = |path: &Path, reason: String| ModelError::Write { path: path.to_path_buf(), reason };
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
    pub fn load(dir: &Path, device: &Device) -> Result<Self, ModelError> {
        let (config_path, weights) = (dir.join(CONFIG_FILE), dir.join(WEIGHTS_FILE));
        for (path, missing) in [(&config_path, CONFIG_FILE), (&weights, WEIGHTS_FILE)] {
            if !path.is_file() {
                return Err(ModelError::NotFound { dir: dir.to_path_buf(), missing });
            }
        }
        let bad = |reason: String| ModelError::BadManifest { path: config_path.clone(), reason };
        let text = std::fs::read(&config_path).map_err(|e| bad(e.to_string()))?;
        let manifest: Manifest = serde_json::from_slice(&text).map_err(|e| bad(e.to_string()))?;
        if manifest.format != FORMAT_VERSION {
            return Err(bad(format!("format {} (this binpick reads format {FORMAT_VERSION})", manifest.format)));
        }
        manifest.config.validate().map_err(|e| bad(e.to_string()))?;
        let network = GraNet::init(&manifest.config, device)?.try_load_file(&weights).map_err(|e| {
            ModelError::Weights { path: weights.clone(), config: config_path.clone(), reason: e.to_string() }
        })?;
        Ok(Self { config: manifest.config, network, provenance: manifest.provenance })
    }
}
