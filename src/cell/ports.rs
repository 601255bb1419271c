//! The `Scanner`, `Arm` and `Gripper` ports: what the pick loop asks of a scanner, an arm and
//! a gripper, simulated or real. Safety limits wrap these same traits. The grasp predictor's
//! port is `grasp::GraspPredictor` (grasps know nothing of the cell).

use nalgebra::Point3;

use crate::geometry::PointCloud;
use crate::robot::timing::TimedTrajectory;

/// Why a scanner gave no capture.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScannerError {
    /// The scanner (or its adapter) failed; the text says how.
    #[error("scanner fault: {0}")]
    Fault(String),
}

/// One capture: the cloud in the cell's base frame and the sensor origin it was seen from.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// The points (m, base frame).
    pub cloud: PointCloud,
    /// The sensor's optical centre (m, base frame), for normal orientation and occlusion.
    pub viewpoint: Point3<f64>,
}

/// A 3D scanner fixed in the cell.
pub trait Scanner {
    /// Takes one capture of the bin.
    fn capture(&mut self) -> Result<Capture, ScannerError>;
}

/// Why the arm did not do what it was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ArmError {
    /// The arm (or its adapter) failed; the text says how.
    #[error("arm fault: {0}")]
    Fault(String),
    /// A safety wrapper refused the trajectory before anything was sent (`cell::safety`).
    #[error("trajectory refused by the safety limits: {0}")]
    Refused(String),
    /// The arm does not stand at the trajectory's first point; nothing moved.
    #[error("the arm is at {actual:?}, not at the trajectory's start {start:?}")]
    NotAtStart {
        /// The arm's joints (rad).
        actual: [f64; 6],
        /// The trajectory's start (rad).
        start: [f64; 6],
    },
}

/// Why the gripper did not do what it was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GripperError {
    /// The gripper (or its adapter) failed; the text says how.
    #[error("gripper fault: {0}")]
    Fault(String),
    /// The fingers were still moving after this many seconds.
    #[error("the gripper did not stop within {0} s")]
    Timeout(f64),
}

/// What the gripper reports about an object, after the Robotiq's OBJ register.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ObjectStatus {
    /// The fingers are moving (OBJ 0).
    Moving,
    /// Stopped on an object while opening (OBJ 1).
    StoppedOpening,
    /// Stopped on an object while closing (OBJ 2): something is held.
    Holding,
    /// At the requested position: nothing in the way (OBJ 3).
    AtPosition,
}

/// The gripper's opening (metres between the finger pads) and object status.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GripperState {
    /// Distance between the finger pads (m).
    pub opening: f64,
    /// Why the fingers stopped, or that they move.
    pub object: ObjectStatus,
}

/// A 6-joint arm that runs timed trajectories.
pub trait Arm {
    /// The joint configuration now, radians.
    fn configuration(&mut self) -> Result<[f64; 6], ArmError>;
    /// Runs `trajectory` from `span[0]` to `span[1]` (seconds of the trajectory: the stretch
    /// between two stops) and returns when the arm is there.
    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError>;
}

/// A parallel two-finger gripper.
pub trait Gripper {
    /// Closes until the fingers stop, on an object or fully closed.
    fn close(&mut self) -> Result<GripperState, GripperError>;
    /// Opens until the fingers stop.
    fn open(&mut self) -> Result<GripperState, GripperError>;
    /// The opening and object status now, without moving.
    fn state(&mut self) -> Result<GripperState, GripperError>;
}
