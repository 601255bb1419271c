//! `GraNet`: the whole network of docs/granet.md as one burn `Module` — GFE, the EdgeConv after
//! FPS, OPS, VPS and GPG — and its forward pass over one scene, which interleaves the
//! modules with the graph work between them (FPS, kNN graphs, top-k, cylinder crops) on the
//! CPU. Selections read the predictions back, so they carry no gradient, as in the paper.
//!
//! Training feeds the selections the labels instead (`Guide::Labels`, the paper's teacher
//! forcing, docs/granet.md): the labelled object points for the object FPS, the top nodes by
//! labelled value as grasp points, the labelled best view for each crop. Every head still
//! gets its loss. Under `approach.max_tilt_deg` both the predicted and the labelled view are
//! the best of the allowed views (`granet::approach`).
//!
//! # Shapes (n1 = gfe_nodes, n2 = object_nodes, n3 = grasp_nodes)
//!
//! - input: `SceneInput` of N points
//! - objectness `[n1, 2]`, value logits `[n2, M]`, view scores `[n3, V]`,
//!   operation `[n3, D, A]` x 3 (`GraNetOutput`)

use std::time::{Duration, Instant};

use burn::prelude::*;
use burn::tensor::activation::softmax;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::approach::{AllowedViews, best_view};
use super::crop::cylinder_crop;
use super::input::SceneInput;
use super::modules::{
    EdgeConv, EdgeConvConfig, Formulation, Gfe, GfeConfig, Gpg, GpgConfig, Operation, Ops, OpsConfig, Vps, VpsConfig,
};
use super::sampling::{farthest_point_sample, gather_points, masked_farthest_point_sample, top_k};
use super::targets::SceneTargets;
use super::tensor::{Neighbours, matrix, to_vec};
use super::{GraNetConfig, GranetError};
use crate::geometry::knn::knn_graph;
use crate::grasp::views;

/// How GPS picks the grasp points among the object nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspPointSelection {
    /// The top nodes by value (GraNet's learned selection).
    #[default]
    Value,
    /// FPS among the object nodes (the paper's "without GPS" ablation).
    Fps,
}

/// What drives the selections between the stages.
#[derive(Debug, Clone, Copy)]
pub enum Guide<'a> {
    /// The network's own predictions (inference).
    Predicted,
    /// The labels (training; see the module doc).
    Labels(&'a SceneTargets),
}

/// The whole network: GFE, its EdgeConv, OPS, VPS and GPG (see the module doc).
#[derive(Module, Debug)]
pub struct GraNet {
    gfe: Gfe,
    embed: EdgeConv,
    ops: Ops,
    vps: Vps,
    gpg: Gpg,
}

/// One scene's outputs, and which canonical rows of the `SceneInput` each stage kept.
#[derive(Debug, Clone)]
pub struct GraNetOutput {
    /// `[n1, 2]` logits (background, object) of the GFE nodes.
    pub objectness: Tensor<2>,
    /// `[n2, M]` DoV logits of the object nodes.
    pub value_logits: Tensor<2>,
    /// `[n3, V]` view scores of the grasp points.
    pub view_scores: Tensor<2>,
    /// `[n3, D, A]` scores, angle logits, widths.
    pub operation: Operation,
    /// Canonical rows of the GFE nodes (the FPS over the input).
    pub gfe_rows: Vec<u32>,
    /// Per GFE node, whether the object FPS counted it as an object point.
    pub object_mask: Vec<bool>,
    /// Canonical rows of the object nodes.
    pub object_rows: Vec<u32>,
    /// Canonical rows of the grasp points.
    pub grasp_rows: Vec<u32>,
    /// Per grasp point, its position among the GFE nodes (its objectness row).
    pub grasp_gfe_index: Vec<u32>,
    /// Per grasp point, its position among the object nodes (its value row).
    pub grasp_object_index: Vec<u32>,
    /// Per grasp point, the view its crop was taken along (an allowed one under
    /// `approach.max_tilt_deg`).
    pub grasp_views: Vec<u32>,
    /// Wall time of each stage (`STAGES`), the device synchronised at each boundary.
    pub timings: Vec<(&'static str, Duration)>,
}

/// The forward pass's stages, in order, as `GraNetOutput::timings` and `granet::flops` name them.
pub const STAGES: [&str; 6] = ["gfe", "embed", "ops", "vps", "gpg", "operation"];

/// Times the stages of one forward pass.
struct StageClock {
    device: Device,
    last: Instant,
    timings: Vec<(&'static str, Duration)>,
}

impl StageClock {
    fn new(device: &Device) -> Self {
        Self { device: device.clone(), last: Instant::now(), timings: Vec::with_capacity(STAGES.len()) }
    }

