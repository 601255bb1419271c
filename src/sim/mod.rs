//! The simulated cell: the rapier world of table, bin and objects, the simulated scanner,
//! and the simulated arm and gripper.

pub mod arm;
pub mod calibration;
pub mod campaign;
mod convert;
mod frustum_grid;
pub mod gripper;
pub mod referee;
pub mod rig;
pub mod scanner;
pub mod scanner_port;
pub mod trace;
pub mod truth;
pub mod world;

pub use scanner::{ScanError, ScanObject, SimScanner};
pub use world::{CellWorld, SettleStats, SimError, SimObject};
