//! `Mlp`: the shared (per-node) multilayer perceptron every GraNet stage uses — Linear, then
//! batch or layer norm, ReLU and dropout between layers — with `MlpConfig` constructors for
//! each MLP of docs/granet.md, sized by `GraNetConfig`.
//!
//! # Shapes
//!
//! - input: `[n, widths[0]]` (n nodes, or n = nodes x samples flattened by the caller)
//! - output: `[n, widths[last]]`

use burn::nn::{BatchNorm, BatchNormConfig, Dropout, DropoutConfig, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::activation::relu;
use burn::tensor::module::batch_norm_train;

use crate::granet::GraNetConfig;
use crate::granet::error::GranetError;

/// Which normalisation follows each hidden Linear.
#[derive(Config, Debug, PartialEq)]
pub enum Norm {
    /// Over the rows (nodes) of the scene, as the paper's `BatchNorm1d` (see `scene_norm`).
    Batch,
    /// Over each row's features (independent of the other nodes).
    Layer,
    None,
}

#[derive(Config, Debug)]
pub struct MlpConfig {
    /// Layer widths, input first: `[c_in, hidden.., c_out]` (at least two).
    pub widths: Vec<usize>,
    #[config(default = "Norm::Batch")]
    pub norm: Norm,
    /// Dropout after every activation (docs/granet.md: 0.2 in the hop MLPs and the GPG MLP).
    #[config(default = 0.0)]
    pub dropout: f64,
    /// Norm + ReLU (+ dropout) after the last Linear too: feature MLPs want it, heads
    /// that emit logits or regressions do not.
    #[config(default = false)]
    pub activate_last: bool,
}

#[derive(Module, Debug)]
pub enum NormLayer {
    Batch(BatchNorm),
    Layer(LayerNorm),
}

#[derive(Module, Debug)]
pub struct MlpLayer {
    linear: Linear,
    norm: Option<NormLayer>,
    dropout: Option<Dropout>,
    activate: bool,
}

#[derive(Module, Debug)]
pub struct Mlp {
    layers: Vec<MlpLayer>,
    d_input: usize,
    d_output: usize,
}

impl MlpConfig {
    /// The per-hop MLP phi_p: 3 -> hop_hidden -> hop, dropout.
    pub fn hop(c: &GraNetConfig) -> Self {
        Self::new(vec![3, c.widths.hop_hidden, c.widths.hop]).with_dropout(c.dropout).with_activate_last(true)
    }

    /// The position encoding sigma: 3 -> position[0] -> position[1] -> hop.
    pub fn position(c: &GraNetConfig) -> Self {
        let w = &c.widths;
        Self::new(vec![3, w.position[0], w.position[1], w.hop]).with_activate_last(true)
    }

    /// OPS: features -> objectness.. -> 2 logits.
    pub fn objectness(c: &GraNetConfig) -> Self {
        Self::new(chain(c.widths.features, &c.widths.objectness, 2))
    }

    /// VPS: features -> value.. -> value_classes logits.
    pub fn value(c: &GraNetConfig) -> Self {
        Self::new(chain(c.widths.features, &c.widths.value, c.value_classes))
    }

    /// The GPG MLP: features -> gpg.. -> features, dropout.
    pub fn gpg(c: &GraNetConfig) -> Self {
        Self::new(chain(c.widths.features, &c.widths.gpg, c.widths.features))
            .with_dropout(c.dropout)
            .with_activate_last(true)
    }

    /// The approach head: features -> approach -> views -> views scores.
    pub fn approach(c: &GraNetConfig) -> Self {
        Self::new(vec![c.widths.features, c.widths.approach, c.views, c.views])
    }

    /// The crop MLP: 3 -> crop.. (max over the samples follows it).
    pub fn crop(c: &GraNetConfig) -> Self {
        Self::new(std::iter::once(3).chain(c.widths.crop.iter().copied()).collect()).with_activate_last(true)
    }

    /// The operation head: crop feature -> operation.. -> 3 x angles.
    pub fn operation(c: &GraNetConfig) -> Self {
        let input = c.widths.crop.last().copied().unwrap_or(3);
        Self::new(chain(input, &c.widths.operation, 3 * c.angles))
    }

    /// The MLP, or an error naming the bad width or dropout.
    pub fn init(&self, device: &Device) -> Result<Mlp, GranetError> {
        if self.widths.len() < 2 || self.widths.contains(&0) {
            return Err(GranetError::Invalid {
                what: "mlp widths",
                reason: format!("{:?}: needs an input and an output width, all positive", self.widths),
            });
        }
        if !(self.dropout.is_finite() && (0.0..1.0).contains(&self.dropout)) {
            return Err(GranetError::Invalid {
                what: "mlp dropout",
                reason: format!("{} is not in [0, 1)", self.dropout),
            });
        }
        let last = self.widths.len() - 2;
        let layers = self
            .widths
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let activate = i < last || self.activate_last;
                let norm = match (&self.norm, activate) {
                    (Norm::Batch, true) => Some(NormLayer::Batch(BatchNormConfig::new(w[1]).init(device))),
                    (Norm::Layer, true) => Some(NormLayer::Layer(LayerNormConfig::new(w[1]).init(device))),
                    _ => None,
                };
                let dropout = (activate && self.dropout > 0.0).then(|| DropoutConfig::new(self.dropout).init());
                // Batch norm cancels a bias before it (zero gradient): leave it out there.
                let bias = !matches!(norm, Some(NormLayer::Batch(_)));
                let linear = LinearConfig::new(w[0], w[1]).with_bias(bias).init(device);
                MlpLayer { linear, norm, dropout, activate }
            })
            .collect();
        Ok(Mlp { layers, d_input: self.widths[0], d_output: self.widths[self.widths.len() - 1] })
    }
}

