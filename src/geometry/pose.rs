//! Poses as written in config files (`xyz` in metres, `rpy_deg` roll-pitch-yaw in degrees).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

/// A pose in a YAML file: translation in metres and fixed-axis roll, pitch, yaw in degrees
/// (rotation = Rz(yaw) * Ry(pitch) * Rx(roll), the URDF convention).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    /// Translation in metres.
    pub xyz: [f64; 3],
    /// Fixed-axis roll, pitch and yaw in degrees; zero when omitted.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
}

impl PoseSpec {
    /// A pure translation (metres), no rotation.
    pub fn from_xyz(xyz: [f64; 3]) -> Self {
        Self { xyz, rpy_deg: [0.0; 3] }
    }

    /// The pose of `pose`, as a config file writes it.
    pub fn from_isometry(pose: &Isometry3<f64>) -> Self {
        let (r, p, y) = pose.rotation.euler_angles();
        let t = pose.translation.vector;
        Self { xyz: [t.x, t.y, t.z], rpy_deg: [r, p, y].map(f64::to_degrees) }
    }

    /// The rigid transform this spec describes.
    pub fn isometry(&self) -> Isometry3<f64> {
        let [r, p, y] = self.rpy_deg.map(f64::to_radians);
        Isometry3::from_parts(
            Translation3::new(self.xyz[0], self.xyz[1], self.xyz[2]),
            UnitQuaternion::from_euler_angles(r, p, y),
        )
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.xyz.iter().chain(&self.rpy_deg).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn rpy_follows_urdf_convention() {
        let pose = PoseSpec { xyz: [1.0, 2.0, 3.0], rpy_deg: [0.0, 0.0, 90.0] }.isometry();
        let x = pose.rotation * Vector3::x();
        assert!((x - Vector3::y()).norm() < 1e-12, "yaw 90 maps x to y, got {x}");
        let back = PoseSpec::from_isometry(&pose);
        assert!(back.xyz.iter().zip([1.0, 2.0, 3.0]).all(|(a, b)| (a - b).abs() < 1e-12), "{back:?}");
        assert!((back.rpy_deg[2] - 90.0).abs() < 1e-9 && back.rpy_deg[0].abs() < 1e-9, "{back:?}");
        let down = PoseSpec { xyz: [0.0; 3], rpy_deg: [180.0, 0.0, 0.0] }.isometry();
        assert!((down.rotation * Vector3::z() + Vector3::z()).norm() < 1e-12);
    }
}
