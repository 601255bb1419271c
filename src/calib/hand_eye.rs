//! Eye-to-hand calibration: the scanner fixed, a sphere on the tool at an unknown offset `p`
//! in the TCP frame. Pose `i` gives the TCP pose `(R_i, t_i)` in the base frame and the
//! sphere's centre `c_i` in the scanner frame; the unknown `base_T_scanner = (R, t)` and `p`
//! satisfy `R c_i + t = R_i p + t_i`.
//!
//! 1. Closed-form start: the equations are linear in the 9 entries of `R`, `t` and `p`
//!    (15 unknowns, 3 equations a pose); least squares by SVD, `R` projected onto SO(3) (SVD,
//!    determinant +1), then `t` and `p` solved again with `R` fixed.
//! 2. Levenberg-Marquardt over `(w, t, p)` with `R <- exp([w]x) R`: residual
//!    `e_i = R c_i + t - R_i p - t_i`, Jacobian `[-[R c_i]x, I, -R_i]`.
//! 3. Outliers: the worst pose is dropped while its residual exceeds
//!    [`OUTLIER_FACTOR`] times the median and [`OUTLIER_FLOOR_MM`], for at most
//!    [`MAX_OUTLIER_ROUNDS`] rounds, never below [`MIN_POSES`].
//! 4. Verdict: the residual RMS against [`PASS_RMS_MM`] and the condition number of the
//!    refinement's Jacobian against [`MAX_CONDITION`] (a larger one is refused outright).

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::CalibError;

/// Fewest poses solved from: the closed-form start has 15 unknowns (5 poses), and a sixth
/// leaves one pose of redundancy to see a bad pose by.
pub const MIN_POSES: usize = 6;

/// Largest condition number of the refinement's Jacobian (parameters in rad and m) accepted.
/// Poses spread over the scanner's view with tilts of 15-35 degrees give tens to a few
/// hundred (28 for the 12 generated poses in simulation); a set that leaves a direction free — one tool
/// orientation (the offset cannot be told from the scanner's position), sphere centres on one
/// line (the rotation about it is free) — is singular: 1.1e13 for the 11 one-orientation poses
/// of the simulated test, infinite on exact data. 1e4 lies orders of magnitude from both.
pub const MAX_CONDITION: f64 = 1e4;

/// Largest residual RMS (mm) of a passing calibration. A UR5's absolute positioning error
/// with its nominal kinematics is up to about a millimetre over the working space (its
/// repeatability is 0.1 mm), and a sphere centre from a 0.5 mm-noise scanner is good to a tenth
/// of that; an RMS above 1 mm means a pose set, sphere fit or robot that cannot give the
/// millimetre-level `scanner_to_base` the grasps need.
pub const PASS_RMS_MM: f64 = 1.0;

/// A pose is an outlier when its residual exceeds this many times the median residual...
pub const OUTLIER_FACTOR: f64 = 3.0;
/// ...and this much (mm), so that clean sets with tiny residuals lose no pose to noise.
pub const OUTLIER_FLOOR_MM: f64 = 0.5;
/// Most poses dropped as outliers, one per round.
pub const MAX_OUTLIER_ROUNDS: usize = 3;

/// Levenberg-Marquardt iterations at most.
const LM_ITERATIONS: usize = 100;

/// One calibration pose: where the TCP was and where the scanner saw the sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// TCP pose in the base frame (forward kinematics of the arm's joints).
    pub tcp_pose: Isometry3<f64>,
    /// The sphere's centre in the scanner's frame, m.
    pub centre_in_scanner: Point3<f64>,
}

/// Pass or fail, with the reasons of a fail.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Whether the result may be written into the cell config.
    pub pass: bool,
    /// Residual RMS over the poses used, mm.
    pub rms_mm: f64,
    /// Condition number of the refinement's Jacobian at the solution.
    pub condition: f64,
    /// Why it failed (empty on a pass).
    pub reasons: Vec<String>,
}

/// The solved calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct HandEyeResult {
    /// The scanner's pose in the base frame: `scanner_to_base` of the real-cell config.
    pub scanner_to_base: Isometry3<f64>,
    /// The sphere centre's offset in the TCP frame, m.
    pub sphere_in_tcp: Vector3<f64>,
    /// Residual of every observation given (used or not) at the solution, mm.
    pub residuals_mm: Vec<f64>,
    /// Whether each observation was used (false: dropped as an outlier).
    pub used: Vec<bool>,
    /// The verdict.
    pub verdict: Verdict,
}

