//! Grasps: the GraspNet-convention `Grasp` type and its files, gripper volumes, finger
//! contacts and friction, collision filtering, NMS, annotation, AP evaluation and the
//! baseline predictor.

pub mod annotate;
pub mod baseline;
pub mod collision;
pub mod command;
pub mod contact;
pub mod eval;
pub mod graspnet;
pub mod gripper;
pub mod nms;
pub mod predictor;
pub mod refine;
pub mod views;
pub mod workspace;

pub use graspnet::{
    GRASPNET_FLOATS, Grasp, GraspError, parse_json, parse_npy, read_json, read_npy, write_json, write_npy,
};
pub use nms::{NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
