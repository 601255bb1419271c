//! GraNet's loss (docs/granet.md, 'Loss'): L = 0.5 L_GPS + 0.3 L_view + 0.2 (L_score +
//! L_angle + L_width), with L_GPS = 0.5 CE(objectness) + 0.5 focal(DoV). Terms over an empty
//! mask are 0 (still in the graph, so a batch without any grasp label trains the rest).
//!
//! - objectness: cross entropy over the GFE nodes;
//! - DoV: focal loss (gamma 2) over the object nodes, class weights n / (classes present x
//!   count of the class), so every class present weighs alike and the weights average 1;
//! - view: mean squared error over the 300 views, grasp points on objects only (the paper's
//!   targets; `ViewTargets::Normalised` divides each row by its maximum and counts only rows
//!   whose maximum is positive; under `approach.max_tilt_deg` only the allowed views count);
//! - per (grasp point, depth), the target angle is the labelled best of the crop's view: a
//!   Huber loss (delta 1) on the score there, cross entropy of the angle logits, a Huber loss
//!   on (width - label) / 0.1; only on object points whose crop took the labelled best view
//!   and whose target score exceeds 0.1 (`ScoreTargets::WholeGrid` trains the score instead
//!   on every angle and depth of such points' labelled view, zeros included).

use burn::prelude::*;
use burn::tensor::activation::log_softmax;
use serde::{Deserialize, Serialize};

use super::approach::AllowedViews;
use super::input::SceneInput;
use super::network::GraNetOutput;
use super::targets::{SceneTargets, argmax};
use super::tensor::to_vec;
use super::{GraNetConfig, GranetError};

/// Weight of L_GPS in the total (the paper's, docs/granet.md 'Loss').
pub const GPS_WEIGHT: f32 = 0.5;
/// Weight of L_view in the total (the paper's).
pub const VIEW_WEIGHT: f32 = 0.3;
/// Weight of L_score + L_angle + L_width in the total (the paper's).
pub const OPERATION_WEIGHT: f32 = 0.2;
/// The focusing exponent gamma of the DoV focal loss (the paper's).
pub const FOCAL_GAMMA: f32 = 2.0;
/// Grasp targets below this processed score are not trained on.
pub const SCORE_THRESHOLD: f32 = 0.1;
/// Widths are compared in units of the largest width.
pub const MAX_WIDTH: f32 = 0.1;

/// What the view head is trained against (`training.view_targets`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ViewTargets {
    /// The labelled view scores as they are, the MSE averaged over every grasp point on an
    /// object (the paper).
    #[default]
    Paper,
    /// Each grasp point's view scores divided by their maximum (over the allowed views), the
    /// MSE averaged over the grasp points on objects whose maximum is positive: a row of zeros
    /// (no collision-free candidate) says nothing about which view is best.
    Normalised,
}

/// Where the operation head's score is trained (`training.score_targets`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScoreTargets {
    /// Per depth at the labelled best angle only, and only where that label exceeds
    /// [`SCORE_THRESHOLD`] (the paper): the score never sees a failing depth or angle.
    #[default]
    Paper,
    /// Every angle of every depth at the labelled view, zeros included (graspnet-baseline's
    /// score loss): decoding compares scores across depths and angles, so it is taught
    /// which of them fail. The angle and width terms keep the paper's mask.
    WholeGrid,
}

impl ScoreTargets {
    /// Whether this is the paper's.
    pub fn is_paper(&self) -> bool {
        *self == Self::Paper
    }
}

