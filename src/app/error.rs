//! The command line's one error: every domain error a command can meet, as it came (the
//! messages are the domain's own), and the few the command line makes itself.

use std::path::PathBuf;

/// What stopped a command. `main` prints it with its chain of sources.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A config or scene file is missing or invalid.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// An object model or the library could not be loaded.
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    /// A scene could not be generated or restored.
    #[error(transparent)]
    Scene(#[from] crate::sim::SceneError),
    /// The physics world could not be built or asked.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// The simulated scanner refused a capture.
    #[error(transparent)]
    Scan(#[from] crate::sim::ScanError),
    /// A PLY cloud could not be read or written.
    #[error(transparent)]
    Ply(#[from] crate::geometry::ply::PlyError),
    /// A picture could not be drawn.
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// A chart could not be drawn.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// An output file could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    /// The robot model could not be built.
    #[error(transparent)]
    Model(#[from] crate::robot::model::ModelError),
    /// The pick planner could not be built.
    #[error(transparent)]
    Planner(#[from] crate::robot::plan::PlannerError),
    /// A motion could not be timed.
    #[error(transparent)]
    Timing(#[from] crate::robot::timing::TimingError),
    /// A simulated pick stopped part-way.
    #[error(transparent)]
    Execute(#[from] crate::cell::execute::ExecuteError),
    /// The AP evaluation failed.
    #[error(transparent)]
    Eval(#[from] crate::grasp::eval::EvalError),
    /// The ground-truth labels or oracle grasps could not be built.
    #[error(transparent)]
    Truth(#[from] crate::grasp::eval::truth::TruthError),
    /// The baseline predictor's config is invalid.
    #[error(transparent)]
    Baseline(#[from] crate::grasp::baseline::BadBaselineConfig),
    /// A grasp file could not be read or written, or a grasp is not a rigid pose.
    #[error(transparent)]
    Grasp(#[from] crate::grasp::GraspError),
    /// A GraNet model folder could not be loaded.
    #[error(transparent)]
    GranetModel(#[from] crate::granet::ModelFolderError),
    /// The chosen predictor could not be built.
    #[error(transparent)]
    Predictor(#[from] super::predictors::PredictorError),
    /// A picture of GraNet's stages could not be drawn.
    #[error(transparent)]
    StagePicture(#[from] crate::render::granet::StagePictureError),
    /// A grasp picture could not be drawn.
    #[error(transparent)]
    Picture(#[from] crate::render::grasps::PictureError),
    /// Annotating grasp labels failed.
    #[error(transparent)]
    Annotate(#[from] crate::grasp::annotate::AnnotateError),
    /// The GraNet dataset could not be built or read.
    #[error(transparent)]
    Dataset(#[from] crate::granet::dataset::DatasetError),
    /// GraNet training failed.
    #[error(transparent)]
    Train(#[from] crate::granet::train::TrainError),
    /// A trial campaign stopped.
    #[error(transparent)]
    Trials(#[from] crate::sim::campaign::CampaignError),
    /// A real-cell command stopped.
    #[error(transparent)]
    Cell(#[from] crate::hw::real_cell::RealCellError),
    /// Importing objects into the library failed.
    #[error(transparent)]
    Import(#[from] crate::assets::import::ImportError),
    /// Importing a robot description failed.
    #[error(transparent)]
    RobotImport(#[from] crate::robot::description::DescriptionError),
    /// A calibration failed.
    #[error(transparent)]
    Calib(#[from] crate::calib::CalibError),
    /// A YAML document could not be written or parsed.
    #[error(transparent)]
    Yaml(#[from] yaml_serde::Error),
    /// A progress bar's template is invalid.
    #[error(transparent)]
    ProgressTemplate(#[from] indicatif::style::TemplateError),
    /// A folder could not be made.
    #[error("creating {path}")]
    Create {
        /// The folder.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("writing {path}")]
    Writing {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// `--name` names no scene of the set.
    #[error("{path}: no scene named `{name}`")]
    NoScene {
        /// The scene set file.
        path: PathBuf,
        /// The name given.
        name: String,
    },
    /// `binpick ik`: no joint solution reaches the pose.
    #[error("no joint solution within the limits reaches that pose (tool0 at {x:.3}, {y:.3}, {z:.3} m)")]
    Unreachable {
        /// tool0's x (m, base frame).
        x: f64,
        /// tool0's y (m, base frame).
        y: f64,
        /// tool0's z (m, base frame).
        z: f64,
    },
    /// `--rerun` in a build without the Rerun recorder.
    #[error(
        "--rerun {}: this binpick was built without Rerun recordings; build it with `{}` (docs/rerun.md)",
        .path.display(),
        super::recording::BUILD_HINT
    )]
    NoRerun {
        /// The recording asked for.
        path: PathBuf,
    },
    /// A Rerun recording could not be written.
    #[error("Rerun recording {}: {message}", .path.display())]
    Recording {
        /// The `.rrd` file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// `--shard` is not `I/N`.
    #[error(transparent)]
    Shard(Box<crate::sim::campaign::CampaignError>),
    /// An option's value that the command refuses.
    #[error("option {option}: {reason}")]
    Option {
        /// The option.
        option: &'static str,
        /// Why its value is refused.
        reason: String,
    },
    /// `binpick predict`: the predictor failed on this cloud.
    #[error("{path}: {error}")]
    Predict {
        /// The cloud.
        path: PathBuf,
        /// The predictor's error.
        error: crate::grasp::predictor::PredictError,
    },
    /// `binpick predict`: the crop to the bin left nothing.
    #[error(
        "{path}: no points left after cropping to the bin (of {points}); pass --no-crop for clouds of other scenes"
    )]
    EmptyCrop {
        /// The cloud.
        path: PathBuf,
        /// Its points before the crop.
        points: usize,
    },
    /// `binpick predict --top 0`.
    #[error("--top must be 1 or more")]
    ZeroTop,
    /// `binpick eval`: an option's value is out of range.
    #[error("--{option} {value}: {reason}")]
    BadOption {
        /// The option, without its dashes.
        option: &'static str,
        /// The value given.
        value: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// `binpick eval`: the scene sets hold no scene.
    #[error("no scenes to evaluate in {0}")]
    NoScenes(String),
    /// A number on the command line that is NaN or infinite.
    #[error("{what}: {value} is not a finite number")]
    NotFinite {
        /// Which number.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// `binpick plan`: the planner rejected the grasp.
    #[error("grasp rejected: {0}")]
    Rejected(crate::robot::plan::PlanRejection),
}

impl Error {
    /// The error and its sources, joined by `: ` (as `error: {e:#}` printed them before). A
    /// source whose message the text already ends with is not repeated: some errors print
    /// their source in their own message and keep it as the source for its type.
    pub fn chain(&self) -> String {
        let mut text = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(e) = source {
            let message = e.to_string();
            if !text.ends_with(&message) {
                text += &format!(": {message}");
            }
            source = e.source();
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ConfigError;
    use crate::granet::train::TrainError;
    use crate::sim::campaign::CampaignError;

    /// An error with a message of its own and a source.
    #[derive(Debug, thiserror::Error)]
    #[error("outer")]
    struct Outer(#[source] std::io::Error);

    fn gone() -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::NotFound, "gone")
    }

    #[test]
    fn the_chain_names_each_source_once() {
        // A source that its wrapper prints in its own message (a campaign's setup error).
        let inner = ConfigError::Io { path: "objects/index.yaml".into(), error: gone() };
        let setup = CampaignError::Setup { scene: Some("a".into()), source: inner.into() };
        assert_eq!(Error::Trials(setup).chain(), "scene `a`: objects/index.yaml: cannot read: gone");
        // A source with a message of its own is appended.
        let outer = Error::Train(TrainError::Eval(Box::new(Outer(gone()))));
        assert_eq!(outer.chain(), "outer: gone");
    }
}
