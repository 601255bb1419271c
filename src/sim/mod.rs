//! The simulated cell: the rapier world of table, bin and objects, and the simulated scanner.

mod convert;
pub mod world;

pub use world::{CellWorld, SettleStats, SimError, SimObject};
