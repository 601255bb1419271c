//! The pick loop's observer, a port like [`super::Pictures`]: a recording of what the cell did
//! (`binpick trials --rerun`, `binpick plan --rerun`) is written by the viz layer
//! (`viz::rerun::RerunRecorder`, built with the `rerun` feature); a run that records nothing
//! passes [`NoObserver`]. Observing never changes what the loop does: every call gets
//! read-only copies of what happened.

use nalgebra::Isometry3;

use crate::config::CellConfig;
use crate::geometry::{PointCloud, TriMesh};
use crate::grasp::Grasp;
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;

/// Where the cell stood after one physics step (or at a capture): the arm, the gripper and
/// every object still in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct CellStep {
    /// Simulated time since the rig was built, seconds.
    pub t: f64,
    /// The arm's joints, rad.
    pub q: [f64; 6],
    /// The TCP in the base frame.
    pub tcp: Isometry3<f64>,
    /// Inner distance between the pads, m.
    pub opening: f64,
    /// Each object's pose (its mesh's frame) by label.
    pub objects: Vec<(u32, Isometry3<f64>)>,
}

/// One object of a scene: its label, its library id and its surface mesh (object frame).
#[derive(Debug, Clone, Copy)]
pub struct ObservedObject<'a> {
    /// The cloud's label of the object (scene instance index + 1).
    pub label: u32,
    /// The object's library id.
    pub id: &'a str,
    /// The surface mesh in the object's frame, metres.
    pub mesh: &'a TriMesh,
}

/// One attempt (or `binpick plan`'s one pick) as the observer sees it, after it ended.
#[derive(Debug, Clone, Copy)]
pub struct ObservedAttempt<'a> {
    /// The name of the attempt's own timeline, e.g. `novel-a-r0-a2` (`plan` for `binpick plan`).
    pub timeline: &'a str,
    /// What happened, in a line or two.
    pub summary: &'a str,
    /// The scanner's whole capture, when there was one.
    pub capture: Option<&'a PointCloud>,
    /// The grasps the predictor proposed.
    pub candidates: &'a [Grasp],
    /// The grasp executed.
    pub chosen: Option<&'a Grasp>,
    /// The chosen grasp's planned, timed motion.
    pub trajectory: Option<&'a TimedTrajectory>,
    /// The cell step by step, oldest first (at most [`CellObserver::step_rate`] per second of
    /// simulated time; empty where nothing was simulated).
    pub steps: &'a [CellStep],
}

/// Watches the pick loop. Every method has a default that does nothing.
pub trait CellObserver {
    /// How many cell steps per simulated second the observer wants, `None` for none (the
    /// simulation then records none).
    fn step_rate(&self) -> Option<f64> {
        None
    }

    /// Once, before anything else: the cell's fixed parts and its arm.
    fn cell(&self, _cell: &CellConfig, _model: &RobotModel) {}

    /// A scene run begins: its objects, by label.
    fn scene(&self, _objects: &[ObservedObject]) {}

    /// An attempt ended.
    fn attempt(&self, _attempt: &ObservedAttempt) {}
}

/// Observes nothing.
pub struct NoObserver;

impl CellObserver for NoObserver {}
