//! The pictures the pick loop asks for — an attempt's picture, a planned trajectory's plot, a
//! campaign's report — as a port: the viz layer draws them (`render::CellPictures`), a run
//! that wants none passes [`NoPictures`]. What an attempt's picture shows is decided here
//! ([`GraspPicture`]): the full-resolution capture around the bin, the 2F-85 as its boxes at
//! the executed pose, the candidates turned down, and a caption.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Vector3};

use super::trial_report::CampaignReport;
use crate::config::{BinConfig, CellConfig, ConfigError};
use crate::geometry::PointCloud;
use crate::grasp::Grasp;
use crate::grasp::workspace::Workspace;
use crate::robot::gripper_model::GripperGeometry;
use crate::robot::timing::TimedTrajectory;

/// Why a picture was not drawn (the drawing layer's own error).
pub type PictureError = Box<dyn std::error::Error + Send + Sync>;

/// Draws the pick loop's pictures.
pub trait Pictures {
    /// `picture` as PNG at `path`, and a small copy at `thumbnail` when given.
    fn attempt(&self, path: &Path, thumbnail: Option<&Path>, picture: &GraspPicture) -> Result<(), PictureError>;
    /// Positions and velocities of the joints over time, as PNG.
    fn trajectory(&self, path: &Path, trajectory: &TimedTrajectory) -> Result<(), PictureError>;
    /// The campaign report in `dir`: `report.html` and its charts as PNGs; returns the charts
    /// written (title, path relative to `dir`).
    fn report(&self, dir: &Path, report: &CampaignReport) -> Result<Vec<(String, PathBuf)>, PictureError>;
}

/// Draws nothing and succeeds.
pub struct NoPictures;

impl Pictures for NoPictures {
    fn attempt(&self, _: &Path, _: Option<&Path>, _: &GraspPicture) -> Result<(), PictureError> {
        Ok(())
    }

    fn trajectory(&self, _: &Path, _: &TimedTrajectory) -> Result<(), PictureError> {
        Ok(())
    }

    fn report(&self, _: &Path, _: &CampaignReport) -> Result<Vec<(String, PathBuf)>, PictureError> {
        Ok(Vec::new())
    }
}

/// One box of the gripper placed in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedBox {
    /// Which part of the gripper (`gripper palm`, `gripper finger +y`, ...).
    pub name: &'static str,
    /// The box's centre and axes in the base frame.
    pub pose: Isometry3<f64>,
    /// Half extents along the box's axes (m).
    pub half: Vector3<f64>,
}

/// How the picture's outcome reads at a glance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// An object reached the drop zone.
    Success,
    /// The pick ran and removed nothing, or removed it elsewhere.
    Failure,
    /// Nothing was executed (no grasp, no plan, a fault), or there is no outcome (`predict`).
    NotRun,
}

/// What one picture shows: an attempt's (`trials --pictures`, `cell`) or a prediction's
/// (`binpick predict`).
#[derive(Debug, Clone)]
pub struct GraspPicture {
    /// The points to draw, at full resolution; labels, when present, tell the objects apart.
    pub cloud: PointCloud,
    /// The 2F-85's palm and fingers (open) at the executed (or best) grasp; empty for none.
    pub gripper: Vec<PlacedBox>,
    /// The grasp the gripper is drawn at: its approach is drawn as an arrow.
    pub grasp: Option<Grasp>,
    /// Other grasps, drawn faintly: the candidates an attempt turned down, `predict`'s runners-up.
    pub faint: Vec<Grasp>,
    /// The caption's lines: a title, then what happened and why.
    pub caption: Vec<String>,
    /// How the outcome reads: the colour of the caption's bar.
    pub verdict: Verdict,
}

/// What every picture of a cell needs: the bin (the region drawn) and the gripper's boxes.
#[derive(Debug, Clone)]
pub struct PictureSetup {
    bin: BinConfig,
    geometry: GripperGeometry,
    flange_to_tcp: Isometry3<f64>,
    /// The fingers' opening as the gripper comes down (fully open).
    opening: f64,
}

