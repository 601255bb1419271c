//! Grasps: the GraspNet-convention `Grasp` type and its file formats (the gripper model,
//! collision filter, annotation, evaluation and baseline predictor join with their issue).

pub mod types;

pub use types::{GRASPNET_FLOATS, Grasp, GraspError, read_npy, write_json, write_npy};
