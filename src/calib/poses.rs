//! Calibration poses: generated inside the scanner's view and range, or read from a file;
//! either way each is reached by the UR5's IK within its joint limits, the straight joint move
//! to it from the previous pose is collision-checked with the cell planner's model
//! ([`ArmCollision`]) with the sphere as a held object, and timed with the cell's limits.
//!
//! Generated poses: a sphere centre drawn in the inner part of the image (`image_margin`) at a
//! distance inside the scanner's range (`range_margin`) and at least `min_height` above the
//! table; the tool's approach axis (TCP z, along which the sphere sits) points at the scanner,
//! tilted by `tilt_deg` about a random horizontal axis and spun about itself at random, so the
//! sphere faces the scanner with the gripper behind it. Candidates closer than `min_spacing` to
//! an earlier pose, out of reach, or colliding are dropped.
//!
//! Pose files, YAML: `joints_deg: [[q1..q6], ...]` (degrees) or `tcp: [{ xyz: [..], rpy_deg:
//! [..] }, ...]` (the TCP in the base frame); CSV: one pose a line, six joint angles in
//! degrees (`#` comments and a header line of names allowed).

use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::{CalibError, CalibrationConfig};
use crate::config::CellConfig;
use crate::geometry::PoseSpec;
use crate::geometry::shapes::ellipsoid;
use crate::robot::collision::{ArmCollision, HeldObject};
use crate::robot::ik::Ur5;
use crate::robot::model::RobotModel;
use crate::robot::timing::{JointLimits, TimedTrajectory, time_path};

/// The held sphere is checked grown by this (m): its offset in the TCP frame is only a guess.
pub const SPHERE_CLEARANCE: f64 = 0.01;

/// One pose to visit.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationPose {
    /// Joint configuration, rad.
    pub q: [f64; 6],
    /// TCP pose in the base frame at `q`.
    pub tcp: Isometry3<f64>,
    /// Where the sphere is expected in the base frame (the offset guess at `tcp`).
    pub expected_centre: Point3<f64>,
}

/// The poses in order with the timed moves between them.
#[derive(Debug, Clone)]
pub struct CalibrationPlan {
    /// Where the arm starts (and returns to), rad.
    pub start: [f64; 6],
    /// The poses.
    pub poses: Vec<CalibrationPose>,
    /// `moves[i]` goes from the previous pose (or `start`) to `poses[i]`.
    pub moves: Vec<TimedTrajectory>,
    /// From the last pose back to `start`.
    pub back: TimedTrajectory,
}

impl CalibrationPlan {
    /// Total time of the moves, s.
    pub fn duration(&self) -> f64 {
        self.moves.iter().map(TimedTrajectory::duration).sum::<f64>() + self.back.duration()
    }
}

/// A requested pose: joints, or a TCP pose to solve the IK for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseTarget {
    /// Joint angles, rad.
    Joints([f64; 6]),
    /// TCP pose in the base frame.
    Tcp(Isometry3<f64>),
}

/// The arm's kinematics and collision model with the sphere held, and the cell's limits.
struct Mover {
    ur5: Ur5,
    collision: ArmCollision,
    held: HeldObject,
    limits: JointLimits,
    offset: Vector3<f64>,
}

impl Mover {
    fn new(cell: &CellConfig, config: &CalibrationConfig) -> Result<Self, CalibError> {
        let robot = |e: &dyn std::fmt::Display| CalibError::Robot(e.to_string());
        let model = RobotModel::from_cell(cell).map_err(|e| robot(&e))?;
        let ur5 = Ur5::new(model.joint_range());
        let collision = ArmCollision::new(model, cell).map_err(|e| robot(&e))?;
        let offset = Vector3::from(config.sphere_offset_guess);
        let r = (config.sphere_radius() + SPHERE_CLEARANCE) as f32;
        let sphere: Vec<Point3<f64>> =
            ellipsoid([r; 3], 12, 6).vertices.iter().map(|v| v.cast::<f64>() + offset).collect();
        let held = collision.hold(&[sphere]).map_err(|e| robot(&e))?;
        let limits = JointLimits::from_config(cell, config.poses.speed_scale)?;
        Ok(Self { ur5, collision, held, limits, offset })
    }

    fn model(&self) -> &RobotModel {
        self.collision.model()
    }

