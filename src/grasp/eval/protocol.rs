//! graspnetAPI's per-scene protocol (`eval_grasp` + `collision_detection` +
//! `get_grasp_score`): clip widths, NMS, assign each grasp to the object of the nearest model
//! point, keep the top 10 per object and those scoring at least the 50th best overall, test
//! each against the evaluation gripper (collision, empty) and score the rest by the smallest
//! friction level at which they are force-closure on their object.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::metrics::{ApSummary, precision_table};
use super::{EvalConfig, EvalError, EvalObject, SceneModel};
use crate::grasp::contact::friction_level;
use crate::grasp::gripper::Region;
use crate::grasp::{Grasp, nms};

/// What the evaluation made of one selected grasp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspOutcome {
    /// The grasp as evaluated (width clipped; its own `object` as the predictor gave it).
    pub grasp: Grasp,
    /// Label of the object the grasp was assigned to (nearest model point).
    pub object: u32,
    /// A scene point lies in a finger or the bottom of the evaluation gripper.
    pub collided: bool,
    /// Fewer than `empty_threshold` scene points lie between the fingers.
    pub empty: bool,
    /// Scene points between the fingers.
    pub inner_points: usize,
    /// The friction the finger contacts need (`None`: not tested, or no contacts found).
    pub min_friction: Option<f64>,
    /// graspnetAPI's score: the smallest friction level at which the grasp closes, -1 when it
    /// collides, is empty or closes at no level.
    pub score: f64,
}

/// One scene (one captured view) evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneResult {
    /// Grasps given, and those dropped first for a non-finite pose, width, depth or score.
    pub input: usize,
    /// Grasps dropped for a non-finite pose, width, depth or score.
    pub non_finite: usize,
    /// Grasps left after NMS.
    pub after_nms: usize,
    /// The selected grasps, best confidence first: what Precision@k counts.
    pub outcomes: Vec<GraspOutcome>,
    /// Precision@k: row k - 1, column = friction level.
    pub precision: Vec<Vec<f64>>,
    /// AP figures of `precision`.
    pub summary: ApSummary,
}

fn finite(g: &Grasp) -> bool {
    let q = g.pose.rotation.quaternion();
    let t = g.pose.translation.vector;
    [g.width, g.depth, g.score].iter().chain(t.iter()).chain(q.coords.iter()).all(|v| v.is_finite())
}

/// Best score first; graspnetAPI sorts with `argsort(-score)`, ties in no defined order.
fn by_score_desc(a: &Grasp, b: &Grasp) -> std::cmp::Ordering {
    b.score.total_cmp(&a.score)
}

/// graspnetAPI's selection from grasps already assigned to objects (`owner[i]` is grasp
/// `i`'s object index, `objects` of them): per object the `per_object` best, then of those
/// per object only the ones scoring at least the `top_k`-th best of all kept (or the lowest,
/// when fewer). Returns, per object, the kept grasp indices, best first.
pub fn select_top(
    grasps: &[Grasp],
    owner: &[usize],
    objects: usize,
    per_object: usize,
    top_k: usize,
) -> Vec<Vec<usize>> {
    let mut per: Vec<Vec<usize>> = vec![Vec::new(); objects];
    for (i, &o) in owner.iter().enumerate() {
        per[o].push(i);
    }
    for list in &mut per {
        list.sort_by(|&a, &b| by_score_desc(&grasps[a], &grasps[b]));
        list.truncate(per_object);
    }
    let mut all: Vec<f64> = per.iter().flatten().map(|&i| grasps[i].score).collect();
    if all.is_empty() {
        return per;
    }
    all.sort_by(|a, b| b.total_cmp(a));
    let min_score = all[(top_k - 1).min(all.len() - 1)];
    for list in &mut per {
        list.retain(|&i| grasps[i].score >= min_score);
    }
    per
}

/// Whether any scene point lies in a finger or the bottom, and how many lie between the
/// fingers (both counted in full, as graspnetAPI's masks are).
pub(crate) fn gripper_test(grasp: &Grasp, points: &[Point3<f64>], config: &EvalConfig) -> (bool, usize) {
    let inverse = grasp.pose.inverse();
    let (mut collided, mut inner) = (false, 0);
    for p in points {
        match config.gripper.region(&(inverse * p).coords, grasp.width, grasp.depth) {
            Region::Finger | Region::Bottom => collided = true,
            Region::Inner => inner += 1,
            Region::Outside => {}
        }
    }
    (collided, inner)
}

/// The friction the grasp needs on its object, as dex-net's `ParallelJawPtGrasp3D` closes:
/// jaws centred at grasp point + depth * approach, closing along y from the grasp's width.
pub(crate) fn min_friction(grasp: &Grasp, object: &EvalObject) -> Option<f64> {
    let centre = grasp.pose.translation.vector + grasp.approach() * grasp.depth;
    let local = object.pose.inverse_transform_point(&Point3::from(centre));
    let closing = object.pose.rotation.inverse() * grasp.closing();
    object.model.shape.close_fingers(&local, &closing, grasp.width).map(|pair| pair.min_friction())
}

/// Evaluates one scene's predicted grasps against its model (built from `objects`, in the
/// same order) as graspnetAPI does. Grasps with non-finite values are dropped and counted.
pub fn evaluate_scene(
    model: &SceneModel,
    objects: &[EvalObject],
    grasps: &[Grasp],
    config: &EvalConfig,
) -> Result<SceneResult, EvalError> {
    config.validate().map_err(EvalError::Config)?;
    if model.object_count() != objects.len() {
        return Err(EvalError::ObjectMismatch { model: model.object_count(), given: objects.len() });
    }
    let clipped: Vec<Grasp> = grasps
        .iter()
        .filter(|g| finite(g))
        .map(|g| Grasp { width: g.width.clamp(0.0, config.max_width), ..*g })
        .collect();
    let non_finite = grasps.len() - clipped.len();
    let kept = nms(&clipped, config.nms_translation, config.nms_rotation_deg);
    let mut outcomes = Vec::new();
    if !objects.is_empty() && !model.object_points.is_empty() {
        let owner: Vec<usize> =
            kept.iter().map(|g| model.nearest_object(&Point3::from(g.pose.translation.vector)).unwrap_or(0)).collect();
        let selected = select_top(&kept, &owner, objects.len(), config.per_object, config.top_k);
        for (i, indices) in selected.iter().enumerate().filter(|(_, s)| !s.is_empty()) {
            let points = model.points_near(i, config.outlier);
            let object = &objects[i];
            for &g in indices {
                let grasp = kept[g];
                let (collided, inner_points) = gripper_test(&grasp, &points, config);
                let empty = inner_points < config.empty_threshold;
                let min_friction = if collided || empty { None } else { min_friction(&grasp, object) };
                let score = min_friction
                    .and_then(|mu| friction_level(mu, &config.friction))
                    .map_or(-1.0, |level| config.friction[level]);
                outcomes.push(GraspOutcome {
                    grasp,
                    object: object.label,
                    collided,
                    empty,
                    inner_points,
                    min_friction,
                    score,
                });
            }
        }
    }
    outcomes.sort_by(|a, b| by_score_desc(&a.grasp, &b.grasp));
    let scores: Vec<f64> = outcomes.iter().map(|o| o.score).collect();
    let precision = precision_table(&scores, &config.friction, config.top_k);
    let summary = ApSummary::from_table(&precision, &config.friction);
    Ok(SceneResult { input: grasps.len(), non_finite, after_nms: kept.len(), outcomes, precision, summary })
}
