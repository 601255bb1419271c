//! `GranetPredictor`: GraNet behind the `GraspPredictor` port — the cloud cropped to the
//! bin's workspace as the pick loop crops it (GraNet trains on such crops; optional, and a
//! no-op on a cloud the loop cropped already), sampled to the network's N points, one
//! forward pass on the CPU, and the decoded grasps (turned and centred on the cropped cloud
//! when `decode.refine` asks, `grasp::refine`); `run` also returns the intermediate
//! outputs (object mask, values, grasp points) for pictures.

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use rand::Rng;
use rand::SeedableRng;
use rand::seq::index::sample;
use rand_chacha::ChaCha8Rng;

use super::decode::decode_grasps;
use super::input::SceneInput;
use super::model_folder::{GranetModel, ModelFolderError};
use super::network::{GraNetOutput, Guide};
use super::tensor::cpu_device;
use crate::config::{BinConfig, project_file};
use crate::geometry::PointCloud;
use crate::grasp::Grasp;
use crate::grasp::predictor::{GraspPredictor, Observation, PredictError, check_observation};
use crate::grasp::refine::refine;
use crate::grasp::workspace::Workspace;

/// Where `--predictor granet` looks for weights unless told (`models/` of the checkout).
pub fn default_model_dir() -> PathBuf {
    project_file("models/granet-6k-tuned")
}

/// GraNet on the CPU, from a model folder.
#[derive(Debug)]
pub struct GranetPredictor {
    model: GranetModel,
    /// Seeds the point sampling and the canonical order.
    seed: u64,
    crop: Option<(Workspace, BinConfig)>,
}

/// One prediction with what led to it.
pub struct GranetRun {
    /// The sampled, centred and ordered points the network saw.
    pub input: SceneInput,
    /// Every head's raw output (object mask, values, grasp points, views, operations).
    pub output: GraNetOutput,
    /// The decoded grasps, in the cloud's frame.
    pub grasps: Vec<Grasp>,
}

impl GranetPredictor {
    /// Runs `model` without a crop; `seed` seeds the point sampling and the canonical order.
    pub fn new(model: GranetModel, seed: u64) -> Self {
        Self { model, seed, crop: None }
    }

    /// Crops every cloud to `workspace` of `bin` first.
    pub fn with_crop(self, workspace: Workspace, bin: BinConfig) -> Self {
        Self { crop: Some((workspace, bin)), ..self }
    }

    /// Loads the model folder `dir` (see `granet::model_folder`) for inference.
    pub fn load(dir: &Path, seed: u64) -> Result<Self, ModelFolderError> {
        Ok(Self::new(GranetModel::load(dir, &cpu_device())?, seed))
    }

    /// The network and its sizes.
    pub fn model(&self) -> &GranetModel {
        &self.model
    }

    /// Samples, runs and decodes (see the module doc).
    pub fn run(&self, observation: &Observation) -> Result<GranetRun, PredictError> {
        let fail = |message: String| PredictError::Failed { predictor: "granet".into(), message };
        check_observation(observation)?;
        let config = &self.model.config;
        let cropped: Option<PointCloud> =
            self.crop.as_ref().map(|(w, bin)| w.crop(observation.cloud(), bin, self.seed));
        let cloud = cropped.as_ref().unwrap_or(observation.cloud());
        let finite: Vec<Point3<f32>> =
            cloud.points.iter().copied().filter(|p| p.coords.iter().all(|c| c.is_finite())).collect();
        let needed = config.k.max(32);
        if finite.len() < needed {
            return Err(PredictError::TooFewPoints { finite: finite.len(), needed });
        }
        let points: Vec<Point3<f32>> =
            sample_indices(finite.len(), config.points, self.seed).into_iter().map(|i| finite[i]).collect();
        let input = SceneInput::new(&points, config, self.seed).map_err(|e| fail(e.to_string()))?;
        let output = self.model.forward(&input, Guide::Predicted).map_err(|e| fail(e.to_string()))?;
        let mut grasps = decode_grasps(&output, &input, config).map_err(|e| fail(e.to_string()))?;
        if let Some(how) = config.decode.refine {
            grasps = refine(&grasps, &finite, how);
        }
        Ok(GranetRun { input, output, grasps })
    }
}

impl GraspPredictor for GranetPredictor {
    fn name(&self) -> &str {
        "granet"
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        Ok(self.run(observation)?.grasps)
    }

    /// The network config (decoding included) and the weights' provenance.
    fn settings(&self) -> Option<serde_json::Value> {
        let config = serde_json::to_value(&self.model.config).ok()?;
        Some(serde_json::json!({ "model": { "config": config, "provenance": self.model.provenance } }))
    }
}

/// Indices of exactly `n` of `len` points: a random subset without repeats when there are
/// more, all of them plus random repeats when fewer (as graspnet-baseline pads its input).
pub fn sample_indices(len: usize, n: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if len >= n {
        return sample(&mut rng, len, n).into_vec();
    }
    let mut out: Vec<usize> = (0..len).collect();
    while out.len() < n && len > 0 {
        out.push(rng.random_range(0..len));
    }
    out
}
