//! binpick: closed-loop robot bin picking — simulated cell, grasp prediction, UR5 planning.

pub mod assets;
pub mod cell;
pub mod config;
pub mod geometry;
pub mod grasp;
pub mod plot;
pub mod png_file;
pub mod render;
pub mod robot;
pub mod scene;
pub mod sim;
