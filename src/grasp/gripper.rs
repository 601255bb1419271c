//! Gripper volumes in the grasp frame (x approach, y closing, z = x cross y): graspnetAPI's
//! evaluation gripper, and the jaw gripper whose boxes the collision filter tests.

use nalgebra::Vector3;

use crate::config::EvaluationGripper;
use crate::robot::gripper_model::GripperGeometry;

/// A part of the gripper, for logs and pictures of rejected grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// The finger on the -y side.
    FingerMinusY,
    /// The finger on the +y side.
    FingerPlusY,
    /// The palm (graspnetAPI's "bottom") behind the fingers.
    Palm,
    /// The volume the fingers and palm sweep through on the approach.
    Corridor,
}

impl Part {
    /// The part's name in rejection messages, e.g. `finger -y`.
    pub fn name(self) -> &'static str {
        match self {
            Part::FingerMinusY => "finger -y",
            Part::FingerPlusY => "finger +y",
            Part::Palm => "palm",
            Part::Corridor => "approach corridor",
        }
    }
}

/// An axis-aligned box of the grasp frame, open on every side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspBox {
    /// The gripper part the box belongs to.
    pub part: Part,
    /// Lower corner in the grasp frame, metres.
    pub min: Vector3<f64>,
    /// Upper corner in the grasp frame, metres.
    pub max: Vector3<f64>,
}

impl GraspBox {
    /// Whether `p` (grasp frame) lies strictly inside.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| self.min[i] < p[i] && p[i] < self.max[i])
    }

    /// Volume, cubic metres.
    pub fn volume(&self) -> f64 {
        (self.max - self.min).product()
    }

    /// Half extents, metres.
    pub fn half(&self) -> Vector3<f64> {
        (self.max - self.min) / 2.0
    }

    /// Centre in the grasp frame, metres.
    pub fn centre(&self) -> Vector3<f64> {
        (self.max + self.min) / 2.0
    }
}

/// A parallel-jaw gripper as boxes in the grasp frame. The fingertips sit at the grasp's
/// depth; the fingers reach `finger_length` back from there, the palm `palm_depth` further.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JawGripper {
    /// Finger extent along the closing direction (y).
    pub finger_thickness: f64,
    /// Finger extent along the approach (x).
    pub finger_length: f64,
    /// Finger extent along z; `None` takes the grasp's own height.
    pub finger_height: Option<f64>,
    /// Palm extent along the approach (x), behind the fingers.
    pub palm_depth: f64,
    /// Palm extent along y; `None` spans both fingers at the grasp's width.
    pub palm_span: Option<f64>,
    /// Palm extent along z; `None` is the finger height.
    pub palm_height: Option<f64>,
}

/// The boxes of one grasp: two fingers, palm, approach corridor, and the space between the fingers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperBoxes {
    /// The fingers (-y, +y), the palm and the approach corridor: what must not hold points.
    pub solid: [GraspBox; 4],
    /// Between the finger pads (graspnetAPI's "inner" region), which should hold the object.
    pub inner: GraspBox,
}

impl JawGripper {
    /// graspnet-baseline's inference gripper: 0.01 m fingers, 0.06 m long, as tall as the
    /// grasp, with a palm as thick as a finger.
    pub fn graspnet() -> Self {
        Self {
            finger_thickness: 0.01,
            finger_length: 0.06,
            finger_height: None,
            palm_depth: 0.01,
            palm_span: None,
            palm_height: None,
        }
    }

    /// The cell's 2F-85 boxes (given in the flange frame) with the TCP `tcp_z` out of the flange.
    pub fn from_geometry(g: &GripperGeometry, tcp_z: f64) -> Self {
        let [palm_x, palm_y, palm_z] = g.palm_size;
        Self {
            finger_thickness: g.finger_size[1],
            finger_length: (tcp_z + g.fingertip_past_tcp - palm_z).max(0.0),
            finger_height: Some(g.finger_size[0]),
            palm_depth: palm_z,
            palm_span: Some(palm_y),
            palm_height: Some(palm_x),
        }
    }

    /// The boxes for a grasp of this `width`, `depth` and `height`, with a corridor
    /// `corridor` long behind the palm.
    pub fn boxes(&self, width: f64, depth: f64, height: f64, corridor: f64) -> GripperBoxes {
        let t = self.finger_thickness;
        let fh = self.finger_height.unwrap_or(height) / 2.0;
        let span = self.palm_span.unwrap_or(width + 2.0 * t) / 2.0;
        let ph = self.palm_height.unwrap_or(2.0 * fh) / 2.0;
        let root = depth - self.finger_length;
        let back = root - self.palm_depth;
        let y_out = width / 2.0 + t;
        let b = |part, min: [f64; 3], max: [f64; 3]| GraspBox { part, min: min.into(), max: max.into() };
        // The corridor is what every box sweeps through on the approach: widest and tallest of them.
        let (cy, cz) = (span.max(y_out), ph.max(fh));
        GripperBoxes {
            solid: [
                b(Part::FingerMinusY, [root, -y_out, -fh], [depth, -width / 2.0, fh]),
                b(Part::FingerPlusY, [root, width / 2.0, -fh], [depth, y_out, fh]),
                b(Part::Palm, [back, -span, -ph], [root, span, ph]),
                b(Part::Corridor, [back - corridor, -cy, -cz], [back, cy, cz]),
            ],
            inner: GraspBox {
                part: Part::Palm,
                min: Vector3::new(root, -width / 2.0, -fh),
                max: Vector3::new(depth, width / 2.0, fh),
            },
        }
    }
}