/// Drawn beyond the bin's inner faces (m): its walls and rim.
const REGION_MARGIN: f64 = 0.03;
/// Drawn above the rim (m): objects piled over it.
const REGION_ABOVE_RIM: f64 = 0.15;

impl PictureSetup {
    /// The cell's bin, its 2F-85 (`gripper.geometry`, `robot.flange_to_tcp`) and stroke.
    pub fn from_cell(cell: &CellConfig) -> Result<Self, ConfigError> {
        Ok(Self {
            bin: cell.bin,
            geometry: GripperGeometry::load(&cell.gripper.geometry)?,
            flange_to_tcp: cell.robot.flange_to_tcp.isometry(),
            opening: cell.gripper.stroke,
        })
    }

    /// Every finite point of `cloud` in and around the bin (walls and rim included).
    pub fn region(&self, cloud: &PointCloud) -> PointCloud {
        let all = Workspace {
            margin: self.bin.wall_thickness + REGION_MARGIN,
            above_rim: REGION_ABOVE_RIM,
            points: usize::MAX,
        };
        all.crop(cloud, &self.bin, 0)
    }

    /// The palm and both fingers, open, with the TCP where `grasp` puts it (as the planner does).
    pub fn gripper_boxes(&self, grasp: &Grasp) -> Vec<PlacedBox> {
        self.boxes_at(&grasp.tcp_pose(self.geometry.fingertip_past_tcp), self.opening)
    }

    /// The palm and both fingers with the TCP at `tcp` and the pads `opening` apart (m).
    pub fn boxes_at(&self, tcp: &Isometry3<f64>, opening: f64) -> Vec<PlacedBox> {
        let flange = tcp * self.flange_to_tcp.inverse();
        let tcp_z = self.flange_to_tcp.translation.z;
        let fingers = [true, false].into_iter().filter_map(|plus| self.geometry.finger(tcp_z, opening, plus));
        std::iter::once(self.geometry.palm())
            .chain(fingers)
            .map(|b| PlacedBox { name: b.name, pose: flange * Translation3::from(b.centre), half: b.half })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion};

    use super::*;
    use crate::config::load_cell;

    #[test]
    fn the_gripper_is_placed_where_the_planner_puts_the_tcp() {
        let cell = load_cell(None).unwrap();
        let setup = PictureSetup::from_cell(&cell).unwrap();
        // Straight down (approach -z), closing along y, 2 cm deep.
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[-Vector3::z(), Vector3::y(), Vector3::x()]));
        let centre = Vector3::new(0.5, 0.0, 0.1);
        let grasp = Grasp {
            pose: Isometry3::from_parts(centre.into(), UnitQuaternion::from_rotation_matrix(&r)),
            width: 0.05,
            height: 0.02,
            depth: 0.02,
            score: 1.0,
            object: None,
        };
        let boxes = setup.gripper_boxes(&grasp);
        let names: Vec<&str> = boxes.iter().map(|b| b.name).collect();
        assert_eq!(names, ["gripper palm", "gripper finger +y", "gripper finger -y"]);
        // The fingertips reach the grasp's depth below its centre; the fingers stand open.
        for finger in &boxes[1..] {
            let tip = finger.pose * Point3::new(0.0, 0.0, finger.half.z);
            assert!((tip.z - (centre.z - grasp.depth)).abs() < 1e-9, "{tip:?}");
            let inner = finger.pose.translation.y.abs() - finger.half.y;
            assert!((inner - cell.gripper.stroke / 2.0).abs() < 1e-9, "{inner}");
        }
        let palm = boxes[0].pose * Point3::new(0.0, 0.0, -boxes[0].half.z);
        let flange_z = centre.z - grasp.depth
            + setup.geometry.fingertip_past_tcp
            + cell.robot.flange_to_tcp.isometry().translation.z;
        assert!((palm.z - flange_z).abs() < 1e-9, "the palm sits on the flange: {palm:?}");
    }
}
