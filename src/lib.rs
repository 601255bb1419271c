//! binpick: closed-loop robot bin picking — simulated cell, grasp prediction, UR5 planning.

#![warn(missing_docs)]

pub mod app;
pub mod assets;
pub mod atomic_file;
pub mod calib;
pub mod cell;
pub mod config;
pub mod geometry;
pub mod granet;
pub mod grasp;
pub mod hw;
pub mod plot;
pub mod render;
pub mod robot;
pub mod scene;
pub mod sim;
#[cfg(feature = "rerun")]
pub mod viz;
