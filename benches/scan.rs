//! Full-resolution simulated scan (1032 x 772, projector shadows, labels) of the default cell
//! with 8 synthetic objects of about 2k triangles each (DESIGN.md budget: 80 ms).

use std::f64::consts::PI;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use binpick::config::load_cell;
use binpick::geometry::TriMesh;
use binpick::sim::{ScanObject, SimScanner};

/// A UV ellipsoid: `2 * slices * (stacks - 1)` triangles (1984 for 32 x 32).
fn ellipsoid(radii: [f32; 3], slices: u32, stacks: u32) -> TriMesh {
    let mut vertices = vec![Point3::new(0.0, 0.0, radii[2]), Point3::new(0.0, 0.0, -radii[2])];
    for i in 1..stacks {
        let theta = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            let (s, c) = theta.sin_cos();
            vertices.push(Point3::new(radii[0] * s * phi.cos(), radii[1] * s * phi.sin(), radii[2] * c));
        }
    }
    let ring = |i: u32, j: u32| 2 + (i - 1) * slices + j % slices;
    let mut triangles = Vec::new();
    for j in 0..slices {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([1, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
        for i in 1..stacks - 1 {
            triangles.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            triangles.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    TriMesh::new(vertices, triangles)
}

/// A box with each face split into `n x n` quads: `12 n^2` triangles (2028 for n = 13).
fn tessellated_box(half: [f32; 3], n: u32) -> TriMesh {
    let mut mesh = TriMesh::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = mesh.vertices.len() as u32;
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = [0.0; 3];
                    p[axis] = sign * half[axis];
                    p[u] = half[u] * (2.0 * i as f32 / n as f32 - 1.0);
                    p[v] = half[v] * (2.0 * j as f32 / n as f32 - 1.0);
                    mesh.vertices.push(Point3::from(p));
                }
            }
            let at = |i: u32, j: u32| base + i * (n + 1) + j;
            for i in 0..n {
                for j in 0..n {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    // Outward winding on both signs.
                    if sign > 0.0 {
                        mesh.triangles.extend([[a, b, c], [a, c, d]]);
                    } else {
                        mesh.triangles.extend([[a, c, b], [a, d, c]]);
                    }
                }
            }
        }
    }
    mesh
}

fn scan(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let scanner = SimScanner::new(&cell);
    let meshes = [
        ellipsoid([0.04, 0.03, 0.025], 32, 32),
        tessellated_box([0.035, 0.025, 0.02], 13),
        ellipsoid([0.03, 0.03, 0.03], 32, 32),
        tessellated_box([0.03, 0.03, 0.045], 13),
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
    group.finish();
}

criterion_group!(benches, scan);
criterion_main!(benches);
