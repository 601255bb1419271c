//! Settling a 5-object pile of real library objects (budget in docs/performance.md: 1 s wall).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::assets::{ObjectLibrary, Split};
use binpick::config::load_cell;
use binpick::sim::settle::generate;

fn settle(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let mut group = c.benchmark_group("settle");
    group.sample_size(10);
    for split in [Split::Seen, Split::Novel] {
        let spec = common::pile(&format!("bench-{split}"), split, 5, 5);
        group.bench_function(format!("pile_5_{split}"), |b| b.iter(|| generate(&cell, &library, &spec).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, settle);
criterion_main!(benches);