impl HandEyeResult {
    /// `scanner_to_base` in the cell config's convention (xyz m, rpy deg).
    pub fn pose_spec(&self) -> crate::geometry::PoseSpec {
        crate::geometry::PoseSpec::from_isometry(&self.scanner_to_base)
    }

    /// The `scanner_to_base` line of `config/ur5_cell.yaml`'s `scanner:` section, or
    /// [`CalibError::VerdictFailed`] when the verdict did not pass.
    pub fn scanner_to_base_yaml(&self) -> Result<String, CalibError> {
        if !self.verdict.pass {
            return Err(CalibError::VerdictFailed(self.verdict.reasons.join("; ")));
        }
        let crate::geometry::PoseSpec { xyz: [x, y, z], rpy_deg: [r, p, w] } = self.pose_spec();
        Ok(format!(
            "scanner_to_base: {{ xyz: [{x:.6}, {y:.6}, {z:.6}], rpy_deg: [{r:.4}, {p:.4}, {w:.4}] }}   \
             # hand-eye calibration: {} poses, RMS {:.3} mm\n",
            self.used.iter().filter(|u| **u).count(),
            self.verdict.rms_mm
        ))
    }
}

impl std::fmt::Display for HandEyeResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let crate::geometry::PoseSpec { xyz: [x, y, z], rpy_deg: [r, p, w] } = self.pose_spec();
        writeln!(f, "scanner_to_base: xyz [{x:.6}, {y:.6}, {z:.6}] m, rpy [{r:.4}, {p:.4}, {w:.4}] deg")?;
        let s = self.sphere_in_tcp * 1e3;
        writeln!(f, "sphere in the TCP frame: [{:.3}, {:.3}, {:.3}] mm", s.x, s.y, s.z)?;
        for (i, (e, used)) in self.residuals_mm.iter().zip(&self.used).enumerate() {
            writeln!(f, "  pose {i:2}: residual {e:7.3} mm{}", if *used { "" } else { "  (outlier, not used)" })?;
        }
        let v = &self.verdict;
        write!(
            f,
            "verdict: {} (RMS {:.3} mm, limit {PASS_RMS_MM}; condition {:.1}, limit {MAX_CONDITION:.0e})",
            if v.pass { "PASS" } else { "FAIL" },
            v.rms_mm,
            v.condition
        )?;
        for reason in &v.reasons {
            write!(f, "\n  {reason}")?;
        }
        Ok(())
    }
}

/// Solves `base_T_scanner` and the sphere offset from the observations (see the module).
pub fn solve(observations: &[Observation]) -> Result<HandEyeResult, CalibError> {
    for (index, o) in observations.iter().enumerate() {
        let (t, q) = (&o.tcp_pose.translation.vector, &o.tcp_pose.rotation.coords);
        if !t.iter().chain(q.iter()).all(|v| v.is_finite()) {
            return Err(CalibError::NonFiniteInput { index, what: "the TCP pose" });
        }
        if !o.centre_in_scanner.iter().all(|v| v.is_finite()) {
            return Err(CalibError::NonFiniteInput { index, what: "the sphere centre" });
        }
    }
    if observations.len() < MIN_POSES {
        return Err(CalibError::TooFewPoses { usable: observations.len(), required: MIN_POSES });
    }
    let mut used = vec![true; observations.len()];
    let mut state = linear_start(observations);
    check_condition(observations, &used, &state)?;
    let mut condition;
    let mut rounds = 0;
    loop {
        let subset: Vec<Observation> = observations.iter().zip(&used).filter(|(_, u)| **u).map(|(o, _)| *o).collect();
        state = refine(&subset, state);
        condition = check_condition(observations, &used, &state)?;
        if rounds == MAX_OUTLIER_ROUNDS || subset.len() <= MIN_POSES {
            break;
        }
        let residuals = residuals_mm(observations, &state);
        let mut kept: Vec<f64> = residuals.iter().zip(&used).filter(|(_, u)| **u).map(|(e, _)| *e).collect();
        kept.sort_by(f64::total_cmp);
        let median = kept[kept.len() / 2];
        let worst = (0..observations.len()).filter(|&i| used[i]).max_by(|&a, &b| residuals[a].total_cmp(&residuals[b]));
        match worst {
            Some(i) if residuals[i] > (OUTLIER_FACTOR * median).max(OUTLIER_FLOOR_MM) => used[i] = false,
            _ => break,
        }
        rounds += 1;
    }
    let residuals = residuals_mm(observations, &state);
    let n_used = used.iter().filter(|u| **u).count();
    let rms_mm =
        (residuals.iter().zip(&used).filter(|(_, u)| **u).map(|(e, _)| e * e).sum::<f64>() / n_used as f64).sqrt();
    let mut reasons = Vec::new();
    if rms_mm.is_nan() || rms_mm > PASS_RMS_MM {
        reasons.push(format!("residual RMS {rms_mm:.3} mm above {PASS_RMS_MM} mm"));
    }
    let (rotation, t, p) = state;
    Ok(HandEyeResult {
        scanner_to_base: Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_rotation_matrix(&rotation)),
        sphere_in_tcp: p,
        residuals_mm: residuals,
        used,
        verdict: Verdict { pass: reasons.is_empty(), rms_mm, condition, reasons },
    })
}

