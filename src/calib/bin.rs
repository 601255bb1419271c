//! The bin from one scan of it empty: the floor plane (RANSAC, then least squares on the
//! inliers) inside the expected cavity, the rim (the wall tops: the densest horizontal layer
//! above half the depth), and a rectangle fitted to the rim's points: yaw from their principal
//! directions, then refined by a line through each wall top (the wall tops are strips one wall
//! thickness wide; a line fitted through a strip's points runs along its middle), the centre
//! and inner size from the strips' middle lines.

use nalgebra::{Isometry3, Matrix2, Vector2, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::CalibError;
use crate::config::BinConfig;
use crate::geometry::PointCloud;

/// How far the bin may stand from its configured place, m: the search regions grow by this.
pub const SEARCH_MARGIN: f64 = 0.06;
/// The floor is looked for within this height of the configured floor, m.
pub const FLOOR_SEARCH: f64 = 0.03;
/// Floor inliers lie within this of the plane, m (a few sigma of a 0.5 mm depth noise).
pub const FLOOR_THRESHOLD: f64 = 0.002;
/// Rim points lie within this of the rim's height, m.
pub const RIM_BAND: f64 = 0.003;
/// Largest floor tilt accepted, degrees.
pub const MAX_FLOOR_TILT_DEG: f64 = 10.0;
/// Largest difference (m) between the fitted and the configured inner length or width: more
/// means the rectangle fit did not find this bin (a tilted cloud from a scanner pose that is
/// off smears the wall tops into a smaller, turned rectangle).
pub const MAX_SIZE_ERROR: f64 = 0.005;
/// Fewest floor or rim points accepted.
pub const MIN_POINTS: usize = 500;
/// RANSAC samples of the floor plane.
const PLANE_ITERATIONS: usize = 300;
/// Rectangle refinement rounds.
const RECTANGLE_ROUNDS: usize = 4;

/// A bin pose and size, measured or configured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinEstimate {
    /// Centre of the cavity in x, y (base frame), m.
    pub xy: [f64; 2],
    /// Turn about z, degrees.
    pub yaw_deg: f64,
    /// Height of the floor's top at the centre, m.
    pub floor_z: f64,
    /// Height of the wall tops, m.
    pub rim_z: f64,
    /// Inner length (x), width (y) and depth (rim above floor), m.
    pub inner_size: [f64; 3],
}

/// The fitted bin against the configured one.
#[derive(Debug, Clone, PartialEq)]
pub struct BinFit {
    /// What the scan shows.
    pub measured: BinEstimate,
    /// What the config says.
    pub configured: BinEstimate,
    /// The floor's tilt from horizontal, degrees.
    pub floor_tilt_deg: f64,
    /// Floor and rim points used.
    pub floor_points: usize,
    /// Rim points used.
    pub rim_points: usize,
    /// The configured floor thickness, to give the pose of the bin's outer bottom face.
    floor_thickness: f64,
}

impl BinEstimate {
    /// The configured bin as an estimate.
    pub fn of_config(bin: &BinConfig) -> Self {
        let pose = bin.isometry();
        let (lo, hi) = bin.inner_box();
        let centre = pose * nalgebra::center(&lo, &hi);
        let (_, _, yaw) = pose.rotation.euler_angles();
        Self {
            xy: [centre.x, centre.y],
            yaw_deg: yaw.to_degrees(),
            floor_z: (pose * lo).z,
            rim_z: (pose * hi).z,
            inner_size: bin.inner_size,
        }
    }
}

impl BinFit {
    /// Measured minus configured: x, y (m), yaw (deg, wrapped to +-90), floor height (m), inner
    /// size (m).
    pub fn differences(&self) -> ([f64; 2], f64, f64, [f64; 3]) {
        let (m, c) = (&self.measured, &self.configured);
        let yaw = (m.yaw_deg - c.yaw_deg + 90.0).rem_euclid(180.0) - 90.0;
        (
            [m.xy[0] - c.xy[0], m.xy[1] - c.xy[1]],
            yaw,
            m.floor_z - c.floor_z,
            std::array::from_fn(|i| m.inner_size[i] - c.inner_size[i]),
        )
    }

