//! Decoding GraNet's outputs into grasps (docs/granet.md, 'Decoding', as graspnet-baseline):
//! per grasp point the crop's view, per depth the angle of the largest angle logit and the
//! score and width there, the depth of the best score; width x `decode.width_margin` (the
//! paper's 1.2) clipped to 0.1 m, height 0.02 m; grasp points predicted as background are
//! dropped. With `decode.grasps_per_point` above 1, each point adds the other angles with the
//! highest scores, each at its best-scoring depth; `decode.depths` limits the depths chosen, and
//! `decode.score: levels` scores each grasp by its point's value and view as well.

use nalgebra::{Isometry3, Translation3};

use super::config::GraspScore;
use super::input::SceneInput;
use super::network::{GraNetOutput, expected_class};
use super::targets::argmax;
use super::tensor::to_vec;
use super::{GraNetConfig, GranetError};
use crate::grasp::Grasp;
use crate::grasp::views::{grasp_angle, grasp_rotation, grasp_views};

/// graspnet-baseline's width limit, metres: wider grasps are clipped to it.
pub const MAX_WIDTH: f64 = 0.1;
/// graspnet-baseline's finger height, metres, given to every decoded grasp.
pub const FINGER_HEIGHT: f64 = 0.02;

/// The grasps of `output` (a forward over `input`), in the frame of the points `input` was
/// made from: per grasp point on an object, the paper's grasp, then (with
/// `decode.grasps_per_point` above 1) the next best angles by score.
pub fn decode_grasps(
    output: &GraNetOutput,
    input: &SceneInput,
    config: &GraNetConfig,
) -> Result<Vec<Grasp>, GranetError> {
    let objectness = to_vec(output.objectness.clone())?;
    let op = &output.operation;
    let (scores, logits, widths) =
        (to_vec(op.scores.clone())?, to_vec(op.angle_logits.clone())?, to_vec(op.widths.clone())?);
    let (depths, angles) = (config.crop.depths.len(), config.angles);
    let per_point = config.decode.grasps_per_point.clamp(1, angles);
    let allowed = config.decode.depth_indices(&config.crop.depths);
    let Some(&first_depth) = allowed.first() else { return Ok(Vec::new()) };
    let views = grasp_views(config.views);
    let level_factors = match config.decode.score {
        GraspScore::Operation => None,
        GraspScore::Levels => Some(level_factors(output, config)?),
    };
    let mut grasps = Vec::with_capacity(output.grasp_rows.len() * per_point);
    for (j, &row) in output.grasp_rows.iter().enumerate() {
        let g = output.grasp_gfe_index[j] as usize;
        if objectness[2 * g + 1] <= objectness[2 * g] {
            continue;
        }
        let slot = |d: usize, a: usize| (j * depths + d) * angles + a;
        // The paper's (score, depth, angle): per depth the angle of the largest logit, the
        // depth of the best score there.
        let paper = best_scored(
            allowed.iter().map(|&d| {
                let a = argmax(&logits[slot(d, 0)..slot(d, angles)]);
                (scores[slot(d, a)], d, a)
            }),
            (first_depth, 0),
        );
        let mut chosen = vec![paper];
        if per_point > 1 {
            // Every other angle at its best-scoring depth, best score first.
            let mut others: Vec<Scored> = (0..angles)
                .filter(|&a| a != paper.2)
                .map(|a| best_scored(allowed.iter().map(|&d| (scores[slot(d, a)], d, a)), (first_depth, a)))
                .collect();
            others.sort_by(|x, y| y.0.total_cmp(&x.0));
            chosen.extend(others.into_iter().take(per_point - 1));
        }
        let centre = (input.points[row as usize].coords + input.centre).cast::<f64>();
        let view = &views[output.grasp_views[j] as usize];
        let factor = level_factors.as_ref().map_or(1.0, |f| f[j]);
        for (score, d, a) in chosen {
            let width = f64::from(widths[slot(d, a)]) * config.decode.width_margin;
            let rotation = grasp_rotation(view, grasp_angle(a, angles));
            grasps.push(Grasp {
                pose: Isometry3::from_parts(Translation3::from(centre), rotation.into()),
                width: width.clamp(0.0, MAX_WIDTH),
                height: FINGER_HEIGHT,
                depth: config.crop.depths[d],
                score: f64::from(score * factor),
                object: None,
            });
        }
    }
    Ok(grasps)
}

/// Per grasp point, its view score (the view it was cropped along, at least 0) times its
/// expected degree of value over the largest class: `GraspScore::Levels`' factor.
fn level_factors(output: &GraNetOutput, config: &GraNetConfig) -> Result<Vec<f32>, GranetError> {
    let values = expected_class(output.value_logits.clone())?;
    let view_scores = to_vec(output.view_scores.clone())?;
    let top_class = (config.value_classes.max(2) - 1) as f32;
    let factors = output.grasp_object_index.iter().zip(&output.grasp_views).enumerate().map(|(j, (&node, &view))| {
        let value = values[node as usize] / top_class;
        view_scores[j * config.views + view as usize].max(0.0) * value
    });
    Ok(factors.collect())
}

/// A candidate grasp of one point: (score, depth index, angle index).
type Scored = (f32, usize, usize);

/// The candidate of largest score, the first of equal ones; (depth, angle) `fallback` with score
/// -inf when none beats -inf (all NaN).
fn best_scored(candidates: impl Iterator<Item = Scored>, fallback: (usize, usize)) -> Scored {
    candidates.fold((f32::NEG_INFINITY, fallback.0, fallback.1), |best, c| if c.0 > best.0 { c } else { best })
}
