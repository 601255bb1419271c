//! Cell calibration (issue 15): where the fixed scanner stands in the robot's base frame
//! (eye-to-hand, a sphere held by the tool) and where the bin stands (one scan of the empty
//! bin). The library side of `binpick calibrate`; the commands wire these entry points:
//!
//! - [`sphere::find_sphere`]: a sphere of known diameter near an expected place in a cloud;
//! - [`hand_eye::solve`]: `base_T_scanner` and the sphere's offset in the TCP frame from
//!   (TCP pose, sphere centre in the scanner frame) pairs, with a [`hand_eye::Verdict`];
//! - [`poses::generate`] / [`poses::load_pose_file`] + [`poses::plan_poses`]: the poses to visit,
//!   reachable, collision-checked with the sphere as a held object, timed;
//! - [`run::calibrate_scanner`]: the procedure over the cell's `Arm` and `Scanner` ports;
//! - [`bin::fit_bin`]: the bin's pose and inner size from a scan of the empty bin.
//!
//! Every failure is a [`CalibError`]. Nothing here writes a file: a passing result gives the
//! YAML snippet to paste ([`hand_eye::HandEyeResult::scanner_to_base_yaml`]).

pub mod bin;
pub mod config;
pub mod hand_eye;
pub mod poses;
pub mod run;
pub mod sphere;

pub use config::CalibrationConfig;

use std::path::PathBuf;

use crate::cell::{ArmError, ScannerError};

/// Everything that can go wrong in a calibration.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// A cloud with no points at all.
    #[error("the cloud has no points")]
    EmptyCloud,
    /// A cloud with NaN or infinite coordinates: refused, not skipped (the scanner adapters drop
    /// invalid pixels already, so a non-finite point means the capture itself is broken).
    #[error("the cloud has {count} non-finite points (first at index {first}); refusing it")]
    NonFinitePoints {
        /// Points with a non-finite coordinate.
        count: usize,
        /// Index of the first.
        first: usize,
    },
    /// No sphere of the given diameter near the expected centre.
    #[error(
        "no sphere of diameter {diameter_mm:.1} mm within {search_mm:.0} mm of the expected centre \
         {expected:?} (m): {points_near} points there, the best candidate had {best_inliers} inliers"
    )]
    NoSphere {
        /// The sphere's diameter (mm).
        diameter_mm: f64,
        /// The search radius around the expected centre (mm).
        search_mm: f64,
        /// The expected centre (m, the cloud's frame).
        expected: [f64; 3],
        /// Points within the search radius.
        points_near: usize,
        /// Inliers of the best candidate sphere.
        best_inliers: usize,
    },
    /// A sphere was found but too few points lie on it for a trustworthy centre.
    #[error("the sphere has {found} inlier points, fewer than the {required} required")]
    TooFewInliers {
        /// Inlier points found.
        found: usize,
        /// Inlier points required.
        required: usize,
    },
    /// Fewer usable poses than the solve needs.
    #[error("{usable} usable poses, fewer than the {required} the solve needs")]
    TooFewPoses {
        /// Poses with a sphere found.
        usable: usize,
        /// Poses the solve needs.
        required: usize,
    },
    /// The poses do not constrain the unknowns (e.g. one orientation, or collinear positions).
    #[error("the poses do not constrain the solution: {reason} (condition number {condition:.3e}, limit {limit:.0e})")]
    Degenerate {
        /// What is unconstrained, in words.
        reason: String,
        /// The condition number of the solve.
        condition: f64,
        /// The largest condition number accepted.
        limit: f64,
    },
    /// A non-finite pose or measurement handed to the solver.
    #[error("pose {index}: {what} is not finite")]
    NonFiniteInput {
        /// The pose, from 0.
        index: usize,
        /// Which input (the TCP pose, the sphere centre).
        what: &'static str,
    },
    /// A pose file that cannot be used.
    #[error("{path}: {reason}")]
    BadPoseFile {
        /// The pose file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A requested pose the arm cannot reach within its joint limits.
    #[error("pose {index}: unreachable: {reason}")]
    Unreachable {
        /// The pose, from 0.
        index: usize,
        /// Why, from the IK.
        reason: String,
    },
    /// A move between poses that the collision check refuses.
    #[error("pose {index}: the move there collides: {contact}")]
    Collision {
        /// The pose moved to, from 0.
        index: usize,
        /// The bodies in contact.
        contact: String,
    },
    /// Pose generation found fewer poses than asked for.
    #[error(
        "only {found} of {wanted} poses found in the scanner's view that the arm reaches without collision after {tries} tries"
    )]
    NotEnoughPoses {
        /// Poses found.
        found: usize,
        /// Poses asked for.
        wanted: usize,
        /// Candidate poses tried.
        tries: usize,
    },
    /// A move could not be timed with the cell's limits.
    #[error("timing: {0}")]
    Timing(#[from] crate::robot::timing::TimingError),
    /// The robot model or the collision model could not be built.
    #[error("robot: {0}")]
    Robot(String),
    /// A bad calibration parameter.
    #[error("calibration config: {0}")]
    Config(#[from] crate::config::ConfigError),
    /// The arm failed during the procedure.
    #[error("pose {index}: {error}")]
    Arm {
        /// The pose, from 0.
        index: usize,
        /// The arm's error.
        error: ArmError,
    },
    /// The scanner failed during the procedure.
    #[error("pose {index}: {error}")]
    Scanner {
        /// The pose, from 0.
        index: usize,
        /// The scanner's error.
        error: ScannerError,
    },
    /// The arm is not where the planned poses start.
    #[error("the arm is at {actual:?} (rad), not at the planned start {start:?}")]
    NotAtStart {
        /// The arm's joints (rad).
        actual: [f64; 6],
        /// The plan's start (rad).
        start: [f64; 6],
    },
    /// A result whose verdict failed: nothing to write.
    #[error("the calibration failed its verdict, nothing written: {0}")]
    VerdictFailed(String),
    /// The bin fit found no floor or rim.
    #[error("bin: {0}")]
    Bin(String),
}

/// Refuses an empty cloud and one with any non-finite point.
pub(crate) fn check_cloud(cloud: &crate::geometry::PointCloud) -> Result<(), CalibError> {
    if cloud.is_empty() {
        return Err(CalibError::EmptyCloud);
    }
    let mut bad = cloud.points.iter().enumerate().filter(|(_, p)| !p.iter().all(|c| c.is_finite()));
    if let Some((first, _)) = bad.next() {
        return Err(CalibError::NonFinitePoints { count: 1 + bad.count(), first });
    }
    Ok(())
}
