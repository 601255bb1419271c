//! Jerk-limited trajectory timing (budget in docs/performance.md: <= 20 us for one 6-DoF
//! segment), with the shipped sim limits: one rest-to-rest pick segment, a 10-waypoint path,
//! and for comparison rsruckig's own intermediate-waypoint solver on the same path.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rsruckig::prelude::*;

use binpick::config::load_cell;
use binpick::robot::timing::{JointLimits, Joints, time_path};

/// Pre-grasp above the bin to the grasp, about 10 cm lower (typical UR5 joint deltas).
const PRE_GRASP: Joints = [0.10, -1.60, 1.70, -1.65, -1.57, 0.30];
const GRASP: Joints = [0.12, -1.35, 1.95, -2.15, -1.57, 1.10];

/// Home -> above bin -> pre-grasp -> grasp -> lift -> over the drop zone -> drop -> back up ->
/// via -> home. Every joint reverses at the grasp and the drop, so they are stops anyway.
fn path() -> Vec<Joints> {
    vec![
        [0.0, -1.57, 1.57, -1.57, -1.57, 0.0],
        [0.05, -1.65, 1.65, -1.60, -1.57, 0.15],
        PRE_GRASP,
        GRASP,
        [0.11, -1.50, 1.80, -1.85, -1.57, 1.05],
        [0.90, -1.55, 1.60, -1.60, -1.57, 0.80],
        [1.40, -1.40, 1.75, -1.90, -1.57, 0.50],
        [1.40, -1.55, 1.60, -1.60, -1.57, 0.40],
        [0.70, -1.60, 1.60, -1.57, -1.57, 0.20],
        [0.0, -1.57, 1.57, -1.57, -1.57, 0.0],
    ]
}

fn timing(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let limits = JointLimits::from_config(&cell, 1.0).expect("shipped limits");
    let path = path();

    let mut otg = Ruckig::<6, IgnoreErrorHandler>::new(None, 0.0);
    let mut input = InputParameter::<6>::new(None);
    input.max_velocity = DataArrayOrVec::Stack(limits.velocity);
    input.max_acceleration = DataArrayOrVec::Stack(limits.acceleration);
    input.max_jerk = DataArrayOrVec::Stack(limits.jerk);
    input.current_position = DataArrayOrVec::Stack(path[0]);
    input.target_position = DataArrayOrVec::Stack(*path.last().unwrap());
    input.intermediate_positions = path[1..path.len() - 1].iter().map(|q| DataArrayOrVec::Stack(*q)).collect();
    let mut trajectory = Trajectory::new(None);
    otg.calculate(&input, &mut trajectory).expect("rsruckig waypoints");
    let ours = time_path(&path, &limits, &[]).unwrap();
    eprintln!(
        "10-waypoint path duration: time_path {:.3} s, rsruckig intermediate_positions {:.3} s",
        ours.duration(),
        trajectory.get_duration()
    );

    let mut group = c.benchmark_group("timing");
    group.bench_function("segment_rest_to_rest", |b| {
        b.iter(|| time_path(black_box(&[PRE_GRASP, GRASP]), &limits, &[]).unwrap())
    });
    group.bench_function("path_10_waypoints", |b| b.iter(|| time_path(black_box(&path), &limits, &[]).unwrap()));
    group.sample_size(10);
    group.bench_function("rsruckig_intermediate_positions_10", |b| {
        b.iter(|| otg.calculate(black_box(&input), &mut trajectory).unwrap())
    });
    group.finish();
}

criterion_group!(benches, timing);
criterion_main!(benches);
