//! The grasp predictors a pick loop can run (`--predictor`), shared by `binpick trials` and
//! `binpick cell`. `ground-truth` and `oracle` read the simulator's truth: the simulation
//! builds them (`sim::truth`); a real cell has no truth and refuses them.

use serde::{Deserialize, Serialize};

use std::path::Path;

use crate::granet::GranetPredictor;
use crate::granet::predictor::default_model_dir;
use crate::grasp::baseline::{BaselineConfig, BaselinePredictor};
use crate::grasp::command::CommandPredictor;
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
    /// GraNet from a model folder (`--model`, default models/granet-cpu).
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

/// Checks that `command` (the `--command` line) goes with `Command` only, and `model` (a GraNet
/// model folder) with `Granet` only.
pub fn check_options(kind: PredictorKind, command: Option<&str>, model: Option<&Path>) -> Result<(), String> {
    if model.is_some() && kind != PredictorKind::Granet {
        return Err("--model goes with --predictor granet".into());
    }
    match (kind, command) {
        (PredictorKind::Command, None) => Err("--predictor command needs --command".into()),
        (PredictorKind::Command, Some(_)) | (_, None) => Ok(()),
        (_, Some(_)) => Err("--command goes with --predictor command".into()),
    }
}

/// The predictor `kind` names (see [`check_options`]). The truth-reading kinds are refused
/// here: only the simulation has a truth to read.
pub fn make_predictor(
    kind: PredictorKind,
    command: Option<&str>,
    model: Option<&Path>,
) -> Result<Box<dyn GraspPredictor>, String> {
    check_options(kind, command, model)?;
    match (kind, command) {
        (PredictorKind::Baseline, _) => BaselinePredictor::new(BaselineConfig::default())
            .map(|p| Box::new(p) as Box<dyn GraspPredictor>)
            .map_err(|e| e.to_string()),
        (PredictorKind::Command, Some(command)) => Ok(Box::new(CommandPredictor::new(command))),
        (PredictorKind::Command, None) => Err("--predictor command needs --command".into()),
        (PredictorKind::Granet, _) => {
            let dir = model.map_or_else(default_model_dir, Path::to_path_buf);
            // The pick loop crops the cloud to the workspace before predicting.
            GranetPredictor::load(&dir, 0).map(|p| Box::new(p) as Box<dyn GraspPredictor>).map_err(|e| e.to_string())
        }
        (PredictorKind::GroundTruth | PredictorKind::Oracle, _) => Err(format!(
            "--predictor {} reads the simulator's ground truth (object poses and labels), which a real cell \
             does not have: run it in simulation, `binpick trials --predictor {}`",
            kind.name(),
            kind.name()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_go_with_their_predictor_and_truth_is_refused_here() {
        assert!(check_options(PredictorKind::Baseline, None, None).is_ok());
        assert!(check_options(PredictorKind::GroundTruth, None, None).is_ok());
        let wrong = check_options(PredictorKind::Oracle, Some("true"), None).unwrap_err();
        assert!(wrong.contains("--command goes with --predictor command"), "{wrong}");
        let model = check_options(PredictorKind::GroundTruth, None, Some(Path::new("m"))).unwrap_err();
        assert!(model.contains("--model goes with --predictor granet"), "{model}");
        for kind in [PredictorKind::GroundTruth, PredictorKind::Oracle] {
            let refused = make_predictor(kind, None, None).err().expect("refused");
            assert!(refused.contains(kind.name()) && refused.contains("binpick trials"), "{refused}");
        }
        assert_eq!(make_predictor(PredictorKind::Baseline, None, None).unwrap().name(), "baseline");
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
