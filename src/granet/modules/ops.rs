//! `Ops`: GraNet's object point selection head (docs/granet.md, 'Grasp point selection'): an
//! MLP that classifies every GFE node as background (class 0) or object (class 1). The FPS
//! among the predicted object points that follows it is graph work outside the module
//! (`masked_farthest_point_sample`).
//!
//! # Shapes
//!
//! - input: `[n, features]`
//! - output: `[n, 2]` logits (background, object)

use burn::prelude::*;

use super::mlp::{Formulation, Mlp, MlpConfig};
use crate::granet::GraNetConfig;
use crate::granet::error::GranetError;

/// The sizes of an [`Ops`].
#[derive(Config, Debug)]
pub struct OpsConfig {
    /// features -> hidden.. -> 2.
    pub mlp: MlpConfig,
}

/// The object point selection head: objectness logits per node.
#[derive(Module, Debug)]
pub struct Ops {
    mlp: Mlp,
}

impl OpsConfig {
    /// GraNet's OPS at the sizes of `c`.
    pub fn granet(c: &GraNetConfig) -> Self {
        Self::new(MlpConfig::objectness(c))
    }

    /// A freshly initialised head on `device`, or an error for an MLP that does not end in 2
    /// classes.
    pub fn init(&self, device: &Device) -> Result<Ops, GranetError> {
        let mlp = self.mlp.init(device)?;
        if mlp.d_output() != 2 {
            return Err(GranetError::Invalid {
                what: "ops config",
                reason: format!("{:?} must end in 2 classes", self.mlp.widths),
            });
        }
        Ok(Ops { mlp })
    }
}

impl Ops {
    /// Objectness logits: `[n, features]` -> `[n, 2]`.
    pub fn forward(&self, features: Tensor<2>, formulation: Formulation) -> Result<Tensor<2>, GranetError> {
        self.mlp.forward(features, formulation)
    }
}
