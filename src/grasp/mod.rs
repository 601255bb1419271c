//! Grasps: the GraspNet-convention `Grasp` type and its files, gripper volumes, finger
//! contacts and friction, collision filtering, NMS, annotation, AP evaluation and the
//! baseline predictor.

pub mod collision;
pub mod contact;
pub mod gripper;
pub mod nms;
pub mod types;

pub use nms::{NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
pub use types::{GRASPNET_FLOATS, Grasp, GraspError, read_npy, write_json, write_npy};