/// Rotation, translation of `base_T_scanner` and the sphere offset.
type State = (Rotation3<f64>, Vector3<f64>, Vector3<f64>);

fn residual(o: &Observation, (r, t, p): &State) -> Vector3<f64> {
    let tcp = &o.tcp_pose;
    r * o.centre_in_scanner.coords + t - (tcp.rotation * p + tcp.translation.vector)
}

fn residuals_mm(observations: &[Observation], state: &State) -> Vec<f64> {
    observations.iter().map(|o| residual(o, state).norm() * 1e3).collect()
}

/// The closed-form start (module step 1).
fn linear_start(observations: &[Observation]) -> State {
    let n = observations.len();
    let mut a = DMatrix::<f64>::zeros(3 * n, 15);
    let mut b = DVector::<f64>::zeros(3 * n);
    for (i, o) in observations.iter().enumerate() {
        let c = o.centre_in_scanner;
        let ri = o.tcp_pose.rotation.to_rotation_matrix();
        for k in 0..3 {
            let row = 3 * i + k;
            for j in 0..3 {
                a[(row, 3 * j + k)] = c[j]; // R[k, j], column-major
                a[(row, 12 + j)] = -ri[(k, j)];
            }
            a[(row, 9 + k)] = 1.0;
            b[row] = o.tcp_pose.translation.vector[k];
        }
    }
    let x = a.svd(true, true).solve(&b, 1e-12).unwrap_or_else(|_| DVector::zeros(15));
    let m = Matrix3::from_column_slice(&x.as_slice()[..9]);
    let rotation = project_to_so3(&m);
    // t and p again with R fixed: t - R_i p = t_i - R c_i.
    let mut a2 = DMatrix::<f64>::zeros(3 * n, 6);
    let mut b2 = DVector::<f64>::zeros(3 * n);
    for (i, o) in observations.iter().enumerate() {
        let ri = o.tcp_pose.rotation.to_rotation_matrix();
        let rhs = o.tcp_pose.translation.vector - rotation * o.centre_in_scanner.coords;
        for k in 0..3 {
            a2[(3 * i + k, k)] = 1.0;
            for j in 0..3 {
                a2[(3 * i + k, 3 + j)] = -ri[(k, j)];
            }
            b2[3 * i + k] = rhs[k];
        }
    }
    let y = a2.svd(true, true).solve(&b2, 1e-12).unwrap_or_else(|_| DVector::zeros(6));
    (rotation, Vector3::new(y[0], y[1], y[2]), Vector3::new(y[3], y[4], y[5]))
}

/// The rotation nearest `m` in the Frobenius norm.
fn project_to_so3(m: &Matrix3<f64>) -> Rotation3<f64> {
    let svd = m.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else { return Rotation3::identity() };
    let mut d = Matrix3::identity();
    if (u * vt).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    Rotation3::from_matrix_unchecked(u * d * vt)
}

/// The refinement's Jacobian (3 rows a pose; columns w, t, p).
fn jacobian(observations: &[Observation], (r, _, _): &State) -> DMatrix<f64> {
    let mut j = DMatrix::<f64>::zeros(3 * observations.len(), 9);
    for (i, o) in observations.iter().enumerate() {
        let rc = r * o.centre_in_scanner.coords;
        let ri = o.tcp_pose.rotation.to_rotation_matrix();
        let skew = -rc.cross_matrix();
        for k in 0..3 {
            for m in 0..3 {
                j[(3 * i + k, m)] = skew[(k, m)];
                j[(3 * i + k, 6 + m)] = -ri[(k, m)];
            }
            j[(3 * i + k, 3 + k)] = 1.0;
        }
    }
    j
}