/// The view head's targets for the grasp points: `rows x views` labels and each row's weight
/// (0 or 1) in the mean over rows. `rows[j]` is grasp point `j`'s labelled view scores (`None`:
/// no labelled grasp point, all zero), `on_object[j]` whether it is on an object.
fn view_labels(
    rows: &[Option<&[f32]>],
    on_object: &[bool],
    views: usize,
    targets: ViewTargets,
    allowed: Option<&AllowedViews>,
) -> (Vec<f32>, Vec<f32>) {
    let mut labels = vec![0.0f32; rows.len() * views];
    let mut weights = vec![0.0f32; rows.len()];
    for (j, (row, &object)) in rows.iter().zip(on_object).enumerate() {
        let out = &mut labels[j * views..(j + 1) * views];
        if let Some(scores) = row {
            out.copy_from_slice(scores);
        }
        let counts = match targets {
            ViewTargets::Paper => true,
            ViewTargets::Normalised => {
                let max = out
                    .iter()
                    .enumerate()
                    .filter(|&(v, _)| allowed.is_none_or(|a| a.contains(v)))
                    .fold(0.0f32, |m, (_, &s)| m.max(s));
                if max > 0.0 {
                    out.iter_mut().for_each(|s| *s /= max);
                }
                max > 0.0
            }
        };
        weights[j] = f32::from(u8::from(object && counts));
    }
    (labels, weights)
}

/// The total and every term, each a one-element tensor.
#[derive(Debug, Clone)]
pub struct GraNetLoss {
    /// The weighted sum that is back-propagated.
    pub total: Tensor<1>,
    /// Cross entropy of the objectness over the GFE nodes.
    pub objectness: Tensor<1>,
    /// Focal loss of the DoV classes over the object nodes.
    pub value: Tensor<1>,
    /// MSE of the view scores over the grasp points on objects.
    pub view: Tensor<1>,
    /// Huber loss of the score at the target angle.
    pub score: Tensor<1>,
    /// Cross entropy of the angle logits against the target angle.
    pub angle: Tensor<1>,
    /// Huber loss of the width error in units of [`MAX_WIDTH`].
    pub width: Tensor<1>,
}

/// The terms read back, for logs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LossValues {
    /// [`GraNetLoss::total`].
    pub total: f32,
    /// [`GraNetLoss::objectness`].
    pub objectness: f32,
    /// [`GraNetLoss::value`].
    pub value: f32,
    /// [`GraNetLoss::view`].
    pub view: f32,
    /// [`GraNetLoss::score`].
    pub score: f32,
    /// [`GraNetLoss::angle`].
    pub angle: f32,
    /// [`GraNetLoss::width`].
    pub width: f32,
}

impl GraNetLoss {
    /// Every term read back to the host.
    pub fn values(&self) -> Result<LossValues, GranetError> {
        let v = |t: &Tensor<1>| to_vec(t.clone()).map(|v| v[0]);
        Ok(LossValues {
            total: v(&self.total)?,
            objectness: v(&self.objectness)?,
            value: v(&self.value)?,
            view: v(&self.view)?,
            score: v(&self.score)?,
            angle: v(&self.angle)?,
            width: v(&self.width)?,
        })
    }
}

