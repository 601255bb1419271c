//! UR Real-Time Data Exchange (RTDE, TCP 30004): the packet codec, the data types and variable table, a typed robot
//! state, an async client, and an in-process controller emulator for tests.

pub mod client;
pub mod emulator;
pub mod error;
pub mod frame;
pub mod packet;
pub mod recipe;
pub mod state;
pub mod types;

pub use client::{ClientConfig, RtdeClient};
pub use emulator::{Emulator, EmulatorConfig};
pub use error::RtdeError;
pub use packet::{ClientPacket, ControllerVersion, Protocol, ServerPacket, SetupType, TextMessage};
pub use recipe::{InputRecipe, OutputRecipe};
pub use state::{RobotMode, RobotState, RuntimeState, SafetyMode};
pub use types::{RtdeType, Value};

/// The RTDE TCP port of a UR controller.
pub const RTDE_PORT: u16 = 30004;
