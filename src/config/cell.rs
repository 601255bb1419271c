//! `CellConfig`: the cell's static layout (table, bin, scanner, drop zone), physics and seeds.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::{ConfigFile, GraspingConfig, Invalid, TrialsConfig, in_range, positive, resolve};
use crate::geometry::shapes::box_corners;
use crate::geometry::{CameraIntrinsics, PoseSpec};

/// The whole cell. All poses are in the robot base frame (z up, metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellConfig {
    /// Object library folder (`index.yaml` inside), relative to this file.
    pub objects: PathBuf,
    /// Seeds of scene sampling and scanner noise.
    pub seeds: SeedConfig,
    /// The table the robot and the bin stand on.
    pub table: TableConfig,
    /// The bin the objects are picked from.
    pub bin: BinConfig,
    /// The fixed structured-light scanner over the bin.
    pub scanner: ScannerConfig,
    /// Where carried objects are released.
    pub drop_zone: DropZoneConfig,
    /// The simulation's time step, contact and settling parameters.
    pub physics: PhysicsConfig,
    /// The UR5: URDF, tool offset, home pose and joint limits.
    pub robot: RobotConfig,
    /// The Robotiq 2F-85's geometry and drive settings.
    pub gripper: GripperConfig,
    /// The collision filter, evaluation gripper and annotation grid.
    pub grasping: GraspingConfig,
    /// The pick-trial protocol.
    pub trials: TrialsConfig,
}

/// The Robotiq 2F-85's drive, as its URCap sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperConfig {
    /// The gripper's boxes (palm, fingers), relative to this file.
    pub geometry: PathBuf,
    /// Largest opening between the finger pads, metres.
    pub stroke: f64,
    /// Grip force, N (the 2F-85 gives 20 to 235 N).
    pub force: f64,
    /// Finger speed, m/s (0.02 to 0.15).
    pub speed: f64,
    /// How the simulated pads hold what they touch (the real cell ignores it).
    pub contact: ContactModel,
}

/// The simulated pads' contact model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModel {
    /// Compliant pads whose patches hold by friction, tangential and torsional
    /// (`sim::gripper::grip`): the model of the 2F-85.
    #[default]
    SoftFinger,
    /// rapier's point contacts alone, for diagnosis: what the simulation did before the grip
    /// model, and why it dropped objects a real gripper holds.
    RigidPoints,
}

/// The arm. Its base frame is the cell's base frame, so the bin pose places the bin
/// relative to the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// UR5 URDF (with collision meshes), relative to this file.
    pub urdf: PathBuf,
    /// Pose of the tool centre point (midway between the finger pads) in the flange frame
    /// (`tool0`, z out of the flange).
    pub flange_to_tcp: PoseSpec,
    /// Joint configuration the arm starts in and returns to, degrees.
    pub home_deg: [f64; 6],
    /// Per-joint limits of timed trajectories (degrees per s, s^2, s^3).
    pub max_velocity_deg: [f64; 6],
    pub max_acceleration_deg: [f64; 6],
    pub max_jerk_deg: [f64; 6],
}

/// Seeds of everything random in the cell: scene sampling and scanner noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedConfig {
    /// Seed for scenes whose spec gives none.
    pub scenes: u64,
    /// Base seed of the scanner's noise; each capture mixes in the scene seed and its index.
    pub scanner: u64,
}

/// The table top, an axis-aligned box in the base frame; lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableConfig {
    /// Height of the table top (the robot stands on it).
    pub top_z: f64,
    /// Centre of the table top in x, y.
    pub centre_xy: [f64; 2],
    /// Extent in x, y.
    pub size: [f64; 2],
    /// Thickness of the table top, metres.
    pub thickness: f64,
}

/// An open box. Its frame has the origin at the centre of the outer bottom face, z up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BinConfig {
    /// Pose of the bin frame (centre of the outer bottom face) in the base frame.
    pub pose: PoseSpec,
    /// Inner length (x), width (y) and depth (z).
    pub inner_size: [f64; 3],
    /// Thickness of the four walls, metres.
    pub wall_thickness: f64,
    /// Thickness of the floor, metres.
    pub floor_thickness: f64,
}

impl BinConfig {
    /// The bin frame in the base frame.
    pub fn isometry(&self) -> Isometry3<f64> {
        self.pose.isometry()
    }

