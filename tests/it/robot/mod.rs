//! The UR5: its description, kinematics, path timing and pick planning.

mod kinematics;
mod model;
mod plan;
mod timing;
