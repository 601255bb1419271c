//! Importing one YCB-sized object: a 16384-triangle torus soup (the size of a YCB STL)
//! through welding, decimation to 1500 triangles and VHACD; and VHACD alone on the
//! committed surface mesh of the YCB power drill.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point3;

use binpick::assets::ObjectLibrary;
use binpick::assets::convex::{self, VhacdOptions};
use binpick::assets::import::{PieceSource, ProcessParams, SizeLimits, process};
use binpick::assets::meshio::SourceMesh;
use binpick::geometry::TriMesh;

/// Torus soup, 2 u v triangles: tube radius 2 cm around a 5 cm circle, like a YCB object.
fn torus_soup(u: u32, v: u32) -> TriMesh {
    use std::f32::consts::TAU;
    let (big_r, r) = (0.05, 0.02);
    let point = |i: u32, j: u32| {
        let (a, b) = (TAU * (i % u) as f32 / u as f32, TAU * (j % v) as f32 / v as f32);
        Point3::new((big_r + r * b.cos()) * a.cos(), (big_r + r * b.cos()) * a.sin(), r * b.sin())
    };
    let mut soup = TriMesh::default();
    for i in 0..u {
        for j in 0..v {
            let q = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
            for corners in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                let base = soup.vertices.len() as u32;
                soup.vertices.extend(corners);
                soup.triangles.push([base, base + 1, base + 2]);
            }
        }
    }
    soup
}

fn import(c: &mut Criterion) {
    let params =
        ProcessParams { target_triangles: 1500, vhacd: VhacdOptions::default(), limits: SizeLimits::default() };
    let soup = SourceMesh { mesh: torus_soup(128, 64), groups: None };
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