/// The loss of `output` (a forward over `input`) against `targets` (indexed by input point).
pub fn granet_loss(
    output: &GraNetOutput,
    input: &SceneInput,
    targets: &SceneTargets,
    config: &GraNetConfig,
) -> Result<GraNetLoss, GranetError> {
    targets.check(input.len())?;
    if (targets.views, targets.angles, targets.depths) != (config.views, config.angles, config.crop.depths.len()) {
        return Err(GranetError::Invalid {
            what: "loss targets",
            reason: format!(
                "{} views x {} angles x {} depths; the network has {} x {} x {}",
                targets.views,
                targets.angles,
                targets.depths,
                config.views,
                config.angles,
                config.crop.depths.len()
            ),
        });
    }
    let device = output.objectness.device();
    let point = |row: u32| input.input_index(row) as usize;

    let object_labels: Vec<i64> = output.gfe_rows.iter().map(|&r| i64::from(targets.objectness[point(r)])).collect();
    let objectness = cross_entropy(output.objectness.clone(), &object_labels, &device);

    let dov: Vec<i64> = output.object_rows.iter().map(|&r| i64::from(targets.dov[point(r)])).collect();
    if let Some(&c) = dov.iter().find(|&&c| c as usize >= config.value_classes) {
        return Err(GranetError::IndexOutOfRange { what: "DoV labels", index: c as usize, len: config.value_classes });
    }
    let value = focal_loss(output.value_logits.clone(), &dov, config.value_classes, &device);

    // Views: object grasp points only, and of those the rows `view_labels` weighs.
    let (n3, views) = (output.grasp_rows.len(), config.views);
    let allowed = AllowedViews::of(config);
    let rows: Vec<Option<&[f32]>> = output.grasp_rows.iter().map(|&r| targets.view_scores_of(point(r))).collect();
    let on_object: Vec<bool> = output.grasp_rows.iter().map(|&r| targets.objectness[point(r)]).collect();
    let (labels, weights) = view_labels(&rows, &on_object, views, config.training.view_targets, allowed.as_ref());
    let squared = (output.view_scores.clone() - floats([n3, views], labels, &device)).powi_scalar(2);
    let per_point = match &allowed {
        None => squared.mean_dim(1),
        // Disallowed views are never chosen: their scores are not trained.
        Some(a) => {
            let mask: Vec<f32> = (0..n3).flat_map(|_| a.mask().iter().map(|&m| f32::from(u8::from(m)))).collect();
            (squared * floats([n3, views], mask, &device)).sum_dim(1).div_scalar(a.count().max(1) as f32)
        }
    };
    let view = masked_mean(per_point.reshape([n3]), &weights, &device);

    // Operation: the labelled best angle per (grasp point, depth).
    let (depths, angles) = (targets.depths, targets.angles);
    let slots = n3 * depths;
    let (mut best_angle, mut best_score, mut best_width, mut mask) =
        (vec![0i64; slots], vec![0.0f32; slots], vec![0.0f32; slots], vec![0.0f32; slots]);
    // `ScoreTargets::WholeGrid`: every slot's label and whether its grasp point counts.
    let whole_grid = config.training.score_targets == ScoreTargets::WholeGrid;
    let (mut grid_scores, mut grid_mask) = (vec![0.0f32; slots * angles], vec![0.0f32; slots * angles]);
    for (j, &r) in output.grasp_rows.iter().enumerate() {
        let i = point(r);
        let labelled_view = targets.best_view(i).map(|v| v as u32);
        let Some((scores, widths)) = targets.grid(i) else { continue };
        if !targets.objectness[i] || labelled_view != Some(output.grasp_views[j]) {
            continue;
        }
        if whole_grid {
            let at = j * depths * angles..(j + 1) * depths * angles;
            grid_scores[at.clone()].copy_from_slice(scores);
            grid_mask[at].fill(1.0);
        }
        for d in 0..depths {
            let row = &scores[d * angles..(d + 1) * angles];
            let a = argmax(row);
            let s = j * depths + d;
            (best_angle[s], best_score[s], best_width[s]) = (a as i64, row[a], widths[d * angles + a]);
            mask[s] = f32::from(u8::from(row[a] > SCORE_THRESHOLD));
        }
    }
    let index = Tensor::<3, Int>::from_data(TensorData::new(best_angle, [n3, depths, 1]), &device);
    let op = &output.operation;
    let at_best = |t: &Tensor<3>| t.clone().gather(2, index.clone()).reshape([slots]);
    let score = if whole_grid {
        let all = op.scores.clone().reshape([slots * angles]);
        masked_mean(huber(all - floats([slots * angles], grid_scores, &device)), &grid_mask, &device)
    } else {
        masked_mean(huber(at_best(&op.scores) - floats([slots], best_score, &device)), &mask, &device)
    };
    let angle_nll = log_softmax(op.angle_logits.clone(), 2).gather(2, index.clone()).reshape([slots]).neg();
    let angle = masked_mean(angle_nll, &mask, &device);
    let width_error = (at_best(&op.widths) - floats([slots], best_width, &device)).div_scalar(MAX_WIDTH);
    let width = masked_mean(huber(width_error), &mask, &device);

    let gps = (objectness.clone() + value.clone()).mul_scalar(0.5);
    let total = gps.mul_scalar(GPS_WEIGHT)
        + view.clone().mul_scalar(VIEW_WEIGHT)
        + (score.clone() + angle.clone() + width.clone()).mul_scalar(OPERATION_WEIGHT);
    Ok(GraNetLoss { total, objectness, value, view, score, angle, width })
}

