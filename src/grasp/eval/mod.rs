//! AP evaluation exactly as graspnetAPI's `eval_scene` / `eval_grasp` define it: the scene
//! model (object model points at their poses plus the bin as points), the per-scene protocol
//! (width clip, NMS, assignment to the nearest object, top 10 per object and top 50 overall,
//! evaluation-gripper collision and empty checks, force-closure friction scores), the
//! Precision@k / AP metrics with their aggregation over scenes and splits (`binpick eval` is
//! `app::eval`).

pub mod metrics;
pub mod oracle;
pub mod protocol;
pub mod report;
pub mod scene_model;
pub mod truth;

use serde::{Deserialize, Serialize};

use crate::config::{CellConfig, EvaluationGripper, Invalid, in_range, positive};

pub use metrics::{ApSummary, SplitRow, TableSum, precision_table};
pub use protocol::{GraspOutcome, SceneResult, evaluate_scene, select_top};
pub use scene_model::{EvalObject, ObjectEvalModel, SceneModel, bin_points};

/// Why a scene could not be evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// An object's mesh has no surface to sample model points on.
    #[error("object `{id}`: {message}")]
    Model {
        /// The object's library id.
        id: String,
        /// What is wrong with its mesh.
        message: String,
    },
    /// An object's mesh cannot be ray cast for the finger contacts.
    #[error("object `{id}`: {error}")]
    Shape {
        /// The object's library id.
        id: String,
        /// Why the mesh cannot be ray cast.
        error: crate::grasp::contact::MeshShapeError,
    },
    /// The objects given do not match the scene model's.
    #[error("scene model holds {model} objects but {given} were given")]
    ObjectMismatch {
        /// Objects the scene model was built from.
        model: usize,
        /// Objects given with it.
        given: usize,
    },
    /// The evaluation config has a value out of range.
    #[error("evaluation config: {} = {}: {}", .0.field, .0.value, .0.reason)]
    Config(Invalid),
}

/// graspnetAPI's evaluation constants; [`EvalConfig::from_cell`] takes the gripper from the cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalConfig {
    /// Widths are clipped to [0, max_width] before anything else (graspnetAPI: 0.1 m).
    pub max_width: f64,
    /// NMS thresholds (0.03 m, 30 degrees).
    pub nms_translation: f64,
    /// NMS rotation threshold, degrees (graspnetAPI: 30).
    pub nms_rotation_deg: f64,
    /// Best grasps kept per object (10).
    pub per_object: usize,
    /// Precision@k for k = 1..=top_k, and the rank that sets the score cut-off (50).
    pub top_k: usize,
    /// Friction levels, ascending (0.2 .. 1.2).
    pub friction: Vec<f64>,
    /// Voxel the object model points are reduced to (0.008 m).
    pub model_voxel: f64,
    /// Grid spacing of the bin's floor and wall points (graspnetAPI's table grid: 0.008 m).
    pub environment_spacing: f64,
    /// Scene points within each object's bounding box grown by this take part in its
    /// collision checks (graspnetAPI's `outlier`, 0.05 m).
    pub outlier: f64,
    /// A grasp with fewer scene points between its fingers is empty (10).
    pub empty_threshold: usize,
    /// graspnetAPI's evaluation gripper.
    pub gripper: EvaluationGripper,
}

impl Default for EvalConfig {
    fn default() -> Self {
        Self {
            max_width: 0.1,
            nms_translation: crate::grasp::NMS_TRANSLATION,
            nms_rotation_deg: crate::grasp::NMS_ROTATION_DEG,
            per_object: 10,
            top_k: 50,
            friction: vec![0.2, 0.4, 0.6, 0.8, 1.0, 1.2],
            model_voxel: 0.008,
            environment_spacing: 0.008,
            outlier: 0.05,
            empty_threshold: 10,
            gripper: EvaluationGripper { finger_width: 0.01, height: 0.02, base_depth: 0.02 },
        }
    }
}

impl EvalConfig {
    /// graspnetAPI's constants with the cell's evaluation gripper.
    pub fn from_cell(cell: &CellConfig) -> Self {
        Self { gripper: cell.grasping.evaluation_gripper, ..Self::default() }
    }

    /// Checks every value, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), Invalid> {
        in_range("eval.max_width", self.max_width, 0.001, 1.0)?;
        in_range("eval.nms_translation", self.nms_translation, 0.0, 1.0)?;
        in_range("eval.nms_rotation_deg", self.nms_rotation_deg, 0.0, 180.0)?;
        in_range("eval.model_voxel", self.model_voxel, 0.001, 0.1)?;
        in_range("eval.environment_spacing", self.environment_spacing, 0.001, 0.1)?;
        in_range("eval.outlier", self.outlier, 0.0, 1.0)?;
        if self.per_object == 0 || self.top_k == 0 || self.top_k > 10_000 {
            return Err(Invalid::new(
                "eval.top_k",
                (self.per_object, self.top_k),
                "per_object and top_k must be 1 or more",
            ));
        }
        let ascending = self.friction.windows(2).all(|w| w[0] < w[1]);
        if self.friction.is_empty() || !ascending {
            return Err(Invalid::new("eval.friction", &self.friction, "give ascending levels"));
        }
        positive("eval.friction", &self.friction)?;
        let g = &self.gripper;
        positive("eval.gripper", &[g.finger_width, g.height, g.base_depth])
    }
}
