//! Point sampling: uniform points on a mesh surface, voxel averaging (open3d's
//! `voxel_down_sample`) and farthest-point sampling.

use std::collections::HashMap;

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::TriMesh;

/// `count` points spread uniformly over the surface of `mesh` (area-weighted triangles,
/// uniform barycentric coordinates), reproducible from `seed`.
pub fn sample_surface(mesh: &TriMesh, count: usize, seed: u64) -> Vec<Point3<f32>> {
    let mut cumulative = Vec::with_capacity(mesh.triangles.len());
    let mut total = 0.0_f64;
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t).map(|p| p.cast::<f64>());
        total += (b - a).cross(&(c - a)).norm() / 2.0;
        cumulative.push(total);
    }
    if total <= 0.0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let target = rng.random::<f64>() * total;
            let t = cumulative.partition_point(|&c| c < target).min(cumulative.len() - 1);
            let [a, b, c] = mesh.corners(t).map(|p| p.cast::<f64>());
            let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            (a + (b - a) * u + (c - a) * v).cast()
        })
        .collect()
}

/// The integer cell of `p` in a grid of `voxel` edges.
pub fn voxel_key(p: &Point3<f32>, voxel: f32) -> [i32; 3] {
    [0, 1, 2].map(|i| (p[i] / voxel).floor() as i32)
}

/// One point per occupied voxel, the mean of the points in it (open3d's
/// `voxel_down_sample`), in the order voxels are first met. Non-finite points are skipped.
pub fn voxel_down_sample(points: &[Point3<f32>], voxel: f32) -> Vec<Point3<f32>> {
    let mut slots: HashMap<[i32; 3], usize> = HashMap::with_capacity(points.len() / 2);
    let mut sums: Vec<([f64; 3], u32)> = Vec::new();
    for p in points.iter().filter(|p| p.iter().all(|c| c.is_finite())) {
        let slot = *slots.entry(voxel_key(p, voxel)).or_insert_with(|| {
            sums.push(([0.0; 3], 0));
            sums.len() - 1
        });
        let (sum, n) = &mut sums[slot];
        for i in 0..3 {
            sum[i] += f64::from(p[i]);
        }
        *n += 1;
    }
    sums.iter().map(|(s, n)| Point3::new(s[0], s[1], s[2]).map(|c| (c / f64::from(*n)) as f32)).collect()
}

/// Indices of `count` points chosen by farthest-point sampling, starting from point 0: each
/// next point is the one farthest from all chosen so far.
pub fn farthest_point_indices(points: &[Point3<f32>], count: usize) -> Vec<usize> {
    let count = count.min(points.len());
    let mut chosen = Vec::with_capacity(count);
    if count == 0 {
        return chosen;
    }
    let mut distance = vec![f32::INFINITY; points.len()];
    let mut next = 0;
    for _ in 0..count {
        chosen.push(next);
        let last = points[next];
        let mut best = (0, -1.0_f32);
        for (i, p) in points.iter().enumerate() {
            let d = (p - last).norm_squared().min(distance[i]);
            distance[i] = d;
            if d > best.1 {
                best = (i, d);
            }
        }
        next = best.0;
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    #[test]
    fn surface_samples_lie_on_the_faces_in_proportion_to_their_area() {
        let mesh = cuboid([0.1, 0.05, 0.01], [0.0; 3]);
        let points = sample_surface(&mesh, 4000, 7);
        let on_face = |p: &Point3<f32>| {
            ((p.x.abs() - 0.1).abs() < 1e-5) || ((p.y.abs() - 0.05).abs() < 1e-5) || ((p.z.abs() - 0.01).abs() < 1e-5)
        };
        assert!(points.iter().all(on_face));
        // The two large faces (0.2 x 0.1) hold 0.04 / 0.052 of the area.
        let top_bottom = points.iter().filter(|p| (p.z.abs() - 0.01).abs() < 1e-5).count() as f64 / 4000.0;
        assert!((top_bottom - 0.04 / 0.052).abs() < 0.03, "{top_bottom}");
        assert_eq!(points, sample_surface(&mesh, 4000, 7), "reproducible");
    }

    #[test]
    fn voxels_average_their_points_and_skip_nan() {
        let points = [
            Point3::new(0.001, 0.001, 0.001),
            Point3::new(0.003, 0.001, 0.001),
            Point3::new(0.012, 0.0, 0.0),
            Point3::new(f32::NAN, 0.0, 0.0),
        ];
        let down = voxel_down_sample(&points, 0.01);
        assert_eq!(down.len(), 2);
        assert!((down[0] - Point3::new(0.002, 0.001, 0.001)).norm() < 1e-7);
    }

    #[test]
    fn farthest_points_spread_out() {
        let line: Vec<_> = (0..=100).map(|i| Point3::new(i as f32 / 100.0, 0.0, 0.0)).collect();
        let picked = farthest_point_indices(&line, 3);
        assert_eq!(picked, vec![0, 100, 50]);
    }
}
