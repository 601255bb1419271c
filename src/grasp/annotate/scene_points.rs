//! The scene model the collision labels test against: points sampled on every object's
//! surface at its pose and on the bin's floor and walls (graspnetAPI tests the evaluation
//! gripper against the scene's model points the same way), and a uniform grid for radius
//! queries around grasp points.

use std::collections::HashMap;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::config::BinConfig;
use crate::geometry::TriMesh;
use crate::geometry::sampling::{sample_surface, voxel_down_sample, voxel_key};
use crate::geometry::shapes::cuboid;

/// Surface samples drawn per model point before voxel averaging, for even coverage.
const OVERSAMPLE: f64 = 4.0;
/// Label of the bin's points in the model.
pub const BIN_LABEL: u32 = 0;

/// Points on everything in the scene, in the scene frame, with the label of what they lie on.
#[derive(Debug, Clone, Default)]
pub struct ScenePoints {
    /// Points in the scene frame, metres.
    pub points: Vec<Point3<f64>>,
    /// Label of what each point lies on: an object's scene label, or [`BIN_LABEL`] for the bin.
    pub labels: Vec<u32>,
}

/// Points about `spacing` apart on the surface of `mesh` (its own frame).
pub fn surface_points(mesh: &TriMesh, spacing: f64, seed: u64) -> Vec<Point3<f32>> {
    let n = (OVERSAMPLE * mesh.surface_area() / (spacing * spacing)).ceil();
    let n = if n.is_finite() { (n as usize).clamp(1, 50_000_000) } else { 1 };
    voxel_down_sample(&sample_surface(mesh, n, seed), spacing as f32)
}

impl ScenePoints {
    /// Adds `mesh` at `pose` sampled at `spacing`.
    pub fn add_mesh(&mut self, mesh: &TriMesh, pose: &Isometry3<f64>, label: u32, spacing: f64, seed: u64) {
        for p in surface_points(mesh, spacing, seed) {
            self.points.push(pose * p.cast::<f64>());
            self.labels.push(label);
        }
    }

    /// Adds the bin's floor and walls (every face of each slab).
    pub fn add_bin(&mut self, bin: &BinConfig, spacing: f64, seed: u64) {
        let pose = bin.isometry();
        for (i, (half, centre)) in bin.slabs().into_iter().enumerate() {
            let slab = cuboid(half.cast::<f32>().into(), centre.coords.cast::<f32>().into());
            self.add_mesh(&slab, &pose, BIN_LABEL, spacing, seed.wrapping_add(i as u64));
        }
    }
}

/// A uniform grid over points for "all points within r" queries, r no more than the cell edge.
pub struct PointGrid {
    cell: f64,
    cells: HashMap<[i32; 3], Vec<u32>>,
}

impl PointGrid {
    /// Buckets `points` in cubic cells of edge `cell` (metres).
    pub fn new(points: &[Point3<f64>], cell: f64) -> Self {
        let mut cells: HashMap<[i32; 3], Vec<u32>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            cells.entry(voxel_key(&p.cast(), cell as f32)).or_default().push(i as u32);
        }
        Self { cell, cells }
    }

    /// Indices of the points of `points` (the ones the grid was built on) within `radius` of `centre`.
    pub fn within(&self, points: &[Point3<f64>], centre: &Point3<f64>, radius: f64, out: &mut Vec<u32>) {
        out.clear();
        let reach = (radius / self.cell).ceil() as i32;
        let [cx, cy, cz] = voxel_key(&centre.cast(), self.cell as f32);
        let r2 = radius * radius;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    if let Some(ids) = self.cells.get(&[cx + dx, cy + dy, cz + dz]) {
                        out.extend(ids.iter().filter(|&&i| (points[i as usize] - centre).norm_squared() <= r2));
                    }
                }
            }
        }
    }
}

/// The offsets of `ids` from `centre`, for per-view projection.
pub fn offsets(points: &[Point3<f64>], ids: &[u32], centre: &Point3<f64>, out: &mut Vec<Vector3<f64>>) {
    out.clear();
    out.extend(ids.iter().map(|&i| points[i as usize] - centre));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_queries_find_exactly_the_points_within() {
        let points: Vec<Point3<f64>> = (0..1000)
            .map(|i| Point3::new((i % 10) as f64 * 0.01, ((i / 10) % 10) as f64 * 0.01, (i / 100) as f64 * 0.01))
            .collect();
        let grid = PointGrid::new(&points, 0.03);
        let centre = Point3::new(0.045, 0.05, 0.02);
        let mut found = Vec::new();
        grid.within(&points, &centre, 0.025, &mut found);
        found.sort();
        let brute: Vec<u32> = (0..1000).filter(|&i| (points[i as usize] - centre).norm() <= 0.025).collect();
        assert_eq!(found, brute);
        assert!(!found.is_empty());
    }

    #[test]
    fn model_points_cover_a_box_at_its_pose() {
        let mut model = ScenePoints::default();
        let pose = Isometry3::translation(1.0, 0.0, 0.0);
        model.add_mesh(&cuboid([0.05, 0.05, 0.05], [0.0; 3]), &pose, 3, 0.005, 1);
        // 0.06 m^2 at 5 mm spacing: about 2400 points, all on the box surface at x = 1.
        assert!(model.points.len() > 1500 && model.points.len() < 3500, "{}", model.points.len());
        assert!(model.points.iter().all(|p| (p.x - 1.0).abs() <= 0.0501 && p.y.abs() <= 0.0501));
        assert!(model.labels.iter().all(|&l| l == 3));
    }
}
