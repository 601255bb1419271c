//! Helpers shared by the integration tests.

pub mod fuzz;
mod recorder;
mod runtime;

pub use recorder::Recorder;
pub use runtime::OnRuntimeThread;
