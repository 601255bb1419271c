//! Per-point normals by principal component analysis of each point's k nearest neighbours
//! (the eigenvector of the smallest covariance eigenvalue), oriented toward a viewpoint.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use rayon::prelude::*;

use super::knn::KnnIndex;

/// A point's estimated normal and its surface variation `l0 / (l0 + l1 + l2)` (0 on a plane,
/// 1/3 for isotropic scatter), which tells flat neighbourhoods from edges and noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalEstimate {
    /// Unit normal, flipped to face the viewpoint.
    pub normal: Vector3<f32>,
    /// Surface variation `l0 / (l0 + l1 + l2)` of the neighbourhood, from 0 (plane) to 1/3 (scatter); 1 when no normal could be fitted.
    pub variation: f32,
}

/// Normals of `points` from their `k` nearest neighbours in `index` (built over the same
/// points), each flipped to face `viewpoint`. Points that are not finite, or have fewer than
/// three finite neighbours, get the unit vector toward the viewpoint and variation 1.
pub fn estimate_normals(
    points: &[Point3<f32>],
    index: &KnnIndex,
    k: usize,
    viewpoint: &Point3<f32>,
) -> Vec<NormalEstimate> {
    points.par_iter().map(|p| estimate_one(p, points, index, k, viewpoint)).collect()
}

/// [`estimate_normals`] building its own index.
pub fn estimate_normals_of(points: &[Point3<f32>], k: usize, viewpoint: &Point3<f32>) -> Vec<NormalEstimate> {
    match KnnIndex::new(points) {
        Ok(index) => estimate_normals(points, &index, k, viewpoint),
        Err(_) => points.iter().map(|p| fallback(p, viewpoint)).collect(),
    }
}

fn fallback(p: &Point3<f32>, viewpoint: &Point3<f32>) -> NormalEstimate {
    let towards = (viewpoint - p).try_normalize(1e-12).unwrap_or_else(Vector3::z);
    NormalEstimate {
        normal: if towards.iter().all(|c| c.is_finite()) { towards } else { Vector3::z() },
        variation: 1.0,
    }
}

fn estimate_one(
    p: &Point3<f32>,
    points: &[Point3<f32>],
    index: &KnnIndex,
    k: usize,
    viewpoint: &Point3<f32>,
) -> NormalEstimate {
    let neighbours = index.nearest(p, k.max(3));
    if neighbours.len() < 3 {
        return fallback(p, viewpoint);
    }
    // Accumulate in f64 about the first neighbour so large coordinates lose no precision.
    let origin = points[neighbours[0].index].cast::<f64>();
    let n = neighbours.len() as f64;
    let mut mean = Vector3::zeros();
    let mut second = Matrix3::zeros();
    for nb in &neighbours {
        let d = points[nb.index].cast::<f64>() - origin;
        mean += d;
        second += d * d.transpose();
    }
    mean /= n;
    let covariance = second / n - mean * mean.transpose();
    let eigen = SymmetricEigen::new(covariance);
    let (smallest, _) =
        eigen.eigenvalues.iter().enumerate().fold((0, f64::INFINITY), |b, (i, &v)| if v < b.1 { (i, v) } else { b });
    let total: f64 = eigen.eigenvalues.iter().map(|v| v.max(0.0)).sum();
    let mut normal: Vector3<f32> = eigen.eigenvectors.column(smallest).into_owned().cast();
    if !normal.iter().all(|c| c.is_finite()) || normal.norm() < 0.5 {
        return fallback(p, viewpoint);
    }
    normal.normalize_mut();
    if normal.dot(&(viewpoint - p)) < 0.0 {
        normal = -normal;
    }
    let variation = if total > 0.0 { (eigen.eigenvalues[smallest].max(0.0) / total) as f32 } else { 0.0 };
    NormalEstimate { normal, variation }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_tilted_plane_gets_its_normal_facing_the_viewpoint() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let normal = Vector3::new(0.3, -0.2, 1.0).normalize();
        let u = normal.cross(&Vector3::x()).normalize();
        let v = normal.cross(&u);
        let points: Vec<Point3<f32>> = (0..800)
            .map(|_| {
                let (a, b) = (rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1));
                Point3::from(u * a + v * b + normal * rng.random_range(-2e-4..2e-4)) + Vector3::new(0.5, 0.0, 0.1)
            })
            .collect();
        for (viewpoint, sign) in [(Point3::new(0.5, 0.0, 1.0), 1.0), (Point3::new(0.5, 0.0, -1.0), -1.0)] {
            let normals = estimate_normals_of(&points, 16, &viewpoint);
            for e in &normals {
                assert!(e.normal.dot(&(normal * sign)) > 0.99, "{:?} vs {:?}", e.normal, normal * sign);
                assert!(e.variation < 0.01);
            }
        }
    }

    #[test]
    fn a_sphere_seen_from_outside_gets_outward_radial_normals() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let centre = Vector3::new(0.4, 0.1, 0.05);
        let radius = 0.04;
        // The cap a scanner 1 m above sees: every point whose outward normal faces the viewpoint.
        let viewpoint = Point3::new(0.4, 0.1, 1.0);
        let points: Vec<Point3<f32>> = (0..6000)
            .filter_map(|_| {
                let d = Vector3::new(rng.random::<f32>() - 0.5, rng.random::<f32>() - 0.5, rng.random::<f32>() - 0.5);
                let d = d.try_normalize(1e-6)?;
                let p = Point3::from(centre + d * radius);
                (d.dot(&(viewpoint - p)) > 0.2).then_some(p)
            })
            .collect();
        let normals = estimate_normals_of(&points, 12, &viewpoint);
        let mut worst = 1.0_f32;
        for (p, e) in points.iter().zip(&normals) {
            let radial = (p.coords - centre).normalize();
            worst = worst.min(e.normal.dot(&radial));
        }
        assert!(worst > 0.97, "worst cosine to the radial direction {worst}");
    }

    #[test]
    fn isolated_and_nan_points_fall_back_to_the_view_direction() {
        let points = [Point3::new(0.0, 0.0, 0.0), Point3::new(f32::NAN, 0.0, 0.0)];
        let viewpoint = Point3::new(0.0, 0.0, 2.0);
        let normals = estimate_normals_of(&points, 8, &viewpoint);
        assert_eq!(normals[0].normal, Vector3::z());
        assert_eq!(normals[0].variation, 1.0);
        assert!(normals[1].normal.iter().all(|c| c.is_finite()));
    }
}
