//! `EdgeConv` and `ResidualEdgeConv` (docs/granet.md): h_i' = max_j ( W_r (h_j - h_i) + W_c h_i + b )
//! over node i's kNN, computed in projection-before-gather form.
//!
//! The edge term is linear, so it splits into a neighbour part and a centre part:
//! max_j ( W_r h_j ) - W_r h_i + W_c h_i + b. Per node we compute P = W_r H and
//! Q = W_c H + b - P once (two N x C_in x C_out matmuls), gather P by the kNN table and take
//! the max over the k neighbours: the per-edge work is a gather and a max, not a matmul
//! (k times fewer flops than the per-edge form, and no N x k x C_in edge tensor). The max is a
//! running max over the k neighbour columns (`Neighbours::max_gather`), so no N x k x C_out
//! tensor either.
//!
//! Normalisation and ReLU follow the max. That keeps the projection form exact: ReLU is
//! monotone, so it commutes with the max; batch norm over the aggregated nodes replaces
//! DGCNN's batch norm over edges (which would need the edge tensor).
//!
//! # Shapes
//!
//! - `h`: `[n, d_input]`, `neighbours`: `[n, k]` (`Neighbours`)
//! - output: `[n, d_output]`; residual: `[n, width]` -> `[n, width]`

use burn::nn::{BatchNorm, BatchNormConfig, Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::activation::relu;

use super::mlp::{Formulation, batch_norm_of};
use crate::granet::GraNetConfig;
use crate::granet::error::GranetError;
use crate::granet::tensor::{Neighbours, max_pair};

/// The sizes of an [`EdgeConv`].
#[derive(Config, Debug)]
pub struct EdgeConvConfig {
    /// Features per input node.
    pub d_input: usize,
    /// Features per output node.
    pub d_output: usize,
    /// Batch norm over the nodes after the max (before the ReLU).
    #[config(default = true)]
    pub norm: bool,
}

/// One EdgeConv: `theta` is W_r (no bias: it cancels in h_j - h_i), `phi` is W_c and b
/// (b only without the norm).
#[derive(Module, Debug)]
pub struct EdgeConv {
    theta: Linear,
    phi: Linear,
    norm: Option<BatchNorm>,
    d_input: usize,
    d_output: usize,
}

impl EdgeConvConfig {
    /// GFE's EdgeConv after FPS: H (3 x hop wide) -> features, without batch norm (DGL's
    /// `EdgeConv` default). With a norm over one scene's nodes, h_global — the same on every
    /// node — would be cancelled twice: by h_j - h_i, and by the norm subtracting the mean
    /// of W_c h_global. Without it, W_c h_global shifts every node's pre-activation alike, and
    /// the ReLU makes that count.
    pub fn gfe(c: &GraNetConfig) -> Self {
        Self::new(3 * c.widths.hop, c.widths.features).with_norm(false)
    }

    /// A freshly initialised layer on `device`, or an error for a zero width.
    pub fn init(&self, device: &Device) -> Result<EdgeConv, GranetError> {
        if self.d_input == 0 || self.d_output == 0 {
            return Err(GranetError::Invalid {
                what: "edge conv widths",
                reason: format!("{} -> {}: both must be positive", self.d_input, self.d_output),
            });
        }
        Ok(EdgeConv {
            theta: LinearConfig::new(self.d_input, self.d_output).with_bias(false).init(device),
            // A bias before batch norm in training mode has zero gradient (the norm subtracts
            // the mean): only without the norm does b exist.
            phi: LinearConfig::new(self.d_input, self.d_output).with_bias(!self.norm).init(device),
            norm: self.norm.then(|| BatchNormConfig::new(self.d_output).init(device)),
            d_input: self.d_input,
            d_output: self.d_output,
        })
    }
}

impl EdgeConv {
    /// Features per input node.
    pub fn d_input(&self) -> usize {
        self.d_input
    }

    /// Features per output node.
    pub fn d_output(&self) -> usize {
        self.d_output
    }

    /// W_r: `[d_input, d_output]` weight, no bias.
    pub fn theta(&self) -> &Linear {
        &self.theta
    }

    /// W_c: `[d_input, d_output]` weight, and bias b when the layer has no norm.
    pub fn phi(&self) -> &Linear {
        &self.phi
    }

    /// The batch norm after the max, when the layer has one.
    pub fn norm(&self) -> Option<&BatchNorm> {
        self.norm.as_ref()
    }

    /// max_j ( W_r (h_j - h_i) + W_c h_i + b ), before norm and ReLU: `[n, d_input]` -> `[n, d_output]`.
    pub fn aggregate(
        &self,
        h: Tensor<2>,
        neighbours: &Neighbours,
        formulation: Formulation,
    ) -> Result<Tensor<2>, GranetError> {
        neighbours.check_features("edge conv input", &h, self.d_input)?;
        let p = self.theta.forward(h.clone());
        let centre = self.phi.forward(h) - p.clone();
        let pair = match formulation {
            Formulation::Fast => max_pair,
            Formulation::Reference => Tensor::max_pair,
        };
        Ok(neighbours.max_gather(p, pair) + centre)
    }

    /// The full layer: ReLU(norm(aggregate)).
    pub fn forward(
        &self,
        h: Tensor<2>,
        neighbours: &Neighbours,
        formulation: Formulation,
    ) -> Result<Tensor<2>, GranetError> {
        let x = self.aggregate(h, neighbours, formulation)?;
        let x = match &self.norm {
            Some(norm) => batch_norm_of(formulation)(norm, x),
            None => x,
        };
        Ok(relu(x))
    }
}

/// The sizes of a [`ResidualEdgeConv`].
#[derive(Config, Debug)]
pub struct ResidualEdgeConvConfig {
    /// Features per node, in and out.
    pub width: usize,
    /// Batch norm over the nodes after the max (before the ReLU).
    #[config(default = true)]
    pub norm: bool,
}

/// G' = G + EdgeConv(G) (the paper's G_res + G, docs/granet.md), width kept.
#[derive(Module, Debug)]
pub struct ResidualEdgeConv {
    conv: EdgeConv,
}

impl ResidualEdgeConvConfig {
    /// The residual EdgeConvs of VPS and GPG: features -> features.
    pub fn granet(c: &GraNetConfig) -> Self {
        Self::new(c.widths.features)
    }

    /// A freshly initialised layer on `device`, or an error for a zero width.
    pub fn init(&self, device: &Device) -> Result<ResidualEdgeConv, GranetError> {
        let conv = EdgeConvConfig::new(self.width, self.width).with_norm(self.norm).init(device)?;
        Ok(ResidualEdgeConv { conv })
    }
}

impl ResidualEdgeConv {
    /// Features per node, in and out.
    pub fn width(&self) -> usize {
        self.conv.d_input
    }

    /// The inner EdgeConv (G_res = conv(G)).
    pub fn conv(&self) -> &EdgeConv {
        &self.conv
    }

    /// G + EdgeConv(G): `[n, width]` -> `[n, width]`.
    pub fn forward(
        &self,
        g: Tensor<2>,
        neighbours: &Neighbours,
        formulation: Formulation,
    ) -> Result<Tensor<2>, GranetError> {
        Ok(self.conv.forward(g.clone(), neighbours, formulation)? + g)
    }
}
