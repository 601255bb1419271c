//! The real cell's adapters against the protocol emulators (and ignored real-hardware tests).

mod cell_calibrate;
mod dashboard;
mod emulated_cell;
mod fault_matrix;
mod ply_scanner;
mod robotiq;
mod robotiq_gripper;
mod rtde;
mod ur_arm;
mod ur_cell;
mod ur_rtde_interop;

use std::path::PathBuf;

/// The real controller for the ignored real-hardware tests: `BINPICK_UR_HOST`, or `None` (saying
/// so) when it is unset, and the test has nothing to do.
fn real_host() -> Option<String> {
    let host = std::env::var("BINPICK_UR_HOST").ok();
    if host.is_none() {
        eprintln!("BINPICK_UR_HOST is not set: nothing to test");
    }
    host
}

/// The real cell's config for those tests: `BINPICK_CELL_CONFIG`, else the shipped one.
fn real_cell_config() -> PathBuf {
    std::env::var("BINPICK_CELL_CONFIG")
        .map_or_else(|_| binpick::config::project_file("config/ur5_cell.yaml"), PathBuf::from)
}
