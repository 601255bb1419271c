//! Grasps: labels, AP evaluation and the baseline predictor.

mod annotate;
mod baseline;
mod eval;
