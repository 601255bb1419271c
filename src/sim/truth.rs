//! The ceiling of execution in `binpick trials`: `--predictor ground-truth` and `--predictor
//! oracle` read the simulator's truth instead of the cloud, so prediction failures can be told
//! from execution failures on the same scenes, seeds, filter and rules. They are built by
//! `grasp::eval::truth` exactly as `binpick eval` builds them, for the objects where they were
//! at the attempt's capture (after the earlier picks changed the bin): the scanner records the
//! poses it scanned ([`PoseRecordingScanner`]) and the predictor reads them ([`TruthPredictor`]).

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use nalgebra::Isometry3;

use super::rig::SimRig;
use crate::assets::ObjectModel;
use crate::cell::predictors::PredictorKind;
use crate::cell::{Capture, Scanner, ScannerError};
use crate::grasp::Grasp;
use crate::grasp::eval::truth::{SceneTruth, TruthObject};
use crate::grasp::predictor::{GraspPredictor, Observation, PredictError, check_observation};

/// Object labels with their poses (base frame).
pub type ObjectPoses = Vec<(u32, Isometry3<f64>)>;

/// The objects' labels and poses at the latest capture, shared by the scanner that took it
/// and the predictor that reads it.
#[derive(Debug, Clone, Default)]
pub struct CapturedPoses(Arc<Mutex<Option<ObjectPoses>>>);

impl CapturedPoses {
    fn set(&self, poses: ObjectPoses) {
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(poses);
    }

    /// The latest capture's poses; `None` before the first capture.
    pub fn latest(&self) -> Option<ObjectPoses> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// A scanner port that also records where the rig's objects were when it captured.
pub struct PoseRecordingScanner<S> {
    inner: S,
    rig: Rc<RefCell<SimRig>>,
    poses: CapturedPoses,
}

impl<S: Scanner> PoseRecordingScanner<S> {
    /// Wraps `inner`; each capture stores the poses of `rig`'s objects into `poses`.
    pub fn new(inner: S, rig: Rc<RefCell<SimRig>>, poses: CapturedPoses) -> Self {
        Self { inner, rig, poses }
    }
}

impl<S: Scanner> Scanner for PoseRecordingScanner<S> {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        let capture = self.inner.capture()?;
        let rig = self.rig.borrow();
        let poses = rig
            .world
            .objects()
            .iter()
            .map(|o| rig.world.object_pose(o.label).map(|pose| (o.label, pose)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ScannerError::Fault(e.to_string()))?;
        self.poses.set(poses);
        Ok(capture)
    }
}

/// Which truth a [`TruthPredictor`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TruthKind {
    /// The scene's ground-truth labels at the captured poses, best first.
    GroundTruth,
    /// Grasps built from the true meshes at the captured poses.
    Oracle,
}

impl TruthKind {
    /// The kind `--predictor` names, if it is one of these.
    pub fn of(kind: PredictorKind) -> Option<Self> {
        match kind {
            PredictorKind::GroundTruth => Some(TruthKind::GroundTruth),
            PredictorKind::Oracle => Some(TruthKind::Oracle),
            _ => None,
        }
    }

    /// The `--predictor` name.
    pub fn name(self) -> &'static str {
        match self {
            TruthKind::GroundTruth => PredictorKind::GroundTruth.name(),
            TruthKind::Oracle => PredictorKind::Oracle.name(),
        }
    }
}

/// Truth grasps for the scene as it was at the latest capture: every object in the world then,
/// the bin as the cell config has it. One per scene run (its objects' models and its seed).
pub struct TruthPredictor {
    kind: TruthKind,
    truth: Arc<SceneTruth>,
    models: HashMap<u32, Arc<ObjectModel>>,
    poses: CapturedPoses,
    seed: u64,
    calls: AtomicU64,
}

impl TruthPredictor {
    /// `models` are the scene's objects by label; `seed` seeds the oracle (mixed with the call
    /// number, so attempt `i` of a scene run gets the same grasps every time it runs).
    pub fn new(
        kind: TruthKind,
        truth: Arc<SceneTruth>,
        models: HashMap<u32, Arc<ObjectModel>>,
        poses: CapturedPoses,
        seed: u64,
    ) -> Self {
        Self { kind, truth, models, poses, seed, calls: AtomicU64::new(0) }
    }

    fn failed(&self, message: String) -> PredictError {
        PredictError::Failed { predictor: self.kind.name().into(), message }
    }
}

impl GraspPredictor for TruthPredictor {
    fn name(&self) -> &str {
        self.kind.name()
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        check_observation(observation)?;
        let call = self.calls.fetch_add(1, Ordering::Relaxed);
        let poses = self.poses.latest().ok_or_else(|| self.failed("no capture recorded the objects' poses".into()))?;
        let objects = poses
            .iter()
            .map(|&(label, pose)| {
                let model =
                    self.models.get(&label).ok_or_else(|| self.failed(format!("no model for object {label}")))?;
                Ok(TruthObject { label, id: &model.info.id, mesh: &model.mesh, pose })
            })
            .collect::<Result<Vec<_>, PredictError>>()?;
        let grasps = match self.kind {
            TruthKind::GroundTruth => self.truth.ground_truth(&objects),
            TruthKind::Oracle => self.truth.oracle(&objects, self.seed ^ call.wrapping_mul(0x9E37_79B9_7F4A_7C15)),
        };
        grasps.map_err(|e| self.failed(e.to_string()))
    }
}