    fn pose(&self, q: [f64; 6]) -> CalibrationPose {
        let tcp = self.model().tcp(&q);
        CalibrationPose { q, tcp, expected_centre: tcp * Point3::from(self.offset) }
    }

    /// The IK solution for `tcp` nearest `near`.
    fn reach(&self, tcp: &Isometry3<f64>, near: &[f64; 6]) -> Option<[f64; 6]> {
        self.ur5.best(&(tcp * self.model().flange_to_tcp().inverse()), near)
    }

    /// The contact on the straight move `a` to `b` with the sphere held, if any.
    fn collision(&self, a: &[f64; 6], b: &[f64; 6]) -> Option<String> {
        self.collision.first_collision_holding(Some(&self.held), a, b).map(|c| c.contact.to_string())
    }

    fn time(&self, a: &[f64; 6], b: &[f64; 6]) -> Result<TimedTrajectory, CalibError> {
        Ok(time_path(&[*a, *b], &self.limits, &[])?)
    }

    fn plan(&self, start: &[f64; 6], poses: Vec<CalibrationPose>) -> Result<CalibrationPlan, CalibError> {
        let mut moves = Vec::with_capacity(poses.len());
        let mut previous = *start;
        for (index, pose) in poses.iter().enumerate() {
            if let Some(contact) = self.collision(&previous, &pose.q) {
                return Err(CalibError::Collision { index, contact });
            }
            moves.push(self.time(&previous, &pose.q)?);
            previous = pose.q;
        }
        if let Some(contact) = self.collision(&previous, start) {
            return Err(CalibError::Collision { index: poses.len(), contact });
        }
        let back = self.time(&previous, start)?;
        Ok(CalibrationPlan { start: *start, poses, moves, back })
    }
}

/// `config.poses.count` poses with the sphere in the view of the scanner at `scanner_to_base`
/// (the configured pose: the guess the calibration corrects), starting from `start`.
pub fn generate(
    cell: &CellConfig,
    scanner_to_base: &Isometry3<f64>,
    config: &CalibrationConfig,
    start: &[f64; 6],
) -> Result<CalibrationPlan, CalibError> {
    let mover = Mover::new(cell, config)?;
    let g = &config.poses;
    let k = cell.scanner.camera();
    let [w, h] = cell.scanner.resolution.map(f64::from);
    let (near, far) = (cell.scanner.range[0] + g.range_margin, cell.scanner.range[1] - g.range_margin);
    let scanner_origin = Point3::from(scanner_to_base.translation.vector);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut poses: Vec<CalibrationPose> = Vec::with_capacity(g.count);
    let mut previous = *start;
    let mut tries = 0;
    while poses.len() < g.count && tries < g.max_tries {
        tries += 1;
        let keep = 1.0 - g.image_margin;
        let u = k.cx + rng.random_range(-keep..=keep) * w / 2.0;
        let v = k.cy + rng.random_range(-keep..=keep) * h / 2.0;
        if near >= far {
            break;
        }
        let distance = rng.random_range(near..far);
        let centre = scanner_to_base * Point3::from(k.ray(u, v) * distance);
        if centre.z < cell.table.top_z + g.min_height
            || poses.iter().any(|p| (p.expected_centre - centre).norm() < g.min_spacing)
        {
            continue;
        }
        let to_scanner = Unit::new_normalize(scanner_origin - centre);
        let align = UnitQuaternion::rotation_between(&Vector3::z(), &to_scanner)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        let azimuth = rng.random_range(0.0..std::f64::consts::TAU);
        let tilt_axis = to_scanner.cross(&Vector3::new(azimuth.cos(), azimuth.sin(), 0.0));
        let Some(tilt_axis) = Unit::try_new(tilt_axis, 1e-6) else { continue };
        let tilt = rng.random_range(g.tilt_deg[0]..=g.tilt_deg[1]).to_radians();
        let spin = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let rotation = UnitQuaternion::from_axis_angle(&tilt_axis, tilt)
            * align
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), spin);
        let tcp = Isometry3::from_parts(Translation3::from(centre.coords - rotation * mover.offset), rotation);
        let Some(q) = mover.reach(&tcp, &previous) else { continue };
        if mover.collision(&previous, &q).is_some() {
            continue;
        }
        poses.push(mover.pose(q));
        previous = q;
    }
    if poses.len() < g.count {
        return Err(CalibError::NotEnoughPoses { found: poses.len(), wanted: g.count, tries });
    }
    mover.plan(start, poses)
}

