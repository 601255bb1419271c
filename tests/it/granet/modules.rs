//! GraNet's burn modules: output shapes at the CPU config, EdgeConv's projection form against
//! a per-edge reference, determinism under a seed, permutation equivariance, gradients
//! reaching every parameter, and the fast formulation (`Formulation::Fast`: the scene norm, the
//! pooled crop MLP) against the straightforward one.

use std::sync::Mutex;

use binpick::geometry::knn::KnnIndex;
use binpick::granet::modules::dropout;
use binpick::granet::modules::gpg::crop_chunks;
use binpick::granet::modules::mlp::{scene_norm, scene_norm_reference};
use binpick::granet::modules::{
    EdgeConv, EdgeConvConfig, Formulation, GfeConfig, GpgConfig, MlpConfig, Norm, ResidualEdgeConvConfig,
};
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{Neighbours, cpu_device, matrix, to_vec};
use binpick::granet::{Adjacency, Crops, GraNetConfig, Normalisation, cylinder_crop, hop_features};
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::nn::BatchNormConfig;
use burn::prelude::*;
use burn::tensor::Gradients;
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::support::max_abs_diff;

/// burn's flex RNG (parameter init, dropout) is one global: tests that seed it and draw from
/// it must not interleave.
static RNG: Mutex<()> = Mutex::new(());

fn lock() -> std::sync::MutexGuard<'static, ()> {
    RNG.lock().unwrap_or_else(|e| e.into_inner())
}

fn random_rows(rng: &mut ChaCha8Rng, rows: usize, width: usize) -> Vec<f32> {
    (0..rows * width).map(|_| rng.random_range(-1.0f32..1.0)).collect()
}

fn random_knn(rng: &mut ChaCha8Rng, nodes: usize, k: usize) -> Vec<u32> {
    (0..nodes * k).map(|_| rng.random_range(0..nodes as u32)).collect()
}

#[test]
fn every_module_has_the_configured_shapes_at_the_cpu_config() {
    let _g = lock();
    let c = GraNetConfig::cpu().unwrap();
    let device = cpu_device();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = 64;
    let w = &c.widths;
    let cases = [
        (MlpConfig::hop(&c), 3, w.hop),
        (MlpConfig::position(&c), 3, w.hop),
        (MlpConfig::objectness(&c), w.features, 2),
        (MlpConfig::value(&c), w.features, c.value_classes),
        (MlpConfig::gpg(&c), w.features, w.features),
        (MlpConfig::approach(&c), w.features, c.views),
        (MlpConfig::crop(&c), 3, *w.crop.last().unwrap()),
        (MlpConfig::operation(&c), *w.crop.last().unwrap(), 3 * c.angles),
    ];
    for (config, d_in, d_out) in cases {
        let mlp = config.init(&device).unwrap();
        assert_eq!((mlp.d_input(), mlp.d_output()), (d_in, d_out), "{config:?}");
        let x = matrix(&random_rows(&mut rng, n, d_in), n, d_in, &device).unwrap();
        assert_eq!(mlp.forward(x, Formulation::Fast).unwrap().dims(), [n, d_out], "{config:?}");
    }

    let knn = Neighbours::new(&random_knn(&mut rng, n, c.k), c.k, &device).unwrap();
    let gfe = EdgeConvConfig::gfe(&c).init(&device).unwrap();
    assert_eq!((gfe.d_input(), gfe.d_output()), (3 * w.hop, w.features));
    let h = matrix(&random_rows(&mut rng, n, 3 * w.hop), n, 3 * w.hop, &device).unwrap();
    let g = gfe.forward(h, &knn, Formulation::Fast).unwrap();
    assert_eq!(g.dims(), [n, w.features]);
    let res = ResidualEdgeConvConfig::granet(&c).init(&device).unwrap();
    assert_eq!(res.forward(g, &knn, Formulation::Fast).unwrap().dims(), [n, w.features]);
}

