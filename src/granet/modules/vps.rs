//! `Vps`: GraNet's value point selection head (docs/granet.md, 'Grasp point selection'): a
//! residual EdgeConv over the object nodes' kNN graph, then an MLP that classifies each
//! node's degree of value (DoV, M classes). The top-k by predicted value that follows it is
//! graph work outside the module (`top_k`).
//!
//! # Shapes
//!
//! - input: `[n, features]` object-node features, `neighbours`: `[n, k]`
//! - output: `[n, features]` refined features (the grasp points' features are rows of it)
//!   and `[n, value_classes]` logits

use burn::prelude::*;

use super::edge_conv::{ResidualEdgeConv, ResidualEdgeConvConfig};
use super::mlp::{Formulation, Mlp, MlpConfig};
use crate::granet::GraNetConfig;
use crate::granet::error::GranetError;
use crate::granet::tensor::Neighbours;

/// The sizes of a [`Vps`].
#[derive(Config, Debug)]
pub struct VpsConfig {
    /// The residual EdgeConv before the classifier.
    pub conv: ResidualEdgeConvConfig,
    /// features -> hidden.. -> value classes.
    pub classifier: MlpConfig,
}

/// The value point selection head: refined features and DoV logits per object node.
#[derive(Module, Debug)]
pub struct Vps {
    conv: ResidualEdgeConv,
    classifier: Mlp,
}

impl VpsConfig {
    /// GraNet's VPS at the sizes of `c`.
    pub fn granet(c: &GraNetConfig) -> Self {
        Self::new(ResidualEdgeConvConfig::granet(c), MlpConfig::value(c))
    }

    /// A freshly initialised head on `device`, or an error for a classifier that does not take
    /// the conv's features.
    pub fn init(&self, device: &Device) -> Result<Vps, GranetError> {
        let conv = self.conv.init(device)?;
        let classifier = self.classifier.init(device)?;
        if classifier.d_input() != conv.width() {
            return Err(GranetError::Invalid {
                what: "vps config",
                reason: format!(
                    "classifier {:?} must take the conv's {} features",
                    self.classifier.widths,
                    conv.width()
                ),
            });
        }
        Ok(Vps { conv, classifier })
    }
}

impl Vps {
    /// `(features, value logits)`: `[n, features]` -> `[n, features]`, `[n, value_classes]`.
    pub fn forward(
        &self,
        h: Tensor<2>,
        neighbours: &Neighbours,
        formulation: Formulation,
    ) -> Result<(Tensor<2>, Tensor<2>), GranetError> {
        let g = self.conv.forward(h, neighbours, formulation)?;
        let logits = self.classifier.forward(g.clone(), formulation)?;
        Ok((g, logits))
    }
}
