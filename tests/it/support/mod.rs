//! Helpers shared by the integration tests.

mod recorder;
mod runtime;

pub use recorder::Recorder;
pub use runtime::OnRuntimeThread;
