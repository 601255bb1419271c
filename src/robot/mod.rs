//! The UR5: its URDF chain (forward kinematics of every link), analytic inverse
//! kinematics, and jerk-limited trajectory timing.
pub mod collision;
pub mod description;
pub mod gripper_model;
pub mod ik;
pub mod model;
pub mod plan;
pub mod timing;
