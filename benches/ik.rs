//! UR5 analytic inverse kinematics (budget in docs/performance.md: all 8 solutions in <= 5 us).

use std::f64::consts::{PI, TAU};
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::robot::ik::{JointRange, UR5, Ur5};

fn ik(c: &mut Criterion) {
    let q = [0.3, -1.2, 1.4, -1.7, -1.5, 0.2];
    let flange = UR5.forward(&q);
    c.bench_function("ik/all_solutions", |b| b.iter(|| UR5.inverse(black_box(&flange), 0.0)));
    let ur5 = Ur5::new(JointRange { lower: [-TAU; 6], upper: [TAU, TAU, PI, TAU, TAU, TAU] });
    let tool0 = ur5.tool0(&q);
    let current = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];
    c.bench_function("ik/best_of_limited_solutions", |b| b.iter(|| ur5.best(black_box(&tool0), &current)));
    c.bench_function("ik/forward", |b| b.iter(|| UR5.forward(black_box(&q))));
}

criterion_group!(benches, ik);
criterion_main!(benches);
