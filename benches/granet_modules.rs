//! GraNet's burn modules on the flex CPU device: EdgeConv forward (projection-before-gather
//! form, batch norm + ReLU included) on the kNN graph of seeded random points, at the CPU
//! size (N = 4096, k = 16, 64 -> 128, also forward + backward) and the paper's GFE EdgeConv
//! (N = 7000, k = 32, 192 -> 256); GFE forward at the CPU and paper sizes; the operation head
//! (crop MLP, max over the samples, head) on crops of a scanned bin at the CPU size, in both
//! formulations, and its parts: the scene norm of the crop MLP's 65536 x 128 pre-activations
//! and the elementwise max.

mod common;

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use binpick::config::load_cell;
use binpick::geometry::knn::{KnnIndex, knn_graph};
use binpick::granet::modules::mlp::{scene_norm, scene_norm_reference};
use binpick::granet::modules::{EdgeConvConfig, Formulation, GfeConfig, GpgConfig};
use binpick::granet::tensor::{Neighbours, cpu_device, matrix, max_pair};
use binpick::granet::{
    Adjacency, GraNetConfig, Normalisation, cylinder_crop, farthest_point_sample, gather_points, hop_features,
};
use binpick::grasp::views::grasp_views;
use burn::nn::BatchNormConfig;
use burn::prelude::*;
use burn::tensor::activation::relu;

struct Case {
    h: Vec<f32>,
    knn: Vec<u32>,
}

fn case(n: usize, k: usize, width: usize) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let points: Vec<Point3<f32>> =
        (0..n).map(|_| Point3::new(rng.random::<f32>(), rng.random::<f32>(), rng.random::<f32>())).collect();
    let knn = knn_graph(&points, k).expect("knn").indices;
    let h = (0..n * width).map(|_| rng.random_range(-1.0f32..1.0)).collect();
    Case { h, knn }
}

fn edge_conv(c: &mut Criterion) {
    println!("{}", common::cpu_line());
    let mut group = c.benchmark_group("granet_modules");
    group.sample_size(10).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
    for (name, n, k, ci, co) in
        [("cpu_4096_k16_64_128", 4096, 16, 64, 128), ("paper_7000_k32_192_256", 7000, 32, 192, 256)]
    {
        let device = cpu_device();
        device.seed(2);
        let data = case(n, k, ci);
        let conv = EdgeConvConfig::new(ci, co).init(&device).unwrap();
        let knn = Neighbours::new(&data.knn, k, &device).unwrap();
        let h = matrix(&data.h, n, ci, &device).unwrap();
        group.bench_function(format!("edge_conv_fwd_{name}"), |b| {
            b.iter(|| {
                let out = conv.forward(h.clone(), &knn, Formulation::Fast).unwrap();
                device.sync().unwrap();
                out
            })
        });
        // Gather all k neighbours' rows, then max: the [n, k, co] tensor `max_gather` avoids.
        group.bench_function(format!("edge_conv_fwd_gather_then_max_{name}"), |b| {
            b.iter(|| {
                let p = conv.theta().forward(h.clone());
                let centre = conv.phi().forward(h.clone()) - p.clone();
                let max = knn.gather(p).max_dim(1).reshape([n, co]);
                let out = relu(conv_norm(&conv, max + centre));
                device.sync().unwrap();
                out
            })
        });
        if n == 4096 {
            // The per-edge form it replaces: an [n, k, ci] edge tensor and a matmul per edge.
            let idx = Tensor::<1, Int>::from_data(
                TensorData::new(data.knn.iter().map(|&i| i64::from(i)).collect(), [n * k]),
                &device,
            );
            let wr = conv.theta().weight.val().unsqueeze_dim::<3>(0);
            group.bench_function(format!("edge_conv_fwd_per_edge_{name}"), |b| {
                b.iter(|| {
                    let hj = h.clone().select(0, idx.clone()).reshape([n, k, ci]);
                    let hi = h.clone().reshape([n, 1, ci]);
                    let edges = (hj - hi).matmul(wr.clone()) + conv.phi().forward(h.clone()).reshape([n, 1, co]);
                    let out = relu(conv_norm(&conv, edges.max_dim(1).reshape([n, co])));
                    device.sync().unwrap();
                    out
                })
            });
            let ad = device.autodiff();
            let conv = EdgeConvConfig::new(ci, co).init(&ad).unwrap();
            let knn = Neighbours::new(&data.knn, k, &ad).unwrap();
            let h = matrix(&data.h, n, ci, &ad).unwrap();
            group.bench_function(format!("edge_conv_fwd_bwd_{name}"), |b| {
                b.iter(|| {
                    let grads = conv.forward(h.clone(), &knn, Formulation::Fast).unwrap().sum().backward();
                    ad.sync().unwrap();
                    grads
                })
            });
        }
    }
    group.finish();
}