    /// The inner cavity as (min, max) corners in the bin frame.
    pub fn inner_box(&self) -> (Point3<f64>, Point3<f64>) {
        let [x, y, z] = self.inner_size;
        let f = self.floor_thickness;
        (Point3::new(-x / 2.0, -y / 2.0, f), Point3::new(x / 2.0, y / 2.0, f + z))
    }

    /// The eight corners of the inner cavity in the base frame.
    pub fn inner_corners(&self) -> [Point3<f64>; 8] {
        let (lo, hi) = self.inner_box();
        let centre = nalgebra::center(&lo, &hi);
        box_corners(&((hi - lo) / 2.0), &(self.isometry() * Isometry3::translation(centre.x, centre.y, centre.z)))
    }

    /// Whether a base-frame point lies in the cavity, grown by `margin` on every side but the top,
    /// and up to `above_rim` over the rim.
    pub fn contains(&self, p: &Point3<f64>, margin: f64, above_rim: f64) -> bool {
        let local = self.isometry().inverse_transform_point(p);
        let (lo, hi) = self.inner_box();
        local.x.abs() <= hi.x + margin
            && local.y.abs() <= hi.y + margin
            && local.z >= lo.z - margin
            && local.z <= hi.z + above_rim
    }

    /// Half extents and centres (bin frame) of the floor and the four walls, as boxes.
    pub fn slabs(&self) -> Vec<(Vector3<f64>, Point3<f64>)> {
        let [x, y, z] = self.inner_size;
        let (t, f) = (self.wall_thickness, self.floor_thickness);
        let (ox, oy, h) = (x / 2.0 + t, y / 2.0 + t, f + z);
        vec![
            (Vector3::new(ox, oy, f / 2.0), Point3::new(0.0, 0.0, f / 2.0)),
            (Vector3::new(t / 2.0, oy, h / 2.0), Point3::new(x / 2.0 + t / 2.0, 0.0, h / 2.0)),
            (Vector3::new(t / 2.0, oy, h / 2.0), Point3::new(-x / 2.0 - t / 2.0, 0.0, h / 2.0)),
            (Vector3::new(x / 2.0, t / 2.0, h / 2.0), Point3::new(0.0, y / 2.0 + t / 2.0, h / 2.0)),
            (Vector3::new(x / 2.0, t / 2.0, h / 2.0), Point3::new(0.0, -y / 2.0 - t / 2.0, h / 2.0)),
        ]
    }
}

/// A structured-light scanner: a pinhole camera plus a projector beside it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScannerConfig {
    /// Pose of the camera's optical frame (z forward, x right, y down).
    pub pose: PoseSpec,
    /// Image width and height in pixels.
    pub resolution: [u32; 2],
    /// Horizontal field of view (square pixels, centred principal point); or give `intrinsics`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov_deg: Option<f64>,
    /// Explicit pinhole intrinsics in pixels, instead of `fov_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intrinsics: Option<CameraIntrinsics>,
    /// Nearest and farthest measurable distance along the ray.
    pub range: [f64; 2],
    /// Standard deviation of the Gaussian depth noise along each ray.
    pub depth_noise_sigma: f64,
    /// Projector position in the camera's optical frame.
    pub projector_offset: [f64; 3],
    /// Points whose surface is seen more obliquely than this (angle between ray and normal) drop out.
    pub grazing_limit_deg: f64,
    /// Size of the scanner's housing, a box in the optical frame spanning camera and projector
    /// (x along the baseline): an obstacle the arm must avoid.
    pub housing_size: [f64; 3],
}

impl ScannerConfig {
    /// The camera's intrinsics: `intrinsics` if given, else square pixels from `fov_deg`.
    pub fn camera(&self) -> CameraIntrinsics {
        self.intrinsics.unwrap_or_else(|| {
            CameraIntrinsics::from_fov(self.resolution[0], self.resolution[1], self.fov_deg.unwrap_or(50.0))
        })
    }

    /// The camera's optical frame in the base frame.
    pub fn isometry(&self) -> Isometry3<f64> {
        self.pose.isometry()
    }

