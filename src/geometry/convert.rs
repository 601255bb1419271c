//! The one boundary between the library's nalgebra types and rapier's (and parry's) glam types.

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::math::{Pose, Rotation, Vector};

/// A nalgebra pose as rapier's f32 pose.
pub fn pose_to_rapier(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
    )
}

/// A rapier pose as a nalgebra f64 pose.
pub fn pose_from_rapier(pose: &Pose) -> Isometry3<f64> {
    let t = pose.translation;
    let q = pose.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        // rapier keeps it unit in f32; renormalising in f64 would break exact round trips.
        UnitQuaternion::new_unchecked(Quaternion::new(q.w as f64, q.x as f64, q.y as f64, q.z as f64)),
    )
}

/// A nalgebra point as a rapier vector.
pub fn point_to_rapier(p: &Point3<f32>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// A rapier vector as a nalgebra f64 vector.
pub fn vector_from_rapier(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip() {
        let iso = Isometry3::new(Vector3::new(0.5, -0.25, 1.0), Vector3::new(0.3, -1.2, 2.0));
        let back = pose_from_rapier(&pose_to_rapier(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
        let p = Point3::new(0.1, 0.2, 0.3);
        let moved = pose_to_rapier(&iso) * point_to_rapier(&p.cast());
        assert!((vector_from_rapier(moved) - (iso * p.cast::<f64>()).coords).norm() < 1e-6);
    }
}
