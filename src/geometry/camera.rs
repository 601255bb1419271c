//! Pinhole camera model (optical frame: z forward, x right, y down; pixels row-major).

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// A pinhole camera's intrinsic parameters, in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraIntrinsics {
    /// Focal length along the image's u (column) axis, in pixels.
    pub fx: f64,
    /// Focal length along the image's v (row) axis, in pixels.
    pub fy: f64,
    /// Column of the principal point, in pixels.
    pub cx: f64,
    /// Row of the principal point, in pixels.
    pub cy: f64,
}

impl CameraIntrinsics {
    /// Square pixels, principal point at the image centre, horizontal field of view `hfov_deg`.
    pub fn from_fov(width: u32, height: u32, hfov_deg: f64) -> Self {
        let fx = (width as f64 / 2.0) / (hfov_deg.to_radians() / 2.0).tan();
        Self { fx, fy: fx, cx: (width as f64 - 1.0) / 2.0, cy: (height as f64 - 1.0) / 2.0 }
    }

    /// Pixel coordinates `(u, v)` of a point in the optical frame, `None` behind the camera.
    pub fn project(&self, p: &Point3<f64>) -> Option<(f64, f64)> {
        (p.z > 1e-9).then(|| (self.fx * p.x / p.z + self.cx, self.fy * p.y / p.z + self.cy))
    }

    /// Unit ray direction through pixel `(u, v)` in the optical frame.
    pub fn ray(&self, u: f64, v: f64) -> Vector3<f64> {
        Vector3::new((u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_and_project_are_inverse() {
        let k = CameraIntrinsics::from_fov(1032, 772, 50.0);
        let d = k.ray(100.0, 700.0);
        let (u, v) = k.project(&Point3::from(d * 2.0)).unwrap();
        assert!((u - 100.0).abs() < 1e-9 && (v - 700.0).abs() < 1e-9);
        let (u, _) = k.project(&Point3::new((25f64).to_radians().tan(), 0.0, 1.0)).unwrap();
        assert!((u - 1031.5).abs() < 1e-6, "the fov edge maps to the image edge, got {u}");
    }
}