#[test]
fn bad_shapes_are_errors_not_panics() {
    let _g = lock();
    let device = cpu_device();
    let conv = EdgeConvConfig::new(4, 8).init(&device).unwrap();
    let knn = Neighbours::new(&[1, 0, 2, 1, 0, 2], 2, &device).unwrap();
    // Wrong width, and a row count that is not the graph's.
    assert!(conv.forward(Tensor::zeros([3, 5], &device), &knn, Formulation::Fast).is_err());
    assert!(conv.forward(Tensor::zeros([4, 4], &device), &knn, Formulation::Fast).is_err());
    assert!(conv.forward(Tensor::zeros([3, 4], &device), &knn, Formulation::Fast).is_ok());
    let mlp = MlpConfig::new(vec![4, 8]).init(&device).unwrap();
    assert!(mlp.forward(Tensor::zeros([3, 5], &device), Formulation::Fast).is_err());
    assert!(mlp.forward(Tensor::zeros([0, 4], &device), Formulation::Fast).is_err());
    assert!(MlpConfig::new(vec![4]).init(&device).is_err());
    assert!(MlpConfig::new(vec![4, 0, 2]).init(&device).is_err());
    assert!(MlpConfig::new(vec![4, 2]).with_dropout(1.0).init(&device).is_err());
    assert!(EdgeConvConfig::new(0, 8).init(&device).is_err());
}

/// h_i' = max_j ( W_r (h_j - h_i) + W_c h_i + b ), one matmul per edge, in plain loops.
fn per_edge_reference(conv: &EdgeConv, h: &[f32], knn: &[u32], n: usize, k: usize) -> Vec<f32> {
    let (ci, co) = (conv.d_input(), conv.d_output());
    let wr = to_vec(conv.theta().weight.val()).unwrap(); // [ci, co]
    let wc = to_vec(conv.phi().weight.val()).unwrap();
    let b = conv.phi().bias.as_ref().map_or(vec![0.0; co], |b| to_vec(b.val()).unwrap());
    let mut out = vec![f32::NEG_INFINITY; n * co];
    for i in 0..n {
        for &j in &knn[i * k..(i + 1) * k] {
            let j = j as usize;
            for o in 0..co {
                let mut e = b[o];
                for c in 0..ci {
                    e += wr[c * co + o] * (h[j * ci + c] - h[i * ci + c]) + wc[c * co + o] * h[i * ci + c];
                }
                out[i * co + o] = out[i * co + o].max(e);
            }
        }
    }
    out
}

#[test]
fn projection_form_equals_the_per_edge_reference() {
    let _g = lock();
    let device = cpu_device();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let (n, k, ci, co) = (50, 7, 6, 9);
    device.seed(3);
    let conv = EdgeConvConfig::new(ci, co).with_norm(false).init(&device).unwrap();
    let h = random_rows(&mut rng, n, ci);
    let idx = random_knn(&mut rng, n, k);
    let knn = Neighbours::new(&idx, k, &device).unwrap();
    let reference = per_edge_reference(&conv, &h, &idx, n, k);
    let ht = matrix(&h, n, ci, &device).unwrap();
    let aggregated = to_vec(conv.aggregate(ht.clone(), &knn, Formulation::Fast).unwrap()).unwrap();
    assert!(max_abs_diff(&aggregated, &reference) < 1e-4, "{}", max_abs_diff(&aggregated, &reference));
    // Without norm the layer is ReLU of the aggregate.
    let forward = to_vec(conv.forward(ht, &knn, Formulation::Fast).unwrap()).unwrap();
    let relu: Vec<f32> = reference.iter().map(|v| v.max(0.0)).collect();
    assert!(max_abs_diff(&forward, &relu) < 1e-4);
    assert!(relu.iter().any(|&v| v > 0.0) && relu.contains(&0.0), "the test should exercise both ReLU sides");
}