/// GFE (hop MLPs, hop attention, global pooling, position encoding) on precomputed hops.
fn gfe(c: &mut Criterion) {
    let mut group = c.benchmark_group("granet_modules");
    group.sample_size(10).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
    let cpu = GraNetConfig::cpu().expect("config/granet.yaml");
    for (name, config) in [("cpu_4096", cpu), ("paper_12000", GraNetConfig::paper())] {
        let device = cpu_device();
        device.seed(3);
        let n = config.points;
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let points: Vec<Point3<f32>> =
            (0..n).map(|_| Point3::new(rng.random::<f32>(), rng.random::<f32>(), rng.random::<f32>())).collect();
        let x: Vec<f32> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        let a = Adjacency::knn(&points, config.k, Normalisation::Symmetric).expect("adjacency");
        let hops: Vec<Tensor<2>> = hop_features(&a, &x, 3, config.hops)
            .expect("hops")
            .iter()
            .map(|h| matrix(h, n, 3, &device).unwrap())
            .collect();
        let x = matrix(&x, n, 3, &device).unwrap();
        let module = GfeConfig::granet(&config).init(&device).unwrap();
        group.bench_function(format!("gfe_fwd_{name}"), |b| {
            b.iter(|| {
                let out = module.forward(x.clone(), &hops, Formulation::Fast).unwrap();
                device.sync().unwrap();
                out
            })
        });
    }
    group.finish();
}

/// The layer's batch norm, as `EdgeConv::forward` applies it after the max.
fn conv_norm(conv: &binpick::granet::modules::EdgeConv, x: Tensor<2>) -> Tensor<2> {
    match conv.norm() {
        Some(norm) => scene_norm(norm, x),
        None => x,
    }
}

/// The operation head on the crops of 256 grasp points of a scanned bin (4096 points, each
/// grasp point along a random view), fast and reference; then the scene norm of 65536 x 128
/// values both ways, and `max_pair` against burn's on 1024 x 128.
fn operation(c: &mut Criterion) {
    let mut group = c.benchmark_group("granet_operation");
    group.sample_size(10).measurement_time(Duration::from_secs(4)).warm_up_time(Duration::from_secs(1));
    let config = GraNetConfig::cpu().expect("config/granet.yaml");
    let points = common::scanned_bin_points(&load_cell(None).expect("embedded cell config"), config.points);
    let grasp = gather_points(&points, &farthest_point_sample(&points, config.grasp_nodes).unwrap()).unwrap();
    let views = grasp_views(config.views);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let approaches: Vec<_> = grasp.iter().map(|_| -views[rng.random_range(0..views.len())].cast::<f32>()).collect();
    let index = KnnIndex::new(&points).unwrap();
    let crops = cylinder_crop(&points, &index, &grasp, &approaches, &config.cylinder_crop()).unwrap();
    let device = cpu_device();
    device.seed(5);
    let gpg = GpgConfig::granet(&config).init(&device).unwrap();
    for (name, formulation) in
        [("operation_cpu", Formulation::Fast), ("operation_cpu_reference", Formulation::Reference)]
    {
        group.bench_function(name, |b| {
            b.iter(|| {
                let out = gpg.operation(&crops, formulation, &device).unwrap();
                device.sync().unwrap();
                out
            })
        });
    }
    let x = Tensor::<2>::random([65536, 128], burn::tensor::Distribution::Normal(0.5, 2.0), &device);
    let norm = BatchNormConfig::new(128).init(&device);
    group.bench_function("scene_norm_65536x128", |b| b.iter(|| run(&device, || scene_norm(&norm, x.clone() * 1.0))));
    group.bench_function("scene_norm_reference_65536x128", |b| {
        b.iter(|| run(&device, || scene_norm_reference(&norm, x.clone() * 1.0)))
    });
    let (a, b) = (x.clone().narrow(0, 0, 1024), x.narrow(0, 1024, 1024));
    group.bench_function("max_pair_1024x128", |bench| {
        bench.iter(|| run(&device, || max_pair(a.clone() + 0.0, b.clone() + 0.0)))
    });
    group.bench_function("burn_max_pair_1024x128", |bench| {
        bench.iter(|| run(&device, || (a.clone() + 0.0).max_pair(b.clone() + 0.0)))
    });
    group.finish();
}

/// `f`'s tensor, the device synchronised (the inputs are copied inside `f`, as a layer's
/// output is a fresh tensor, so that in-place paths are taken as in the network).
fn run(device: &Device, f: impl Fn() -> Tensor<2>) -> Tensor<2> {
    let out = f();
    device.sync().unwrap();
    out
}

criterion_group!(benches, edge_conv, gfe, operation);
criterion_main!(benches);