/// The condition number of the Jacobian over the used poses; [`CalibError::Degenerate`]
/// above [`MAX_CONDITION`], with the likeliest reason.
fn check_condition(observations: &[Observation], used: &[bool], state: &State) -> Result<f64, CalibError> {
    let subset: Vec<Observation> = observations.iter().zip(used).filter(|(_, u)| **u).map(|(o, _)| *o).collect();
    let sv = jacobian(&subset, state).singular_values();
    let (max, min) = (sv.max(), sv.min());
    let condition = if min > 0.0 { max / min } else { f64::INFINITY };
    if condition <= MAX_CONDITION {
        return Ok(condition);
    }
    let first = subset[0].tcp_pose.rotation;
    let spread = subset.iter().map(|o| o.tcp_pose.rotation.angle_to(&first)).fold(0.0, f64::max);
    let centroid = subset.iter().map(|o| o.centre_in_scanner.coords).sum::<Vector3<f64>>() / subset.len() as f64;
    let scatter = subset.iter().fold(Matrix3::zeros(), |m, o| {
        let d = o.centre_in_scanner.coords - centroid;
        m + d * d.transpose()
    });
    let mut spreads: Vec<f64> = scatter.symmetric_eigenvalues().iter().map(|v| v.max(0.0).sqrt()).collect();
    spreads.sort_by(|a, b| b.total_cmp(a));
    let reason = if spread.to_degrees() < 1.0 {
        format!(
            "every pose has the same tool orientation (within {:.2} deg): the sphere's offset cannot be told \
             from the scanner's position; tilt the tool between poses",
            spread.to_degrees()
        )
    } else if spreads[1] < 1e-3 * spreads[0].max(1e-9) {
        "the sphere centres lie on one line: the rotation about it is free; spread the poses over the view".into()
    } else {
        "the poses leave a direction of the solution free; vary position and orientation more".into()
    };
    Err(CalibError::Degenerate { reason, condition, limit: MAX_CONDITION })
}

