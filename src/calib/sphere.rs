//! A sphere of known radius near an expected centre: RANSAC on three-point samples (three
//! surface points and the radius give two candidate centres), then Gauss-Newton on the centre
//! over the inliers, minimising `sum_i (|p_i - c| - r)^2`.

use nalgebra::{Matrix3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{CalibError, CalibrationConfig};
use crate::geometry::PointCloud;

/// Gauss-Newton rounds (each re-selects the inliers at the current centre).
const REFINE_ROUNDS: usize = 10;
/// Gauss-Newton stops when the centre moves less than this, m.
const REFINE_TOLERANCE: f64 = 1e-9;
/// The inliers' own best-fitting sphere may differ in radius by this fraction of the known
/// one: a 40 mm target seen over a 70-degree cap with 0.5 mm noise fits its radius to a few
/// tenths of a millimetre (5% is 1 mm on it), while a plane or a sphere of another size that
/// touches the model over enough points gives a radius off by far more.
const RADIUS_TOLERANCE: f64 = 0.05;
/// Largest inlier RMS as a fraction of the inlier threshold. The threshold is three sigma of
/// the depth noise, so a real sphere's residuals have an RMS of at most a third of it; the
/// points of a wrong shape that only pass through the band around the model spread evenly
/// over it, an RMS of 1/sqrt(3) = 0.58 of it. (In simulation: 0.36 mm on the sphere, 0.8 mm for
/// a 40 mm model laid over a 25 mm sphere between the fingers, at a 1.5 mm threshold.)
const MAX_RMS_FRACTION: f64 = 0.45;
/// Largest angle (deg) between the found cap's middle and the direction to the viewpoint. A
/// scanner sees a cap about its line of sight, turned by at most the projector's shadowing
/// (its baseline is a quarter of the distance: about 15 degrees).
const MAX_CAP_TURN_DEG: f64 = 30.0;

/// What to look for and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereSearch {
    /// Known radius, m.
    pub radius: f64,
    /// Where the centre is expected, in the cloud's frame.
    pub expected: Point3<f64>,
    /// Largest distance of the centre from `expected`, m.
    pub search_radius: f64,
    /// Largest distance of an inlier from the surface, m.
    pub inlier_threshold: f64,
    /// RANSAC samples.
    pub iterations: usize,
    /// Fewest inliers accepted.
    pub min_inliers: usize,
    /// Seed of the sampling.
    pub seed: u64,
    /// Where the scanner is, in the cloud's frame, when known: the found cap must face it.
    pub viewpoint: Option<Point3<f64>>,
}

impl SphereSearch {
    /// The search of `config` around `expected`.
    pub fn from_config(config: &CalibrationConfig, expected: Point3<f64>) -> Self {
        Self {
            radius: config.sphere_radius(),
            expected,
            search_radius: config.search_radius,
            inlier_threshold: config.inlier_threshold,
            iterations: config.ransac_iterations,
            min_inliers: config.min_inliers,
            seed: config.seed,
            viewpoint: None,
        }
    }
}

/// A found sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereFit {
    /// Centre in the cloud's frame, m.
    pub centre: Point3<f64>,
    /// Points within the inlier threshold of the fitted surface.
    pub inliers: usize,
    /// RMS distance of the inliers from the fitted surface, m.
    pub rms: f64,
    /// Radius of the inliers' own best sphere (any radius), m: a check on the known one.
    pub free_radius: f64,
}

