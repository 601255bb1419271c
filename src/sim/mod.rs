//! The simulated cell: the rapier world of table, bin and objects, the simulated scanner,
//! and the simulated arm and gripper.

pub mod arm;
pub mod calibration;
pub mod campaign;
mod frustum_grid;
pub mod gripper;
pub mod referee;
pub mod rig;
pub mod rig_scanner;
pub mod scanner;
pub mod settle;
pub mod trace;
pub mod truth;
pub mod world;

/// How a settle ended (data, kept with the scene states it is part of).
pub use crate::scene::SettleStats;
pub use scanner::{ScanError, ScanObject, SimScanner};
pub use settle::{Scene, SceneError};
pub use world::{CellWorld, SimError, SimObject};
