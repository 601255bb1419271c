//! The cell's ports — the traits the pick loop drives (`Scanner`, `Arm`, `Gripper`; the
//! predictor's is `grasp::GraspPredictor`) — recording test doubles, the execution of a
//! planned pick, one attempt, and the trial protocol with its log and tables.

pub mod attempt;
pub mod doubles;
pub mod execute;
pub mod ports;
pub mod trial_log;
pub mod trial_report;
pub mod trials;

pub use execute::{PickExecution, execute_pick};
pub use ports::{Arm, ArmError, Capture, Gripper, GripperError, GripperState, ObjectStatus, Scanner, ScannerError};