/// Levenberg-Marquardt from `state` (module step 2).
fn refine(observations: &[Observation], mut state: State) -> State {
    let cost = |s: &State| observations.iter().map(|o| residual(o, s).norm_squared()).sum::<f64>();
    let mut current = cost(&state);
    let mut lambda = 1e-3;
    for _ in 0..LM_ITERATIONS {
        let j = jacobian(observations, &state);
        let mut r = DVector::<f64>::zeros(3 * observations.len());
        for (i, o) in observations.iter().enumerate() {
            r.fixed_rows_mut::<3>(3 * i).copy_from(&residual(o, &state));
        }
        let jtj = j.transpose() * &j;
        let jtr = j.transpose() * &r;
        let mut improved = false;
        while lambda < 1e12 {
            let mut damped = jtj.clone();
            for k in 0..9 {
                damped[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = damped.cholesky().map(|c| c.solve(&(-&jtr))) else {
                lambda *= 10.0;
                continue;
            };
            let w = Vector3::new(step[0], step[1], step[2]);
            let candidate = (
                Rotation3::new(w) * state.0,
                state.1 + Vector3::new(step[3], step[4], step[5]),
                state.2 + Vector3::new(step[6], step[7], step[8]),
            );
            let next = cost(&candidate);
            if next <= current {
                let small = step.norm() < 1e-13 || current - next <= 1e-15 * current.max(1e-30);
                state = candidate;
                current = next;
                lambda = (lambda / 10.0).max(1e-12);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    state
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    fn truth() -> (Isometry3<f64>, Vector3<f64>) {
        let scanner = Isometry3::from_parts(
            Translation3::new(0.52, -0.03, 1.01),
            UnitQuaternion::from_euler_angles(181f64.to_radians(), 1.5f64.to_radians(), -2f64.to_radians()),
        );
        (scanner, Vector3::new(0.004, -0.003, 0.02))
    }

    /// `n` poses around (0.5, 0, 0.35) with tilts up to 35 degrees, centres seen with `sigma` noise.
    fn observations(n: usize, sigma: f64, seed: u64, tilt: bool) -> Vec<Observation> {
        let (scanner, p) = truth();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma).unwrap();
        (0..n)
            .map(|_| {
                let centre = Vector3::new(
                    0.5 + rng.random_range(-0.15..0.15),
                    rng.random_range(-0.1..0.1),
                    0.35 + rng.random_range(-0.1..0.1),
                );
                let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0).normalize();
                let angle = if tilt { rng.random_range(15f64..35.0).to_radians() } else { 0.0 };
                let spin = if tilt { rng.random_range(-1.5..1.5) } else { 0.0 };
                let rotation = UnitQuaternion::from_scaled_axis(axis * angle)
                    * UnitQuaternion::from_scaled_axis(Vector3::z() * spin);
                let tcp = Isometry3::from_parts(Translation3::from(centre - rotation * p), rotation);
                let seen = scanner.inverse_transform_point(&Point3::from(centre));
                let n3 = Vector3::from_fn(|_, _| noise.sample(&mut rng));
                Observation { tcp_pose: tcp, centre_in_scanner: seen + n3 }
            })
            .collect()
    }

    #[test]
    fn recovers_the_scanner_and_the_offset_from_noisy_poses() {
        let (scanner, p) = truth();
        let result = solve(&observations(12, 5e-5, 1, true)).unwrap();
        let (dt, dr) = crate::robot::ik::pose_error(&result.scanner_to_base, &scanner);
        println!("{result}\nerror {:.4} mm, {:.5} deg", dt * 1e3, dr.to_degrees());
        // Centres good to 0.05 mm a axis over +-0.15 m: a few tenths of a mm and of a mrad.
        assert!(dt < 5e-4 && dr.to_degrees() < 0.05, "{dt} m, {dr} rad");
        assert!((result.sphere_in_tcp - p).norm() < 3e-4);
        assert!(result.verdict.pass && result.used.iter().all(|u| *u));
        assert!(result.verdict.condition < MAX_CONDITION / 10.0, "{}", result.verdict.condition);
        let yaml = result.scanner_to_base_yaml().unwrap();
        assert!(yaml.starts_with("scanner_to_base: { xyz: [0.51") && yaml.contains("RMS 0.1"), "{yaml}");
    }

    #[test]
    fn exact_data_is_solved_exactly_by_the_closed_form_start() {
        let (scanner, p) = truth();
        let obs = observations(8, 0.0, 2, true);
        let (r, t, q) = linear_start(&obs);
        assert!((t - scanner.translation.vector).norm() < 1e-9 && (q - p).norm() < 1e-9);
        assert!((r.matrix() - scanner.rotation.to_rotation_matrix().matrix()).norm() < 1e-9);
    }

    #[test]
    fn an_outlier_pose_is_dropped() {
        let mut obs = observations(12, 5e-5, 3, true);
        obs[4].centre_in_scanner.x += 0.01;
        let result = solve(&obs).unwrap();
        assert!(!result.used[4] && result.used.iter().filter(|u| !**u).count() == 1, "{result}");
        assert!(result.residuals_mm[4] > 5.0 && result.verdict.pass, "{result}");
    }

    #[test]
    fn too_few_poses_are_refused() {
        let err = solve(&observations(5, 0.0, 4, true)).unwrap_err();
        assert!(matches!(err, CalibError::TooFewPoses { usable: 5, required: MIN_POSES }), "{err}");
    }

    #[test]
    fn one_tool_orientation_is_refused() {
        let err = solve(&observations(12, 5e-5, 5, false)).unwrap_err();
        println!("{err}");
        let CalibError::Degenerate { reason, condition, .. } = &err else { panic!("{err}") };
        assert!(reason.contains("same tool orientation") && *condition > MAX_CONDITION, "{err}");
    }

    #[test]
    fn collinear_centres_are_refused() {
        let mut obs = observations(12, 5e-5, 6, true);
        let (scanner, p) = truth();
        for (i, o) in obs.iter_mut().enumerate() {
            let centre = Vector3::new(0.35 + 0.03 * i as f64, 0.05, 0.3);
            o.tcp_pose.translation.vector = centre - o.tcp_pose.rotation * p;
            o.centre_in_scanner = scanner.inverse_transform_point(&Point3::from(centre));
        }
        let err = solve(&obs).unwrap_err();
        println!("{err}");
        let CalibError::Degenerate { reason, .. } = &err else { panic!("{err}") };
        assert!(reason.contains("one line"), "{err}");
    }

    #[test]
    fn nan_input_is_refused() {
        let mut obs = observations(8, 0.0, 7, true);
        obs[3].centre_in_scanner.z = f64::NAN;
        assert!(matches!(solve(&obs), Err(CalibError::NonFiniteInput { index: 3, .. })));
    }

    #[test]
    fn a_failed_verdict_writes_nothing() {
        let mut result = solve(&observations(12, 5e-5, 8, true)).unwrap();
        result.verdict.pass = false;
        result.verdict.reasons.push("test".into());
        assert!(matches!(result.scanner_to_base_yaml(), Err(CalibError::VerdictFailed(_))));
    }
}