/// Plans `targets` in order from `start`: IK for TCP targets (nearest the previous pose),
/// joint limits, collisions with the sphere held, timing. Errors name the pose.
pub fn plan_poses(
    cell: &CellConfig,
    config: &CalibrationConfig,
    targets: &[PoseTarget],
    start: &[f64; 6],
) -> Result<CalibrationPlan, CalibError> {
    let mover = Mover::new(cell, config)?;
    let mut poses = Vec::with_capacity(targets.len());
    let mut previous = *start;
    for (index, target) in targets.iter().enumerate() {
        let q = match target {
            PoseTarget::Joints(q) => {
                mover.model().check_limits(q).map_err(|e| CalibError::Unreachable { index, reason: e.to_string() })?;
                *q
            }
            PoseTarget::Tcp(tcp) => mover.reach(tcp, &previous).ok_or_else(|| CalibError::Unreachable {
                index,
                reason: "no IK solution within the joint limits".into(),
            })?,
        };
        poses.push(mover.pose(q));
        previous = q;
    }
    mover.plan(start, poses)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    #[serde(default)]
    joints_deg: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    tcp: Option<Vec<PoseSpec>>,
}

/// Reads a pose file (module doc: YAML `joints_deg` / `tcp`, or CSV of joint degrees). Errors
/// name the file and the pose or line: unreadable, unparsable, empty, a row of other than six
/// numbers, a NaN or infinite value.
pub fn load_pose_file(path: &Path) -> Result<Vec<PoseTarget>, CalibError> {
    let bad = |reason: String| CalibError::BadPoseFile { path: path.into(), reason };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let targets = if is_csv { parse_csv(&text, &bad) } else { parse_yaml(&text, &bad) }?;
    if targets.is_empty() {
        return Err(bad("no poses".into()));
    }
    Ok(targets)
}

/// Makes the pose file's [`CalibError::BadPoseFile`] from a reason.
type BadFile<'a> = &'a dyn Fn(String) -> CalibError;

fn joints(row: &[f64], what: &str, bad: BadFile) -> Result<PoseTarget, CalibError> {
    let q: [f64; 6] =
        row.try_into().map_err(|_| bad(format!("{what}: {} values, expected 6 joint angles", row.len())))?;
    if let Some(j) = q.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!("{what}: joint {} is {} (not finite)", j + 1, q[j])));
    }
    Ok(PoseTarget::Joints(q.map(f64::to_radians)))
}

fn parse_yaml(text: &str, bad: BadFile) -> Result<Vec<PoseTarget>, CalibError> {
    let file: PoseFile = yaml_serde::from_str(text).map_err(|e| bad(e.to_string()))?;
    match (file.joints_deg, file.tcp) {
        (Some(rows), None) => rows.iter().enumerate().map(|(i, row)| joints(row, &format!("pose {i}"), bad)).collect(),
        (None, Some(poses)) => poses
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if p.is_finite() {
                    Ok(PoseTarget::Tcp(p.isometry()))
                } else {
                    Err(bad(format!("pose {i}: not finite: {p:?}")))
                }
            })
            .collect(),
        (Some(_), Some(_)) => Err(bad("give either `joints_deg` or `tcp`, not both".into())),
        (None, None) => Err(bad("no `joints_deg` or `tcp` list".into())),
    }
}

