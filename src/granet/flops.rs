//! Floating-point operations of one GraNet forward pass per stage, counted from the sizes:
//! a multiply-add is 2 FLOPs (every Linear: 2 x rows x in x out), a max over gathered
//! neighbours or crop samples is 1 per element compared. Normalisation, activations and the
//! graph work between the stages (FPS, kNN, crops) are left out: they are memory-bound, and
//! the benchmark times them inside their stage.

use super::GraNetConfig;
use super::modules::MlpConfig;

/// (stage, FLOPs) for the stages of `network::STAGES`, plus "graph": the sparse products of
/// the SIGN hops (2 per stored entry, per coordinate, per hop; about 1.5 N k entries for the
/// union-symmetrised kNN graph, the figure used here).
pub fn stage_flops(c: &GraNetConfig) -> Vec<(&'static str, f64)> {
    let f = c.widths.features as f64;
    let k = c.k as f64;
    let (n, n1, n2, n3) = (c.points as f64, c.gfe_nodes as f64, c.object_nodes as f64, c.grasp_nodes as f64);
    let edge_conv = |rows: f64, d_in: f64, d_out: f64| 2.0 * 2.0 * rows * d_in * d_out + rows * k * d_out;
    let hop = c.widths.hop as f64;
    let p = c.hops as f64;
    let gfe = p * mlp(n, &MlpConfig::hop(c)) + mlp(n, &MlpConfig::position(c))
        // psi on both poolings, the gate and the gated features.
        + 2.0 * 2.0 * n * p * p + 2.0 * n * hop + 2.0 * n * hop * hop;
    let crop = MlpConfig::crop(c);
    let crop_width = *crop.widths.last().unwrap_or(&3) as f64;
    let slots = n3 * c.crop.depths.len() as f64;
    vec![
        ("graph", 2.0 * 1.5 * n * k * 3.0 * p),
        ("gfe", gfe),
        ("embed", edge_conv(n1, 3.0 * hop, f)),
        ("ops", mlp(n1, &MlpConfig::objectness(c))),
        ("vps", edge_conv(n2, f, f) + mlp(n2, &MlpConfig::value(c))),
        ("gpg", 2.0 * edge_conv(n3, f, f) + mlp(n3, &MlpConfig::gpg(c)) + mlp(n3, &MlpConfig::approach(c))),
        (
            "operation",
            mlp(slots * c.crop.samples as f64, &crop)
                + slots * c.crop.samples as f64 * crop_width
                + mlp(slots, &MlpConfig::operation(c)),
        ),
    ]
}

/// 2 x rows x sum of in x out over the MLP's layers.
fn mlp(rows: f64, config: &MlpConfig) -> f64 {
    2.0 * rows * config.widths.windows(2).map(|w| (w[0] * w[1]) as f64).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_model_counts_more_in_every_stage_and_mlps_count_2_per_multiply_add() {
        let (cpu, paper) = (stage_flops(&GraNetConfig::cpu().unwrap()), stage_flops(&GraNetConfig::paper()));
        assert_eq!(cpu.len(), super::super::network::STAGES.len() + 1);
        for ((name, a), (_, b)) in cpu.iter().zip(&paper) {
            assert!(b > a && *a > 0.0, "{name}: cpu {a}, paper {b}");
        }
        assert_eq!(mlp(10.0, &MlpConfig::new(vec![3, 4, 5])), 2.0 * 10.0 * (12.0 + 20.0));
    }
}
