//! Jerk-limited path timing: limits hold at every controller sample, the path passes every
//! waypoint and stops where asked, joints are synchronised, durations match rsruckig, and bad
//! input is refused with the offending value named.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rsruckig::prelude::*;

use binpick::config::load_cell;
use binpick::plot::TrajectoryPlot;
use binpick::robot::timing::{JointLimits, Joints, TimedTrajectory, TimingError, time_path};

/// Ruckig keeps velocity and acceleration within 1e-12 of their limits; evaluating the profile
/// polynomials a few seconds into a segment adds roundoff of ~1e-15 relative. 1e-9 relative
/// plus 1e-12 absolute covers both with room, and still catches any real violation.
fn within(value: f64, limit: f64) -> bool {
    value.abs() <= limit * (1.0 + 1e-9) + 1e-12
}

fn shipped_limits(speed_scale: f64) -> JointLimits {
    JointLimits::from_config(&load_cell(None).expect("embedded cell config"), speed_scale).unwrap()
}

/// Pick-like random paths: a random start, then steps of up to 1 rad per joint (some joints
/// idle), an occasional duplicate waypoint, and random stops.
fn random_path(rng: &mut ChaCha8Rng) -> (Vec<Joints>, Vec<usize>) {
    let n = rng.random_range(2..=8);
    let mut q: Joints = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
    let mut path = vec![q];
    for _ in 1..n {
        if !rng.random_bool(0.1) {
            for v in &mut q {
                if rng.random_bool(0.8) {
                    *v += rng.random_range(-1.0..1.0);
                }
            }
        }
        path.push(q);
    }
    let stops = (1..n - 1).filter(|_| rng.random_bool(0.3)).collect();
    (path, stops)
}

fn random_cases() -> Vec<(Vec<Joints>, Vec<usize>, JointLimits, TimedTrajectory)> {
    let mut rng = ChaCha8Rng::seed_from_u64(20261201);
    (0..60)
        .map(|i| {
            let (path, stops) = random_path(&mut rng);
            let limits = shipped_limits(if i % 3 == 0 { 0.3 } else { 1.0 });
            let timed = time_path(&path, &limits, &stops).unwrap_or_else(|e| panic!("case {i}: {e}"));
            (path, stops, limits, timed)
        })
        .collect()
}

#[test]
fn every_500_hz_sample_respects_velocity_acceleration_and_jerk_limits() {
    for (case, (_, _, limits, timed)) in random_cases().iter().enumerate() {
        let samples = timed.sample(500.0).unwrap();
        for s in &samples {
            for j in 0..6 {
                assert!(within(s.qd[j], limits.velocity[j]), "case {case} t {} J{}: qd {}", s.t, j + 1, s.qd[j]);
                assert!(within(s.qdd[j], limits.acceleration[j]), "case {case} t {} J{}: qdd {}", s.t, j + 1, s.qdd[j]);
            }
        }
        // Acceleration is piecewise linear with slopes within +-jerk and continuous across
        // segments (every segment starts and ends at acceleration 0), so a difference quotient
        // is a mean slope and stays within the limit. Roundoff of the two accelerations (~1e-14
        // rad/s^2) over the 2 ms step is ~1e-11; intervals under 1 us (the shortened last one)
        // would magnify it, so they are skipped.
        for pair in samples.windows(2) {
            let dt = pair[1].t - pair[0].t;
            if dt < 1e-6 {
                continue;
            }
            for j in 0..6 {
                let jerk = (pair[1].qdd[j] - pair[0].qdd[j]) / dt;
                assert!(
                    jerk.abs() <= limits.jerk[j] * (1.0 + 1e-6) + 1e-6,
                    "case {case} t {} J{}: jerk {jerk}",
                    pair[0].t,
                    j + 1
                );
            }
        }
    }
}

#[test]
fn passes_through_every_waypoint_and_stops_where_asked() {
    for (case, (path, stops, limits, timed)) in random_cases().iter().enumerate() {
        let times = timed.boundary_times();
        assert_eq!(times.len(), path.len());
        assert_eq!(times.last().copied(), Some(timed.duration()));
        assert!(times.windows(2).all(|w| w[1] >= w[0]), "case {case}: {times:?}");
        for (i, (&t, w)) in times.iter().zip(path).enumerate() {
            let (q, qd, qdd) = timed.state_at(t);
            // The segment starting here is evaluated at 0, which is the waypoint itself;
            // 1e-9 rad is only a margin for the last waypoint, taken at the trajectory's end.
            for j in 0..6 {
                assert!((q[j] - w[j]).abs() <= 1e-9, "case {case} waypoint {i} J{}: {} vs {}", j + 1, q[j], w[j]);
                assert!(qdd[j].abs() <= 1e-9, "case {case} waypoint {i}: acceleration {qdd:?}");
            }
            let stop = i == 0 || i + 1 == path.len() || stops.contains(&i);
            if stop {
                assert!(qd.iter().all(|v| v.abs() <= 1e-12), "case {case} waypoint {i} is a stop: {qd:?}");
            }
            assert_eq!(qd, timed.waypoint_velocities()[i]);
            // The segment arriving here must end where the next one starts: Ruckig accepts a
            // final position within 1e-8 rad of its target, and 1 ns before arrival the joint is
            // at most velocity * 1 ns away. Zero-length segments (duplicates) are skipped.
            if i > 0 && t - times[i - 1] > 1e-6 {
                let (q_before, qd_before, _) = timed.state_at(t - 1e-9);
                for j in 0..6 {
                    let slack = limits.velocity[j] * 1e-9 + 1e-8;
                    assert!(
                        (q_before[j] - w[j]).abs() <= slack,
                        "case {case} arriving at {i} J{}: {}",
                        j + 1,
                        q_before[j]
                    );
                    let vslack = limits.acceleration[j] * 1e-9 + 1e-8;
                    assert!(
                        (qd_before[j] - qd[j]).abs() <= vslack,
                        "case {case} arriving at {i} J{}: qd {}",
                        j + 1,
                        qd_before[j]
                    );
                }
            }
        }
    }
}

