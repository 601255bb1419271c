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

/// The largest absolute difference between two equally long vectors.
pub fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}