/// Where a point lies relative to graspnetAPI's evaluation gripper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Region {
    /// Neither in a finger, the bottom, nor between the fingers.
    Outside,
    /// In one of the fingers.
    Finger,
    /// In the bottom (palm) behind the fingers.
    Bottom,
    /// Between the fingers: the points that make a grasp non-empty.
    Inner,
}

impl EvaluationGripper {
    /// graspnetAPI's masks for a point `p` in the grasp frame of a grasp `width` wide and
    /// `depth` deep: fingers x in (-base_depth, depth), |y| in (w/2, w/2 + finger_width);
    /// bottom x in (-base_depth - finger_width, -base_depth); all |z| < height/2.
    #[inline] // the collision labels' inner loop
    pub fn region(&self, p: &Vector3<f64>, width: f64, depth: f64) -> Region {
        let (w, fw) = (width / 2.0, self.finger_width);
        if p.z.abs() >= self.height / 2.0 || p.y.abs() >= w + fw {
            return Region::Outside;
        }
        if -self.base_depth < p.x && p.x < depth {
            if p.y.abs() > w { Region::Finger } else { Region::Inner }
        } else if -self.base_depth - fw < p.x && p.x < -self.base_depth {
            Region::Bottom
        } else {
            Region::Outside
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    const EVAL: EvaluationGripper = EvaluationGripper { finger_width: 0.01, height: 0.02, base_depth: 0.02 };

    #[test]
    fn evaluation_regions_follow_graspnet_api_masks() {
        let region = |x, y, z| EVAL.region(&Vector3::new(x, y, z), 0.06, 0.03);
        assert_eq!(region(0.0, 0.0, 0.0), Region::Inner);
        assert_eq!(region(0.0, 0.035, 0.0), Region::Finger);
        assert_eq!(region(0.0, -0.035, 0.0), Region::Finger);
        assert_eq!(region(0.0, 0.045, 0.0), Region::Outside, "beyond the finger");
        assert_eq!(region(-0.025, 0.0, 0.0), Region::Bottom);
        assert_eq!(region(-0.035, 0.0, 0.0), Region::Outside, "behind the bottom");
        assert_eq!(region(0.035, 0.0, 0.0), Region::Outside, "past the fingertips");
        assert_eq!(region(0.0, 0.0, 0.011), Region::Outside, "above the fingers");
    }

    #[test]
    fn graspnet_boxes_have_graspnet_baseline_volumes() {
        let (w, d, h, a) = (0.06, 0.02, 0.02, 0.05);
        let boxes = JawGripper::graspnet().boxes(w, d, h, a);
        let volumes: Vec<f64> = boxes.solid.iter().map(GraspBox::volume).collect();
        let expected = [h * 0.06 * 0.01, h * 0.06 * 0.01, h * (w + 0.02) * 0.01, h * (w + 0.02) * a];
        for (v, e) in volumes.iter().zip(expected) {
            assert!((v - e).abs() < 1e-12, "{volumes:?} vs {expected:?}");
        }
        assert!(boxes.solid[0].contains(&Vector3::new(0.0, -0.035, 0.0)));
        assert!(boxes.solid[3].contains(&Vector3::new(-0.06, 0.0, 0.0)), "behind the palm");
        assert!(boxes.inner.contains(&Vector3::new(0.0, 0.0, 0.0)));
    }

    #[test]
    fn cell_boxes_put_the_2f85_fingers_at_the_tips() {
        let g = GripperGeometry::load(&config::project_file("robots/robotiq_2f85/gripper.yaml")).unwrap();
        let boxes = JawGripper::from_geometry(&g, 0.15).boxes(0.05, 0.02, 0.02, 0.05);
        let finger = boxes.solid[1];
        assert!((finger.max.x - 0.02).abs() < 1e-12 && (finger.min.x - (0.02 - 0.085)).abs() < 1e-12);
        let palm = boxes.solid[2];
        assert!((palm.max.y - 0.045).abs() < 1e-12 && (palm.min.x - (0.02 - 0.085 - 0.075)).abs() < 1e-12);
    }
}