    fn lap(&mut self) -> Result<(), GranetError> {
        self.device.sync().map_err(|e| GranetError::Invalid { what: "device sync", reason: format!("{e:?}") })?;
        let now = Instant::now();
        self.timings.push((STAGES[self.timings.len()], now - self.last));
        self.last = now;
        Ok(())
    }
}

impl GraNet {
    /// A freshly initialised network of `config`'s sizes (seed the device for repeatability).
    pub fn init(config: &GraNetConfig, device: &Device) -> Result<GraNet, GranetError> {
        Ok(GraNet {
            gfe: GfeConfig::granet(config).init(device)?,
            embed: EdgeConvConfig::gfe(config).init(device)?,
            ops: OpsConfig::granet(config).init(device)?,
            vps: VpsConfig::granet(config).init(device)?,
            gpg: GpgConfig::granet(config).init(device)?,
        })
    }

    /// The forward pass over one scene (see the module doc).
    pub fn forward(
        &self,
        config: &GraNetConfig,
        input: &SceneInput,
        guide: Guide,
    ) -> Result<GraNetOutput, GranetError> {
        self.forward_as(config, input, guide, Formulation::Fast)
    }

    /// `forward` in the given formulation (`Formulation::Reference`: the straightforward one,
    /// for tests and benchmarks).
    pub fn forward_as(
        &self,
        config: &GraNetConfig,
        input: &SceneInput,
        guide: Guide,
        formulation: Formulation,
    ) -> Result<GraNetOutput, GranetError> {
        let device = self.device();
        if let Guide::Labels(t) = guide {
            t.check(input.len())?;
        }
        let label = |row: u32| input.input_index(row) as usize;
        let mut clock = StageClock::new(&device);

        // GFE on the scene graph, then FPS and the EdgeConv on the GFE nodes' graph.
        let x = matrix(&super::graph::positions_matrix(&input.points), input.len(), 3, &device)?;
        let hops = input.hops.iter().map(|h| matrix(h, input.len(), 3, &device)).collect::<Result<Vec<_>, _>>()?;
        let h = self.gfe.forward(x, &hops, formulation)?;
        clock.lap()?;
        let gfe_rows = farthest_point_sample(&input.points, config.gfe_nodes)?;
        let gfe_points = gather_points(&input.points, &gfe_rows)?;
        let f1 = self.embed.forward(
            h.select(0, rows_tensor(&gfe_rows, &device)),
            &neighbours(&gfe_points, config.k, &device)?,
            formulation,
        )?;
        clock.lap()?;

        // OPS: objectness, then FPS among the object points.
        let objectness = self.ops.forward(f1.clone(), formulation)?;
        let object_mask: Vec<bool> = match guide {
            Guide::Labels(t) => gfe_rows.iter().map(|&r| t.objectness[label(r)]).collect(),
            Guide::Predicted => to_vec(objectness.clone())?.chunks_exact(2).map(|l| l[1] > l[0]).collect(),
        };
        let object_index = masked_farthest_point_sample(&gfe_points, &object_mask, config.object_nodes)?;
        let object_rows: Vec<u32> = object_index.iter().map(|&i| gfe_rows[i as usize]).collect();
        let object_points = gather_points(&gfe_points, &object_index)?;
        clock.lap()?;

        // VPS: value, then the grasp points.
        let (g2, value_logits) = self.vps.forward(
            f1.select(0, rows_tensor(&object_index, &device)),
            &neighbours(&object_points, config.k, &device)?,
            formulation,
        )?;
        let grasp_index = match config.grasp_points {
            GraspPointSelection::Fps => farthest_point_sample(&object_points, config.grasp_nodes)?,
            GraspPointSelection::Value => {
                let values = match guide {
                    Guide::Labels(t) => object_rows.iter().map(|&r| t.value[label(r)]).collect(),
                    Guide::Predicted => expected_class(value_logits.clone())?,
                };
                top_k(&values, config.grasp_nodes)?
            }
        };
        let grasp_rows: Vec<u32> = grasp_index.iter().map(|&i| object_rows[i as usize]).collect();
        let grasp_gfe_index: Vec<u32> = grasp_index.iter().map(|&i| object_index[i as usize]).collect();
        let grasp_points = gather_points(&object_points, &grasp_index)?;
        clock.lap()?;

        // GPG: features and view scores, then crops along the chosen views.
        let f3 = self.gpg.features(
            g2.select(0, rows_tensor(&grasp_index, &device)),
            &neighbours(&grasp_points, config.k, &device)?,
            formulation,
        )?;
        let view_scores = self.gpg.view_scores(f3, formulation)?;
        // Under `approach.max_tilt_deg` the choice, predicted or labelled, is among the allowed views.
        let allowed = AllowedViews::of(config);
        let predicted_views: Vec<usize> = to_vec(view_scores.clone())?
            .chunks_exact(config.views)
            .map(|scores| best_view(scores, allowed.as_ref()))
            .collect();
        let grasp_views: Vec<u32> = grasp_rows
            .iter()
            .zip(&predicted_views)
            .map(|(&r, &v)| match guide {
                Guide::Labels(t) => {
                    t.view_scores_of(label(r)).map_or(v, |scores| best_view(scores, allowed.as_ref())) as u32
                }
                Guide::Predicted => v as u32,
            })
            .collect();
        clock.lap()?;
        let directions = views::grasp_views(config.views);
        // A view points from the grasp point to the gripper: the approach is its opposite.
        let approaches: Vec<Vector3<f32>> =
            grasp_views.iter().map(|&v| -directions[v as usize].cast::<f32>()).collect();
        let crops = cylinder_crop(&input.points, &input.index, &grasp_points, &approaches, &config.cylinder_crop())?;
        let operation = self.gpg.operation(&crops, formulation, &device)?;
        clock.lap()?;
        Ok(GraNetOutput {
            objectness,
            value_logits,
            view_scores,
            operation,
            gfe_rows,
            object_mask,
            object_rows,
            grasp_rows,
            grasp_gfe_index,
            grasp_object_index: grasp_index,
            grasp_views,
            timings: clock.timings,
        })
    }

    /// The device the weights are on (the CPU for a network without weights).
    pub(crate) fn device(&self) -> Device {
        self.devices().into_iter().next().unwrap_or_else(super::tensor::cpu_device)
    }
}

fn rows_tensor(rows: &[u32], device: &Device) -> Tensor<1, Int> {
    let values: Vec<i64> = rows.iter().map(|&r| i64::from(r)).collect();
    Tensor::from_data(TensorData::new(values, [rows.len()]), device)
}

fn neighbours(points: &[Point3<f32>], k: usize, device: &Device) -> Result<Neighbours, GranetError> {
    Neighbours::from_knn(&knn_graph(points, k)?, device)
}

/// The predicted value of each node: its expected DoV class, sum_c c p_c (smooth, so fewer
/// ties than the argmax class).
pub(crate) fn expected_class(logits: Tensor<2>) -> Result<Vec<f32>, GranetError> {
    let [_, classes] = logits.dims();
    let p = to_vec(softmax(logits, 1))?;
    Ok(p.chunks_exact(classes).map(|row| row.iter().enumerate().map(|(c, &p)| c as f32 * p).sum()).collect())
}