    /// The measured `bin.pose` line for the cell config (centre of the outer bottom face).
    pub fn bin_pose_yaml(&self) -> String {
        let m = &self.measured;
        let z = m.floor_z - self.floor_thickness;
        format!(
            "pose: {{ xyz: [{:.4}, {:.4}, {z:.4}], rpy_deg: [0, 0, {:.3}] }}   # measured by calibrate bin\n",
            m.xy[0], m.xy[1], m.yaw_deg
        )
    }
}

impl std::fmt::Display for BinFit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (m, c) = (&self.measured, &self.configured);
        let ([dx, dy], dyaw, dz, ds) = self.differences();
        let mm = |v: f64| v * 1e3;
        writeln!(f, "              measured       configured     difference")?;
        writeln!(f, "x        {:10.4} m   {:10.4} m   {:+8.2} mm", m.xy[0], c.xy[0], mm(dx))?;
        writeln!(f, "y        {:10.4} m   {:10.4} m   {:+8.2} mm", m.xy[1], c.xy[1], mm(dy))?;
        writeln!(f, "yaw      {:10.3} deg {:10.3} deg {:+8.3} deg", m.yaw_deg, c.yaw_deg, dyaw)?;
        writeln!(f, "floor z  {:10.4} m   {:10.4} m   {:+8.2} mm", m.floor_z, c.floor_z, mm(dz))?;
        for (i, name) in ["length", "width", "depth"].iter().enumerate() {
            writeln!(f, "{name:8} {:10.4} m   {:10.4} m   {:+8.2} mm", m.inner_size[i], c.inner_size[i], mm(ds[i]))?;
        }
        write!(
            f,
            "floor tilt {:.3} deg; {} floor and {} rim points",
            self.floor_tilt_deg, self.floor_points, self.rim_points
        )
    }
}

/// Fits the bin in `cloud` (base frame, the bin empty) near where `bin` says it is.
pub fn fit_bin(cloud: &PointCloud, bin: &BinConfig) -> Result<BinFit, CalibError> {
    super::check_cloud(cloud)?;
    let configured = BinEstimate::of_config(bin);
    let pose = bin.isometry();
    let [l, w, d] = bin.inner_size;
    let t = bin.wall_thickness;
    let local: Vec<Vector3<f64>> =
        cloud.points.iter().map(|p| pose.inverse_transform_point(&p.cast::<f64>()).coords).collect();
    let points: Vec<Vector3<f64>> = cloud.points.iter().map(|p| p.cast::<f64>().coords).collect();

    // Floor: inside the cavity shrunk by the margin, near the configured floor height.
    let shrink = |half: f64| (half - SEARCH_MARGIN).max(half / 2.0);
    let floor_local_z = bin.floor_thickness;
    let floor: Vec<Vector3<f64>> = local
        .iter()
        .zip(&points)
        .filter(|(q, _)| {
            q.x.abs() < shrink(l / 2.0) && q.y.abs() < shrink(w / 2.0) && (q.z - floor_local_z).abs() < FLOOR_SEARCH
        })
        .map(|(_, p)| *p)
        .collect();
    let (normal, offset, floor_points) = fit_floor(&floor)?;
    let floor_tilt_deg = normal.angle(&Vector3::z()).to_degrees();

    // Rim: the densest 1 mm layer above half the depth, within the outer footprint grown by
    // the margin.
    let floor_height = |x: f64, y: f64| (offset - normal.x * x - normal.y * y) / normal.z;
    let above: Vec<&Vector3<f64>> = local
        .iter()
        .zip(&points)
        .filter(|(q, p)| {
            q.x.abs() < l / 2.0 + t + SEARCH_MARGIN
                && q.y.abs() < w / 2.0 + t + SEARCH_MARGIN
                && p.z > floor_height(p.x, p.y) + d / 2.0
        })
        .map(|(_, p)| p)
        .collect();
    let rim_z = densest_layer(&above).ok_or_else(|| CalibError::Bin("no wall tops above half the depth".into()))?;
    let rim: Vec<Vector2<f64>> =
        above.iter().filter(|p| (p.z - rim_z).abs() < RIM_BAND).map(|p| Vector2::new(p.x, p.y)).collect();
    if rim.len() < MIN_POINTS {
        return Err(CalibError::Bin(format!("{} rim points, fewer than {MIN_POINTS}", rim.len())));
    }
    let (centre, yaw, size) = fit_rectangle(&rim, configured.yaw_deg.to_radians(), [l, w], t)?;
    if (0..2).any(|i| (size[i] - [l, w][i]).abs() > MAX_SIZE_ERROR) {
        return Err(CalibError::Bin(format!(
            "the fitted cavity is {:.1} x {:.1} mm, the config's {:.1} x {:.1} mm (more than {:.0} mm apart; the floor \
             tilts {floor_tilt_deg:.2} deg): the scanner pose is off (calibrate the scanner first), the bin is not \
             empty, or it is another bin",
            size[0] * 1e3,
            size[1] * 1e3,
            l * 1e3,
            w * 1e3,
            MAX_SIZE_ERROR * 1e3
        )));
    }
    let floor_z = floor_height(centre.x, centre.y);
    let measured = BinEstimate {
        xy: [centre.x, centre.y],
        yaw_deg: yaw.to_degrees(),
        floor_z,
        rim_z,
        inner_size: [size[0], size[1], rim_z - floor_z],
    };
    Ok(BinFit {
        measured,
        configured,
        floor_tilt_deg,
        floor_points,
        rim_points: rim.len(),
        floor_thickness: bin.floor_thickness,
    })
}

