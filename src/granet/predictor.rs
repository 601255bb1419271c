//! `GranetPredictor`: GraNet behind the `GraspPredictor` port — the (workspace-cropped)
//! cloud sampled to the network's N points, one forward pass on the CPU, and the decoded
//! grasps; `run` also returns the intermediate outputs (object mask, values, grasp points)
//! for pictures.

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use rand::SeedableRng;
use rand::seq::index::sample;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::decode::decode_grasps;
use super::input::SceneInput;
use super::model::{GranetModel, ModelError};
use super::network::{GraNetOutput, Guide};
use super::tensor::cpu_device;
use crate::config::project_file;
use crate::grasp::Grasp;
use crate::grasp::predictor::{GraspPredictor, Observation, PredictError, check_observation};

/// Where `--predictor granet` looks for weights unless told (`models/` of the checkout).
pub fn default_model_dir() -> PathBuf {
    project_file("models/granet-cpu")
}

/// GraNet on the CPU, from a model folder.
#[derive(Debug)]
pub struct GranetPredictor {
    model: GranetModel,
    /// Seeds the point sampling and the canonical order.
    seed: u64,
}

/// One prediction with what led to it.
pub struct GranetRun {
    pub input: SceneInput,
    pub output: GraNetOutput,
    pub grasps: Vec<Grasp>,
}

impl GranetPredictor {
    pub fn new(model: GranetModel, seed: u64) -> Self {
        Self { model, seed }
    }

    /// Loads the model folder `dir` (see `granet::model`) for inference.
    pub fn load(dir: &Path, seed: u64) -> Result<Self, ModelError> {
        Ok(Self::new(GranetModel::load(dir, &cpu_device())?, seed))
    }

    pub fn model(&self) -> &GranetModel {
        &self.model
    }

    /// Samples, runs and decodes (see the module doc).
    pub fn run(&self, observation: &Observation) -> Result<GranetRun, PredictError> {
        let fail = |message: String| PredictError::Failed { predictor: "granet".into(), message };
        check_observation(observation)?;
        let config = &self.model.config;
        let finite: Vec<Point3<f32>> =
            observation.cloud.points.iter().copied().filter(|p| p.coords.iter().all(|c| c.is_finite())).collect();
        let needed = config.k.max(32);
        if finite.len() < needed {
            return Err(PredictError::TooFewPoints { finite: finite.len(), needed });
        }
        let points = sample_points(&finite, config.points, self.seed);
        let input = SceneInput::new(&points, config, self.seed).map_err(|e| fail(e.to_string()))?;
        let output = self.model.forward(&input, Guide::Predicted).map_err(|e| fail(e.to_string()))?;
        let grasps = decode_grasps(&output, &input, config).map_err(|e| fail(e.to_string()))?;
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
}

/// Exactly `n` of `points`: a random subset without repeats when there are more, all of them
/// plus random repeats when fewer (as graspnet-baseline pads its input).
pub fn sample_points(points: &[Point3<f32>], n: usize, seed: u64) -> Vec<Point3<f32>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if points.len() >= n {
        return sample(&mut rng, points.len(), n).into_iter().map(|i| points[i]).collect();
    }
    let mut out = points.to_vec();
    while out.len() < n {
        out.push(points[rng.random_range(0..points.len())]);
    }
    out
}