#[test]
fn segments_stay_near_the_span_of_their_waypoints() {
    // time_path drops pass-through velocities that make a joint swing more than 1 mrad past
    // its two waypoints; 1e-9 is margin for the sampled positions' roundoff.
    for (case, (path, _, _, timed)) in random_cases().iter().enumerate() {
        let times = timed.boundary_times();
        for s in timed.sample(500.0).unwrap() {
            let k = (times.partition_point(|&b| b <= s.t).max(1) - 1).min(path.len() - 2);
            for (j, (a, b)) in path[k].iter().zip(&path[k + 1]).enumerate() {
                let (lo, hi) = (a.min(*b), a.max(*b));
                assert!(
                    s.q[j] >= lo - 1e-3 - 1e-9 && s.q[j] <= hi + 1e-3 + 1e-9,
                    "case {case} t {} J{}: {}",
                    s.t,
                    j + 1,
                    s.q[j]
                );
            }
        }
    }
}

#[test]
fn all_joints_of_a_segment_start_and_finish_together() {
    let limits = shipped_limits(1.0);
    // Displacements spanning 30x: unsynchronised, J6 would be done long before J1.
    let start: Joints = [0.0; 6];
    let goal: Joints = [1.5, -1.0, 0.6, 0.3, -0.15, 0.05];
    let timed = time_path(&[start, goal, start], &limits, &[]).unwrap();
    let short_alone = independent_duration(&limits, &start, &goal, 5);
    for k in 0..2 {
        let (t0, t1) = (timed.boundary_times()[k], timed.boundary_times()[k + 1]);
        let (from, to) = if k == 0 { (start, goal) } else { (goal, start) };
        assert!(short_alone < 0.5 * (t1 - t0), "the check below would not tell: {short_alone} vs {}", t1 - t0);
        for fraction in [0.02, 0.5, 0.98] {
            let (q, _, _) = timed.state_at(t0 + fraction * (t1 - t0));
            for j in 0..6 {
                let progress = (q[j] - from[j]) / (to[j] - from[j]);
                assert!(
                    progress > 1e-6 && progress < 1.0 - 1e-6,
                    "segment {k} at {fraction}: J{} progress {progress}",
                    j + 1
                );
            }
        }
    }
}

/// The time-optimal duration of joint `j` alone (no synchronisation) for a rest-to-rest move.
fn independent_duration(limits: &JointLimits, from: &Joints, to: &Joints, j: usize) -> f64 {
    let (mut otg, mut input) = ruckig_for(limits, from, to);
    input.synchronization = Synchronization::None;
    let mut trajectory = Trajectory::new(None);
    otg.calculate(&input, &mut trajectory).unwrap();
    trajectory.get_independent_min_durations()[j]
}

fn ruckig_for(limits: &JointLimits, from: &Joints, to: &Joints) -> (Ruckig<6, ThrowErrorHandler>, InputParameter<6>) {
    let mut input = InputParameter::new(None);
    input.max_velocity = DataArrayOrVec::Stack(limits.velocity);
    input.max_acceleration = DataArrayOrVec::Stack(limits.acceleration);
    input.max_jerk = DataArrayOrVec::Stack(limits.jerk);
    input.current_position = DataArrayOrVec::Stack(*from);
    input.target_position = DataArrayOrVec::Stack(*to);
    (Ruckig::new(None, 0.0), input)
}

#[test]
fn a_large_move_is_no_faster_than_the_velocity_limit_and_matches_rsruckig() {
    for scale in [1.0, 0.25] {
        let limits = shipped_limits(scale);
        let (from, to): (Joints, Joints) = ([0.0; 6], [3.0, -2.0, 1.0, 0.5, 2.5, -3.1]);
        let timed = time_path(&[from, to], &limits, &[]).unwrap();
        let slowest = (0..6).map(|j| (to[j] - from[j]).abs() / limits.velocity[j]).fold(0.0, f64::max);
        assert!(timed.duration() >= slowest, "{} < {slowest}", timed.duration());
        let (mut otg, input) = ruckig_for(&limits, &from, &to);
        let mut trajectory = Trajectory::new(None);
        otg.calculate(&input, &mut trajectory).unwrap();
        // The same library call on the same input: equal up to float noise of the sum of times.
        assert!(
            (timed.duration() - trajectory.get_duration()).abs() <= 1e-12,
            "{} vs {}",
            timed.duration(),
            trajectory.get_duration()
        );
    }
}

