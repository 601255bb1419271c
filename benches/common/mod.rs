//! Scenes and clouds the benchmarks share, so their figures are measured on the same inputs.
#![allow(dead_code)] // each benchmark uses part of it

use nalgebra::Point3;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use binpick::assets::{ObjectLibrary, Split};
use binpick::config::{CellConfig, project_file};
use binpick::scene::{Layout, SampleRule, SceneSet, SceneSpec};
use binpick::sim::SimScanner;
use binpick::sim::settle::generate;

/// A pile of `count` objects of `split`, seeded.
pub fn pile(name: &str, split: Split, count: usize, seed: u64) -> SceneSpec {
    SceneSpec {
        name: name.into(),
        seed: Some(seed),
        layout: Layout::Pile,
        objects: Vec::new(),
        sample: Some(SampleRule { split, count: [count, count] }),
    }
}

/// `count` points of a scan of the first paper-novel scene inside the bin (as the workspace
/// crop keeps them), in a seeded random order.
pub fn scanned_bin_points(cell: &CellConfig, count: usize) -> Vec<Point3<f32>> {
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let set = SceneSet::load(&project_file("scenes/paper-novel.yaml")).expect("scene set");
    let spec = set.find(None, cell.seeds.scenes).expect("a scene");
    let scene = generate(cell, &library, &spec).expect("scene");
    let cloud = SimScanner::new(cell).capture(&scene.scan_objects().unwrap(), 1).expect("scan");
    let mut points: Vec<_> =
        cloud.points.iter().copied().filter(|p| cell.bin.contains(&p.cast::<f64>(), 0.0, 0.05)).collect();
    points.shuffle(&mut ChaCha8Rng::seed_from_u64(7));
    points.truncate(count);
    assert_eq!(points.len(), count, "the scan holds fewer than {count} bin points");
    points
}
