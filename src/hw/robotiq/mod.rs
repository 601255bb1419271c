//! The Robotiq 2F-85 gripper through its URCap socket (TCP 63352, ASCII `SET` / `GET` lines): a client with
//! activation and position / speed / force moves that report object detection and faults, and an in-process
//! emulator with a simulated finger that stops on an object.

pub mod client;
pub mod emulator;
pub mod protocol;

pub use client::{RobotiqClient, RobotiqError, RobotiqTiming};
pub use emulator::{RobotiqEmulator, RobotiqEmulatorConfig};
pub use protocol::{GripperStatus, ObjectStatus, Var};

/// The URCap gripper socket port on a UR controller.
pub const ROBOTIQ_PORT: u16 = 63352;
