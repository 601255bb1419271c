//! The grasp predictors a pick loop can run (`--predictor`), shared by `binpick trials` and
//! `binpick cell`, and the port that builds them ([`PredictorFactory`]). `ground-truth` and `oracle` read the simulator's truth: the simulation
//! builds them (`sim::truth`); a real cell has no truth and refuses them.

use serde::{Deserialize, Serialize};

use std::path::Path;

use crate::grasp::predictor::GraspPredictor;

/// The predictors a pick loop can run; `--predictor` takes [`PredictorKind::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PredictorKind {
    /// The antipodal sampler (`grasp::baseline`): the best shipped predictor until GraNet's
    /// weights ship.
    #[default]
    Baseline,
    /// An external program per attempt (`--command`).
    Command,
    /// GraNet from a model folder (`--model`, default models/granet-6k-tuned).
    Granet,
    /// The scene's ground-truth labels where the objects are at each capture (label cache,
    /// best first, as `binpick eval --predictor ground-truth`): the ceiling of execution. Simulation only.
    GroundTruth,
    /// Grasps built from the true meshes and poses at each capture (as `binpick eval
    /// --predictor oracle`). Simulation only.
    Oracle,
}

impl PredictorKind {
    /// The name `--predictor` takes.
    pub fn name(self) -> &'static str {
        match self {
            PredictorKind::Baseline => "baseline",
            PredictorKind::Command => "command",
            PredictorKind::Granet => "granet",
            PredictorKind::GroundTruth => "ground-truth",
            PredictorKind::Oracle => "oracle",
        }
    }

    /// Whether it reads the simulator's truth (object poses, labels) rather than the cloud.
    pub fn reads_ground_truth(self) -> bool {
        matches!(self, PredictorKind::GroundTruth | PredictorKind::Oracle)
    }
}

/// `--command` or `--model` given to a predictor they do not go with, or `--command` missing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionMismatch {
    /// `--model` given to another predictor than GraNet.
    #[error("--model goes with --predictor granet")]
    ModelWithoutGranet,
    /// `--predictor command` without `--command`.
    #[error("--predictor command needs --command")]
    MissingCommand,
    /// `--command` given to another predictor than `command`.
    #[error("--command goes with --predictor command")]
    CommandWithoutCommandPredictor,
}

/// Checks that `command` (the `--command` line) goes with `Command` only, and `model` (a GraNet
/// model folder) with `Granet` only.
pub fn check_options(kind: PredictorKind, command: Option<&str>, model: Option<&Path>) -> Result<(), OptionMismatch> {
    if model.is_some() && kind != PredictorKind::Granet {
        return Err(OptionMismatch::ModelWithoutGranet);
    }
    match (kind, command) {
        (PredictorKind::Command, None) => Err(OptionMismatch::MissingCommand),
        (PredictorKind::Command, Some(_)) | (_, None) => Ok(()),
        (_, Some(_)) => Err(OptionMismatch::CommandWithoutCommandPredictor),
    }
}

/// Why a [`PredictorFactory`] could not build a predictor (the factory's own error).
pub type PredictorBuildError = Box<dyn std::error::Error + Send + Sync>;

/// Builds the predictor `kind` names, with `command` (`--command`) and `model` (a GraNet
/// model folder) as [`check_options`] pairs them: the command line's factory
/// (`app::predictors`). The truth-reading kinds are the simulation's to build.
pub trait PredictorFactory {
    /// The predictor, or why not.
    fn make(
        &self,
        kind: PredictorKind,
        command: Option<&str>,
        model: Option<&Path>,
    ) -> Result<Box<dyn GraspPredictor>, PredictorBuildError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_go_with_their_predictor() {
        assert!(check_options(PredictorKind::Baseline, None, None).is_ok());
        assert!(check_options(PredictorKind::GroundTruth, None, None).is_ok());
        let wrong = check_options(PredictorKind::Oracle, Some("true"), None);
        assert_eq!(wrong, Err(OptionMismatch::CommandWithoutCommandPredictor));
        let model = check_options(PredictorKind::GroundTruth, None, Some(Path::new("m")));
        assert_eq!(model, Err(OptionMismatch::ModelWithoutGranet));
        assert_eq!(check_options(PredictorKind::Command, None, None), Err(OptionMismatch::MissingCommand));
        assert!(OptionMismatch::ModelWithoutGranet.to_string().contains("--model goes with --predictor granet"));
    }

    #[test]
    fn names_match_the_log() {
        for kind in [
            PredictorKind::Baseline,
            PredictorKind::Command,
            PredictorKind::Granet,
            PredictorKind::GroundTruth,
            PredictorKind::Oracle,
        ] {
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.name());
        }
    }
}
