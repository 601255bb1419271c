//! Full-resolution simulated scan (1032 x 772, projector shadows, labels) of the default cell
//! with 8 synthetic objects of about 2k triangles each, and of a settled 10-object pile of
//! real YCB meshes (budget in docs/performance.md: 80 ms).

mod common;

use std::f64::consts::PI;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use binpick::assets::{ObjectLibrary, Split};
use binpick::config::load_cell;
use binpick::geometry::shapes::{ellipsoid, tessellated_cuboid};
use binpick::sim::settle::generate;
use binpick::sim::{ScanObject, SimScanner};

fn scan(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let scanner = SimScanner::new(&cell);
    let meshes = [
        ellipsoid([0.04, 0.03, 0.025], 32, 32),
        tessellated_cuboid([0.035, 0.025, 0.02], 13),
        ellipsoid([0.03, 0.03, 0.03], 32, 32),
        tessellated_cuboid([0.03, 0.03, 0.045], 13),
    ];
    let floor = cell.bin.floor_thickness;
    let objects: Vec<ScanObject> = (0..8)
        .map(|k| {
            let mesh = &meshes[k % meshes.len()];
            let (x, y) = (0.5 - 0.15 + 0.1 * (k % 4) as f64, if k < 4 { -0.075 } else { 0.075 });
            let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.3 * k as f64, k as f64 * PI / 4.0));
            let z = floor + mesh.bounds().1.coords.amax() as f64;
            ScanObject { mesh, pose: Isometry3::from_parts(Translation3::new(x, y, z), rotation), label: k as u32 + 1 }
        })
        .collect();
    let triangles: usize = objects.iter().map(|o| o.mesh.triangles.len()).sum();
    let points = scanner.capture(&objects, 7).expect("valid scene").len();
    println!("scene: {} objects, {triangles} triangles; scan gives {points} points", objects.len());
    let mut group = c.benchmark_group("scan");
    group.sample_size(20);
    group.bench_function("full_res_shadows_labels_8_objects", |b| b.iter(|| scanner.capture(&objects, 7).unwrap()));
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let spec = common::pile("bench-seen-pile", Split::Seen, 10, 11);
    let scene = generate(&cell, &library, &spec).expect("scene");
    let pile = scene.scan_objects().expect("scene objects");
    let triangles: usize = pile.iter().map(|o| o.mesh.triangles.len()).sum();
    println!("pile: {} YCB objects, {triangles} triangles", pile.len());
    group.bench_function("full_res_shadows_labels_ycb_pile_10", |b| b.iter(|| scanner.capture(&pile, 7).unwrap()));
    group.finish();
}

criterion_group!(benches, scan);
criterion_main!(benches);