/// On the autodiff device dropout and batch statistics are live, so the seed fixes the
/// thread's dropout masks too (`modules::dropout`).
fn seeded_output(seed: u64, training: bool) -> Vec<f32> {
    let device = if training { cpu_device().autodiff() } else { cpu_device() };
    device.seed(seed);
    dropout::seed_thread(seed);
    let conv = ResidualEdgeConvConfig::new(16).init(&device).unwrap();
    let mlp = MlpConfig::new(vec![16, 32, 8]).with_dropout(0.2).init(&device).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let knn = Neighbours::new(&random_knn(&mut rng, 40, 5), 5, &device).unwrap();
    let h = matrix(&random_rows(&mut rng, 40, 16), 40, 16, &device).unwrap();
    to_vec(mlp.forward(conv.forward(h, &knn, Formulation::Fast).unwrap(), Formulation::Fast).unwrap()).unwrap()
}

#[test]
fn a_fixed_seed_gives_identical_outputs() {
    let _g = lock();
    for training in [false, true] {
        let a = seeded_output(11, training);
        assert_eq!(a, seeded_output(11, training), "training {training}");
        assert_ne!(a, seeded_output(12, training), "the seed must reach the parameters");
    }
}

#[test]
fn permuting_nodes_permutes_edge_conv_rows() {
    let _g = lock();
    let device = cpu_device();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (n, k, ci, co) = (60, 8, 5, 12);
    device.seed(6);
    let conv = EdgeConvConfig::new(ci, co).init(&device).unwrap();
    let h = random_rows(&mut rng, n, ci);
    let idx = random_knn(&mut rng, n, k);
    // New node a is old node perm[a]; its neighbours are the old ones' new indices.
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.random_range(0..=i));
    }
    let mut inverse = vec![0u32; n];
    for (a, &old) in perm.iter().enumerate() {
        inverse[old] = a as u32;
    }
    let h2: Vec<f32> = perm.iter().flat_map(|&old| h[old * ci..(old + 1) * ci].to_vec()).collect();
    let idx2: Vec<u32> =
        perm.iter().flat_map(|&old| idx[old * k..(old + 1) * k].iter().map(|&j| inverse[j as usize])).collect();

    let run = |h: &[f32], idx: &[u32]| {
        let knn = Neighbours::new(idx, k, &device).unwrap();
        to_vec(conv.forward(matrix(h, n, ci, &device).unwrap(), &knn, Formulation::Fast).unwrap()).unwrap()
    };
    let out = run(&h, &idx);
    let out2 = run(&h2, &idx2);
    let expected: Vec<f32> = perm.iter().flat_map(|&old| out[old * co..(old + 1) * co].to_vec()).collect();
    assert!(max_abs_diff(&out2, &expected) < 1e-5);
    assert_ne!(out2, out, "a permutation that changes nothing proves nothing");
}

/// Sum of |grad| for every trained float parameter, in visiting order (the tests ask for more
/// than 1e-2: a parameter the loss cannot see, such as a bias before batch norm, still gets
/// float noise of ~1e-5).
struct GradSums<'a> {
    grads: &'a Gradients,
    sums: Vec<Option<f32>>,
}

impl ModuleVisitor for GradSums<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        // Batch norm's running statistics are visited too, but are state, not trained.
        if !param.val().is_require_grad() {
            return;
        }
        let sum = param.val().grad(self.grads).map(|g| to_vec(g).unwrap().iter().map(|v| v.abs()).sum());
        self.sums.push(sum);
    }
}

