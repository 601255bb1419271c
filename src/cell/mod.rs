//! The cell's ports — the traits the pick loop drives (`Arm`, `Gripper`; the scanner and the
//! grasp predictor join with their issues) — recording test doubles, and the execution of a
//! planned pick over the ports.

pub mod doubles;
pub mod execute;
pub mod ports;

pub use execute::{PickExecution, execute_pick};
pub use ports::{Arm, ArmError, Gripper, GripperError, GripperState, ObjectStatus};
