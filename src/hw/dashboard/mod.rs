//! The UR dashboard server (TCP 29999, one text line per command and per reply): power, brakes, program load /
//! play / stop, protective-stop unlock, robot mode and safety status; a client and an in-process emulator that
//! drives the RTDE emulator's controller state.

pub mod client;
pub mod command;
pub mod emulator;

pub use client::{DashboardClient, DashboardError};
pub use command::Command;
pub use emulator::DashboardEmulator;

/// The dashboard TCP port of a UR controller.
pub const DASHBOARD_PORT: u16 = 29999;
/// The line a dashboard server greets with.
pub const GREETING: &str = "Connected: Universal Robots Dashboard Server";
