//! `TriMesh`: an indexed triangle mesh with the volume and centroid integrals physics needs.

use nalgebra::{Point3, Vector3};

/// An indexed triangle mesh, vertices in metres; a closed mesh's outward faces wind
/// counter-clockwise seen from outside (see [`TriMesh::signed_volume`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions in metres.
    pub vertices: Vec<Point3<f32>>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh from its vertices and triangles, unchecked (see [`TriMesh::defect`]).
    pub fn new(vertices: Vec<Point3<f32>>, triangles: Vec<[u32; 3]>) -> Self {
        Self { vertices, triangles }
    }

    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [Point3<f32>; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// Why the mesh cannot be used, if it cannot: out-of-range indices or non-finite vertices.
    pub fn defect(&self) -> Option<String> {
        if self.triangles.is_empty() {
            return Some("mesh has no triangles".into());
        }
        if let Some(i) = self.vertices.iter().position(|v| !v.coords.iter().all(|c| c.is_finite())) {
            return Some(format!("vertex {i} is not finite ({:?})", self.vertices[i]));
        }
        let n = self.vertices.len() as u32;
        if let Some(t) = self.triangles.iter().position(|t| t.iter().any(|&i| i >= n)) {
            return Some(format!("triangle {t} indexes {:?} but the mesh has {n} vertices", self.triangles[t]));
        }
        None
    }

    /// Signed enclosed volume (divergence theorem, f64 accumulation); positive for
    /// outward-facing triangles of a closed mesh.
    pub fn signed_volume(&self) -> f64 {
        self.tetra_sums().0
    }

    /// Centroid of the enclosed solid (the centre of mass at uniform density); falls back
    /// to the vertex mean when the mesh encloses no volume.
    pub fn solid_centroid(&self) -> Point3<f64> {
        let (volume, moment) = self.tetra_sums();
        if volume.abs() > 1e-12 {
            Point3::from(moment / volume)
        } else {
            let sum = self.vertices.iter().fold(Vector3::zeros(), |s, v| s + v.coords.cast::<f64>());
            Point3::from(sum / self.vertices.len().max(1) as f64)
        }
    }

    /// (volume, first moment) summed over the tetrahedra spanned by the origin and each triangle.
    fn tetra_sums(&self) -> (f64, Vector3<f64>) {
        let mut volume = 0.0;
        let mut moment = Vector3::zeros();
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t).map(|p| p.coords.cast::<f64>());
            let v = a.dot(&b.cross(&c)) / 6.0;
            volume += v;
            moment += (a + b + c) * (v / 4.0);
        }
        (volume, moment)
    }

    /// Total area of the triangles, in square metres.
    pub fn surface_area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t).map(|p| p.coords.cast::<f64>());
                (b - a).cross(&(c - a)).norm() / 2.0
            })
            .sum()
    }

    /// Axis-aligned bounds `(min, max)`; the origin for an empty mesh.
    pub fn bounds(&self) -> (Point3<f32>, Point3<f32>) {
        let first = self.vertices.first().copied().unwrap_or_else(Point3::origin);
        self.vertices.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
    }

    /// Moves every vertex by `offset` (metres).
    pub fn translate(&mut self, offset: Vector3<f32>) {
        for v in &mut self.vertices {
            *v += offset;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    /// An axis-aligned box mesh with outward faces.
    #[test]
    fn box_volume_centroid_and_area() {
        let mesh = cuboid([0.1, 0.2, 0.3], [1.0, -2.0, 0.5]);
        assert!((mesh.signed_volume() - 0.2 * 0.4 * 0.6).abs() < 1e-6);
        let c = mesh.solid_centroid();
        assert!((c - Point3::new(1.0, -2.0, 0.5)).norm() < 1e-5, "{c}");
        assert!((mesh.surface_area() - 2.0 * (0.08 + 0.12 + 0.24)).abs() < 1e-5);
        assert!(mesh.defect().is_none());
    }

    #[test]
    fn defects_are_named() {
        let mut mesh = cuboid([1.0; 3], [0.0; 3]);
        mesh.triangles.push([0, 1, 99]);
        assert!(mesh.defect().unwrap().contains("99"));
        mesh.triangles.pop();
        mesh.vertices[3].y = f32::NAN;
        assert!(mesh.defect().unwrap().contains("vertex 3"));
    }
}
