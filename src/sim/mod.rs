//! The simulated cell: the rapier world of table, bin and objects, and the simulated scanner.

pub mod arm;
mod convert;
mod frustum_grid;
pub mod scanner;
pub mod world;

pub use scanner::{ScanError, ScanObject, SimScanner};
pub use world::{CellWorld, SettleStats, SimError, SimObject};
