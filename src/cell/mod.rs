//! The cell's ports — the traits the pick loop drives (`Scanner`, `Arm`, `Gripper`; the
//! predictor's is `grasp::GraspPredictor`) — recording test doubles, the safety limits as an
//! `Arm` wrapper, the execution of a planned pick, one attempt, the trial protocol with its log
//! and tables, a real cell's scene run with its operator referee and dry run, and the ports
//! of what the viz layer draws (pictures) and records (an observer).

pub mod attempt;
pub mod doubles;
pub mod execute;
pub mod observer;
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
pub use observer::{CellObserver, NoObserver};
pub use pictures::{NoPictures, Pictures};
pub use ports::{Arm, ArmError, Capture, Gripper, GripperError, GripperState, ObjectStatus, Scanner, ScannerError};
