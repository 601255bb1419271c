//! Pick planning per grasp tried (docs/performance.md: under 2 ms per grasp): the bin-centre
//! top-down grasp planned, timed and verified from home, and an unreachable grasp rejected.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use binpick::robot::plan::PickPlanner;

fn plan(c: &mut Criterion) {
    let cell = binpick::config::load_cell(None).expect("embedded cell config");
    let planner = PickPlanner::new(&cell).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let floor = cell.bin.isometry() * Point3::new(0.0, 0.0, cell.bin.floor_thickness);
    let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.3);
    let grasp = Isometry3::from_parts(Translation3::new(floor.x, floor.y, floor.z + 0.05), down);
    let far = Isometry3::from_parts(Translation3::new(2.0, 0.0, 0.3), down);
    c.bench_function("plan/bin_centre_grasp", |b| b.iter(|| planner.plan(black_box(&grasp), &home).unwrap()));
    c.bench_function("plan/unreachable_grasp", |b| b.iter(|| planner.plan(black_box(&far), &home).unwrap_err()));
    let q = planner.plan(&grasp, &home).unwrap().waypoints[1];
    c.bench_function("plan/clearance_one_configuration", |b| b.iter(|| planner.collision().clearance(black_box(&q))));
}

criterion_group!(benches, plan);
criterion_main!(benches);