    /// The housing as (half extents, pose of its centre) in the base frame: centred between
    /// camera and projector, aligned with the optical frame.
    pub fn housing(&self) -> (Vector3<f64>, Isometry3<f64>) {
        let centre = Vector3::from(self.projector_offset) / 2.0;
        (Vector3::from(self.housing_size) / 2.0, self.isometry() * Isometry3::translation(centre.x, centre.y, centre.z))
    }

    /// Projector position in the base frame.
    pub fn projector_position(&self) -> Point3<f64> {
        self.isometry() * Point3::from(self.projector_offset)
    }
}

/// Where carried objects are released: an axis-aligned box in the base frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropZoneConfig {
    /// Centre of the box in the base frame, metres.
    pub centre: [f64; 3],
    /// Extent of the box in x, y, z, metres.
    pub size: [f64; 3],
}

/// The rapier simulation: time step, contact coefficients and when a settle stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsConfig {
    /// Simulation time step in seconds.
    pub time_step: f64,
    /// Coulomb friction coefficient of every contact.
    pub friction: f64,
    /// Coefficient of restitution of every contact (0 no bounce, 1 elastic).
    pub restitution: f64,
    /// Damping of every object's spin (1/s): stands in for the rolling resistance rapier
    /// lacks, without which round objects roll forever on a flat floor.
    pub angular_damping: f64,
    /// Settling stops when every object is slower than these for `rest_time` seconds...
    pub rest_linear_speed: f64,
    /// Angular speed below which an object counts as at rest, rad/s.
    pub rest_angular_speed: f64,
    /// How long every object must stay below the rest speeds, seconds.
    pub rest_time: f64,
    /// ...or after this much simulated time.
    pub settle_time_cap: f64,
    /// Height above the bin rim from which pile objects are dropped.
    pub drop_height: f64,
}

impl ConfigFile for CellConfig {
    fn resolve_paths(&mut self, base: &Path) {
        resolve(base, &mut self.objects);
        resolve(base, &mut self.robot.urdf);
        resolve(base, &mut self.gripper.geometry);
        self.grasping.resolve_paths(base);
    }

    fn validate(&self) -> Result<(), Invalid> {
        let t = &self.table;
        positive("table.size", &t.size)?;
        positive("table.thickness", &[t.thickness])?;
        finite("table.top_z", &[t.top_z])?;
        finite("table.centre_xy", &t.centre_xy)?;
        let b = &self.bin;
        finite_pose("bin.pose", &b.pose)?;
        positive("bin.inner_size", &b.inner_size)?;
        positive("bin.wall_thickness", &[b.wall_thickness])?;
        positive("bin.floor_thickness", &[b.floor_thickness])?;
        if (b.pose.xyz[2] - t.top_z).abs() > 1e-3 {
            return Err(Invalid::new(
                "bin.pose.xyz",
                b.pose.xyz,
                format!("the bin must stand on the table top (z = {})", t.top_z),
            ));
        }
        self.validate_scanner()?;
        let d = &self.drop_zone;
        finite("drop_zone.centre", &d.centre)?;
        positive("drop_zone.size", &d.size)?;
        if b.contains(&Point3::from(d.centre), b.wall_thickness, 0.5) {
            return Err(Invalid::new("drop_zone.centre", d.centre, "lies over the bin"));
        }
        let p = &self.physics;
        in_range("physics.time_step", p.time_step, 1e-4, 0.05)?;
        in_range("physics.friction", p.friction, 0.0, 5.0)?;
        in_range("physics.restitution", p.restitution, 0.0, 1.0)?;
        in_range("physics.angular_damping", p.angular_damping, 0.0, 100.0)?;
        positive("physics.rest_linear_speed", &[p.rest_linear_speed])?;
        positive("physics.rest_angular_speed", &[p.rest_angular_speed])?;
        positive("physics.rest_time", &[p.rest_time])?;
        positive("physics.settle_time_cap", &[p.settle_time_cap])?;
        positive("physics.drop_height", &[p.drop_height])?;
        let r = &self.robot;
        finite_pose("robot.flange_to_tcp", &r.flange_to_tcp)?;
        if !r.home_deg.iter().all(|q| q.is_finite() && q.abs() <= 360.0) {
            return Err(Invalid::new("robot.home_deg", r.home_deg, "each joint must be within +-360 degrees"));
        }
        positive("robot.max_velocity_deg", &r.max_velocity_deg)?;
        positive("robot.max_acceleration_deg", &r.max_acceleration_deg)?;
        positive("robot.max_jerk_deg", &r.max_jerk_deg)?;
        let g = &self.gripper;
        in_range("gripper.stroke", g.stroke, 0.01, 0.2)?;
        in_range("gripper.force", g.force, 20.0, 235.0)?;
        in_range("gripper.speed", g.speed, 0.02, 0.15)?;
        self.grasping.validate()?;
        self.trials.validate()
    }
}