#[test]
fn samples_start_at_zero_end_exactly_at_the_end_and_never_skip_a_period() {
    let (path, stops, _, timed) = random_cases().swap_remove(1);
    for rate in [125.0, 500.0] {
        let samples = timed.sample(rate).unwrap();
        assert_eq!(samples[0].t, 0.0);
        assert_eq!(samples[0].q, path[0]);
        let last = samples.last().unwrap();
        assert_eq!(last.t, timed.duration());
        assert_eq!(last.q, *path.last().unwrap());
        assert_eq!(last.qd, [0.0; 6]);
        // Grid times are k / rate, exact to 1 ulp; 1e-12 s is that margin.
        assert!(samples.windows(2).all(|w| w[1].t > w[0].t && w[1].t - w[0].t <= 1.0 / rate + 1e-12), "{stops:?}");
        assert_eq!(samples.len(), (timed.duration() * rate).ceil() as usize + 1);
    }
}

#[test]
fn csv_and_plot_are_written() {
    let (_, _, _, timed) = random_cases().swap_remove(2);
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("trajectory.csv");
    timed.write_csv(&csv, 125.0).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let samples = timed.sample(125.0).unwrap();
    assert_eq!(rows.len(), samples.len());
    assert!(rows.iter().all(|r| r.len() == 13));
    assert_eq!(rows.last().unwrap()[0], timed.duration());
    assert_eq!(rows[1][1..7], samples[1].q);

    let png = dir.path().join("trajectory.png");
    timed.write_plot_png(&png).unwrap();
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    let reader = decoder.read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (1000, 700));
    assert!(matches!(timed.write_csv(&dir.path().join("missing/x.csv"), 125.0), Err(TimingError::Io { .. })));
}

#[test]
fn bad_input_is_refused_with_the_value_named() {
    let limits = shipped_limits(1.0);
    let ok: Joints = [0.1; 6];
    let mut nan = ok;
    nan[3] = f64::NAN;
    let error = time_path(&[ok, ok, nan], &limits, &[]).unwrap_err();
    assert!(matches!(error, TimingError::NonFiniteWaypoint { waypoint: 2, joint: 3, .. }), "{error}");
    assert!(error.to_string().contains("waypoint 2: joint 4 is NaN"), "{error}");
    let mut inf = ok;
    inf[0] = f64::NEG_INFINITY;
    assert!(matches!(
        time_path(&[inf, ok], &limits, &[]),
        Err(TimingError::NonFiniteWaypoint { waypoint: 0, joint: 0, .. })
    ));

    for count in [0, 1] {
        let error = time_path(&vec![ok; count], &limits, &[]).unwrap_err();
        assert!(matches!(error, TimingError::TooFewWaypoints { count: c } if c == count), "{error}");
    }
    let error = time_path(&[ok, ok], &limits, &[5]).unwrap_err();
    assert!(matches!(error, TimingError::StopOutOfRange { index: 5, count: 2 }), "{error}");

    for (quantity, value) in [("velocity", 0.0), ("acceleration", -1.0), ("jerk", f64::NAN), ("jerk", f64::INFINITY)] {
        let mut bad = limits;
        match quantity {
            "velocity" => bad.velocity[2] = value,
            "acceleration" => bad.acceleration[2] = value,
            _ => bad.jerk[2] = value,
        }
        let error = time_path(&[ok, [0.5; 6]], &bad, &[]).unwrap_err();
        assert!(matches!(error, TimingError::BadLimit { quantity: q, joint: 2, .. } if q == quantity), "{error}");
        assert!(error.to_string().contains(&format!("joint 3: {quantity} limit {value}")), "{error}");
    }

    let timed = time_path(&[ok, [0.5; 6]], &limits, &[]).unwrap();
    for rate in [0.0, -125.0, f64::NAN, f64::INFINITY, 1e12] {
        assert!(matches!(timed.sample(rate), Err(TimingError::BadSampleRate { .. })), "rate {rate}");
    }
}

#[test]
fn an_impossible_duration_surfaces_ruckigs_result_code() {
    // 1e-9 of the shipped speed: a 3 rad move would take ~1e9 s, beyond Ruckig's 7e3 s range.
    let limits = shipped_limits(1e-9);
    let error = time_path(&[[0.0; 6], [3.0; 6]], &limits, &[]).unwrap_err();
    assert!(matches!(error, TimingError::Ruckig { segment: 0, code: -101, .. }), "{error}");
    assert!(error.to_string().contains("code -101"), "{error}");
}
