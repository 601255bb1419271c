//! `Gpg`: GraNet's grasp pose generation (docs/granet.md, 'Grasp pose generation', as
//! graspnet-baseline): two residual EdgeConvs and an MLP over the grasp points' kNN graph,
//! the approach head's 300 view scores, and the operation head over cylinder crops of the raw
//! input xyz (one crop per gripper depth, a shared MLP and a max over the samples) with 12
//! scores, 12 angle logits and 12 widths per (grasp point, depth). The crops themselves are
//! graph work outside the module (`cylinder_crop`): they depend on the chosen approach, not
//! on weights.
//!
//! # Shapes
//!
//! - `features`: `[n, features]`, `neighbours`: `[n, k]` -> `[n, features]`
//! - `view_scores`: `[n, features]` -> `[n, views]`
//! - `operation`: the `Crops` of n grasp points (depths x samples slots each) -> `Operation`
//!   with scores, angle logits and widths, each `[n, depths, angles]`

use burn::prelude::*;

use super::edge_conv::{ResidualEdgeConv, ResidualEdgeConvConfig};
use super::mlp::{Formulation, Mlp, MlpConfig};
use crate::granet::GraNetConfig;
use crate::granet::crop::Crops;
use crate::granet::error::GranetError;
use crate::granet::tensor::{Neighbours, SlotPooling, matrix};

/// Grasp points whose crops the crop MLP takes as one chunk (`Mlp::forward_pooled`): about 1500
/// distinct rows, 0.75 MiB at the CPU model's 128 features (8 to 64 measured alike; all 256 at
/// once took 30 % more CPU time, most of it page faults).
const GRASPS_PER_CHUNK: usize = 16;

/// The sizes of a [`Gpg`].
#[derive(Config, Debug)]
pub struct GpgConfig {
    /// Each residual EdgeConv before the MLP.
    pub conv: ResidualEdgeConvConfig,
    /// Residual EdgeConvs before the MLP (docs/granet.md: 2).
    #[config(default = 2)]
    pub convs: usize,
    /// features -> .. -> features.
    pub mlp: MlpConfig,
    /// features -> .. -> views.
    pub approach: MlpConfig,
    /// 3 -> .. -> crop feature.
    pub crop: MlpConfig,
    /// crop feature -> .. -> 3 x angles.
    pub operation: MlpConfig,
    /// In-plane angles per depth.
    pub angles: usize,
    /// Gripper depths: crops per grasp point.
    pub depths: usize,
    /// Slots per crop.
    pub samples: usize,
}

/// Grasp pose generation: grasp-point features, the approach head and the operation head
/// (see the module doc).
#[derive(Module, Debug)]
pub struct Gpg {
    convs: Vec<ResidualEdgeConv>,
    mlp: Mlp,
    approach: Mlp,
    crop: Mlp,
    operation: Mlp,
    angles: usize,
    depths: usize,
    samples: usize,
}

/// The operation head's outputs, each `[n, depths, angles]`.
#[derive(Debug, Clone)]
pub struct Operation {
    /// Predicted grasp score per angle.
    pub scores: Tensor<3>,
    /// Unnormalised log-probabilities of the in-plane angles.
    pub angle_logits: Tensor<3>,
    /// Metres (the loss compares them to labels divided by the largest width).
    pub widths: Tensor<3>,
}

impl GpgConfig {
    /// GraNet's GPG at the sizes of `c`.
    pub fn granet(c: &GraNetConfig) -> Self {
        Self::new(
            ResidualEdgeConvConfig::granet(c),
            MlpConfig::gpg(c),
            MlpConfig::approach(c),
            MlpConfig::crop(c),
            MlpConfig::operation(c),
            c.angles,
            c.crop.depths.len(),
            c.crop.samples,
        )
    }

