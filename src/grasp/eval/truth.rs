//! Grasps from a scene's truth instead of a cloud, for `binpick eval` and `binpick trials`
//! alike: the ground-truth labels (one label grasp per annotated grasp point of every object,
//! from the label cache, collision-checked in the scene, best first) and the oracle (antipodal
//! grasps built from the true meshes and poses, see [`oracle_grasps`]). Both need the objects'
//! true poses: the evaluation has them per scene, the pick loop from the simulator at each
//! capture. No real cell has them.
//!
//! The per-object labels (loaded or annotated) and evaluation models are kept in memory, so a
//! campaign of many scenes and attempts builds each object's once.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, Point3, Vector3};

use super::oracle::oracle_grasps;
use super::{EvalConfig, EvalError, EvalObject, ObjectEvalModel, SceneModel, bin_points};
use crate::config::{AnnotationConfig, BinConfig, CellConfig};
use crate::geometry::TriMesh;
use crate::grasp::Grasp;
use crate::grasp::annotate::{
    AnnotateError, LabelParams, ObjectLabels, SceneLabelOptions, SceneLabels, SceneObject, load_or_annotate,
    scene_grasps,
};

/// Grasps per object the oracle constructs.
pub const ORACLE_PER_OBJECT: usize = 20;

/// One object where it truly is.
#[derive(Debug, Clone, Copy)]
pub struct TruthObject<'a> {
    /// Its scene label (what the grasps' `object` says).
    pub label: u32,
    /// Its library id (the label cache's key, with the mesh).
    pub id: &'a str,
    /// Its surface mesh, object frame.
    pub mesh: &'a TriMesh,
    /// Object frame in the scene (base) frame.
    pub pose: Isometry3<f64>,
}

/// Why ground-truth grasps could not be made or evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TruthError {
    /// The labels could not be made or read.
    #[error("ground-truth labels: {0}")]
    Labels(#[from] AnnotateError),
    /// An object's evaluation model could not be built.
    #[error("evaluation model: {0}")]
    Model(#[from] EvalError),
}

/// The cell's truth grasps: the label cache and the evaluation models they are built from.
pub struct SceneTruth {
    annotation: AnnotationConfig,
    cache: PathBuf,
    bin: BinConfig,
    config: EvalConfig,
    /// The bin's floor and walls as points (the evaluation's environment).
    environment: Vec<Point3<f64>>,
    /// Where the oracle's approaches come from: the scanner's side of the bin.
    up: Vector3<f64>,
    labels: Mutex<HashMap<String, Arc<ObjectLabels>>>,
    models: Mutex<HashMap<String, Arc<ObjectEvalModel>>>,
}

impl SceneTruth {
    /// The truth of `cell`'s scenes, judged with `config` (`EvalConfig::from_cell` unless the
    /// evaluation asks otherwise).
    pub fn new(cell: &CellConfig, config: EvalConfig) -> Self {
        let viewpoint = Point3::from(cell.scanner.isometry().translation.vector);
        let up = (viewpoint - cell.bin.isometry() * Point3::origin()).try_normalize(1e-9).unwrap_or_else(Vector3::z);
        Self {
            annotation: cell.grasping.annotation.clone(),
            cache: cell.grasping.annotation.cache.clone(),
            bin: cell.bin,
            environment: bin_points(&cell.bin, config.environment_spacing),
            config,
            up,
            labels: Mutex::new(HashMap::new()),
            models: Mutex::new(HashMap::new()),
        }
    }

    /// The label grid the ground truth reads (checked: the cache stores only some grids).
    pub fn label_params(&self) -> Result<LabelParams, AnnotateError> {
        LabelParams::from_config(&self.annotation)
    }

    /// The evaluation constants.
    pub fn config(&self) -> &EvalConfig {
        &self.config
    }

    /// The bin's floor and walls as the evaluation's points.
    pub fn environment(&self) -> &[Point3<f64>] {
        &self.environment
    }

    /// The object's evaluation model, built once.
    pub fn eval_model(&self, id: &str, mesh: &TriMesh) -> Result<Arc<ObjectEvalModel>, EvalError> {
        let cached = self.models.lock().unwrap_or_else(|e| e.into_inner()).get(id).cloned();
        if let Some(model) = cached {
            return Ok(model);
        }
        // Built outside the lock: two threads may build the same model once each, harmlessly.
        let model = Arc::new(ObjectEvalModel::new(id, mesh, self.config.model_voxel)?);
        self.models.lock().unwrap_or_else(|e| e.into_inner()).insert(id.into(), model.clone());
        Ok(model)
    }

    /// The object's labels from the cache (annotated first when missing, which takes a while).
    pub fn object_labels(&self, id: &str, mesh: &TriMesh) -> Result<Arc<ObjectLabels>, AnnotateError> {
        let cached = self.labels.lock().unwrap_or_else(|e| e.into_inner()).get(id).cloned();
        if let Some(labels) = cached {
            return Ok(labels);
        }
        let (labels, _) = load_or_annotate(&self.cache, id, mesh, &self.label_params()?, None)?;
        let labels = Arc::new(labels);
        self.labels.lock().unwrap_or_else(|e| e.into_inner()).insert(id.into(), labels.clone());
        Ok(labels)
    }

    /// One ground-truth grasp per annotated grasp point of every object (the lowest friction
    /// level it holds at), collision-checked against all of them and the bin; best first.
    /// No objects, no grasps.
    pub fn ground_truth(&self, objects: &[TruthObject]) -> Result<Vec<Grasp>, TruthError> {
        if objects.is_empty() {
            return Ok(Vec::new());
        }
        let mut labelled = Vec::with_capacity(objects.len());
        for o in objects {
            let labels = self.object_labels(o.id, o.mesh)?;
            labelled.push(SceneObject { label: o.label, id: o.id.into(), mesh: o.mesh, pose: o.pose, labels });
        }
        let options = SceneLabelOptions::new(self.config.gripper);
        let scene = SceneLabels::new(labelled, Some(&self.bin), options)?;
        Ok(scene_grasps(&scene, 1))
    }

    /// The evaluation's view of the objects: their models where they are, and the scene model.
    pub fn scene_model(&self, objects: &[TruthObject]) -> Result<(Vec<EvalObject>, SceneModel), EvalError> {
        let mut eval_objects = Vec::with_capacity(objects.len());
        for o in objects {
            eval_objects.push(EvalObject { label: o.label, pose: o.pose, model: self.eval_model(o.id, o.mesh)? });
        }
        let model = SceneModel::new(&eval_objects, self.environment.clone());
        Ok((eval_objects, model))
    }

    /// The oracle's grasps on a scene model (see [`oracle_grasps`]), in the order it found them.
    pub fn oracle_on(&self, model: &SceneModel, objects: &[EvalObject], seed: u64) -> Vec<Grasp> {
        oracle_grasps(model, objects, &self.config, ORACLE_PER_OBJECT, &self.up, seed)
    }

    /// The oracle's grasps on the objects where they are, best first.
    pub fn oracle(&self, objects: &[TruthObject], seed: u64) -> Result<Vec<Grasp>, TruthError> {
        let (eval_objects, model) = self.scene_model(objects)?;
        let mut grasps = self.oracle_on(&model, &eval_objects, seed);
        grasps.sort_by(|a, b| b.score.total_cmp(&a.score));
        Ok(grasps)
    }
}