/// A fixed obstacle of the cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Obstacle {
    /// The table top.
    Table,
    /// The bin's floor slab.
    BinFloor,
    /// A bin wall, named by the side of the bin (bin frame) it closes: `+x`, `-x`, `+y`, `-y`.
    BinWall(&'static str),
    /// The scanner's housing over the bin.
    ScannerHousing,
}

impl std::fmt::Display for Obstacle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Obstacle::Table => write!(f, "table"),
            Obstacle::BinFloor => write!(f, "bin floor"),
            Obstacle::BinWall(side) => write!(f, "bin wall {side}"),
            Obstacle::ScannerHousing => write!(f, "scanner housing"),
        }
    }
}

impl CellConfig {
    /// The cell's fixed boxes as (obstacle, half extents, pose in the base frame): the table
    /// first, then the bin floor and walls, then (`with_housing`) the scanner housing.
    pub fn obstacles(&self, with_housing: bool) -> Vec<(Obstacle, Vector3<f64>, Isometry3<f64>)> {
        let t = &self.table;
        let table_pose = Isometry3::translation(t.centre_xy[0], t.centre_xy[1], t.top_z - t.thickness / 2.0);
        let table_half = Vector3::new(t.size[0] / 2.0, t.size[1] / 2.0, t.thickness / 2.0);
        let mut out = vec![(Obstacle::Table, table_half, table_pose)];
        let bin = self.bin.isometry();
        // `BinConfig::slabs` order: floor, +x, -x, +y, -y.
        let names = [Obstacle::BinFloor, Obstacle::BinWall("+x"), Obstacle::BinWall("-x")];
        let names = names.into_iter().chain([Obstacle::BinWall("+y"), Obstacle::BinWall("-y")]);
        for (obstacle, (half, centre)) in names.zip(self.bin.slabs()) {
            out.push((obstacle, half, bin * Isometry3::translation(centre.x, centre.y, centre.z)));
        }
        if with_housing {
            let (half, pose) = self.scanner.housing();
            out.push((Obstacle::ScannerHousing, half, pose));
        }
        out
    }

    fn validate_scanner(&self) -> Result<(), Invalid> {
        let s = &self.scanner;
        finite_pose("scanner.pose", &s.pose)?;
        let [w, h] = s.resolution;
        if w == 0 || h == 0 || w > 8192 || h > 8192 {
            return Err(Invalid::new("scanner.resolution", s.resolution, "each side must be 1..=8192 pixels"));
        }
        match (s.fov_deg, s.intrinsics) {
            (Some(_), Some(_)) => {
                return Err(Invalid::new("scanner.fov_deg", s.fov_deg, "give fov_deg or intrinsics, not both"));
            }
            (None, None) => return Err(Invalid::new("scanner.fov_deg", s.fov_deg, "give fov_deg or intrinsics")),
            (Some(f), None) => in_range("scanner.fov_deg", f, 1.0, 170.0)?,
            (None, Some(k)) => positive("scanner.intrinsics", &[k.fx, k.fy])?,
        }
        let [near, far] = s.range;
        if !(near.is_finite() && far.is_finite() && 0.0 < near && near < far) {
            return Err(Invalid::new("scanner.range", s.range, "must be 0 < near < far"));
        }
        in_range("scanner.depth_noise_sigma", s.depth_noise_sigma, 0.0, 0.01)?;
        finite("scanner.projector_offset", &s.projector_offset)?;
        in_range("scanner.grazing_limit_deg", s.grazing_limit_deg, 1.0, 90.0)?;
        positive("scanner.housing_size", &s.housing_size)?;
        // Every corner of the bin cavity must be inside the image and the working range.
        let camera = s.camera();
        let to_camera = s.isometry().inverse();
        for corner in self.bin.inner_corners() {
            let p = to_camera * corner;
            match camera.project(&p) {
                Some((u, v)) if (0.0..w as f64).contains(&u) && (0.0..h as f64).contains(&v) => {}
                _ => {
                    return Err(Invalid::new(
                        "scanner.pose",
                        s.pose,
                        format!("bin corner {corner:.3} is outside the camera's view"),
                    ));
                }
            }
            let distance = p.coords.norm();
            if !(near..=far).contains(&distance) {
                return Err(Invalid::new(
                    "scanner.range",
                    s.range,
                    format!("bin corner {corner:.3} is {distance:.3} m from the camera, outside the working range"),
                ));
            }
        }
        Ok(())
    }
}

