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
pub enum CalibError {
    /// A cloud with no points at all.
    #[error("the cloud has no points")]
    EmptyCloud,
    /// A cloud with NaN or infinite coordinates: refused, not skipped (the scanner adapters drop
    /// invalid pixels already, so a non-finite point means the capture itself is broken).
    #[error("the cloud has {count} non-finite points (first at index {first}); refusing it")]
    NonFinitePoints { count: usize, first: usize },
    /// No sphere of the given diameter near the expected centre.
    #[error(
        "no sphere of diameter {diameter_mm:.1} mm within {search_mm:.0} mm of the expected centre \
         {expected:?} (m): {points_near} points there, the best candidate had {best_inliers} inliers"
    )]
    NoSphere { diameter_mm: f64, search_mm: f64, expected: [f64; 3], points_near: usize, best_inliers: usize },
    /// A sphere was found but too few points lie on it for a trustworthy centre.
    #[error("the sphere has {found} inlier points, fewer than the {required} required")]
    TooFewInliers { found: usize, required: usize },
    /// Fewer usable poses than the solve needs.
    #[error("{usable} usable poses, fewer than the {required} the solve needs")]
    TooFewPoses { usable: usize, required: usize },
    /// The poses do not constrain the unknowns (e.g. one orientation, or collinear positions).
    #[error("the poses do not constrain the solution: {reason} (condition number {condition:.3e}, limit {limit:.0e})")]
    Degenerate { reason: String, condition: f64, limit: f64 },
    /// A non-finite pose or measurement handed to the solver.
    #[error("pose {index}: {what} is not finite")]
    NonFiniteInput { index: usize, what: &'static str },
    /// A pose file that cannot be used.
    #[error("{path}: {reason}")]
    BadPoseFile { path: PathBuf, reason: String },
    /// A requested pose the arm cannot reach within its joint limits.
    #[error("pose {index}: unreachable: {reason}")]
    Unreachable { index: usize, reason: String },
    /// A move between poses that the collision check refuses.
    #[error("pose {index}: the move there collides: {contact}")]
    Collision { index: usize, contact: String },
    /// Pose generation found fewer poses than asked for.
    #[error(
        "only {found} of {wanted} poses found in the scanner's view that the arm reaches without collision after {tries} tries"
    )]
    NotEnoughPoses { found: usize, wanted: usize, tries: usize },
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
    Arm { index: usize, error: ArmError },
    /// The scanner failed during the procedure.
    #[error("pose {index}: {error}")]
    Scanner { index: usize, error: ScannerError },
    /// The arm is not where the planned poses start.
    #[error("the arm is at {actual:?} (rad), not at the planned start {start:?}")]
    NotAtStart { actual: [f64; 6], start: [f64; 6] },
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
