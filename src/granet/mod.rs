//! GraNet (docs/granet.md) in burn: the graph machinery in plain Rust (the scene graph's
//! normalised adjacency and SIGN hops, farthest point sampling, top-k, row gathers, the
//! cylinder crop), the modules, the whole network with its loss, and the network's sizes.

pub mod approach;
pub mod batch_step;
pub mod config;
pub mod crop;
pub mod dataset;
pub mod decode;
pub mod error;
pub mod flops;
pub mod graph;
pub mod input;
pub mod loss;
pub mod model_folder;
pub mod modules;
pub mod network;
pub mod predictor;
pub mod sampling;
pub mod synthetic;
pub mod target_stats;
pub mod targets;
pub mod tensor;
pub mod train;
pub mod value_classes;

pub use approach::AllowedViews;
pub use config::{ApproachConfig, CropConfig, DecodeConfig, GraNetConfig, GraspScore, TrainingConfig, WidthConfig};
pub use crop::{Crops, CylinderCrop, cylinder_crop};
pub use dataset::{Augmentation, Dataset, DatasetError, Sample, augment, read_sample, write_sample};
pub use error::GranetError;
pub use graph::{Adjacency, Normalisation, hop_features, positions_matrix, propagate};
pub use input::SceneInput;
pub use loss::{GraNetLoss, LossValues, ScoreTargets, ViewTargets, granet_loss};
pub use model_folder::{GranetModel, ModelFolderError};
pub use network::{GraNet, GraNetOutput, GraspPointSelection, Guide, STAGES};
pub use predictor::{GranetPredictor, GranetRun};
pub use sampling::{farthest_point_sample, gather_points, gather_rows, masked_farthest_point_sample, top_k};
pub use targets::SceneTargets;
pub use value_classes::ValueClassesFrom;
