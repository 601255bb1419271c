//! The 2F-85 as boxes (`robots/robotiq_2f85/gripper.yaml`): a palm on the flange and two
//! fingers reaching just past the TCP, shared by the planner's collision checks and the
//! simulated gripper so that both see the same gripper.

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::config::{self, ConfigError, ConfigFile, Invalid};

/// The 2F-85 as boxes for collision checks and the simulated gripper (`gripper.yaml`); lengths in metres, in the flange frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperGeometry {
    /// Palm extent across (x) and along (y) the closing direction and out of the flange (z).
    pub palm_size: [f64; 3],
    /// Finger width (x) and thickness (y).
    pub finger_size: [f64; 2],
    /// How far the fingertips reach past the TCP along the approach.
    pub fingertip_past_tcp: f64,
    /// The compliant pad on each finger's inner face, from the fingertip back.
    pub pad: PadGeometry,
    /// Static friction of the pads on the objects.
    pub pad_friction: f64,
}

/// A finger pad: a rubber layer over the finger's width and the last `length` of it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PadGeometry {
    /// Along the finger from the fingertip, m.
    pub length: f64,
    /// Of the compliant layer, m.
    pub thickness: f64,
    /// Young's modulus of the rubber, Pa.
    pub modulus: f64,
}

/// A box of the gripper in the flange frame: half extents and centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperBox {
    /// The part's name in contacts, e.g. `gripper palm`.
    pub name: &'static str,
    /// Half extents, metres.
    pub half: Vector3<f64>,
    /// Centre in the flange frame, metres (the box is axis-aligned in that frame).
    pub centre: Vector3<f64>,
}

impl ConfigFile for GripperGeometry {
    fn validate(&self) -> Result<(), Invalid> {
        config::positive("palm_size", &self.palm_size)?;
        config::positive("finger_size", &self.finger_size)?;
        config::positive(
            "pad.length, pad.thickness, pad.modulus",
            &[self.pad.length, self.pad.thickness, self.pad.modulus],
        )?;
        let length = self.palm_size[2];
        if self.pad.length > self.fingertip_past_tcp + 0.5 && length > 0.0 {
            return Err(Invalid::new("pad.length", self.pad.length, "must be shorter than the finger"));
        }
        config::in_range("fingertip_past_tcp", self.fingertip_past_tcp, 0.0, 0.1)?;
        config::in_range("pad_friction", self.pad_friction, 0.0, 5.0)
    }
}

impl GripperGeometry {
    /// Reads and validates a gripper geometry file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        config::load(path)
    }

    /// The palm: a box on the flange, centred on its axis.
    pub fn palm(&self) -> GripperBox {
        let [x, y, z] = self.palm_size;
        GripperBox { name: "gripper palm", half: Vector3::new(x, y, z) / 2.0, centre: Vector3::new(0.0, 0.0, z / 2.0) }
    }

    /// The finger on the `+y` (`plus`) or `-y` side when the fingers' inner faces are `opening`
    /// apart and the TCP lies `tcp_z` out of the flange; `None` when the TCP is inside the palm.
    pub fn finger(&self, tcp_z: f64, opening: f64, plus: bool) -> Option<GripperBox> {
        let [fx, fy] = self.finger_size;
        let root = self.palm_size[2];
        let length = tcp_z + self.fingertip_past_tcp - root;
        if length <= 0.0 {
            return None;
        }
        let y = (opening / 2.0 + fy / 2.0) * if plus { 1.0 } else { -1.0 };
        Some(GripperBox {
            name: if plus { "gripper finger +y" } else { "gripper finger -y" },
            half: Vector3::new(fx / 2.0, fy / 2.0, length / 2.0),
            centre: Vector3::new(0.0, y, root + length / 2.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_gripper_loads_and_its_fingers_reach_past_the_tcp() {
        let g = GripperGeometry::load(&config::project_file("robots/robotiq_2f85/gripper.yaml")).unwrap();
        let finger = g.finger(0.15, 0.085, true).unwrap();
        assert!((finger.centre.z + finger.half.z - 0.16).abs() < 1e-12, "tip 1 cm past a TCP 15 cm out");
        assert!((finger.centre.y - finger.half.y - 0.0425).abs() < 1e-12, "inner face at half the opening");
        assert!(g.finger(0.05, 0.085, true).is_none(), "a TCP inside the palm has no fingers");
    }
}