#[test]
fn gradients_reach_every_edge_conv_parameter() {
    let _g = lock();
    let device = cpu_device().autodiff();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (n, k, c) = (48, 6, 10);
    device.seed(8);
    for residual in [false, true] {
        let knn = Neighbours::new(&random_knn(&mut rng, n, k), k, &device).unwrap();
        let h = matrix(&random_rows(&mut rng, n, c), n, c, &device).unwrap();
        let (loss, sums) = if residual {
            let m = ResidualEdgeConvConfig::new(c).init(&device).unwrap();
            let loss = m.forward(h, &knn, Formulation::Fast).unwrap().sum();
            let grads = loss.backward();
            let mut v = GradSums { grads: &grads, sums: vec![] };
            m.visit(&mut v);
            (loss, v.sums)
        } else {
            let m = EdgeConvConfig::new(c, 2 * c).init(&device).unwrap();
            let loss = m.forward(h, &knn, Formulation::Fast).unwrap().sum();
            let grads = loss.backward();
            let mut v = GradSums { grads: &grads, sums: vec![] };
            m.visit(&mut v);
            (loss, v.sums)
        };
        assert!(to_vec(loss).unwrap()[0].is_finite());
        // theta and phi weights (no bias before the norm), batch norm gamma and beta.
        assert_eq!(sums.len(), 4, "residual {residual}: {sums:?}");
        for (i, s) in sums.iter().enumerate() {
            assert!(s.is_some_and(|s| s > 1e-2), "residual {residual}: parameter {i} has gradient {s:?}: {sums:?}");
        }
    }
}

/// Points, their SIGN hops at the config's k and hops, as tensors.
fn gfe_input(rng: &mut ChaCha8Rng, n: usize, c: &GraNetConfig, device: &Device) -> (Tensor<2>, Vec<Tensor<2>>) {
    let points: Vec<Point3<f32>> = (0..n).map(|_| Point3::new(rng.random(), rng.random(), rng.random())).collect();
    let x: Vec<f32> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let a = Adjacency::knn(&points, c.k, Normalisation::Symmetric).unwrap();
    let hops = hop_features(&a, &x, 3, c.hops).unwrap();
    let hops = hops.iter().map(|h| matrix(h, n, 3, device).unwrap()).collect();
    (matrix(&x, n, 3, device).unwrap(), hops)
}

#[test]
fn gfe_gives_local_global_and_position_features() {
    let _g = lock();
    let c = GraNetConfig::cpu().unwrap();
    let device = cpu_device();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n = 80;
    let gfe = GfeConfig::granet(&c).init(&device).unwrap();
    let (x, hops) = gfe_input(&mut rng, n, &c, &device);
    assert!(gfe.forward(x.clone(), &hops[1..], Formulation::Fast).is_err(), "one hop short");
    let h = gfe.forward(x, &hops, Formulation::Fast).unwrap();
    let hop = c.widths.hop;
    assert_eq!(h.dims(), [n, 3 * hop]);
    assert_eq!(GfeConfig::granet(&GraNetConfig::paper()).init(&device).unwrap().d_output(), 192);
    // h_global is one vector repeated on every node; H_local is not.
    let h = to_vec(h).unwrap();
    let column = |col: usize| (0..n).map(|i| h[i * 3 * hop + col]).collect::<Vec<_>>();
    for col in hop..2 * hop {
        let v = column(col);
        assert!(v.iter().all(|&x| x == v[0]), "global column {col} varies");
    }
    assert!((0..hop).any(|col| column(col).iter().any(|&x| x != column(col)[0])));
}

#[test]
fn gradients_reach_every_gfe_parameter() {
    let _g = lock();
    let c = GraNetConfig::cpu().unwrap();
    let device = cpu_device().autodiff();
    device.seed(10);
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    // No dropout: a dropped unit's gradient may be zero by chance.
    let config = GfeConfig::granet(&c);
    let config = GfeConfig { hop_mlp: config.hop_mlp.clone().with_dropout(0.0), ..config };
    let gfe = config.init(&device).unwrap();
    let (x, hops) = gfe_input(&mut rng, 64, &c, &device);
    let grads = gfe.forward(x, &hops, Formulation::Fast).unwrap().sum().backward();
    let mut v = GradSums { grads: &grads, sums: vec![] };
    gfe.visit(&mut v);
    // phi_p: 2 weights + 2 x (gamma, beta) per hop; psi, theta_f: weight + bias; theta_g: weight;
    // sigma: 3 weights + 3 x (gamma, beta).
    assert_eq!(v.sums.len(), c.hops * 6 + 5 + 9, "{:?}", v.sums);
    for (i, s) in v.sums.iter().enumerate() {
        assert!(s.is_some_and(|s| s > 1e-2), "parameter {i} has gradient {s:?}: {:?}", v.sums);
    }
}

