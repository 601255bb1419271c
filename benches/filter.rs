//! Collision filter: 1000 grasps against a 12000-point cloud of a settled 10-object YCB pile
//! plus the bin and table (budget 5 ms, docs/performance.md;
//! graspnet-baseline's numpy detector ~430 ms).

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use binpick::assets::{ObjectLibrary, Split};
use binpick::config::load_cell;
use binpick::geometry::{BACKGROUND, PointCloud};
use binpick::grasp::Grasp;
use binpick::grasp::collision::CollisionFilter;
use binpick::sim::SimScanner;
use binpick::sim::settle::generate;

fn filter(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let spec = common::pile("bench-filter-pile", Split::Seen, 10, 5);
    let scene = generate(&cell, &library, &spec).expect("scene");
    let scan = SimScanner::new(&cell).capture(&scene.scan_objects().unwrap(), 3).expect("scan");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // GraNet's input: 12000 points of the cloud cropped to the bin.
    let labels = scan.labels.as_ref().expect("labelled scan");
    let inside: Vec<usize> = (0..scan.len()).filter(|&i| cell.bin.contains(&scan.points[i].cast(), 0.0, 0.1)).collect();
    let picked: Vec<usize> = inside.choose_multiple(&mut rng, 12_000).copied().collect();
    let cloud = PointCloud::from_points(picked.iter().map(|&i| scan.points[i]).collect());
    let on_objects: Vec<Point3<f32>> =
        picked.iter().filter(|&&i| labels[i] != BACKGROUND).map(|&i| scan.points[i]).collect();
    // Grasps on object points, approaching from above within 30 degrees of vertical.
    let grasps: Vec<Grasp> = (0..1000)
        .map(|_| {
            let at = on_objects.choose(&mut rng).unwrap().cast::<f64>();
            let tilt = UnitQuaternion::from_scaled_axis(Vector3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                0.0,
            ));
            let x = tilt * -Vector3::z();
            let y = (tilt * Vector3::x()).normalize();
            let spin = UnitQuaternion::from_axis_angle(
                &nalgebra::Unit::new_normalize(x),
                rng.random_range(0.0..std::f64::consts::PI),
            );
            let r = Rotation3::from_basis_unchecked(&[x, spin * y, x.cross(&(spin * y))]);
            Grasp {
                pose: Isometry3::from_parts(Translation3::from(at.coords), UnitQuaternion::from_rotation_matrix(&r)),
                width: rng.random_range(0.02..0.08),
                height: 0.02,
                depth: 0.02,
                score: 1.0,
                object: None,
            }
        })
        .collect();
    let filter = CollisionFilter::from_cell(&cloud, &cell).expect("shipped gripper");
    let gripper = *filter.gripper();
    let kept = filter.check_all(&grasps).iter().filter(|v| v.is_ok()).count();
    println!("{} points, {} after voxels; {kept} of {} grasps kept", cloud.len(), filter.point_count(), grasps.len());
    let mut group = c.benchmark_group("filter");
    group.sample_size(30);
    group.bench_function("1000_grasps_12000_points_bin", |b| {
        b.iter(|| CollisionFilter::new(&cloud, gripper, &cell.grasping.filter, Some(&cell)).check_all(&grasps))
    });
    group.finish();
}

criterion_group!(benches, filter);
criterion_main!(benches);
