//! The scanner calibration over the cell's ports: for each planned pose, move, capture, read the
//! joints, find the sphere, collect; then back to the start and solve. A pose whose capture
//! shows no sphere is reported and skipped; an empty or broken capture, an arm or scanner
//! fault ends the run with its error. Nothing is written: a passing result gives the YAML
//! snippet ([`ScannerCalibration::config_snippet`]), a failing one refuses to.

use nalgebra::{Isometry3, Point3};

use super::hand_eye::{self, HandEyeResult, Observation};
use super::poses::CalibrationPlan;
use super::sphere::{SphereFit, SphereSearch, find_sphere};
use super::{CalibError, CalibrationConfig};
use crate::cell::{Arm, Scanner};
use crate::robot::model::RobotModel;

/// What the procedure is doing, for a progress display.
#[derive(Debug)]
pub enum Progress<'a> {
    /// Moving to pose `index` of `total`.
    Moving {
        /// The pose, from 0.
        index: usize,
        /// Poses in the plan.
        total: usize,
    },
    /// Pose `index` captured with `points` points.
    Captured {
        /// The pose, from 0.
        index: usize,
        /// Points in the capture.
        points: usize,
    },
    /// The sphere found at pose `index`.
    Found {
        /// The pose, from 0.
        index: usize,
        /// The sphere, in the scanner frame.
        fit: &'a SphereFit,
    },
    /// No sphere at pose `index`: the pose is skipped.
    Missed {
        /// The pose, from 0.
        index: usize,
        /// Why no sphere was found.
        error: &'a CalibError,
    },
    /// Back at the start; solving.
    Solving {
        /// Poses with a sphere, going into the solve.
        usable: usize,
    },
}

/// One visited pose.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseRecord {
    /// Joints read from the arm after the move and its capture, rad.
    pub q: [f64; 6],
    /// TCP pose by forward kinematics of `q`.
    pub tcp: Isometry3<f64>,
    /// The sphere in the scanner frame, or why it was not found.
    pub sphere: SphereOutcome,
}

/// What a pose's capture showed.
#[derive(Debug, Clone, PartialEq)]
pub enum SphereOutcome {
    /// The sphere, in the scanner frame.
    Found(SphereFit),
    /// No sphere: the error's message; the pose was left out of the solve.
    Missed(String),
}

/// A finished calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct ScannerCalibration {
    /// Every pose in plan order.
    pub records: Vec<PoseRecord>,
    /// The solve over the poses with a sphere (their order kept).
    pub result: HandEyeResult,
}

impl ScannerCalibration {
    /// The `scanner_to_base` line to put in the real-cell config, only when the verdict passes.
    pub fn config_snippet(&self) -> Result<String, CalibError> {
        self.result.scanner_to_base_yaml()
    }

    /// `calibration.yaml`: the `scanner_to_base` line, the sphere offset, the residuals, which
    /// poses were used, RMS and condition, headed by the `command` that made it; only when
    /// the verdict passes.
    pub fn result_file(&self, command: &str) -> Result<String, CalibError> {
        let snippet = self.config_snippet()?;
        let r = &self.result;
        let s = r.sphere_in_tcp;
        let residuals: Vec<String> = r.residuals_mm.iter().map(|e| format!("{e:.4}")).collect();
        let used: Vec<String> = r.used.iter().map(bool::to_string).collect();
        Ok(format!(
            "# {command}: paste scanner_to_base into the scanner section of the real-cell config\n\
             {snippet}sphere_in_tcp: [{:.6}, {:.6}, {:.6}]   # m\n\
             residuals_mm: [{}]\nused: [{}]\nrms_mm: {:.4}\ncondition: {:.2}\n",
            s.x,
            s.y,
            s.z,
            residuals.join(", "),
            used.join(", "),
            r.verdict.rms_mm,
            r.verdict.condition
        ))
    }

    /// What each pose's capture showed, for the poses without a sphere: `pose i: no sphere: why`.
    pub fn misses(&self) -> Vec<String> {
        let missed = self.records.iter().enumerate().filter_map(|(i, r)| match &r.sphere {
            SphereOutcome::Missed(why) => Some(format!("  pose {i}: no sphere: {why}")),
            SphereOutcome::Found(_) => None,
        });
        missed.collect()
    }
}

/// Runs `plan` on `arm` and `scanner`. `told_scanner_to_base` is the pose the scanner's
/// captures are reported through (the adapter's configured `scanner_to_base`): captures are
/// moved back into the scanner's frame with it, so the result does not depend on it.
pub fn calibrate_scanner(
    arm: &mut dyn Arm,
    scanner: &mut dyn Scanner,
    model: &RobotModel,
    plan: &CalibrationPlan,
    told_scanner_to_base: &Isometry3<f64>,
    config: &CalibrationConfig,
    progress: &mut dyn FnMut(Progress),
) -> Result<ScannerCalibration, CalibError> {
    let total = plan.poses.len();
    let actual = arm.configuration().map_err(|error| CalibError::Arm { index: 0, error })?;
    if actual.iter().zip(&plan.start).any(|(a, b)| (a - b).abs() > 1e-3) {
        return Err(CalibError::NotAtStart { actual, start: plan.start });
    }
    let offset = Point3::from(nalgebra::Vector3::from(config.sphere_offset_guess));
    let to_scanner = told_scanner_to_base.inverse();
    let mut records = Vec::with_capacity(total);
    let mut observations = Vec::with_capacity(total);
    for (index, trajectory) in plan.moves.iter().enumerate() {
        progress(Progress::Moving { index, total });
        arm.execute(trajectory, [0.0, trajectory.duration()]).map_err(|error| CalibError::Arm { index, error })?;
        let capture = scanner.capture().map_err(|error| CalibError::Scanner { index, error })?;
        // Read after the capture: by then the arm has settled where the capture saw it.
        let q = arm.configuration().map_err(|error| CalibError::Arm { index, error })?;
        let tcp = model.tcp(&q);
        progress(Progress::Captured { index, points: capture.cloud.len() });
        let mut cloud = capture.cloud;
        for p in &mut cloud.points {
            *p = (to_scanner * p.cast::<f64>()).cast::<f32>();
        }
        let expected = to_scanner * (tcp * offset);
        let search = SphereSearch {
            seed: config.seed.wrapping_add(index as u64),
            viewpoint: Some(Point3::origin()),
            ..SphereSearch::from_config(config, expected)
        };
        let sphere = match find_sphere(&cloud, &search) {
            Ok(fit) => {
                progress(Progress::Found { index, fit: &fit });
                observations.push(Observation { tcp_pose: tcp, centre_in_scanner: fit.centre });
                SphereOutcome::Found(fit)
            }
            Err(error @ (CalibError::NoSphere { .. } | CalibError::TooFewInliers { .. })) => {
                progress(Progress::Missed { index, error: &error });
                SphereOutcome::Missed(error.to_string())
            }
            Err(error) => return Err(error),
        };
        records.push(PoseRecord { q, tcp, sphere });
    }
    arm.execute(&plan.back, [0.0, plan.back.duration()]).map_err(|error| CalibError::Arm { index: total, error })?;
    progress(Progress::Solving { usable: observations.len() });
    let result = hand_eye::solve(&observations)?;
    Ok(ScannerCalibration { records, result })
}
