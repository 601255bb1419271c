//! Importing one YCB-sized object: a 16384-triangle torus soup (the size of a YCB STL)
//! through welding, decimation to 1500 triangles and VHACD; and VHACD alone on the
//! committed surface mesh of the YCB power drill.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::assets::ObjectLibrary;
use binpick::assets::convex::{self, VhacdOptions};
use binpick::assets::import::{PieceSource, ProcessParams, SizeLimits, process};
use binpick::assets::meshio::SourceMesh;
use binpick::geometry::shapes::torus_soup;

fn import(c: &mut Criterion) {
    let params =
        ProcessParams { target_triangles: 1500, vhacd: VhacdOptions::default(), limits: SizeLimits::default() };
    let soup = SourceMesh { mesh: torus_soup(0.05, 0.02, 128, 64), groups: None };
    let mut group = c.benchmark_group("import");
    group.sample_size(10);
    group.bench_function("torus_16k_triangles", |b| {
        b.iter(|| process(soup.clone(), PieceSource::Vhacd, &params).unwrap())
    });
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/objects");
    let drill = ObjectLibrary::load(&root).and_then(|l| l.model("ycb-035_power_drill")).expect("committed power drill");
    group.bench_function("vhacd_power_drill", |b| b.iter(|| convex::vhacd(&drill.mesh, &params.vhacd).unwrap()));
    group.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
