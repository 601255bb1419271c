//! The kNN graph GraNet builds on its input (budget in docs/performance.md: 12000 points, k =
//! 32, <= 20 ms on 2 cores), on points of a scanned bin: a simulated scan of the first
//! paper-novel scene cropped to the bin, a seeded random 12000 of its points.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::config::load_cell;
use binpick::geometry::knn::{KnnIndex, knn_graph};

fn knn(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    // The bin's contents, as the workspace crop would keep them, then 12000 of them.
    let points = common::scanned_bin_points(&cell, 12000);
    let mut group = c.benchmark_group("knn");
    group.bench_function("graph_12000_points_k32", |b| b.iter(|| knn_graph(&points, 32).unwrap()));
    // The parts: the tree alone, and the queries on one thread.
    group.bench_function("tree_12000_points", |b| b.iter(|| KnnIndex::new(&points).unwrap()));
    group.finish();
}

criterion_group!(benches, knn);
criterion_main!(benches);
