//! The command line's one error: every domain error a command can meet, as it came (the
//! messages are the domain's own), and the few the command line makes itself.

use std::path::PathBuf;

/// What stopped a command. `main` prints it with its chain of sources.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    #[error(transparent)]
    Scene(#[from] crate::sim::SceneError),
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    #[error(transparent)]
    Scan(#[from] crate::sim::ScanError),
    #[error(transparent)]
    Ply(#[from] crate::geometry::ply::PlyError),
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    #[error(transparent)]
    Model(#[from] crate::robot::model::ModelError),
    #[error(transparent)]
    Planner(#[from] crate::robot::plan::PlannerError),
    #[error(transparent)]
    Timing(#[from] crate::robot::timing::TimingError),
    #[error(transparent)]
    Execute(#[from] crate::cell::execute::ExecuteError),
    #[error(transparent)]
    Eval(#[from] crate::grasp::eval::EvalError),
    #[error(transparent)]
    Truth(#[from] crate::grasp::eval::truth::TruthError),
    #[error(transparent)]
    Baseline(#[from] crate::grasp::baseline::BadBaselineConfig),
    #[error(transparent)]
    Grasp(#[from] crate::grasp::GraspError),
    #[error(transparent)]
    GranetModel(#[from] crate::granet::ModelError),
    #[error(transparent)]
    Predictor(#[from] super::predictors::PredictorError),
    #[error(transparent)]
    StagePicture(#[from] crate::render::granet::StagePictureError),
    #[error(transparent)]
    Picture(#[from] crate::render::grasps::PictureError),
    #[error(transparent)]
    Annotate(#[from] crate::grasp::annotate::AnnotateError),
    #[error(transparent)]
    Dataset(#[from] crate::granet::dataset::DatasetError),
    #[error(transparent)]
    Train(#[from] crate::granet::train::TrainError),
    #[error(transparent)]
    Trials(#[from] crate::sim::campaign::CampaignError),
    #[error(transparent)]
    Cell(#[from] crate::hw::real_cell::RealCellError),
    #[error(transparent)]
    Import(#[from] crate::assets::import::ImportError),
    #[error(transparent)]
    RobotImport(#[from] crate::robot::description::DescriptionError),
    #[error(transparent)]
    Calib(#[from] crate::calib::CalibError),
    #[error(transparent)]
    Yaml(#[from] yaml_serde::Error),
    #[error(transparent)]
    ProgressTemplate(#[from] indicatif::style::TemplateError),
    /// A folder could not be made.
    #[error("creating {path}")]
    Create { path: PathBuf, source: std::io::Error },
    /// A file could not be written.
    #[error("writing {path}")]
    Writing { path: PathBuf, source: std::io::Error },
    /// `--name` names no scene of the set.
    #[error("{path}: no scene named `{name}`")]
    NoScene { path: PathBuf, name: String },
    /// `binpick ik`: no joint solution reaches the pose.
    #[error("no joint solution within the limits reaches that pose (tool0 at {x:.3}, {y:.3}, {z:.3} m)")]
    Unreachable { x: f64, y: f64, z: f64 },
    /// `--shard` is not `I/N`.
    #[error(transparent)]
    Shard(Box<crate::sim::campaign::CampaignError>),
    /// An option's value that the command refuses.
    #[error("option {option}: {reason}")]
    Option { option: &'static str, reason: String },
    /// `binpick predict`: the predictor failed on this cloud.
    #[error("{path}: {error}")]
    Predict { path: PathBuf, error: crate::grasp::predictor::PredictError },
    /// `binpick predict`: the crop to the bin left nothing.
    #[error(
        "{path}: no points left after cropping to the bin (of {points}); pass --no-crop for clouds of other scenes"
    )]
    EmptyCrop { path: PathBuf, points: usize },
    /// `binpick predict --top 0`.
    #[error("--top must be 1 or more")]
    ZeroTop,
    /// `binpick eval`: an option's value is out of range.
    #[error("--{option} {value}: {reason}")]
    BadOption { option: &'static str, value: String, reason: &'static str },
    /// `binpick eval`: the scene sets hold no scene.
    #[error("no scenes to evaluate in {0}")]
    NoScenes(String),
    /// A number on the command line that is NaN or infinite.
    #[error("{what}: {value} is not a finite number")]
    NotFinite { what: &'static str, value: f64 },
    /// `binpick plan`: the planner rejected the grasp.
    #[error("grasp rejected: {0}")]
    Rejected(crate::robot::plan::PlanRejection),
}

impl Error {
    /// The error and its sources, joined by `: ` (as `error: {e:#}` printed them before).
    pub fn chain(&self) -> String {
        let mut text = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(e) = source {
            text += &format!(": {e}");
            source = e.source();
        }
        text
    }
}
