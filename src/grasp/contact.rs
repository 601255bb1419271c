//! Finger contacts on an object mesh along a closing line (parry ray casts), and the
//! friction a contact pair needs to be force-closure: the model both the labels and the AP
//! evaluation use.
//!
//! # Contact and friction model
//! Two point fingers close along the line `centre + s * closing` from `max_width / 2` on
//! either side; each stops at the first surface it meets (as dex-net's `close_fingers` does
//! on the SDF). A finger that starts inside the object (the object is wider than
//! `max_width` there) or meets nothing gives no grasp. The normal at a contact is its
//! triangle's face normal. The pair is force-closure with friction `mu` when the line
//! between the contacts lies inside both friction cones: the angle `alpha_i` between the
//! inward normal at contact `i` and the line satisfies `alpha_i <= atan(mu)` (dex-net's
//! `force_closure` test, which graspnetAPI evaluates). The smallest such `mu` is
//! `tan(max(alpha_1, alpha_2))`.

use nalgebra::{Point3, Vector3};
use rapier3d::math::Vector;
use rapier3d::parry::query::{Ray, RayCast};
use rapier3d::parry::shape::{TriMesh as ParryMesh, TriMeshBuilderError};

use crate::geometry::TriMesh;

/// Contacts closer than this are one point: no grasp.
const MIN_WIDTH: f64 = 1e-4;

/// Why a mesh cannot be ray cast.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshShapeError {
    /// No triangles, a non-finite vertex or an index past the vertices ([`TriMesh::defect`]).
    #[error("mesh cannot be ray cast: {0}")]
    Defect(String),
    /// parry refused to build its triangle mesh.
    #[error("mesh cannot be ray cast: {0}")]
    Parry(TriMeshBuilderError),
}

/// An object's surface ready for ray casting, with outward face normals.
pub struct MeshShape {
    mesh: ParryMesh,
    normals: Vec<Vector3<f64>>,
}

/// Where the two fingers touch: points and outward surface normals, in the mesh frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPair {
    /// The two contact points, mesh frame, metres.
    pub points: [Point3<f64>; 2],
    /// Outward unit surface normals at the contacts, mesh frame.
    pub normals: [Vector3<f64>; 2],
}

impl MeshShape {
    /// The mesh ready for ray casting, with its face normals.
    pub fn new(mesh: &TriMesh) -> Result<Self, MeshShapeError> {
        if let Some(defect) = mesh.defect() {
            return Err(MeshShapeError::Defect(defect));
        }
        let normals = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.corners(t).map(|p| p.cast::<f64>());
                (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_else(Vector3::zeros)
            })
            .collect();
        let vertices = mesh.vertices.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
        let mesh = ParryMesh::new(vertices, mesh.triangles.clone()).map_err(MeshShapeError::Parry)?;
        Ok(Self { mesh, normals })
    }

    /// The first surface a finger moving from `start` along the unit `direction` meets within
    /// `reach`: distance and outward normal. `None` when it meets nothing or starts inside.
    fn first_contact(&self, start: &Point3<f64>, direction: &Vector3<f64>, reach: f64) -> Option<(f64, Vector3<f64>)> {
        let f = |v: &Vector3<f64>| Vector::new(v.x as f32, v.y as f32, v.z as f32);
        let ray = Ray::new(f(&start.coords), f(direction));
        let hit = self.mesh.cast_local_ray_and_get_normal(&ray, reach as f32, false)?;
        let normal = self.normals[hit.subshape as usize];
        // Leaving through the surface: the finger started inside the object.
        (normal.dot(direction) < 0.0).then_some((f64::from(hit.time_of_impact), normal))
    }

    /// The contacts of two fingers closing along `closing` (unit) through `centre`, starting
    /// `max_width` apart.
    pub fn close_fingers(&self, centre: &Point3<f64>, closing: &Vector3<f64>, max_width: f64) -> Option<ContactPair> {
        let half = max_width / 2.0;
        let (plus_start, minus_start) = (centre + closing * half, centre - closing * half);
        let (t_plus, n_plus) = self.first_contact(&plus_start, &-closing, max_width)?;
        let (t_minus, n_minus) = self.first_contact(&minus_start, closing, max_width)?;
        if max_width - t_plus - t_minus < MIN_WIDTH {
            return None;
        }
        Some(ContactPair {
            points: [minus_start + closing * t_minus, plus_start - closing * t_plus],
            normals: [n_minus, n_plus],
        })
    }
}

impl ContactPair {
    /// Distance between the contacts: the opening the grasp needs.
    pub fn width(&self) -> f64 {
        (self.points[1] - self.points[0]).norm()
    }

    /// The smallest friction coefficient at which the pair is force-closure (see the module
    /// docs); infinite when a normal is perpendicular to the line between the contacts.
    pub fn min_friction(&self) -> f64 {
        let line = (self.points[1] - self.points[0]).normalize();
        let worst_cos = self.normals.iter().map(|n| n.dot(&line).abs()).fold(1.0_f64, f64::min);
        if worst_cos <= 1e-12 {
            return f64::INFINITY;
        }
        (1.0 - worst_cos * worst_cos).max(0.0).sqrt() / worst_cos
    }
}

/// The first of the ascending `levels` that `mu_min` does not exceed, as its index; `None`
/// when even the highest is too little. A small tolerance keeps `tan(atan(0.3))` at 0.3.
pub fn friction_level(mu_min: f64, levels: &[f64]) -> Option<usize> {
    levels.iter().position(|&mu| mu_min <= mu + 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    #[test]
    fn fingers_closing_across_a_box_touch_its_faces_head_on() {
        let shape = MeshShape::new(&cuboid([0.03, 0.02, 0.05], [0.0; 3])).unwrap();
        let pair = shape.close_fingers(&Point3::new(0.0, 0.005, 0.01), &Vector3::x(), 0.1).unwrap();
        assert!((pair.width() - 0.06).abs() < 1e-6, "{pair:?}");
        assert!((pair.normals[0] + Vector3::x()).norm() < 1e-9 && (pair.normals[1] - Vector3::x()).norm() < 1e-9);
        assert!(pair.min_friction() < 1e-6);
        assert_eq!(friction_level(pair.min_friction(), &[0.1, 0.2]), Some(0));
    }

    #[test]
    fn too_wide_or_missed_objects_give_no_contacts() {
        let shape = MeshShape::new(&cuboid([0.03, 0.02, 0.05], [0.0; 3])).unwrap();
        assert!(shape.close_fingers(&Point3::origin(), &Vector3::x(), 0.05).is_none(), "6 cm box, 5 cm stroke");
        assert!(shape.close_fingers(&Point3::new(0.0, 0.05, 0.0), &Vector3::x(), 0.1).is_none(), "line misses");
    }

    #[test]
    fn a_tilted_closing_line_needs_the_tangent_of_its_tilt() {
        let shape = MeshShape::new(&cuboid([0.03, 0.05, 0.05], [0.0; 3])).unwrap();
        let tilt = 20f64.to_radians();
        let closing = Vector3::new(tilt.cos(), tilt.sin(), 0.0);
        let pair = shape.close_fingers(&Point3::origin(), &closing, 0.1).unwrap();
        assert!((pair.min_friction() - tilt.tan()).abs() < 1e-5, "{}", pair.min_friction());
        assert_eq!(friction_level(pair.min_friction(), &[0.1, 0.2, 0.3, 0.4]), Some(3));
        assert_eq!(friction_level(pair.min_friction(), &[0.1, 0.2, 0.3]), None);
    }
}
