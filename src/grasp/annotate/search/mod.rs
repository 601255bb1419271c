//! Which valid candidates of one grasp point collide with the scene model: a candidate
//! collides when a model point lies in its evaluation gripper's fingers or bottom
//! ([`EvaluationGripper::region`]) at the tested opening.
//!
//! - [`reference`](mod@reference): the straightforward search, kept as the oracle the tests and the
//!   benchmark hold the fast one to.
//! - [`pruned`]: the same tests on the same points, skipping what a bound shows cannot hit
//!   (identical bits; the module doc says why).
//! - [`cells`]: the scene model's points in small cells with bounding spheres, for [`pruned`].

pub mod cells;
pub mod pruned;
pub mod reference;

use nalgebra::{Isometry3, Point3};

use super::object::GridFrames;
use super::scene_points::ScenePoints;
use crate::config::EvaluationGripper;

/// How [`SceneLabels`](super::SceneLabels) finds the colliding candidates. Both give the same
/// bits; [`CollisionSearch::Pruned`] is the default.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CollisionSearch {
    /// [`reference`](mod@reference): every model point near the grasp point, nearest first, against every
    /// open candidate of each view.
    Reference,
    /// [`pruned`]: cells and points skipped by bounds, likely hits tried first.
    #[default]
    Pruned,
}

/// The opening a label width is tested and executed at.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Opening {
    pub factor: f64,
    pub max: f64,
}

impl Opening {
    pub fn of(self, width: f64) -> f64 {
        (width * self.factor).min(self.max).max(width)
    }
}

/// A scene's constants for either search.
pub(crate) struct SearchScene<'a> {
    pub model: &'a ScenePoints,
    pub frames: &'a GridFrames,
    pub gripper: EvaluationGripper,
    pub depths: &'a [f64],
    pub opening: Opening,
    /// Every point of a finger or the bottom of any candidate lies this close to the grasp point.
    pub radius: f64,
    /// The approach (grasp x) range of fingers and bottom, open at both ends.
    pub x_range: (f64, f64),
    /// Half the gripper's height: a finger or bottom point has |z| below it.
    pub half_height: f64,
    /// The squared radius of the y-z disc about the approach axis a finger or bottom point
    /// lies in: the largest |y| a finger reaches (half the widest opening plus a finger)
    /// squared plus `half_height` squared.
    pub disc: f64,
}

impl<'a> SearchScene<'a> {
    pub fn new(
        model: &'a ScenePoints,
        frames: &'a GridFrames,
        gripper: EvaluationGripper,
        depths: &'a [f64],
        opening: Opening,
    ) -> Self {
        let g = gripper;
        let max_depth = depths.iter().copied().fold(0.0, f64::max);
        let y_reach = opening.max / 2.0 + g.finger_width;
        let x_range = (-g.base_depth - g.finger_width, max_depth);
        let radius = (x_range.0.abs().max(x_range.1).powi(2) + y_reach.powi(2) + (g.height / 2.0).powi(2)).sqrt();
        let half_height = g.height / 2.0;
        let disc = y_reach * y_reach + half_height * half_height;
        Self { model, frames, gripper, depths, opening, radius, x_range, half_height, disc }
    }
}

/// One grasp point to search: its object's pose, its place in the scene, its candidates'
/// levels and widths, and the collision bits to set (one per candidate, all clear).
pub(crate) struct GraspPointJob<'a> {
    pub pose: &'a Isometry3<f64>,
    pub centre: Point3<f64>,
    pub levels: &'a [u8],
    pub widths: &'a [u8],
    pub bits: &'a mut [u64],
}

/// Whether candidate `cell`'s bit is set.
pub(crate) fn is_set(bits: &[u64], cell: usize) -> bool {
    bits[cell / 64] >> (cell % 64) & 1 == 1
}

/// Sets candidate `cell`'s bit.
pub(crate) fn set(bits: &mut [u64], cell: usize) {
    bits[cell / 64] |= 1 << (cell % 64);
}
