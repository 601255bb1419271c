//! The command line's one predictor factory: the baseline sampler, an external command and
//! GraNet, built from `--predictor`, `--command`, `--model` and a seed. `trials` and `cell`
//! get it as their [`PredictorFactory`]; `predict` and `eval` build theirs here too.

use std::path::Path;

use crate::cell::predictors::{OptionMismatch, PredictorBuildError, PredictorFactory, PredictorKind, check_options};
use crate::granet::predictor::default_model_dir;
use crate::granet::{GranetPredictor, ModelFolderError};
use crate::grasp::baseline::{BadBaselineConfig, BaselineConfig, BaselinePredictor};
use crate::grasp::command::CommandPredictor;
use crate::grasp::predictor::GraspPredictor;

/// Why a predictor could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PredictorError {
    /// `--command` or `--model` does not go with the predictor.
    #[error(transparent)]
    Options(#[from] OptionMismatch),
    /// The baseline's config is invalid.
    #[error(transparent)]
    Baseline(#[from] BadBaselineConfig),
    /// The GraNet model folder could not be loaded.
    #[error(transparent)]
    Model(#[from] ModelFolderError),
    /// A truth-reading predictor outside the simulation.
    #[error(
        "--predictor {kind} reads the simulator's ground truth (object poses and labels), which a real cell \
         does not have: run it in simulation, `binpick trials --predictor {kind}`"
    )]
    NeedsSimulation {
        /// The predictor's name.
        kind: &'static str,
    },
}

/// The antipodal baseline sampler with its default config, seeded.
pub fn baseline(seed: u64) -> Result<BaselinePredictor, BadBaselineConfig> {
    BaselinePredictor::new(BaselineConfig { seed, ..Default::default() })
}

/// GraNet from `model` (default: models/granet-6k-tuned), seeded.
pub fn granet(model: Option<&Path>, seed: u64) -> Result<GranetPredictor, ModelFolderError> {
    let dir = model.map_or_else(default_model_dir, Path::to_path_buf);
    GranetPredictor::load(&dir, seed)
}

/// The predictor `kind` names, checked against `command` and `model` (see [`check_options`]).
/// The truth-reading kinds are refused: only the simulation has a truth to read, and it
/// builds them itself.
pub fn make(
    kind: PredictorKind,
    command: Option<&str>,
    model: Option<&Path>,
) -> Result<Box<dyn GraspPredictor>, PredictorError> {
    check_options(kind, command, model)?;
    match (kind, command) {
        (PredictorKind::Baseline, _) => Ok(Box::new(baseline(0)?)),
        (PredictorKind::Command, Some(command)) => Ok(Box::new(CommandPredictor::new(command))),
        (PredictorKind::Command, None) => Err(OptionMismatch::MissingCommand.into()),
        // The pick loop crops the cloud to the workspace before predicting.
        (PredictorKind::Granet, _) => Ok(Box::new(granet(model, 0)?)),
        (PredictorKind::GroundTruth | PredictorKind::Oracle, _) => {
            Err(PredictorError::NeedsSimulation { kind: kind.name() })
        }
    }
}

/// [`make`] as the pick loops' port.
pub struct Predictors;

impl PredictorFactory for Predictors {
    fn make(
        &self,
        kind: PredictorKind,
        command: Option<&str>,
        model: Option<&Path>,
    ) -> Result<Box<dyn GraspPredictor>, PredictorBuildError> {
        Ok(make(kind, command, model)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_is_refused_here_and_the_baseline_is_built() {
        for kind in [PredictorKind::GroundTruth, PredictorKind::Oracle] {
            let refused = make(kind, None, None).err().expect("refused").to_string();
            assert!(refused.contains(kind.name()) && refused.contains("binpick trials"), "{refused}");
        }
        assert_eq!(make(PredictorKind::Baseline, None, None).unwrap().name(), "baseline");
        let wrong = make(PredictorKind::Baseline, Some("true"), None).err().expect("refused").to_string();
        assert!(wrong.contains("--command goes with --predictor command"), "{wrong}");
    }
}
