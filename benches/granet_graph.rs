//! GraNet's graph stage on points of a scanned bin (a simulated scan of the first
//! paper-novel scene cropped to the bin, a seeded random 12000 of its points; the CPU size
//! takes 4096 of them): kNN + symmetric normalised adjacency + 4 SIGN hops, farthest point
//! sampling, and the cylinder crop around 512 grasp points.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use binpick::config::load_cell;
use binpick::geometry::knn::{KnnIndex, knn_graph};
use binpick::geometry::sampling::farthest_point_indices;
use binpick::granet::{
    Adjacency, CylinderCrop, GraNetConfig, Normalisation, cylinder_crop, farthest_point_sample, gather_points,
    hop_features, positions_matrix,
};
use binpick::grasp::views::grasp_views;

fn graph_stage(points: &[nalgebra::Point3<f32>], k: usize, hops: usize) -> Vec<Vec<f32>> {
    let a = Adjacency::knn(points, k, Normalisation::Symmetric).unwrap();
    hop_features(&a, &positions_matrix(points), 3, hops).unwrap()
}

fn granet_graph(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let points = common::scanned_bin_points(&cell, 12000);
    let (paper, cpu) = (GraNetConfig::paper(), GraNetConfig::cpu().expect("config/granet.yaml"));
    let small = &points[..cpu.points];

    let mut group = c.benchmark_group("granet_graph");
    group.bench_function("stage_paper_12000_k32_4hops", |b| b.iter(|| graph_stage(&points, paper.k, paper.hops)));
    group.bench_function("stage_cpu_4096_k16_4hops", |b| b.iter(|| graph_stage(small, cpu.k, cpu.hops)));
    let knn = knn_graph(&points, 32).unwrap();
    group.bench_function("adjacency_12000_k32", |b| b.iter(|| Adjacency::from_knn(&knn, Normalisation::Symmetric)));
    let a = Adjacency::from_knn(&knn, Normalisation::Symmetric);
    let x = positions_matrix(&points);
    group.bench_function("hops4_12000_k32", |b| b.iter(|| hop_features(&a, &x, 3, 4).unwrap()));
    group.finish();

    let mut group = c.benchmark_group("granet_fps");
    group.sample_size(20);
    group.bench_function("fps_12000_to_7000", |b| b.iter(|| farthest_point_sample(&points, 7000).unwrap()));
    group.bench_function("reference_fps_12000_to_7000", |b| b.iter(|| farthest_point_indices(&points, 7000)));
    let nodes = gather_points(&points, &farthest_point_sample(&points, 7000).unwrap()).unwrap();
    group.bench_function("fps_7000_to_2048", |b| b.iter(|| farthest_point_sample(&nodes, 2048).unwrap()));
    group.bench_function("reference_fps_7000_to_2048", |b| b.iter(|| farthest_point_indices(&nodes, 2048)));
    group.bench_function("fps_4096_to_2048", |b| b.iter(|| farthest_point_sample(small, 2048).unwrap()));
    group.finish();

    // 512 grasp points spread over the cloud, each along a random view's approach.
    let grasp = gather_points(&points, &farthest_point_sample(&points, 512).unwrap()).unwrap();
    let views = grasp_views(300);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let approaches: Vec<Vector3<f32>> = (0..512).map(|_| -views[rng.random_range(0..300)].cast::<f32>()).collect();
    let crop = CylinderCrop::paper();
    let index = KnnIndex::new(&points).unwrap();
    let mut group = c.benchmark_group("granet_crop");
    group.bench_function("crop_512_grasps_4_depths_64", |b| {
        b.iter(|| cylinder_crop(&points, &index, &grasp, &approaches, &crop).unwrap())
    });
    group.bench_function("crop_512_grasps_with_index", |b| {
        b.iter(|| {
            let index = KnnIndex::new(&points).unwrap();
            cylinder_crop(&points, &index, &grasp, &approaches, &crop).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, granet_graph);
criterion_main!(benches);
