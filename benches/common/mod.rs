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

/// The CPU the figures come from: its model name and whether it has AVX2, FMA and AVX-512
/// (from /proc/cpuinfo; "unknown" elsewhere), printed beside the timings.
pub fn cpu_line() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |name: &str| {
        info.lines().find(|l| l.starts_with(name)).and_then(|l| l.split_once(':')).map(|(_, v)| v.trim().to_string())
    };
    let flags = field("flags").unwrap_or_default();
    let has = |flag: &str| if flags.split_whitespace().any(|f| f == flag) { "yes" } else { "no" };
    format!(
        "CPU: {} ({} logical CPUs), avx2 {}, fma {}, avx512f {}",
        field("model name").unwrap_or_else(|| "unknown".into()),
        info.lines().filter(|l| l.starts_with("processor")).count(),
        has("avx2"),
        has("fma"),
        has("avx512f")
    )
}

/// CPU time this process has used, all threads, user and system, in seconds (from
/// /proc/self/stat, in 1/100 s; `None` elsewhere). On a loaded machine it is a steadier
/// measure of the work than the wall time, which includes the time other processes take.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
    // utime and stime are fields 14 and 15; the list starts at field 3.
    Some((ticks(11)? + ticks(12)?) / 100.0)
}
