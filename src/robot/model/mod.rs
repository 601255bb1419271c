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

pub use link_geometry::CollisionDefect;

/// The flange frame (ROS-Industrial's `tool0`, z out of the flange).
pub const FLANGE_LINK: &str = "tool0";

/// The UR controller's base frame (ROS-Industrial's `base`): the frame the analytic IK, RTDE
/// and the cell config use. All poses are given in it; a URDF without it uses its root link.
pub const BASE_LINK: &str = "base";

/// Number of arm joints.
pub const DOF: usize = 6;

/// Why the arm's URDF could not be loaded, or a query of the model failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The URDF could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The URDF file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The file is not valid URDF XML.
    #[error("{path}: not a valid URDF: {error}")]
    Parse {
        /// The URDF file.
        path: PathBuf,
        /// The URDF parser's error.
        error: urdf_rs::UrdfError,
    },
    /// The URDF does not describe a 6-joint arm from `base` to `tool0`.
    #[error("{path}: {message}")]
    Structure {
        /// The URDF file.
        path: PathBuf,
        /// What is missing or extra.
        message: String,
    },
    /// A joint of the arm has an unusable type, axis, origin or limits.
    #[error("{path}: joint `{joint}`: {message}")]
    Joint {
        /// The URDF file.
        path: PathBuf,
        /// The joint's name.
        joint: String,
        /// What is wrong with it.
        message: String,
    },
    /// A collision element of a link cannot be turned into convex pieces.
    #[error("{path}: link `{link}`: collision {index}: {defect}")]
    Collision {
        /// The URDF file.
        path: PathBuf,
        /// The link's name.
        link: String,
        /// Index of the collision element within the link.
        index: usize,
        /// What is wrong with it.
        defect: CollisionDefect,
    },
    /// `k`'s Jacobian solver did not converge to the asked pose.
    #[error("{path}: the Jacobian solver did not reach the pose from {seed:?}: {message}")]
    NoNumericSolution {
        /// The URDF file.
        path: PathBuf,
        /// Joint angles the solver started from, rad.
        seed: [f64; DOF],
        /// The solver's message (its error type carries `k`'s nalgebra, which stays in this module).
        message: String,
    },
    /// A joint angle lies outside the URDF's position limits.
    #[error("joint {index} ({joint}) at {value:.4} rad is outside its limits [{lower:.4}, {upper:.4}]")]
    OutOfLimits {
        /// Index of the joint, 0 (base) to 5 (wrist 3).
        index: usize,
        /// The joint's name.
        joint: String,
        /// The angle, rad.
        value: f64,
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
}

/// One arm joint as the URDF gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    /// The joint's name in the URDF.
    pub name: String,
    /// Position limits, rad (infinite for a continuous joint).
    pub lower: f64,
    /// Upper position limit, rad (infinite for a continuous joint).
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
    /// The link's name in the URDF.
    pub link: String,
    /// Position of the link in [`RobotModel::link_names`] and [`RobotModel::link_poses`].
    pub index: usize,
    /// Convex pieces: point sets in the link frame, metres, whose hulls are the pieces.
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

    /// The model with the TCP at `flange_to_tcp` in the flange frame (the default is the flange itself).
    pub fn with_flange_to_tcp(mut self, flange_to_tcp: Isometry3<f64>) -> Self {
        self.flange_to_tcp = flange_to_tcp;
        self
    }

    /// The URDF file the model was loaded from.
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

    /// Pose of the TCP in the flange frame (`tool0`).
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
