//! The analytic UR5 kinematics agree with the shipped URDF's chain, and inverse kinematics
//! round-trips through the URDF's forward kinematics within its joint limits.

use binpick::config::load_cell;
use binpick::robot::ik::{Ur5, pose_error};
use binpick::robot::model::RobotModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model_and_ik() -> (RobotModel, Ur5) {
    let model = RobotModel::from_cell(&load_cell(None).unwrap()).unwrap();
    let ur5 = Ur5::new(model.joint_range());
    (model, ur5)
}

fn random_within(model: &RobotModel, rng: &mut ChaCha8Rng) -> [f64; 6] {
    let range = model.joint_range();
    std::array::from_fn(|i| rng.random_range(range.lower[i]..range.upper[i]))
}

#[test]
fn analytic_forward_kinematics_matches_the_urdf() {
    let (model, ur5) = model_and_ik();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..2000 {
        let q = random_within(&model, &mut rng);
        let (dp, dr) = pose_error(&ur5.tool0(&q), &model.flange(&q));
        assert!(dp < 1e-9 && dr < 1e-9, "at {q:?}: {dp} m, {dr} rad apart");
    }
}

#[test]
fn inverse_kinematics_round_trips_through_the_urdf_within_limits() {
    let (model, ur5) = model_and_ik();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut total = 0;
    for _ in 0..3000 {
        let q = random_within(&model, &mut rng);
        let target = model.flange(&q);
        let solutions = ur5.inverse(&target, &q);
        assert!(!solutions.is_empty(), "no solution for the reachable {q:?}");
        total += solutions.len();
        for s in solutions.as_slice() {
            model.check_limits(s).unwrap();
            let (dp, dr) = pose_error(&model.flange(s), &target);
            assert!(dp < 1e-9 && dr < 1e-9, "{s:?} misses by {dp} m, {dr} rad");
        }
        let best = ur5.best(&target, &q).unwrap();
        let travel = best.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(
            travel < 1e-6 || q[4].sin().abs() < 0.1 || q[2].sin().abs() < 0.1,
            "best moved {travel} rad from {q:?}"
        );
    }
    assert!(total > 3000 * 5, "only {total} solutions over 3000 poses");
}

#[test]
fn the_jacobian_solver_refines_a_perturbed_solution() {
    let (model, _) = model_and_ik();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut converged = 0;
    for _ in 0..50 {
        let q = random_within(&model, &mut rng);
        if q[4].sin().abs() < 0.2 || q[2].sin().abs() < 0.2 {
            continue; // near a singularity the Jacobian is ill-conditioned
        }
        let target = model.flange(&q);
        let seed: [f64; 6] = std::array::from_fn(|i| q[i] + rng.random_range(-0.05..0.05));
        let refined = model.solve_numeric(&target, &seed).unwrap_or_else(|e| panic!("{e}"));
        let (dp, dr) = pose_error(&model.flange(&refined), &target);
        assert!(dp < 2e-6 && dr < 2e-6, "{dp} m, {dr} rad");
        converged += 1;
    }
    assert!(converged > 20);
    let unreachable = binpick::geometry::PoseSpec::from_xyz([3.0, 0.0, 0.0]).isometry();
    assert!(model.solve_numeric(&unreachable, &[0.0, -1.5, 1.5, -1.5, -1.5, 0.0]).is_err());
}