fn parse_csv(text: &str, bad: BadFile) -> Result<Vec<PoseTarget>, CalibError> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split([',', ';']).map(str::trim).collect();
        let values: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match values {
            Ok(row) => out.push(joints(&row, &format!("line {}", n + 1), bad)?),
            // A header of names only before the first pose.
            Err(_) if out.is_empty() && fields.iter().all(|f| f.parse::<f64>().is_err()) => continue,
            Err(e) => return Err(bad(format!("line {}: {e}", n + 1))),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_cell;

    fn write(name: &str, text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        (dir, path)
    }

    #[test]
    fn pose_files_parse_and_bad_ones_say_why() {
        let (_d, yaml) =
            write("p.yaml", "joints_deg:\n  - [0, -90, 90, -90, -90, 0]\n  - [10, -80, 80, -90, -90, 0]\n");
        assert_eq!(load_pose_file(&yaml).unwrap().len(), 2);
        let (_d, tcp) = write("t.yaml", "tcp:\n  - { xyz: [0.5, 0, 0.4], rpy_deg: [0, 0, 0] }\n");
        assert!(matches!(load_pose_file(&tcp).unwrap()[0], PoseTarget::Tcp(_)));
        let (_d, csv) = write("p.csv", "q1,q2,q3,q4,q5,q6\n0,-90,90,-90,-90,0 # home\n\n5,-85,85,-90,-90,0\n");
        assert_eq!(load_pose_file(&csv).unwrap().len(), 2);
        for (name, text, needle) in [
            ("nan.yaml", "joints_deg:\n  - [0, -90, .nan, -90, -90, 0]\n", "joint 3"),
            ("five.yaml", "joints_deg:\n  - [0, -90, 90, -90, -90]\n", "5 values"),
            ("nan.csv", "0,-90,90,-90,-90,0\n0,-90,NaN,-90,-90,0\n", "line 2"),
            ("word.csv", "0,-90,90,-90,-90,0\n0,-90,x,-90,-90,0\n", "line 2"),
            ("empty.csv", "# nothing\n", "no poses"),
            ("both.yaml", "joints_deg: []\ntcp: []\n", "either"),
            ("tcp.yaml", "tcp:\n  - { xyz: [0.5, .nan, 0.4] }\n", "not finite"),
        ] {
            let (_d, path) = write(name, text);
            let err = load_pose_file(&path).unwrap_err();
            assert!(matches!(err, CalibError::BadPoseFile { .. }) && err.to_string().contains(needle), "{name}: {err}");
        }
        let err = load_pose_file(Path::new("/nonexistent/poses.yaml")).unwrap_err();
        assert!(err.to_string().contains("cannot read"), "{err}");
    }

    #[test]
    fn generated_poses_are_in_view_reachable_varied_and_clear() {
        let cell = load_cell(None).unwrap();
        let config = CalibrationConfig::default();
        let home = cell.robot.home_deg.map(f64::to_radians);
        let scanner = cell.scanner.isometry();
        let plan = generate(&cell, &scanner, &config, &home).unwrap();
        assert_eq!(plan.poses.len(), config.poses.count);
        assert_eq!(plan.moves.len(), plan.poses.len());
        let k = cell.scanner.camera();
        let mover = Mover::new(&cell, &config).unwrap();
        let mut previous = home;
        for pose in &plan.poses {
            let local = scanner.inverse_transform_point(&pose.expected_centre);
            let (u, v) = k.project(&local).unwrap();
            let d = local.coords.norm();
            assert!(u > 0.0 && u < 1032.0 && v > 0.0 && v < 772.0, "in the image: {u} {v}");
            assert!(d > cell.scanner.range[0] && d < cell.scanner.range[1], "in range: {d}");
            let approach = pose.tcp.rotation * Vector3::z();
            let tilt = approach.angle(&(scanner.translation.vector - pose.expected_centre.coords)).to_degrees();
            assert!((14.9..35.1).contains(&tilt), "tilt {tilt}");
            assert!(mover.model().check_limits(&pose.q).is_ok());
            assert!(mover.collision(&previous, &pose.q).is_none());
            previous = pose.q;
        }
        let spread =
            plan.poses.iter().map(|p| p.tcp.rotation.angle_to(&plan.poses[0].tcp.rotation)).fold(0.0, f64::max);
        assert!(spread.to_degrees() > 30.0, "orientations vary: {}", spread.to_degrees());
        println!("{} poses, {:.1} s of moves", plan.poses.len(), plan.duration());
    }

    #[test]
    fn an_unreachable_tcp_pose_is_named() {
        let cell = load_cell(None).unwrap();
        let home = cell.robot.home_deg.map(f64::to_radians);
        let far = PoseTarget::Tcp(Isometry3::translation(3.0, 0.0, 0.5));
        let err =
            plan_poses(&cell, &CalibrationConfig::default(), &[PoseTarget::Joints(home), far], &home).unwrap_err();
        assert!(matches!(err, CalibError::Unreachable { index: 1, .. }), "{err}");
        let out_of_limits = PoseTarget::Joints([0.0, -1.57, 1.57, -1.57, -1.57, 9.0]);
        let err = plan_poses(&cell, &CalibrationConfig::default(), &[out_of_limits], &home).unwrap_err();
        assert!(matches!(err, CalibError::Unreachable { index: 0, .. }), "{err}");
    }
}