    /// A freshly initialised GPG on `device`, or an error for a zero count or widths that do
    /// not chain.
    pub fn init(&self, device: &Device) -> Result<Gpg, GranetError> {
        let invalid = |reason: String| GranetError::Invalid { what: "gpg config", reason };
        if self.angles == 0 || self.depths == 0 || self.samples == 0 {
            return Err(invalid(format!(
                "{} angles, {} depths, {} samples: all must be positive",
                self.angles, self.depths, self.samples
            )));
        }
        let convs = (0..self.convs).map(|_| self.conv.init(device)).collect::<Result<Vec<_>, _>>()?;
        let (mlp, approach) = (self.mlp.init(device)?, self.approach.init(device)?);
        let (crop, operation) = (self.crop.init(device)?, self.operation.init(device)?);
        let width = self.conv.width;
        if mlp.d_input() != width || mlp.d_output() != width || approach.d_input() != width {
            return Err(invalid(format!(
                "the MLP {:?} and the approach head {:?} must take (and the MLP keep) {width} features",
                self.mlp.widths, self.approach.widths
            )));
        }
        if crop.d_input() != 3 || operation.d_input() != crop.d_output() || operation.d_output() != 3 * self.angles {
            return Err(invalid(format!(
                "crop {:?} must take xyz and feed operation {:?}, which must give 3 x {} outputs",
                self.crop.widths, self.operation.widths, self.angles
            )));
        }
        Ok(Gpg {
            convs,
            mlp,
            approach,
            crop,
            operation,
            angles: self.angles,
            depths: self.depths,
            samples: self.samples,
        })
    }
}

impl Gpg {
    /// Approach views scored per grasp point.
    pub fn views(&self) -> usize {
        self.approach.d_output()
    }

    /// Grasp-point features: the residual EdgeConvs, then the MLP.
    pub fn features(
        &self,
        g: Tensor<2>,
        neighbours: &Neighbours,
        formulation: Formulation,
    ) -> Result<Tensor<2>, GranetError> {
        let g = self.convs.iter().try_fold(g, |g, conv| conv.forward(g, neighbours, formulation))?;
        self.mlp.forward(g, formulation)
    }

    /// The approach head: one score per view and grasp point.
    pub fn view_scores(&self, features: Tensor<2>, formulation: Formulation) -> Result<Tensor<2>, GranetError> {
        self.approach.forward(features, formulation)
    }

    /// The operation head on the crops of `crops.grasps` grasp points.
    pub fn operation(
        &self,
        crops: &Crops,
        formulation: Formulation,
        device: &Device,
    ) -> Result<Operation, GranetError> {
        let (g, d, s, a) = (crops.grasps, self.depths, self.samples, self.angles);
        let slots = g * d * s;
        if g == 0
            || (crops.depths, crops.samples) != (d, s)
            || crops.points.len() != slots * 3
            || crops.indices.len() != slots
        {
            return Err(GranetError::Shape { what: "gpg crops", rows: slots, width: 3, got: crops.points.len() / 3 });
        }
        let pooled = match formulation {
            Formulation::Fast => {
                let (chunks, pooling) = crop_chunks(crops, device)?;
                self.crop.forward_pooled(chunks, &pooling)?
            }
            Formulation::Reference => {
                let c = self.crop.d_output();
                let slots = matrix(&crops.points, slots, 3, device)?;
                self.crop.forward(slots, formulation)?.reshape([g * d, s, c]).max_dim(1).reshape([g * d, c])
            }
        };
        let out = self.operation.forward(pooled, formulation)?.reshape([g, d, 3 * a]);
        Ok(Operation {
            scores: out.clone().narrow(2, 0, a),
            angle_logits: out.clone().narrow(2, a, a),
            widths: out.narrow(2, 2 * a, a),
        })
    }
}

/// The crop MLP's input in `Formulation::Fast` (`Mlp::forward_pooled`): per chunk of
/// `GRASPS_PER_CHUNK` grasp points, their crops' distinct points (`[rows, 3]`) and the
/// `SlotPooling` of their slots.
pub fn crop_chunks(crops: &Crops, device: &Device) -> Result<(Vec<Tensor<2>>, Vec<SlotPooling>), GranetError> {
    let all_slots = crops.indices.len() as f32;
    let (mut chunks, mut pooling) = (Vec::new(), Vec::new());
    for start in (0..crops.grasps).step_by(GRASPS_PER_CHUNK) {
        let grasps = start..(start + GRASPS_PER_CHUNK).min(crops.grasps);
        let groups = grasps.len() * crops.depths;
        let rows = crops.distinct_rows(grasps);
        let n = rows.points.len() / 3;
        pooling.push(SlotPooling::new(&rows.slot_rows, groups, n, all_slots, device)?);
        chunks.push(matrix(&rows.points, n, 3, device)?);
    }
    Ok((chunks, pooling))
}