/// Finds the sphere `search` describes in `cloud`. Refuses an empty cloud and one with any
/// non-finite point ([`CalibError::NonFinitePoints`]); [`CalibError::NoSphere`] when no
/// candidate near the expected centre has `min_inliers` points on it,
/// [`CalibError::TooFewInliers`] when the refined sphere has too few.
pub fn find_sphere(cloud: &PointCloud, search: &SphereSearch) -> Result<SphereFit, CalibError> {
    super::check_cloud(cloud)?;
    let r = search.radius;
    let reach = search.search_radius + r + search.inlier_threshold;
    let near: Vec<Vector3<f64>> = cloud
        .points
        .iter()
        .map(|p| p.cast::<f64>().coords)
        .filter(|p| (p - search.expected.coords).norm() <= reach)
        .collect();
    let no_sphere = |best_inliers| CalibError::NoSphere {
        diameter_mm: 2e3 * r,
        search_mm: 1e3 * search.search_radius,
        expected: search.expected.coords.into(),
        points_near: near.len(),
        best_inliers,
    };
    if near.len() < search.min_inliers.max(3) {
        return Err(no_sphere(0));
    }
    let count =
        |c: &Vector3<f64>| near.iter().filter(|p| ((*p - c).norm() - r).abs() <= search.inlier_threshold).count();
    let mut rng = ChaCha8Rng::seed_from_u64(search.seed);
    let mut best: Option<(usize, Vector3<f64>)> = None;
    for _ in 0..search.iterations {
        let sample: [usize; 3] = std::array::from_fn(|_| rng.random_range(0..near.len()));
        for c in centres_through(&near[sample[0]], &near[sample[1]], &near[sample[2]], r).into_iter().flatten() {
            if (c - search.expected.coords).norm() > search.search_radius {
                continue;
            }
            let n = count(&c);
            if best.is_none_or(|(b, _)| n > b) {
                best = Some((n, c));
            }
        }
    }
    let Some((best_inliers, start)) = best else { return Err(no_sphere(0)) };
    if best_inliers < search.min_inliers {
        return Err(no_sphere(best_inliers));
    }
    let centre = refine(&near, start, r, search.inlier_threshold);
    let on: Vec<f64> =
        near.iter().map(|p| (p - centre).norm() - r).filter(|d| d.abs() <= search.inlier_threshold).collect();
    if on.len() < search.min_inliers {
        return Err(CalibError::TooFewInliers { found: on.len(), required: search.min_inliers });
    }
    if (centre - search.expected.coords).norm() > search.search_radius {
        return Err(no_sphere(on.len()));
    }
    // Another shape can touch a sphere of radius r over enough points (a plane, a larger or
    // smaller sphere): the inliers' own best sphere must have about the same radius.
    let inliers: Vec<Vector3<f64>> =
        near.iter().filter(|p| ((*p - centre).norm() - r).abs() <= search.inlier_threshold).copied().collect();
    let free = match free_radius(&inliers) {
        Some(free) if (free - r).abs() <= RADIUS_TOLERANCE * r => free,
        _ => return Err(no_sphere(on.len())),
    };
    // A scanner sees the cap of a sphere that faces it: the inliers' mean direction from the
    // centre points at the viewpoint.
    if let Some(viewpoint) = search.viewpoint {
        let mean = inliers.iter().map(|p| (p - centre).normalize()).sum::<Vector3<f64>>();
        if mean.angle(&(viewpoint.coords - centre)).to_degrees() > MAX_CAP_TURN_DEG {
            return Err(no_sphere(on.len()));
        }
    }
    let rms = (on.iter().map(|d| d * d).sum::<f64>() / on.len() as f64).sqrt();
    if rms > MAX_RMS_FRACTION * search.inlier_threshold {
        return Err(no_sphere(on.len()));
    }
    Ok(SphereFit { centre: centre.into(), inliers: on.len(), rms, free_radius: free })
}

