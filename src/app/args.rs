//! The command line's faces of domain enums: clap value enums, each converting into the
//! domain's own (which knows nothing of clap).

use std::path::PathBuf;

use crate::assets::Split;
use crate::cell::predictors::PredictorKind;
use crate::geometry::ply::Unit;
use crate::render::ColourBy;

/// `--unit`: the length unit of PLY coordinates ([`Unit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum UnitArg {
    /// Coordinates in metres.
    #[default]
    Metres,
    /// Coordinates in millimetres (PhoXi's default).
    Millimetres,
}

impl From<UnitArg> for Unit {
    fn from(unit: UnitArg) -> Self {
        match unit {
            UnitArg::Metres => Unit::Metres,
            UnitArg::Millimetres => Unit::Millimetres,
        }
    }
}

/// `--colour`: how points are coloured ([`ColourBy`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ColourArg {
    /// By label when the cloud has labels, else by height.
    #[default]
    Auto,
    /// One colour per object label (by height when the cloud has none).
    Label,
    /// A colour ramp over the height (z).
    Height,
}

impl From<ColourArg> for ColourBy {
    fn from(colour: ColourArg) -> Self {
        match colour {
            ColourArg::Auto => ColourBy::Auto,
            ColourArg::Label => ColourBy::Label,
            ColourArg::Height => ColourBy::Height,
        }
    }
}

/// `--split`: an evaluation split of the object library ([`Split`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SplitArg {
    /// YCB objects used in training and evaluation.
    Seen,
    /// YCB objects held out of training.
    Similar,
    /// pybullet's procedural objects, a family never seen in training.
    Novel,
    /// binpick's generated primitive assemblies, for training only.
    Shapes,
}

impl From<SplitArg> for Split {
    fn from(split: SplitArg) -> Self {
        match split {
            SplitArg::Seen => Split::Seen,
            SplitArg::Similar => Split::Similar,
            SplitArg::Novel => Split::Novel,
            SplitArg::Shapes => Split::Shapes,
        }
    }
}

/// `--predictor` of `binpick trials` and `binpick cell` ([`PredictorKind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PredictorArg {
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

impl From<PredictorArg> for PredictorKind {
    fn from(kind: PredictorArg) -> Self {
        match kind {
            PredictorArg::Baseline => PredictorKind::Baseline,
            PredictorArg::Command => PredictorKind::Command,
            PredictorArg::Granet => PredictorKind::Granet,
            PredictorArg::GroundTruth => PredictorKind::GroundTruth,
            PredictorArg::Oracle => PredictorKind::Oracle,
        }
    }
}

/// `--predictor`, `--command` and `--model`: which predictor runs, the same contract in
/// `binpick trials`, `cell` and `eval`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PredictorArgs {
    /// The grasp predictor.
    #[arg(long, value_enum, default_value_t)]
    pub predictor: PredictorArg,
    /// With `--predictor command`: the command line, run by `sh -c` with `{cloud}` (a PLY to
    /// read) and `{grasps}` (a .json or .npy to write) replaced by paths.
    #[arg(long)]
    pub command: Option<String>,
    /// With `--predictor granet`: the model folder (default: models/granet-6k-tuned).
    #[arg(long)]
    pub model: Option<PathBuf>,
}

/// `--shard I/N` of `binpick trials` and `binpick dataset generate`: a slice of the work that
/// other processes or machines run beside it, checked by `sim::campaign::parse_shard`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ShardArgs {
    /// Do only items I, I+N, I+2N, ... of the N asked (0-based; a campaign's scene runs, a
    /// dataset's scenes), e.g. `--shard 3/16`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn predictor_names_match_the_command_line_and_the_log() {
        for arg in PredictorArg::value_variants() {
            let kind = PredictorKind::from(*arg);
            assert_eq!(arg.to_possible_value().unwrap().get_name(), kind.name());
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.name());
        }
    }
}
