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
use crate::granet::tensor::SlotPooling;

/// Which normalisation follows each hidden Linear.
#[derive(Config, Debug, PartialEq)]
pub enum Norm {
    /// Over the rows (nodes) of the scene, as the paper's `BatchNorm1d` (see `scene_norm`).
    Batch,
    /// Over each row's features (independent of the other nodes).
    Layer,
    /// No normalisation: Linear, ReLU.
    None,
}

/// The shape of an [`Mlp`]: its widths, norm, dropout and whether the last layer is activated.
#[derive(Config, Debug)]
pub struct MlpConfig {
    /// Layer widths, input first: `[c_in, hidden.., c_out]` (at least two).
    pub widths: Vec<usize>,
    /// The normalisation after each activated Linear.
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

/// The normalisation module of one layer ([`Norm`] with its weights).
#[derive(Module, Debug)]
pub enum NormLayer {
    /// Batch norm over the scene's rows.
    Batch(BatchNorm),
    /// Layer norm over each row's features.
    Layer(LayerNorm),
}

/// One Linear with its optional norm, ReLU and dropout.
#[derive(Module, Debug)]
pub struct MlpLayer {
    linear: Linear,
    norm: Option<NormLayer>,
    dropout: Option<Dropout>,
    activate: bool,
}

/// A shared per-row multilayer perceptron (see the module doc).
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

    /// The position encoding sigma: 3 -> `position[0]` -> `position[1]` -> hop.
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

/// How a forward pass computes its batch norms and maxima: two formulations of the same
/// function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Formulation {
    /// `scene_norm` (statistics along the first axis), the crop MLP once per distinct crop
    /// point with the max taken before its last beta and ReLU (`Mlp::forward_pooled`), and
    /// `tensor::max_pair`.
    #[default]
    Fast,
    /// `scene_norm_reference` (burn's `batch_norm_train`), the crop MLP over every crop slot
    /// with the max after it, and burn's `max_pair`: the straightforward form, which the tests
    /// and benchmarks compare the fast one with.
    Reference,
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
///
/// The statistics are reductions along the first axis (`mean_dim(0)`), which the CPU backend
/// runs as contiguous SIMD passes, and `x - mean` is done in place where `x` is not shared.
/// burn's `batch_norm_train` (`scene_norm_reference`) transposes its input to reduce along the
/// last axis: on 65536 x 128 values it took 3 x as long (`cargo bench --bench granet_modules`).
pub fn scene_norm(norm: &BatchNorm, x: Tensor<2>) -> Tensor<2> {
    let mean = x.clone().mean_dim(0);
    let centred = x - mean;
    let variance = centred.clone().square().mean_dim(0);
    centred * norm_scale(norm, variance) + norm.beta.val().unsqueeze_dim(0)
}

/// gamma / sqrt(variance + epsilon), `[1, c]`.
fn norm_scale(norm: &BatchNorm, variance: Tensor<2>) -> Tensor<2> {
    norm.gamma.val().unsqueeze_dim(0) / (variance + norm.epsilon).sqrt()
}

/// `scene_norm`'s statistics of rows held in chunks, each row counted by its weight in
/// `pooling` (its share of the slots, as if it were repeated that often; the weighted means
/// are `[1, rows]` matmuls): every chunk minus the mean, and the per-channel scale
/// gamma / sqrt(variance + epsilon), so that `centred * scale + beta` is the norm.
fn chunk_statistics(norm: &BatchNorm, xs: Vec<Tensor<2>>, pooling: &[SlotPooling]) -> (Vec<Tensor<2>>, Tensor<2>) {
    let weighted_sum = |xs: &[Tensor<2>], f: fn(Tensor<2>) -> Tensor<2>| {
        xs.iter().zip(pooling).map(|(x, p)| p.weights().clone().matmul(f(x.clone()))).reduce(|a, b| a + b)
    };
    let mean = weighted_sum(&xs, |x| x).unwrap_or_else(|| unreachable!("forward_pooled passes chunks"));
    let centred: Vec<Tensor<2>> = xs.into_iter().map(|x| x - mean.clone()).collect();
    let variance = weighted_sum(&centred, |c| c.square()).unwrap_or_else(|| unreachable!("as the mean"));
    (centred, norm_scale(norm, variance))
}

/// `scene_norm` as burn's `batch_norm_train` computes it: the reference formulation.
pub fn scene_norm_reference(norm: &BatchNorm, x: Tensor<2>) -> Tensor<2> {
    batch_norm_train(x, norm.gamma.val(), norm.beta.val(), norm.epsilon).output
}

/// The batch norm of `formulation`.
pub fn batch_norm_of(formulation: Formulation) -> fn(&BatchNorm, Tensor<2>) -> Tensor<2> {
    match formulation {
        Formulation::Fast => scene_norm,
        Formulation::Reference => scene_norm_reference,
    }
}

fn chain(input: usize, hidden: &[usize], output: usize) -> Vec<usize> {
    std::iter::once(input).chain(hidden.iter().copied()).chain(std::iter::once(output)).collect()
}

impl Mlp {
    /// Features per input row.
    pub fn d_input(&self) -> usize {
        self.d_input
    }

