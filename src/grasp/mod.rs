//! Grasps: the GraspNet-convention `Grasp` type and its file formats (the gripper model,
//! collision filter, annotation, evaluation and baseline predictor join with their issue).

pub mod nms;
pub mod types;

pub use nms::{NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
pub use types::{GRASPNET_FLOATS, Grasp, GraspError, read_npy, write_json, write_npy};