/// Batch norm over the rows it is given — one scene's nodes — in training and at inference
/// alike, with the layer's gamma and beta.
///
/// burn's `BatchNorm` switches to its running statistics at inference. GraNet runs one scene
/// per forward pass, and the features differ enough between scenes that the running averages
/// normalise a scene unlike its own statistics do: with running statistics the shipped
/// model's objectness loss was 0.27-0.36, with each scene's 0.06-0.08 (8 training and 8
/// held-out samples alike). Every norm therefore uses the statistics of the scene in front of
/// it; training is unchanged (it always did), and the running statistics, still kept, go unused.
pub fn scene_norm<const D: usize>(norm: &BatchNorm, x: Tensor<D>) -> Tensor<D> {
    batch_norm_train(x, norm.gamma.val(), norm.beta.val(), norm.epsilon).output
}

fn chain(input: usize, hidden: &[usize], output: usize) -> Vec<usize> {
    std::iter::once(input).chain(hidden.iter().copied()).chain(std::iter::once(output)).collect()
}

impl Mlp {
    pub fn d_input(&self) -> usize {
        self.d_input
    }

    pub fn d_output(&self) -> usize {
        self.d_output
    }

    /// `[n, d_input]` -> `[n, d_output]`; an error for the wrong width or no rows.
    pub fn forward(&self, x: Tensor<2>) -> Result<Tensor<2>, GranetError> {
        let [rows, width] = x.dims();
        if rows == 0 {
            return Err(GranetError::Empty { what: "mlp input" });
        }
        if width != self.d_input {
            return Err(GranetError::Shape { what: "mlp input", rows, width: self.d_input, got: rows * width });
        }
        Ok(self.layers.iter().fold(x, |x, layer| layer.forward(x)))
    }
}

impl MlpLayer {
    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let x = self.linear.forward(x);
        if !self.activate {
            return x;
        }
        let x = match &self.norm {
            Some(NormLayer::Batch(n)) => scene_norm(n, x),
            Some(NormLayer::Layer(n)) => n.forward(x),
            None => x,
        };
        let x = relu(x);
        match &self.dropout {
            Some(d) => d.forward(x),
            None => x,
        }
    }
}