/// The radius of the sphere (any size) that fits `points` best, algebraically:
/// `|p|^2 = 2 c . p + k` with `r^2 = k + |c|^2`, about the points' mean for conditioning.
fn free_radius(points: &[Vector3<f64>]) -> Option<f64> {
    if points.len() < 4 {
        return None;
    }
    let mean = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let (mut ata, mut atb) = (nalgebra::Matrix4::<f64>::zeros(), nalgebra::Vector4::<f64>::zeros());
    for p in points {
        let q = p - mean;
        let row = nalgebra::Vector4::new(2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0);
        ata += row * row.transpose();
        atb += row * q.norm_squared();
    }
    let x = ata.try_inverse()? * atb;
    let r2 = x[3] + x.fixed_rows::<3>(0).norm_squared();
    (r2 > 0.0 && r2.is_finite()).then(|| r2.sqrt())
}

/// The (up to two) centres of spheres of radius `r` through three points.
fn centres_through(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>, r: f64) -> [Option<Vector3<f64>>; 2] {
    let (u, v) = (b - a, c - a);
    let n = u.cross(&v);
    let n2 = n.norm_squared();
    if n2 < 1e-16 {
        return [None, None];
    }
    // Circumcentre of the triangle.
    let o = a + (v.cross(&n) * u.norm_squared() + n.cross(&u) * v.norm_squared()) / (2.0 * n2);
    let rho2 = (o - a).norm_squared();
    if rho2 > r * r {
        return [None, None];
    }
    let h = (r * r - rho2).sqrt() * n / n2.sqrt();
    [Some(o + h), Some(o - h)]
}

