//! The kNN graph GraNet builds on its input (DESIGN.md budget: 12000 points, k = 32, <= 20 ms
//! on 2 cores), on points of a scanned bin: a simulated scan of the first paper-novel scene
//! cropped to the bin, a seeded random 12000 of its points.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use binpick::assets::ObjectLibrary;
use binpick::config::{load_cell, project_file};
use binpick::geometry::knn::{KnnIndex, knn_graph};
use binpick::scene::SceneSet;
use binpick::sim::SimScanner;

fn knn(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let set = SceneSet::load(&project_file("scenes/paper-novel.yaml")).expect("scene set");
    let spec = set.find(None, cell.seeds.scenes).expect("a scene");
    let scene = binpick::scene::generate(&cell, &library, &spec).expect("scene");
    let cloud = SimScanner::new(&cell).capture(&scene.scan_objects().unwrap(), 1).expect("scan");
    // The bin's contents, as the workspace crop would keep them, then 12000 of them.
    let mut points: Vec<_> =
        cloud.points.iter().copied().filter(|p| cell.bin.contains(&p.cast::<f64>(), 0.0, 0.05)).collect();
    points.shuffle(&mut ChaCha8Rng::seed_from_u64(7));
    points.truncate(12000);
    assert_eq!(points.len(), 12000, "the scan holds fewer than 12000 bin points");
    let mut group = c.benchmark_group("knn");
    group.bench_function("graph_12000_points_k32", |b| b.iter(|| knn_graph(&points, 32).unwrap()));
    // The parts: the tree alone, and the queries on one thread.
    group.bench_function("tree_12000_points", |b| b.iter(|| KnnIndex::new(&points).unwrap()));
    group.finish();
}

criterion_group!(benches, knn);
criterion_main!(benches);
