//! The grasp predictors a pick loop can run (`--predictor`), shared by `binpick trials` and
//! `binpick cell`.

use serde::{Deserialize, Serialize};

use std::path::Path;

use crate::granet::GranetPredictor;
use crate::granet::predictor::default_model_dir;
use crate::grasp::baseline::{BaselineConfig, BaselinePredictor};
use crate::grasp::command::CommandPredictor;
use crate::grasp::predictor::GraspPredictor;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PredictorKind {
    /// The antipodal sampler (`grasp::baseline`): the best shipped predictor until GraNet's
    /// weights ship.
    #[default]
    Baseline,
    /// An external program per attempt (`--command`).
    Command,
    /// GraNet from a model folder (`--model`, default models/granet-cpu).
    Granet,
}

/// The predictor `kind` names; `command` (the `--command` line) goes with `Command` only,
/// `model` (a GraNet model folder) with `Granet` only.
pub fn make_predictor(
    kind: PredictorKind,
    command: Option<&str>,
    model: Option<&Path>,
) -> Result<Box<dyn GraspPredictor>, String> {
    if model.is_some() && kind != PredictorKind::Granet {
        return Err("--model goes with --predictor granet".into());
    }
    match (kind, command) {
        (PredictorKind::Baseline, None) => BaselinePredictor::new(BaselineConfig::default())
            .map(|p| Box::new(p) as Box<dyn GraspPredictor>)
            .map_err(|e| e.to_string()),
        (PredictorKind::Command, Some(command)) => Ok(Box::new(CommandPredictor::new(command))),
        (PredictorKind::Command, None) => Err("--predictor command needs --command".into()),
        (PredictorKind::Granet, None) => {
            let dir = model.map_or_else(default_model_dir, Path::to_path_buf);
            // The pick loop crops the cloud to the workspace before predicting.
            GranetPredictor::load(&dir, 0).map(|p| Box::new(p) as Box<dyn GraspPredictor>).map_err(|e| e.to_string())
        }
        (_, Some(_)) => Err("--command goes with --predictor command".into()),
    }
}
