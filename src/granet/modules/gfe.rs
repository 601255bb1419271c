//! `Gfe`: GraNet's graph feature embedding (docs/granet.md, 'Graph feature embedding') up to
//! the concatenated node features H = [H_local, h_global, H_pos]; FPS and the EdgeConv after
//! it follow outside.
//!
//! - per-hop MLPs H_p = phi_p(A^p X) on the precomputed SIGN hops (no gradient through A^p X);
//! - hop attention S = softmax_p( psi(max_f H) + psi(avg_f H) ) with one Linear psi: P -> P
//!   shared by both poolings, H_local = sum_p S_p H_p;
//! - gated global attention pooling h_global = sum_n softmax_n(theta_g(H_local)) theta_f(H_local),
//!   repeated on every node;
//! - position encoding H_pos = sigma(X).
//!
//! The pooling runs over all rows: one scene per call.
//!
//! # Shapes
//!
//! - `x`: `[n, 3]`, `hops`: P tensors `[n, 3]` (A^1 X .. A^P X)
//! - output: `[n, 3 * hop]` (paper 192, CPU config 96)

use burn::nn::{Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::activation::softmax;

use super::mlp::{Formulation, Mlp, MlpConfig};
use crate::granet::GraNetConfig;
use crate::granet::error::GranetError;

/// The sizes of a [`Gfe`].
#[derive(Config, Debug)]
pub struct GfeConfig {
    /// The per-hop MLP phi_p (3 -> .. -> hop), one per hop.
    pub hop_mlp: MlpConfig,
    /// sigma (3 -> .. -> hop).
    pub position_mlp: MlpConfig,
    /// P, the SIGN hops.
    pub hops: usize,
}

/// The graph feature embedding: per-hop MLPs, hop attention, gated global pooling and the
/// position encoding (see the module doc).
#[derive(Module, Debug)]
pub struct Gfe {
    phi: Vec<Mlp>,
    psi: Linear,
    theta_gate: Linear,
    theta_feature: Linear,
    sigma: Mlp,
    hop: usize,
}

impl GfeConfig {
    /// GraNet's GFE at the sizes of `c`.
    pub fn granet(c: &GraNetConfig) -> Self {
        Self::new(MlpConfig::hop(c), MlpConfig::position(c), c.hops)
    }

    /// A freshly initialised GFE on `device`, or an error for no hops or MLPs that do not
    /// map 3 coordinates to one width.
    pub fn init(&self, device: &Device) -> Result<Gfe, GranetError> {
        let invalid = |reason: String| GranetError::Invalid { what: "gfe config", reason };
        if self.hops == 0 {
            return Err(invalid("needs at least one hop".into()));
        }
        let phi = (0..self.hops).map(|_| self.hop_mlp.init(device)).collect::<Result<Vec<_>, _>>()?;
        let sigma = self.position_mlp.init(device)?;
        let hop = phi[0].d_output();
        if phi[0].d_input() != 3 || sigma.d_input() != 3 || sigma.d_output() != hop {
            return Err(invalid(format!(
                "hop MLP {:?} and position MLP {:?} must both map 3 coordinates to the same width",
                self.hop_mlp.widths, self.position_mlp.widths
            )));
        }
        Ok(Gfe {
            phi,
            psi: LinearConfig::new(self.hops, self.hops).init(device),
            // A bias on the gate shifts every node's logit alike: the softmax cancels it.
            theta_gate: LinearConfig::new(hop, 1).with_bias(false).init(device),
            theta_feature: LinearConfig::new(hop, hop).init(device),
            sigma,
            hop,
        })
    }
}

impl Gfe {
    /// Width of H: H_local, h_global and H_pos side by side.
    pub fn d_output(&self) -> usize {
        3 * self.hop
    }

    /// P, the SIGN hops it takes.
    pub fn hops(&self) -> usize {
        self.phi.len()
    }

    /// H = [H_local, h_global, H_pos]: `[n, 3]` and P x `[n, 3]` -> `[n, 3 * hop]`.
    pub fn forward(
        &self,
        x: Tensor<2>,
        hops: &[Tensor<2>],
        formulation: Formulation,
    ) -> Result<Tensor<2>, GranetError> {
        let [n, width] = x.dims();
        if n == 0 {
            return Err(GranetError::Empty { what: "gfe points" });
        }
        if width != 3 {
            return Err(GranetError::Shape { what: "gfe points", rows: n, width: 3, got: n * width });
        }
        if hops.len() != self.phi.len() {
            return Err(GranetError::Invalid {
                what: "gfe hops",
                reason: format!("{} hop features for {} hops", hops.len(), self.phi.len()),
            });
        }
        if let Some(bad) = hops.iter().find(|h| h.dims() != [n, 3]) {
            let [r, c] = bad.dims();
            return Err(GranetError::Shape { what: "gfe hop features", rows: n, width: 3, got: r * c });
        }
        let p = hops.len();
        // A^p X is data, not a function of parameters: no gradient flows into it.
        let h: Vec<Tensor<3>> = self
            .phi
            .iter()
            .zip(hops)
            .map(|(phi, a)| phi.forward(a.clone().detach(), formulation).map(|h| h.unsqueeze_dim::<3>(1)))
            .collect::<Result<_, _>>()?;
        let h = Tensor::cat(h, 1); // [n, P, hop]
        let max = h.clone().max_dim(2).reshape([n, p]);
        let avg = h.clone().mean_dim(2).reshape([n, p]);
        let s = softmax(self.psi.forward(max) + self.psi.forward(avg), 1); // [n, P]
        let local = (h * s.unsqueeze_dim::<3>(2)).sum_dim(1).reshape([n, self.hop]);

        let gate = softmax(self.theta_gate.forward(local.clone()), 0); // [n, 1], over the nodes
        let global = (gate * self.theta_feature.forward(local.clone())).sum_dim(0); // [1, hop]
        let global = global.expand([n, self.hop]);

        let position = self.sigma.forward(x, formulation)?;
        Ok(Tensor::cat(vec![local, global, position], 1))
    }
}
