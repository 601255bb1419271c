//! The arm's URDF model: loading and checking the file (urdf-rs), the `k` kinematic tree,
//! joint limits, forward kinematics of every link (fast path for the flange `tool0`), the
//! TCP, and each link's convex collision pieces. `k`'s nalgebra 0.30 stays inside this module.
//!
//! `urdf` loads and checks the file, `kinematics` holds the link poses and the `k` boundary,
//! `link_geometry` turns each link's collision elements into convex pieces.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use nalgebra::{Isometry3, Point3, Unit, Vector3};

use super::ik::JointRange;

use crate::config::CellConfig;

mod kinematics;
mod link_geometry;
mod urdf;

/// The flange frame (ROS-Industrial's `tool0`, z out of the flange).
pub const FLANGE_LINK: &str = "tool0";

/// The UR controller's base frame (ROS-Industrial's `base`): the frame the analytic IK, RTDE
/// and the cell config use. All poses are given in it; a URDF without it uses its root link.
pub const BASE_LINK: &str = "base";

/// Number of arm joints.
pub const DOF: usize = 6;

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{path}: cannot read: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error("{path}: not a valid URDF: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: {message}")]
    Structure { path: PathBuf, message: String },
    #[error("{path}: joint `{joint}`: {message}")]
    Joint { path: PathBuf, joint: String, message: String },
    #[error("{path}: link `{link}`: collision {index}: {message}")]
    Collision { path: PathBuf, link: String, index: usize, message: String },
    #[error("{path}: the Jacobian solver did not reach the pose from {seed:?}: {message}")]
    NoNumericSolution { path: PathBuf, seed: [f64; DOF], message: String },
    #[error("joint {index} ({joint}) at {value:.4} rad is outside its limits [{lower:.4}, {upper:.4}]")]
    OutOfLimits { index: usize, joint: String, value: f64, lower: f64, upper: f64 },
}

/// One arm joint as the URDF gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    pub name: String,
    /// Position limits, rad (infinite for a continuous joint).
    pub lower: f64,
    pub upper: f64,
    /// Speed limit, rad/s.
    pub velocity: f64,
    /// Torque limit, N m.
    pub effort: f64,
}

/// A link's collision geometry: convex pieces, each a point set whose convex hull is the
/// piece, in the link frame (the URDF collision origin and mesh scale already applied).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkCollision {
    pub link: String,
    /// Position of the link in [`RobotModel::link_names`] and [`RobotModel::link_poses`].
    pub index: usize,
    pub pieces: Vec<Vec<Point3<f32>>>,
}

/// One arm joint of the flange fast path: the fixed transform from the previous joint's
/// frame (fixed joints in between folded in) and the rotation axis.
#[derive(Debug, Clone)]
struct Step {
    origin: Isometry3<f64>,
    axis: Unit<Vector3<f64>>,
}

/// A 6-joint arm loaded from a URDF.
#[derive(Debug)]
pub struct RobotModel {
    path: PathBuf,
    name: String,
    /// `k` caches transforms inside the chain: the lock makes "set positions, update,
    /// read" one step when threads share the model.
    chain: Mutex<k::Chain<f64>>,
    /// Link names in `k`'s node order, and the node each link belongs to.
    links: Vec<(String, usize)>,
    joints: Vec<JointInfo>,
    /// Pose of the URDF root in the base frame.
    root_in_base: Isometry3<f64>,
    steps: [Step; DOF],
    /// Per link (in `links` order): how many arm joints move it, and its fixed pose in the
    /// frame after the last of them, so link poses need no `k` traversal.
    link_offsets: Vec<(usize, Isometry3<f64>)>,
    /// Last arm joint's frame to the flange.
    flange_tail: Isometry3<f64>,
    flange_to_tcp: Isometry3<f64>,
    collisions: Vec<LinkCollision>,
}
impl RobotModel {
    /// The cell's robot: its URDF (already resolved against the config file) and TCP offset.
    pub fn from_cell(cell: &CellConfig) -> Result<Self, ModelError> {
        Ok(Self::load(&cell.robot.urdf)?.with_flange_to_tcp(cell.robot.flange_to_tcp.isometry()))
    }

    pub fn with_flange_to_tcp(mut self, flange_to_tcp: Isometry3<f64>) -> Self {
        self.flange_to_tcp = flange_to_tcp;
        self
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The URDF's robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The six arm joints, base to wrist.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// Every link of the URDF, in the order of [`Self::link_poses`].
    pub fn link_names(&self) -> impl Iterator<Item = &str> {
        self.links.iter().map(|(name, _)| name.as_str())
    }

    pub fn flange_to_tcp(&self) -> &Isometry3<f64> {
        &self.flange_to_tcp
    }

    /// Links with collision geometry (frame-only links such as `base` and `tool0` have none).
    pub fn collisions(&self) -> &[LinkCollision] {
        &self.collisions
    }

    /// The joints' position limits, for inverse kinematics.
    pub fn joint_range(&self) -> JointRange {
        JointRange {
            lower: std::array::from_fn(|i| self.joints[i].lower),
            upper: std::array::from_fn(|i| self.joints[i].upper),
        }
    }

    /// An error naming the first joint outside its position limits.
    pub fn check_limits(&self, q: &[f64; DOF]) -> Result<(), ModelError> {
        for (index, (j, &value)) in self.joints.iter().zip(q).enumerate() {
            if !(j.lower..=j.upper).contains(&value) {
                let (joint, lower, upper) = (j.name.clone(), j.lower, j.upper);
                return Err(ModelError::OutOfLimits { index, joint, value, lower, upper });
            }
        }
        Ok(())
    }
}