#[test]
fn layer_norm_mlp_treats_rows_alone_and_batch_norm_does_not_in_training() {
    let _g = lock();
    let device = cpu_device().autodiff();
    device.seed(12);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let x = random_rows(&mut rng, 8, 4);
    let first_row = |norm: Norm| {
        let mlp = MlpConfig::new(vec![4, 16, 3]).with_norm(norm).init(&device).unwrap();
        let all = to_vec(mlp.forward(matrix(&x, 8, 4, &device).unwrap(), Formulation::Fast).unwrap()).unwrap();
        let alone = to_vec(mlp.forward(matrix(&x[..4], 1, 4, &device).unwrap(), Formulation::Fast).unwrap()).unwrap();
        max_abs_diff(&all[..3], &alone)
    };
    assert!(first_row(Norm::Layer) < 1e-5);
    assert!(first_row(Norm::None) < 1e-5);
    assert!(first_row(Norm::Batch) > 1e-3, "training batch norm uses the batch's statistics");
}

/// Replaces every vector parameter (the norms' gamma and beta, biases) by a draw from [-1, 1],
/// so that some channels have a negative scale.
struct RandomVectors(ChaCha8Rng);

impl ModuleMapper for RandomVectors {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        if D != 1 {
            return param;
        }
        let rng = &mut self.0;
        param.map(|t| {
            let shape = t.shape();
            let values: Vec<f32> = (0..shape.num_elements()).map(|_| rng.random_range(-1.0f32..1.0)).collect();
            let new = Tensor::from_data(TensorData::new(values, shape), &t.device());
            if t.is_require_grad() { new.require_grad() } else { new }
        })
    }
}

/// Crops of a synthetic pile at 40 of its points (more than one chunk of the fast path), along
/// random approaches; some crops partly filled.
fn pile_crops(config: &GraNetConfig) -> Crops {
    let (cloud, _) = synthetic_scene(config, 2000, 6, 21);
    let index = KnnIndex::new(&cloud).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let centres: Vec<_> = (0..40).map(|_| cloud[rng.random_range(0..cloud.len())]).collect();
    let approaches: Vec<_> =
        (0..40).map(|_| Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), -1.0)).collect();
    let crops = cylinder_crop(&cloud, &index, &centres, &approaches, &config.cylinder_crop()).unwrap();
    assert!(crops.counts.iter().any(|&c| c < 64) && crops.counts.contains(&64));
    crops
}

#[test]
fn scene_norm_matches_burns_batch_norm_train() {
    let device = cpu_device();
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    let (n, c) = (3000, 24);
    // Channels far from zero mean and of different spreads, as pre-activations are.
    let x: Vec<f32> = (0..n * c)
        .map(|i| (i % c) as f32 - 10.0 + (0.05 + 0.1 * (i % c) as f32) * rng.random_range(-1.0..1.0))
        .collect();
    let norm = BatchNormConfig::new(c).init(&device).map(&mut RandomVectors(ChaCha8Rng::seed_from_u64(21)));
    let x = matrix(&x, n, c, &device).unwrap();
    let fast = to_vec(scene_norm(&norm, x.clone())).unwrap();
    let reference = to_vec(scene_norm_reference(&norm, x)).unwrap();
    assert!(max_abs_diff(&fast, &reference) < 1e-4, "{}", max_abs_diff(&fast, &reference));
}