fn floats<const D: usize>(shape: [usize; D], values: Vec<f32>, device: &Device) -> Tensor<D> {
    Tensor::from_data(TensorData::new(values, shape), device)
}

fn label_column(labels: &[i64], device: &Device) -> Tensor<2, Int> {
    Tensor::from_data(TensorData::new(labels.to_vec(), [labels.len(), 1]), device)
}

/// Mean cross entropy of `[n, c]` logits against class labels.
fn cross_entropy(logits: Tensor<2>, labels: &[i64], device: &Device) -> Tensor<1> {
    log_softmax(logits, 1).gather(1, label_column(labels, device)).neg().mean()
}

/// Class-balanced focal loss of `[n, c]` logits (see the module doc).
fn focal_loss(logits: Tensor<2>, labels: &[i64], classes: usize, device: &Device) -> Tensor<1> {
    let mut counts = vec![0usize; classes];
    for &c in labels {
        counts[c as usize] += 1;
    }
    let present = counts.iter().filter(|&&c| c > 0).count().max(1);
    let n = labels.len();
    let weights: Vec<f32> = labels.iter().map(|&c| n as f32 / (present * counts[c as usize]) as f32).collect();
    let log_p = log_softmax(logits, 1).gather(1, label_column(labels, device)).reshape([n]);
    let modulation = (log_p.clone().exp().neg() + 1.0).powf_scalar(FOCAL_GAMMA);
    (modulation * log_p * floats([n], weights, device)).neg().mean()
}

/// Huber loss with delta 1, elementwise: 0.5 q^2 + (|x| - q) with q = min(|x|, 1).
fn huber<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    let a = x.abs();
    let q = a.clone().clamp_max(1.0);
    q.clone().powi_scalar(2).mul_scalar(0.5) + (a - q)
}

/// sum(values x mask) / max(sum(mask), 1).
fn masked_mean(values: Tensor<1>, mask: &[f32], device: &Device) -> Tensor<1> {
    let count = mask.iter().sum::<f32>().max(1.0);
    (values * floats([mask.len()], mask.to_vec(), device)).sum().div_scalar(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalised_view_labels_peak_at_one_and_empty_rows_do_not_weigh() {
        let views = 300;
        let mut peaked = vec![0.0f32; views];
        (peaked[10], peaked[200]) = (0.5, 0.25);
        let zeros = vec![0.0f32; views];
        let rows = [Some(&peaked[..]), Some(&zeros[..]), None, Some(&peaked[..])];
        let on_object = [true, true, true, false];
        let (paper, paper_weights) = view_labels(&rows, &on_object, views, ViewTargets::Paper, None);
        assert_eq!(&paper[..views], &peaked[..], "the paper's labels are the scores");
        assert_eq!(paper_weights, vec![1.0, 1.0, 1.0, 0.0], "every object point counts");
        let (normalised, weights) = view_labels(&rows, &on_object, views, ViewTargets::Normalised, None);
        assert_eq!((normalised[10], normalised[200], normalised[11]), (1.0, 0.5, 0.0));
        assert_eq!(weights, vec![1.0, 0.0, 0.0, 0.0], "rows of zeros and background points do not weigh");
        // Restricted to approaches from above (views 150..), the row's maximum is the allowed one.
        let above = AllowedViews::within_tilt(views, 90.0);
        let (restricted, weights) = view_labels(&rows, &on_object, views, ViewTargets::Normalised, Some(&above));
        assert_eq!((restricted[200], restricted[10]), (1.0, 2.0));
        assert_eq!(weights[0], 1.0);
        let mut below_only = vec![0.0f32; views];
        below_only[3] = 1.0;
        let (_, weights) = view_labels(&[Some(&below_only[..])], &[true], views, ViewTargets::Normalised, Some(&above));
        assert_eq!(weights, vec![0.0], "no positive allowed view: the row does not weigh");
    }
}
