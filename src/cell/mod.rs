//! The cell's ports — the traits the pick loop drives (`Scanner`, `Arm`, `Gripper`; the
//! predictor's is `grasp::GraspPredictor`) — recording test doubles, the safety limits as an
//! `Arm` wrapper, the execution of a planned pick, one attempt, the trial protocol with its log
//! and tables, and a real cell's scene run with its operator referee and dry run.

pub mod attempt;
pub mod doubles;
pub mod execute;
pub mod operator;
pub mod pictures;
pub mod ports;
pub mod predictors;
pub mod safety;
pub mod scene_run;
pub mod trial_log;
pub mod trial_report;
pub mod trials;

pub use execute::{PickExecution, execute_pick};
pub use pictures::{NoPictures, Pictures};
pub use ports::{Arm, ArmError, Capture, Gripper, GripperError, GripperState, ObjectStatus, Scanner, ScannerError};