fn finite(field: &str, values: &[f64]) -> Result<(), Invalid> {
    if values.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(Invalid::new(field, values, "must be finite")) }
}

fn finite_pose(field: &str, pose: &PoseSpec) -> Result<(), Invalid> {
    if pose.is_finite() { Ok(()) } else { Err(Invalid::new(field, pose, "must be finite")) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{ConfigError, DEFAULT_SIM_YAML, load_cell, parse};

    fn parse_sim(text: &str) -> Result<CellConfig, ConfigError> {
        parse(text, Path::new("test/sim.yaml"), Path::new("test"))
    }

    #[test]
    fn embedded_default_is_valid_and_resolves_paths() {
        let cell = load_cell(None).unwrap();
        assert!(cell.objects.is_absolute() || cell.objects.starts_with("config"));
        assert!(cell.objects.ends_with("scenes/objects"), "{}", cell.objects.display());
        assert!(!cell.objects.components().any(|c| c == std::path::Component::ParentDir));
    }

    #[test]
    fn unknown_field_is_rejected_with_file_and_name() {
        let text = DEFAULT_SIM_YAML.replace("wall_thickness:", "wall_thicknes:");
        let message = parse_sim(&text).unwrap_err().to_string();
        assert!(message.contains("test/sim.yaml") && message.contains("wall_thicknes"), "{message}");
    }

    #[test]
    fn invalid_values_name_field_and_value() {
        let text = DEFAULT_SIM_YAML.replace("depth_noise_sigma: 0.0005", "depth_noise_sigma: -0.5");
        let message = parse_sim(&text).unwrap_err().to_string();
        assert!(message.contains("scanner.depth_noise_sigma") && message.contains("-0.5"), "{message}");
    }

    #[test]
    fn repeated_failures_are_avoided_unless_turned_off() {
        assert!(load_cell(None).unwrap().trials.avoid_repeated_failures, "shipped on");
        let off = DEFAULT_SIM_YAML.replace("avoid_repeated_failures: true", "avoid_repeated_failures: false");
        assert!(!parse_sim(&off).unwrap().trials.avoid_repeated_failures);
        let absent = DEFAULT_SIM_YAML.replace("avoid_repeated_failures: true", "");
        assert!(parse_sim(&absent).unwrap().trials.avoid_repeated_failures, "on by default");
        let bad = DEFAULT_SIM_YAML.replace("avoid_repeated_failures: true", "avoid_repeated_failures: 3");
        let message = parse_sim(&bad).unwrap_err().to_string();
        assert!(message.contains("test/sim.yaml") && message.contains("avoid_repeated_failures"), "{message}");
    }

    #[test]
    fn bin_outside_view_is_rejected() {
        let mut cell = load_cell(None).unwrap();
        cell.scanner.pose.xyz[0] += 1.0;
        let err = cell.validate().unwrap_err();
        assert_eq!(err.field, "scanner.pose", "{err:?}");
        let mut cell = load_cell(None).unwrap();
        cell.scanner.range = [0.2, 0.5];
        assert_eq!(cell.validate().unwrap_err().field, "scanner.range");
    }

    #[test]
    fn bin_contains_its_cavity_only() {
        let cell = load_cell(None).unwrap();
        let centre = cell.bin.isometry() * Point3::new(0.0, 0.0, 0.05);
        assert!(cell.bin.contains(&centre, 0.0, 0.0));
        let outside = cell.bin.isometry() * Point3::new(cell.bin.inner_size[0], 0.0, 0.05);
        assert!(!cell.bin.contains(&outside, 0.0, 0.0));
    }
}
