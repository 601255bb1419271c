//! The cell's ports — the traits the pick loop drives (`Scanner`, `Arm`, `Gripper`; the
//! predictor's is `grasp::GraspPredictor`) — recording test doubles, the workspace crop, and
//! the execution of a planned pick over the ports.

pub mod attempt;
pub mod doubles;
pub mod execute;
pub mod ports;
pub mod trial_log;
pub mod trial_report;
pub mod trials;
pub mod workspace;

pub use execute::{PickExecution, execute_pick};
pub use ports::{Arm, ArmError, Capture, Gripper, GripperError, GripperState, ObjectStatus, Scanner, ScannerError};
