//! binpick's integration tests, one binary: a module per part of `src/` (`robot::plan` tests
//! `src/robot/plan.rs`), `support` for what several of them share. Run one part with
//! `cargo test --release --test it hw::` (or any test-name filter).

mod support;

/// Lets the fuzz tests see the largest allocation a reader makes (`support::fuzz`).
#[global_allocator]
static ALLOCATOR: support::fuzz::TrackingAllocator = support::fuzz::TrackingAllocator;

mod assets;
mod calib;
mod calib_cli;
mod cli;
mod fuzz;
mod granet;
mod grasp;
mod hw;
mod layers;
mod robot;
mod scene;
mod shipped_files;
mod sim;
mod viz;