/// RANSAC plane with a near-vertical normal, refined by least squares `z = a x + b y + c`:
/// (unit normal, offset with `n . p = offset`, inliers).
fn fit_floor(points: &[Vector3<f64>]) -> Result<(Vector3<f64>, f64, usize), CalibError> {
    if points.len() < MIN_POINTS {
        return Err(CalibError::Bin(format!(
            "{} points where the floor should be, fewer than {MIN_POINTS}",
            points.len()
        )));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let min_cos = MAX_FLOOR_TILT_DEG.to_radians().cos();
    let mut best = (0, Vector3::z(), 0.0);
    for _ in 0..PLANE_ITERATIONS {
        let [a, b, c] = std::array::from_fn(|_| points[rng.random_range(0..points.len())]);
        let Some(n) = (b - a).cross(&(c - a)).try_normalize(1e-12) else { continue };
        let n = if n.z < 0.0 { -n } else { n };
        if n.z < min_cos {
            continue;
        }
        let offset = n.dot(&a);
        let count = points.iter().filter(|p| (n.dot(p) - offset).abs() < FLOOR_THRESHOLD).count();
        if count > best.0 {
            best = (count, n, offset);
        }
    }
    let (count, n, offset) = best;
    if count < MIN_POINTS {
        return Err(CalibError::Bin(format!("no floor plane: the best had {count} points")));
    }
    let inliers: Vec<&Vector3<f64>> = points.iter().filter(|p| (n.dot(p) - offset).abs() < FLOOR_THRESHOLD).collect();
    let (mut ata, mut atb) = (nalgebra::Matrix3::<f64>::zeros(), Vector3::zeros());
    for p in &inliers {
        let row = Vector3::new(p.x, p.y, 1.0);
        ata += row * row.transpose();
        atb += row * p.z;
    }
    let Some(x) = ata.try_inverse().map(|inv| inv * atb) else { return Ok((n, offset, inliers.len())) };
    // z = a x + b y + c  <=>  (-a, -b, 1) . p = c
    let raw = Vector3::new(-x[0], -x[1], 1.0);
    let norm = raw.norm();
    Ok((raw / norm, x[2] / norm, inliers.len()))
}

/// The middle of the most populated 1 mm height bin, refined to the median of its points.
fn densest_layer(points: &[&Vector3<f64>]) -> Option<f64> {
    let lo = points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    if !lo.is_finite() {
        return None;
    }
    let mut counts = std::collections::HashMap::<i64, usize>::new();
    for p in points {
        *counts.entry(((p.z - lo) / 1e-3).floor() as i64).or_default() += 1;
    }
    let (&bin, _) = counts.iter().max_by_key(|(k, c)| (**c, -**k))?;
    let mid = lo + (bin as f64 + 0.5) * 1e-3;
    let mut near: Vec<f64> = points.iter().map(|p| p.z).filter(|z| (z - mid).abs() < RIM_BAND).collect();
    near.sort_by(f64::total_cmp);
    near.get(near.len() / 2).copied()
}

/// The rectangle of wall-top strips (inner size `inner`, strip width `t`) through `rim`:
/// (centre, yaw near `yaw_hint`, inner size).
fn fit_rectangle(
    rim: &[Vector2<f64>],
    yaw_hint: f64,
    inner: [f64; 2],
    t: f64,
) -> Result<(Vector2<f64>, f64, [f64; 2]), CalibError> {
    let n = rim.len() as f64;
    let mut centre = rim.iter().sum::<Vector2<f64>>() / n;
    let cov = rim.iter().fold(Matrix2::zeros(), |m, p| m + (p - centre) * (p - centre).transpose()) / n;
    let eigen = cov.symmetric_eigen();
    let major = eigen.eigenvectors.column(eigen.eigenvalues.imax()).into_owned();
    let mut yaw = major.y.atan2(major.x);
    // The long axis is the bin's x when its length is the larger size; pick the turn nearest the hint.
    if inner[1] > inner[0] {
        yaw += std::f64::consts::FRAC_PI_2;
    }
    for k in -2..=2 {
        let candidate = yaw + k as f64 * std::f64::consts::PI;
        if (candidate - yaw_hint).abs() <= std::f64::consts::FRAC_PI_2 {
            yaw = candidate;
            break;
        }
    }
    let mut size = inner;
    let (ho, wo) = (inner[0] / 2.0 + t, inner[1] / 2.0 + t);
    for _ in 0..RECTANGLE_ROUNDS {
        let (s, c) = yaw.sin_cos();
        let to_local = |p: &Vector2<f64>| {
            let d = p - centre;
            Vector2::new(c * d.x + s * d.y, -s * d.x + c * d.y)
        };
        let local: Vec<Vector2<f64>> = rim.iter().map(to_local).collect();
        // Per side: points along its middle stretch, (coordinate across, coordinate along).
        let mut turns = Vec::new();
        let mut across = [[0.0; 2]; 2];
        for (axis, half_other) in [(0usize, inner[1] / 2.0), (1, inner[0] / 2.0)] {
            for (k, sign) in [(0usize, 1.0), (1, -1.0)] {
                let strip: Vec<(f64, f64)> = local
                    .iter()
                    .filter(|q| {
                        let (a, b) = if axis == 0 { (q.x, q.y) } else { (q.y, q.x) };
                        let outer = if axis == 0 { ho } else { wo };
                        a * sign > outer - 2.0 * t - 0.01 && a * sign < outer + 0.01 && b.abs() < half_other - t
                    })
                    .map(|q| if axis == 0 { (q.x, q.y) } else { (q.y, q.x) })
                    .collect();
                if strip.len() < 20 {
                    return Err(CalibError::Bin(format!(
                        "wall {} {} has {} rim points",
                        ["x", "y"][axis],
                        ["+", "-"][k],
                        strip.len()
                    )));
                }
                // across = a0 + a1 * along
                let m = strip.len() as f64;
                let (ma, mb) = (strip.iter().map(|s| s.0).sum::<f64>() / m, strip.iter().map(|s| s.1).sum::<f64>() / m);
                let sab: f64 = strip.iter().map(|s| (s.0 - ma) * (s.1 - mb)).sum();
                let sbb: f64 = strip.iter().map(|s| (s.1 - mb).powi(2)).sum();
                let slope = if sbb > 0.0 { sab / sbb } else { 0.0 };
                // x walls: u = X - s tan(d)  -> d = -atan(slope); y walls: v = Y + s tan(d).
                let turn = if axis == 0 { -slope.atan() } else { slope.atan() };
                turns.push((turn, m));
                across[axis][k] = ma;
            }
        }
        let weight: f64 = turns.iter().map(|t| t.1).sum();
        yaw += turns.iter().map(|(d, m)| d * m).sum::<f64>() / weight;
        let shift = Vector2::new((across[0][0] + across[0][1]) / 2.0, (across[1][0] + across[1][1]) / 2.0);
        centre += Vector2::new(c * shift.x - s * shift.y, s * shift.x + c * shift.y);
        size = [across[0][0] - across[0][1] - t, across[1][0] - across[1][1] - t];
    }
    Ok((centre, yaw, size))
}

/// The configured bin moved by `dx`, `dy` (m) and turned by `dyaw_deg` about its centre: for
/// tests and simulated checks.
pub fn moved_bin(bin: &BinConfig, dx: f64, dy: f64, dyaw_deg: f64) -> BinConfig {
    let pose = bin.isometry();
    let turned = Isometry3::translation(pose.translation.x + dx, pose.translation.y + dy, pose.translation.z)
        * nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, dyaw_deg.to_radians())
        * pose.rotation;
    BinConfig { pose: crate::geometry::PoseSpec::from_isometry(&turned), ..*bin }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_cell;
    use nalgebra::Point3;

    /// A noiseless synthetic scan of a bin: floor and wall tops on a 1.5 mm grid, plus the table.
    fn synthetic(bin: &BinConfig) -> PointCloud {
        let pose = bin.isometry();
        let [l, w, d] = bin.inner_size;
        let (t, f) = (bin.wall_thickness, bin.floor_thickness);
        let mut points = Vec::new();
        let step = 0.0015;
        let (nx, ny) = (((l / 2.0 + t + 0.1) / step) as i32, ((w / 2.0 + t + 0.1) / step) as i32);
        for i in -nx..=nx {
            for j in -ny..=ny {
                let (x, y) = (i as f64 * step, j as f64 * step);
                let z = if x.abs() < l / 2.0 && y.abs() < w / 2.0 {
                    f
                } else if x.abs() < l / 2.0 + t && y.abs() < w / 2.0 + t {
                    f + d
                } else {
                    0.0
                };
                points.push((pose * Point3::new(x, y, z)).cast::<f32>());
            }
        }
        PointCloud::from_points(points)
    }

    #[test]
    fn a_moved_bin_is_found_in_a_synthetic_scan() {
        let cell = load_cell(None).unwrap();
        let real = moved_bin(&cell.bin, 0.03, -0.02, 3.0);
        let fit = fit_bin(&synthetic(&real), &cell.bin).unwrap();
        println!("{fit}");
        let ([dx, dy], dyaw, dz, ds) = fit.differences();
        assert!((dx - 0.03).abs() < 1e-3 && (dy + 0.02).abs() < 1e-3, "{dx} {dy}");
        assert!((dyaw - 3.0).abs() < 0.1 && dz.abs() < 1e-4, "{dyaw} {dz}");
        assert!(ds.iter().all(|v| v.abs() < 2e-3), "{ds:?}");
        assert!(fit.bin_pose_yaml().contains("rpy_deg: [0, 0, 3.0"), "{}", fit.bin_pose_yaml());
    }

    #[test]
    fn a_bin_of_another_size_is_refused() {
        let cell = load_cell(None).unwrap();
        let mut bigger = cell.bin.clone();
        bigger.inner_size[1] += 0.02;
        let err = fit_bin(&synthetic(&bigger), &cell.bin).unwrap_err().to_string();
        // The synthetic grid's 1.5 mm pitch rounds the fitted length to 401 mm.
        assert!(
            err.contains("the fitted cavity is 40") && err.contains(" x 320.0 mm, the config's 400.0 x 300.0"),
            "{err}"
        );
    }

    #[test]
    fn no_bin_no_fit() {
        let cell = load_cell(None).unwrap();
        let flat: Vec<Point3<f32>> = (0..100)
            .flat_map(|i| (0..100).map(move |j| Point3::new(0.3 + i as f32 * 0.004, -0.2 + j as f32 * 0.004, 0.0)))
            .collect();
        let err = fit_bin(&PointCloud::from_points(flat), &cell.bin).unwrap_err();
        assert!(matches!(err, CalibError::Bin(_)), "{err}");
        assert!(matches!(fit_bin(&PointCloud::default(), &cell.bin), Err(CalibError::EmptyCloud)));
    }
}