    /// Features per output row.
    pub fn d_output(&self) -> usize {
        self.d_output
    }

    /// `[n, d_input]` -> `[n, d_output]`; an error for the wrong width or no rows.
    pub fn forward(&self, x: Tensor<2>, formulation: Formulation) -> Result<Tensor<2>, GranetError> {
        self.check_input(&x)?;
        let norm = batch_norm_of(formulation);
        Ok(self.layers.iter().fold(x, |x, layer| layer.activation(layer.linear.forward(x), &norm)))
    }

    /// The MLP over the slots of crops, then the max over each group's slots. The rows come in
    /// chunks, each with its `SlotPooling` (`chunks[i]`: `[rows_i, d_input]`, one row per
    /// distinct slot content); the result is `[groups, d_output]`, the chunks' groups in order.
    /// The same numbers, up to rounding, as `forward` over all slots and a max over each
    /// group's slots, computed with less work:
    ///
    /// - each distinct row runs once, and counts in the batch statistics by the slots holding it;
    /// - in the last layer, adding the norm's beta and the ReLU are monotone, so they commute
    ///   with the max and run on the groups' rows only. A last layer with layer norm or dropout
    ///   takes the max after it;
    /// - chunks of a few thousand rows stay in the cache and come from the heap. The CPU
    ///   backend allocates each matmul's output twice (a zeroed buffer, then an aligned copy),
    ///   and buffers of several MiB come fresh from the OS each time: on the 24k distinct rows
    ///   of the CPU model's crops, the page faults and the copy took longer than the matmuls.
    pub fn forward_pooled(&self, chunks: Vec<Tensor<2>>, pooling: &[SlotPooling]) -> Result<Tensor<2>, GranetError> {
        if chunks.is_empty() || chunks.len() != pooling.len() {
            return Err(GranetError::Shape { what: "mlp chunks", rows: pooling.len(), width: 1, got: chunks.len() });
        }
        for (x, p) in chunks.iter().zip(pooling) {
            self.check_input(x)?;
            p.check_rows(x)?;
        }
        let (last, hidden) = self.layers.split_last().ok_or(GranetError::Empty { what: "mlp layers" })?;
        let linear = |layer: &MlpLayer, xs: Vec<Tensor<2>>| -> Vec<Tensor<2>> {
            xs.into_iter().map(|x| layer.linear.forward(x)).collect()
        };
        let h = hidden.iter().fold(chunks, |xs, layer| layer.activate_chunks(linear(layer, xs), pooling));
        let xs = linear(last, h);
        let pooled: Vec<Tensor<2>> = match (last.activate, &last.norm, &last.dropout) {
            (true, Some(NormLayer::Batch(n)), None) => {
                let (centred, scale) = chunk_statistics(n, xs, pooling);
                let beta = n.beta.val().unsqueeze_dim(0);
                (centred.into_iter().zip(pooling)).map(|(c, p)| relu(p.max(c * scale.clone()) + beta.clone())).collect()
            }
            (true, None, None) => xs.into_iter().zip(pooling).map(|(x, p)| relu(p.max(x))).collect(),
            _ => last.activate_chunks(xs, pooling).into_iter().zip(pooling).map(|(x, p)| p.max(x)).collect(),
        };
        Ok(Tensor::cat(pooled, 0))
    }

    fn check_input(&self, x: &Tensor<2>) -> Result<(), GranetError> {
        let [rows, width] = x.dims();
        if rows == 0 {
            return Err(GranetError::Empty { what: "mlp input" });
        }
        if width != self.d_input {
            return Err(GranetError::Shape { what: "mlp input", rows, width: self.d_input, got: rows * width });
        }
        Ok(())
    }
}

impl MlpLayer {
    /// Norm, ReLU and dropout after the Linear (none of them on a last layer without
    /// `activate_last`), with `batch_norm` for a batch norm.
    fn activation(&self, x: Tensor<2>, batch_norm: &dyn Fn(&BatchNorm, Tensor<2>) -> Tensor<2>) -> Tensor<2> {
        if !self.activate {
            return x;
        }
        let x = match &self.norm {
            Some(NormLayer::Batch(n)) => batch_norm(n, x),
            Some(NormLayer::Layer(n)) => n.forward(x),
            None => x,
        };
        self.relu_dropout(x)
    }

    /// `activation` of rows held in chunks, a batch norm's statistics from all of them
    /// (`chunk_statistics`).
    fn activate_chunks(&self, xs: Vec<Tensor<2>>, pooling: &[SlotPooling]) -> Vec<Tensor<2>> {
        match (&self.norm, self.activate) {
            (Some(NormLayer::Batch(n)), true) => {
                let (centred, scale) = chunk_statistics(n, xs, pooling);
                let beta = n.beta.val().unsqueeze_dim(0);
                centred.into_iter().map(|c| self.relu_dropout(c * scale.clone() + beta.clone())).collect()
            }
            _ => xs.into_iter().map(|x| self.activation(x, &scene_norm)).collect(),
        }
    }

    fn relu_dropout(&self, x: Tensor<2>) -> Tensor<2> {
        let x = relu(x);
        match &self.dropout {
            Some(d) => super::dropout::apply(d, x),
            None => x,
        }
    }
}