/// The operation head on crops (crop MLP, max over the samples, head) computed once per
/// distinct crop point with the max before the last norm, against the MLP over every slot
/// with burn's batch norm: the same outputs, and on the autodiff device the same gradients.
#[test]
fn the_pooled_crop_mlp_matches_the_mlp_over_every_slot() {
    let _g = lock();
    let config = GraNetConfig::cpu().unwrap();
    let crops = pile_crops(&config);
    let operation = |gpg: &binpick::granet::modules::Gpg, f: Formulation, device: &Device| {
        let out = gpg.operation(&crops, f, device).unwrap();
        out.scores + out.angle_logits.mul_scalar(0.5) + out.widths.mul_scalar(0.25)
    };
    // On the autodiff device, for the gradients (the two MLPs have no dropout).
    let device = cpu_device().autodiff();
    device.seed(23);
    let gpg = GpgConfig::granet(&config).init(&device).unwrap().map(&mut RandomVectors(ChaCha8Rng::seed_from_u64(24)));
    let fast = to_vec(operation(&gpg, Formulation::Fast, &device)).unwrap();
    let reference = to_vec(operation(&gpg, Formulation::Reference, &device)).unwrap();
    assert_eq!(fast.len(), 40 * 4 * config.angles);
    assert!(max_abs_diff(&fast, &reference) < 1e-4, "{}", max_abs_diff(&fast, &reference));
    let grads = |f: Formulation| {
        let grads = (operation(&gpg, f, &device).powi_scalar(2)).sum().backward();
        let mut v = GradSums { grads: &grads, sums: vec![] };
        gpg.visit(&mut v);
        v.sums.into_iter().map(|s| s.unwrap_or(0.0)).collect::<Vec<f32>>()
    };
    let (fast, reference) = (grads(Formulation::Fast), grads(Formulation::Reference));
    // The crop MLP's 3 weights, 3 gammas and 3 betas; the head's 3 weights, last bias, 2 gammas, 2 betas.
    assert_eq!(fast.iter().filter(|&&s| s > 0.0).count(), 17, "{fast:?}");
    for (a, b) in fast.iter().zip(&reference) {
        assert!((a - b).abs() <= 1e-3 * b.abs().max(1.0), "gradient sums {fast:?} vs {reference:?}");
    }
}

/// `forward_pooled` for every kind of last layer (a norm with a shortcut, none, layer norm, no
/// activation) against `forward` over every slot and the max.
#[test]
fn pooled_mlps_of_every_last_layer_match_the_max_after_forward() {
    let _g = lock();
    let config = GraNetConfig::cpu().unwrap();
    let crops = pile_crops(&config);
    let device = cpu_device();
    device.seed(25);
    let (chunks, pooling) = crop_chunks(&crops, &device).unwrap();
    assert!(chunks.len() > 1, "the test covers more than one chunk");
    let distinct: usize = chunks.iter().map(|c| c.dims()[0]).sum();
    assert!(distinct < crops.indices.len() / 2, "{distinct} distinct rows of {}", crops.indices.len());
    let groups = crops.grasps * crops.depths;
    let slots = matrix(&crops.points, crops.indices.len(), 3, &device).unwrap();
    for (norm, activate_last) in [(Norm::Batch, true), (Norm::None, true), (Norm::Layer, true), (Norm::Batch, false)] {
        let mlp = MlpConfig::new(vec![3, 16, 8])
            .with_norm(norm.clone())
            .with_activate_last(activate_last)
            .init(&device)
            .unwrap()
            .map(&mut RandomVectors(ChaCha8Rng::seed_from_u64(26)));
        let pooled = to_vec(mlp.forward_pooled(chunks.clone(), &pooling).unwrap()).unwrap();
        let all = mlp.forward(slots.clone(), Formulation::Reference).unwrap();
        let reference = to_vec(all.reshape([groups, crops.samples, 8]).max_dim(1)).unwrap();
        let what = format!("{norm:?}, activate_last {activate_last}");
        assert_eq!(pooled.len(), reference.len(), "{what}");
        assert!(max_abs_diff(&pooled, &reference) < 1e-4, "{what}: {}", max_abs_diff(&pooled, &reference));
    }
    assert!(MlpConfig::new(vec![3, 8]).init(&device).unwrap().forward_pooled(chunks[..1].to_vec(), &pooling).is_err());
}
