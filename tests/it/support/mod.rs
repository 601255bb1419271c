//! Helpers shared by the integration tests.

pub mod fuzz;
mod recorder;
mod runtime;

pub use recorder::Recorder;
pub use runtime::OnRuntimeThread;

/// Runs the built `binpick` with `args` (logging at `warn`, no stdin): whether it succeeded, its
/// stdout and its stderr.
pub fn binpick(args: &[&str]) -> (bool, String, String) {
    let out =
        std::process::Command::new(env!("CARGO_BIN_EXE_binpick")).args(args).env("RUST_LOG", "warn").output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}