/// Gauss-Newton on the centre at the known radius over the points within `threshold` of the
/// current sphere.
fn refine(points: &[Vector3<f64>], start: Vector3<f64>, r: f64, threshold: f64) -> Vector3<f64> {
    let mut c = start;
    for _ in 0..REFINE_ROUNDS {
        let (mut jtj, mut jtr) = (Matrix3::zeros(), Vector3::zeros());
        for p in points {
            let d = p - c;
            let dist = d.norm();
            let residual = dist - r;
            if residual.abs() > threshold || dist < 1e-12 {
                continue;
            }
            // d(|p - c| - r)/dc = -(p - c)^T / |p - c|
            let j = -d / dist;
            jtj += j * j.transpose();
            jtr += j * residual;
        }
        let Some(step) = jtj.try_inverse().map(|inv| -(inv * jtr)) else { break };
        c += step;
        if step.norm() < REFINE_TOLERANCE {
            break;
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, Normal};

    /// A noisy cap (the half facing -z, as a scanner above sees it) of a sphere at `centre`.
    fn cap(centre: Vector3<f64>, r: f64, n: usize, sigma: f64, seed: u64) -> Vec<Point3<f32>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma).unwrap();
        (0..n)
            .map(|_| {
                let (theta, phi) = (rng.random_range(0.0..1.2f64), rng.random_range(0.0..std::f64::consts::TAU));
                let dir = Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), -theta.cos());
                Point3::from((centre + dir * (r + noise.sample(&mut rng))).cast::<f32>())
            })
            .collect()
    }

    fn search(expected: Vector3<f64>) -> SphereSearch {
        SphereSearch::from_config(&CalibrationConfig::default(), expected.into())
    }

    #[test]
    fn finds_a_noisy_cap_among_clutter() {
        let centre = Vector3::new(0.1, -0.05, 0.8);
        let mut points = cap(centre, 0.02, 1500, 0.0005, 1);
        // A plane under it and a box-like clutter beside it.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..3000 {
            points.push(Point3::new(rng.random_range(0.0..0.2), rng.random_range(-0.15..0.05), 0.85));
            points.push(Point3::new(
                rng.random_range(0.12..0.16),
                rng.random_range(-0.1..0.0),
                rng.random_range(0.7..0.85),
            ));
        }
        let fit =
            find_sphere(&PointCloud::from_points(points), &search(centre + Vector3::new(0.03, 0.02, -0.02))).unwrap();
        let error = (fit.centre.coords - centre).norm();
        assert!(error < 1e-4, "centre off by {:.3} mm", error * 1e3);
        assert!(fit.inliers >= 1400 && fit.rms < 0.0007, "{fit:?}");
    }

    #[test]
    fn a_sphere_of_another_size_is_not_found() {
        let centre = Vector3::new(0.0, 0.0, 0.8);
        let cloud = PointCloud::from_points(cap(centre, 0.035, 1500, 0.0003, 3));
        assert!(matches!(find_sphere(&cloud, &search(centre)), Err(CalibError::NoSphere { .. })));
        let smaller = PointCloud::from_points(cap(centre, 0.0125, 1500, 0.0003, 3));
        assert!(matches!(find_sphere(&smaller, &search(centre)), Err(CalibError::NoSphere { .. })));
        let plane: Vec<Point3<f32>> =
            (0..80).flat_map(|i| (0..80).map(move |j| Point3::new(i as f32 * 7e-4, j as f32 * 7e-4, 0.8))).collect();
        let err = find_sphere(&PointCloud::from_points(plane), &search(centre)).unwrap_err();
        assert!(matches!(err, CalibError::NoSphere { .. }), "a flat patch is no sphere: {err}");
    }

    #[test]
    fn a_sphere_far_from_the_expected_place_is_not_found() {
        let centre = Vector3::new(0.0, 0.0, 0.8);
        let cloud = PointCloud::from_points(cap(centre, 0.02, 1500, 0.0003, 4));
        let err = find_sphere(&cloud, &search(centre + Vector3::new(0.3, 0.0, 0.0))).unwrap_err();
        assert!(matches!(err, CalibError::NoSphere { points_near: 0, .. }), "{err}");
    }

    #[test]
    fn a_cap_that_does_not_face_the_scanner_is_refused() {
        let centre = Vector3::new(0.0, 0.0, 0.8);
        let cloud = PointCloud::from_points(cap(centre, 0.02, 1500, 0.0003, 7));
        let facing = SphereSearch { viewpoint: Some(Point3::origin()), ..search(centre) };
        let fit = find_sphere(&cloud, &facing).unwrap();
        assert!((fit.free_radius - 0.02).abs() < 5e-4, "{fit:?}");
        let behind = SphereSearch { viewpoint: Some(Point3::new(0.0, 0.0, 2.0)), ..search(centre) };
        assert!(matches!(find_sphere(&cloud, &behind), Err(CalibError::NoSphere { .. })));
    }

    #[test]
    fn empty_and_nan_clouds_are_refused() {
        let centre = Vector3::new(0.0, 0.0, 0.8);
        assert!(matches!(find_sphere(&PointCloud::default(), &search(centre)), Err(CalibError::EmptyCloud)));
        let mut points = cap(centre, 0.02, 500, 0.0003, 5);
        points[7].y = f32::NAN;
        points[9].z = f32::INFINITY;
        let err = find_sphere(&PointCloud::from_points(points), &search(centre)).unwrap_err();
        assert!(matches!(err, CalibError::NonFinitePoints { count: 2, first: 7 }), "{err}");
    }

    #[test]
    fn too_few_points_on_the_sphere() {
        let centre = Vector3::new(0.0, 0.0, 0.8);
        let cloud = PointCloud::from_points(cap(centre, 0.02, 120, 0.0003, 6));
        let err = find_sphere(&cloud, &search(centre)).unwrap_err();
        assert!(matches!(err, CalibError::NoSphere { .. } | CalibError::TooFewInliers { .. }), "{err}");
    }

    #[test]
    fn three_points_give_both_centres() {
        let r = 0.02;
        let [a, b, c] = [Vector3::x(), Vector3::y(), -Vector3::x()].map(|v| v * 0.015);
        let centres = centres_through(&a, &b, &c, r);
        for centre in centres.into_iter().flatten() {
            for p in [a, b, c] {
                assert!(((p - centre).norm() - r).abs() < 1e-12);
            }
        }
        assert!(centres_through(&a, &b, &c, 0.01).iter().all(Option::is_none), "circumradius above r");
    }
}
