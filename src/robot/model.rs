//! The arm's URDF model: loading and checking the file (urdf-rs), the `k` kinematic tree,
//! joint limits, forward kinematics of every link (fast path for the flange `tool0`), the
//! TCP, and each link's convex collision pieces. `k`'s nalgebra 0.30 stays inside this module.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};

use super::ik::JointRange;

use crate::config::CellConfig;
use crate::geometry::ply;

/// The flange frame (ROS-Industrial's `tool0`, z out of the flange).
pub const FLANGE_LINK: &str = "tool0";

/// The UR controller's base frame (ROS-Industrial's `base`): the frame the analytic IK, RTDE
/// and the cell config use. All poses are given in it; a URDF without it uses its root link.
pub const BASE_LINK: &str = "base";

/// Number of arm joints.
pub const DOF: usize = 6;

#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{path}: cannot read: {error}")]
    Io { path: PathBuf, error: std::io::Error },
    #[error("{path}: not a valid URDF: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: {message}")]
    Structure { path: PathBuf, message: String },
    #[error("{path}: joint `{joint}`: {message}")]
    Joint { path: PathBuf, joint: String, message: String },
    #[error("{path}: link `{link}`: collision {index}: {message}")]
    Collision { path: PathBuf, link: String, index: usize, message: String },
    #[error("{path}: the Jacobian solver did not reach the pose from {seed:?}: {message}")]
    NoNumericSolution { path: PathBuf, seed: [f64; DOF], message: String },
    #[error("joint {index} ({joint}) at {value:.4} rad is outside its limits [{lower:.4}, {upper:.4}]")]
    OutOfLimits { index: usize, joint: String, value: f64, lower: f64, upper: f64 },
}

/// One arm joint as the URDF gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    pub name: String,
    /// Position limits, rad (infinite for a continuous joint).
    pub lower: f64,
    pub upper: f64,
    /// Speed limit, rad/s.
    pub velocity: f64,
    /// Torque limit, N m.
    pub effort: f64,
}

/// A link's collision geometry: convex pieces, each a point set whose convex hull is the
/// piece, in the link frame (the URDF collision origin and mesh scale already applied).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkCollision {
    pub link: String,
    /// Position of the link in [`RobotModel::link_names`] and [`RobotModel::link_poses`].
    pub index: usize,
    pub pieces: Vec<Vec<Point3<f32>>>,
}

/// One arm joint of the flange fast path: the fixed transform from the previous joint's
/// frame (fixed joints in between folded in) and the rotation axis.
#[derive(Debug, Clone)]
struct Step {
    origin: Isometry3<f64>,
    axis: Unit<Vector3<f64>>,
}

/// A 6-joint arm loaded from a URDF.
#[derive(Debug)]
pub struct RobotModel {
    path: PathBuf,
    name: String,
    /// `k` caches transforms inside the chain: the lock makes "set positions, update,
    /// read" one step when threads share the model.
    chain: Mutex<k::Chain<f64>>,
    /// Link names in `k`'s node order, and the node each link belongs to.
    links: Vec<(String, usize)>,
    joints: Vec<JointInfo>,
    /// Pose of the URDF root in the base frame.
    root_in_base: Isometry3<f64>,
    steps: [Step; DOF],
    /// Per link (in `links` order): how many arm joints move it, and its fixed pose in the
    /// frame after the last of them, so link poses need no `k` traversal.
    link_offsets: Vec<(usize, Isometry3<f64>)>,
    /// Last arm joint's frame to the flange.
    flange_tail: Isometry3<f64>,
    flange_to_tcp: Isometry3<f64>,
    collisions: Vec<LinkCollision>,
}

impl RobotModel {
    /// Loads and checks a URDF: one tree of links, a `tool0` link, exactly six revolute
    /// joints, all between the root and `tool0`, and readable collision geometry.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|error| ModelError::Io { path: path.into(), error })?;
        let robot = urdf_rs::read_from_string(&text)
            .map_err(|e| ModelError::Parse { path: path.into(), message: e.to_string() })?;
        let tree = Tree::check(&robot, path)?;
        let to_flange = tree.path_to(FLANGE_LINK, path)?;
        let Arm { joints, steps, flange_tail } = arm_joints(&robot, &to_flange, path)?;
        let root_in_base = match tree.path_to(BASE_LINK, path) {
            Ok(to_base) => fixed_pose(&to_base, path)?.inverse(),
            Err(_) => Isometry3::identity(),
        };
        let chain = k::Chain::<f64>::from(&robot);
        let links: Vec<(String, usize)> = chain
            .iter()
            .enumerate()
            .filter_map(|(i, node)| node.link().as_ref().map(|l| (l.name.clone(), i)))
            .collect();
        let base_dir = path.parent().unwrap_or(Path::new(""));
        let mut collisions = Vec::new();
        for link in &robot.links {
            let pieces = link_pieces(link, base_dir, path)?;
            if !pieces.is_empty() {
                let index =
                    links.iter().position(|(name, _)| *name == link.name).ok_or_else(|| ModelError::Structure {
                        path: path.into(),
                        message: format!("link `{}` is not in the chain", link.name),
                    })?;
                collisions.push(LinkCollision { link: link.name.clone(), index, pieces });
            }
        }
        let mut model = Self {
            path: path.into(),
            name: robot.name.clone(),
            chain: Mutex::new(chain),
            links,
            joints,
            root_in_base,
            steps,
            link_offsets: Vec::new(),
            flange_to_tcp: Isometry3::identity(),
            flange_tail,
            collisions,
        };
        model.link_offsets = model.derive_link_offsets();
        Ok(model)
    }

    /// The cell's robot: its URDF (already resolved against the config file) and TCP offset.
    pub fn from_cell(cell: &CellConfig) -> Result<Self, ModelError> {
        Ok(Self::load(&cell.robot.urdf)?.with_flange_to_tcp(cell.robot.flange_to_tcp.isometry()))
    }

    pub fn with_flange_to_tcp(mut self, flange_to_tcp: Isometry3<f64>) -> Self {
        self.flange_to_tcp = flange_to_tcp;
        self
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The URDF's robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The six arm joints, base to wrist.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// Every link of the URDF, in the order of [`Self::link_poses`].
    pub fn link_names(&self) -> impl Iterator<Item = &str> {
        self.links.iter().map(|(name, _)| name.as_str())
    }

    pub fn flange_to_tcp(&self) -> &Isometry3<f64> {
        &self.flange_to_tcp
    }

    /// Links with collision geometry (frame-only links such as `base` and `tool0` have none).
    pub fn collisions(&self) -> &[LinkCollision] {
        &self.collisions
    }

    /// The joints' position limits, for inverse kinematics.
    pub fn joint_range(&self) -> JointRange {
        JointRange {
            lower: std::array::from_fn(|i| self.joints[i].lower),
            upper: std::array::from_fn(|i| self.joints[i].upper),
        }
    }

    /// An error naming the first joint outside its position limits.
    pub fn check_limits(&self, q: &[f64; DOF]) -> Result<(), ModelError> {
        for (index, (j, &value)) in self.joints.iter().zip(q).enumerate() {
            if !(j.lower..=j.upper).contains(&value) {
                let (joint, lower, upper) = (j.name.clone(), j.lower, j.upper);
                return Err(ModelError::OutOfLimits { index, joint, value, lower, upper });
            }
        }
        Ok(())
    }

    /// World (base frame) pose of every link at `q`, in [`Self::link_names`] order. Limits
    /// are not checked: forward kinematics is defined everywhere.
    pub fn link_poses(&self, q: &[f64; DOF]) -> Vec<Isometry3<f64>> {
        let frames = self.joint_frames(q);
        self.link_offsets.iter().map(|(after, offset)| frames[*after] * offset).collect()
    }

    /// The frame after each arm joint (index 0: the root), base frame.
    fn joint_frames(&self, q: &[f64; DOF]) -> [Isometry3<f64>; DOF + 1] {
        let mut frames = [self.root_in_base; DOF + 1];
        for (k, (step, &angle)) in self.steps.iter().zip(q).enumerate() {
            frames[k + 1] = frames[k] * step.origin * UnitQuaternion::from_axis_angle(&step.axis, angle);
        }
        frames
    }

    /// Each link's moving joints and fixed offset, from `k`'s chain: the last joint whose
    /// motion moves the link, and the link's pose in that joint's frame at q = 0.
    fn derive_link_offsets(&self) -> Vec<(usize, Isometry3<f64>)> {
        let zero = [0.0; DOF];
        let rest = self.link_poses_via_k(&zero);
        let turned: Vec<Vec<Isometry3<f64>>> = (0..DOF)
            .map(|i| {
                let mut q = zero;
                q[i] = 1.0;
                self.link_poses_via_k(&q)
            })
            .collect();
        let frames = self.joint_frames(&zero);
        (0..rest.len())
            .map(|l| {
                let moves = |i: usize| {
                    let (a, b) = (&rest[l], &turned[i][l]);
                    (a.translation.vector - b.translation.vector).norm() > 1e-9
                        || a.rotation.angle_to(&b.rotation) > 1e-9
                };
                let after = (0..DOF).rev().find(|&i| moves(i)).map_or(0, |i| i + 1);
                (after, frames[after].inverse() * rest[l])
            })
            .collect()
    }

    /// [`Self::link_poses`] through `k`'s chain.
    fn link_poses_via_k(&self, q: &[f64; DOF]) -> Vec<Isometry3<f64>> {
        // A panic elsewhere cannot leave the chain half-set: every call sets all positions.
        let chain = self.chain.lock().unwrap_or_else(PoisonError::into_inner);
        chain.set_joint_positions_unchecked(q);
        let nodes = chain.update_transforms();
        self.links.iter().map(|&(_, node)| self.root_in_base * from_k(&nodes[node])).collect()
    }

    /// `(link name, world pose)` of every link at `q`.
    pub fn fk(&self, q: &[f64; DOF]) -> Vec<(String, Isometry3<f64>)> {
        self.link_names().map(str::to_owned).zip(self.link_poses(q)).collect()
    }

    /// Pose of the flange `tool0` at `q`: six rotations and fixed transforms, no locking.
    pub fn flange(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.joint_frames(q)[DOF] * self.flange_tail
    }

    /// `k`'s Jacobian solver started at `seed`: refines an approximate solution, and serves
    /// chains without a closed form. Succeeds only within 1e-6 m and 1e-6 rad of `tool0`.
    pub fn solve_numeric(&self, tool0: &Isometry3<f64>, seed: &[f64; DOF]) -> Result<[f64; DOF], ModelError> {
        let fail = |message: String| ModelError::NoNumericSolution { path: self.path.clone(), seed: *seed, message };
        let chain = self.chain.lock().unwrap_or_else(PoisonError::into_inner);
        let end = chain.find_link(FLANGE_LINK).ok_or_else(|| fail(format!("no `{FLANGE_LINK}` link")))?;
        let arm = k::SerialChain::from_end(end);
        arm.set_joint_positions_unchecked(seed);
        arm.update_transforms();
        use k::InverseKinematicsSolver;
        let solver = k::JacobianIkSolver::new(1e-6, 1e-6, 0.5, 200);
        solver.solve(&arm, &to_k(&(self.root_in_base.inverse() * tool0))).map_err(|e| fail(e.to_string()))?;
        let q = arm.joint_positions();
        Ok(std::array::from_fn(|i| q[i]))
    }

    /// Pose of the tool centre point at `q`.
    pub fn tcp(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.flange(q) * self.flange_to_tcp
    }
}

/// The one place `k`'s nalgebra 0.30 meets ours: translation and quaternion components.
fn from_k(pose: &k::Isometry3<f64>) -> Isometry3<f64> {
    let (t, q) = (&pose.translation.vector, pose.rotation.quaternion());
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_unchecked(Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

fn to_k(pose: &Isometry3<f64>) -> k::Isometry3<f64> {
    let (t, q) = (&pose.translation.vector, pose.rotation.quaternion());
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::new_unchecked(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

/// The URDF's link tree, checked so that `k` (which panics or loops on broken trees) only
/// ever sees one rooted tree.
struct Tree<'a> {
    links: HashSet<&'a str>,
    /// Joint whose child each link is (absent for the root).
    parent_joint: HashMap<&'a str, &'a urdf_rs::Joint>,
}

impl<'a> Tree<'a> {
    fn check(robot: &'a urdf_rs::Robot, path: &Path) -> Result<Self, ModelError> {
        let fail = |message: String| ModelError::Structure { path: path.into(), message };
        let mut links = HashSet::new();
        for l in &robot.links {
            if !links.insert(l.name.as_str()) {
                return Err(fail(format!("link `{}` is defined twice", l.name)));
            }
        }
        let mut joint_names = HashSet::new();
        let mut parent_joint = HashMap::new();
        let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
        for j in &robot.joints {
            if !joint_names.insert(j.name.as_str()) {
                return Err(fail(format!("joint `{}` is defined twice", j.name)));
            }
            for end in [&j.parent.link, &j.child.link] {
                if !links.contains(end.as_str()) {
                    return Err(fail(format!("joint `{}` names link `{end}`, which is not defined", j.name)));
                }
            }
            if let Some(other) = parent_joint.insert(j.child.link.as_str(), j) {
                return Err(fail(format!(
                    "link `{}` is the child of both `{}` and `{}`",
                    j.child.link, other.name, j.name
                )));
            }
            children.entry(j.parent.link.as_str()).or_default().push(j.child.link.as_str());
        }
        let roots: Vec<&str> =
            robot.links.iter().map(|l| l.name.as_str()).filter(|l| !parent_joint.contains_key(l)).collect();
        let [root] = roots[..] else {
            return Err(fail(format!(
                "the links do not form one tree: {} root links ({}); is a joint missing?",
                roots.len(),
                roots.join(", ")
            )));
        };
        let mut reached = HashSet::from([root]);
        let mut stack = vec![root];
        while let Some(link) = stack.pop() {
            for &child in children.get(link).into_iter().flatten() {
                if reached.insert(child) {
                    stack.push(child);
                }
            }
        }
        if reached.len() != links.len() {
            let mut cut: Vec<&str> = links.difference(&reached).copied().collect();
            cut.sort_unstable();
            return Err(fail(format!("links {} form a cycle, not reachable from root `{root}`", cut.join(", "))));
        }
        Ok(Self { links, parent_joint })
    }

    /// Joints from the root down to `link`, in order.
    fn path_to(&self, link: &str, path: &Path) -> Result<Vec<&'a urdf_rs::Joint>, ModelError> {
        if !self.links.contains(link) {
            return Err(ModelError::Structure { path: path.into(), message: format!("no link named `{link}`") });
        }
        let mut joints = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint.get(at) {
            joints.push(*j);
            at = &j.parent.link;
        }
        joints.reverse();
        Ok(joints)
    }
}

fn joint_origin(j: &urdf_rs::Joint, path: &Path) -> Result<Isometry3<f64>, ModelError> {
    let (xyz, rpy) = (&j.origin.xyz.0, &j.origin.rpy.0);
    if !xyz.iter().chain(rpy).all(|v| v.is_finite()) {
        let message = format!("origin xyz {xyz:?} rpy {rpy:?} is not finite");
        return Err(ModelError::Joint { path: path.into(), joint: j.name.clone(), message });
    }
    Ok(pose_from(xyz, rpy))
}

/// URDF origin: translation, then fixed-axis roll, pitch, yaw (as `k` reads it too).
fn pose_from(xyz: &[f64; 3], rpy: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Pose of the end of a path of fixed joints relative to its start.
fn fixed_pose(joints: &[&urdf_rs::Joint], path: &Path) -> Result<Isometry3<f64>, ModelError> {
    joints.iter().try_fold(Isometry3::identity(), |pose, j| {
        if j.joint_type != urdf_rs::JointType::Fixed {
            let message = format!("moves, but lies between the root and `{BASE_LINK}`");
            return Err(ModelError::Joint { path: path.into(), joint: j.name.clone(), message });
        }
        Ok(pose * joint_origin(j, path)?)
    })
}

/// The arm joints on the path to the flange, as checked by [`arm_joints`].
struct Arm {
    joints: Vec<JointInfo>,
    steps: [Step; DOF],
    flange_tail: Isometry3<f64>,
}

/// The six arm joints on the path to the flange, their fast-path steps, and the fixed tail.
fn arm_joints(robot: &urdf_rs::Robot, to_flange: &[&urdf_rs::Joint], path: &Path) -> Result<Arm, ModelError> {
    use urdf_rs::JointType::{Continuous, Fixed, Revolute};
    let fail =
        |j: &urdf_rs::Joint, message: String| ModelError::Joint { path: path.into(), joint: j.name.clone(), message };
    let on_path: HashSet<&str> = to_flange.iter().map(|j| j.name.as_str()).collect();
    for j in &robot.joints {
        joint_origin(j, path)?;
        if j.mimic.is_some() {
            return Err(fail(j, "mimic joints are not supported".into()));
        }
        match j.joint_type {
            Fixed => {}
            Revolute | Continuous if on_path.contains(j.name.as_str()) => {}
            Revolute | Continuous => {
                return Err(fail(j, format!("moves, but is not between the root and `{FLANGE_LINK}`")));
            }
            ref other => return Err(fail(j, format!("type {other:?} is not supported (revolute or fixed only)"))),
        }
    }
    let mut joints = Vec::new();
    let mut steps = Vec::new();
    let mut pending = Isometry3::identity();
    for j in to_flange {
        pending *= joint_origin(j, path)?;
        if j.joint_type == Fixed {
            continue;
        }
        let axis = Vector3::from(j.axis.xyz.0);
        let axis = Unit::try_new(axis, 1e-9)
            .filter(|_| axis.iter().all(|v| v.is_finite()))
            .ok_or_else(|| fail(j, format!("axis {:?} is not a direction", j.axis.xyz.0)))?;
        let (lower, upper) = match j.joint_type {
            Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            _ => (j.limit.lower, j.limit.upper),
        };
        // urdf-rs reads a missing <limit> as all zeros; k then treats the joint as unlimited.
        if lower.is_nan() || upper.is_nan() || lower >= upper {
            return Err(fail(j, format!("position limits [{lower}, {upper}] are empty or missing")));
        }
        if !(j.limit.velocity > 0.0 && j.limit.velocity.is_finite()) {
            return Err(fail(j, format!("velocity limit {} is not positive", j.limit.velocity)));
        }
        joints.push(JointInfo {
            name: j.name.clone(),
            lower,
            upper,
            velocity: j.limit.velocity,
            effort: j.limit.effort,
        });
        steps.push(Step { origin: pending, axis });
        pending = Isometry3::identity();
    }
    let steps: [Step; DOF] = steps.try_into().map_err(|s: Vec<Step>| ModelError::Structure {
        path: path.into(),
        message: format!("{} revolute joints between the root and `{FLANGE_LINK}`, expected {DOF}", s.len()),
    })?;
    Ok(Arm { joints, steps, flange_tail: pending })
}

/// Collision pieces of one link in the link frame.
fn link_pieces(link: &urdf_rs::Link, base_dir: &Path, path: &Path) -> Result<Vec<Vec<Point3<f32>>>, ModelError> {
    let mut pieces = Vec::new();
    for (index, c) in link.collision.iter().enumerate() {
        let fail =
            |message: String| ModelError::Collision { path: path.into(), link: link.name.clone(), index, message };
        let (xyz, rpy) = (&c.origin.xyz.0, &c.origin.rpy.0);
        if !xyz.iter().chain(rpy).all(|v| v.is_finite()) {
            return Err(fail(format!("origin xyz {xyz:?} rpy {rpy:?} is not finite")));
        }
        let origin = pose_from(xyz, rpy);
        let local = geometry_pieces(&c.geometry, base_dir).map_err(fail)?;
        for piece in local {
            if piece.len() < 4 || !piece.iter().all(|p| p.coords.iter().all(|v| v.is_finite())) {
                return Err(fail(format!(
                    "a convex piece has {} points or non-finite ones (need 4 or more)",
                    piece.len()
                )));
            }
            pieces.push(piece.iter().map(|p| (origin * p).cast::<f32>()).collect());
        }
    }
    Ok(pieces)
}

/// Pieces of one collision geometry in its own frame: a PLY's `piece` groups (one piece
/// without them), the whole of an STL/OBJ mesh, or hull points of a primitive.
fn geometry_pieces(geometry: &urdf_rs::Geometry, base_dir: &Path) -> Result<Vec<Vec<Point3<f64>>>, String> {
    use urdf_rs::Geometry::{Box, Capsule, Cylinder, Mesh, Sphere};
    let positive = |what: &str, v: f64| {
        if v > 0.0 && v.is_finite() { Ok(v) } else { Err(format!("{what} {v} is not positive")) }
    };
    Ok(vec![match geometry {
        Box { size } => {
            let [x, y, z] = size.0.map(|s| positive("box size", s).map(|s| s / 2.0));
            let (x, y, z) = (x?, y?, z?);
            (0..8).map(|i| Point3::new([-x, x][i & 1], [-y, y][i >> 1 & 1], [-z, z][i >> 2])).collect()
        }
        Sphere { radius } => sphere_points(positive("sphere radius", *radius)?, 0.0),
        Cylinder { radius, length } => {
            let (r, h) = (positive("cylinder radius", *radius)?, positive("cylinder length", *length)? / 2.0);
            ring(r).flat_map(|(x, y)| [Point3::new(x, y, -h), Point3::new(x, y, h)]).collect()
        }
        Capsule { radius, length } => {
            sphere_points(positive("capsule radius", *radius)?, positive("capsule length", *length)? / 2.0)
        }
        Mesh { filename, scale } => return mesh_pieces(filename, scale.as_ref().map(|s| s.0), base_dir),
    }])
}

/// Polygon sides of primitive approximations.
const SIDES: usize = 16;

/// A circle of `SIDES` points whose polygon contains the circle of radius `r`.
fn ring(r: f64) -> impl Iterator<Item = (f64, f64)> {
    let r = r / (std::f64::consts::PI / SIDES as f64).cos();
    (0..SIDES).map(move |i| {
        let a = i as f64 * std::f64::consts::TAU / SIDES as f64;
        (r * a.cos(), r * a.sin())
    })
}

/// Latitude rings of a sphere of radius `r`, the upper half lifted by `+h` and the lower by
/// `-h` (a capsule; a sphere for `h = 0`), scaled out so the hull contains the shape.
fn sphere_points(r: f64, h: f64) -> Vec<Point3<f64>> {
    let step = std::f64::consts::PI / (SIDES / 2) as f64;
    let r = r / (step / 2.0).cos();
    let mut points = Vec::new();
    for i in 0..=SIDES / 2 {
        let polar = i as f64 * step - std::f64::consts::FRAC_PI_2;
        let z = r * polar.sin();
        let lift = if z > 0.0 { h } else { -h };
        let lifts: &[f64] = if i == SIDES / 4 { &[h, -h] } else { &[lift] };
        for &dz in lifts {
            points.extend(ring(r * polar.cos()).map(|(x, y)| Point3::new(x, y, z + dz)));
        }
    }
    points
}

/// Pieces of a mesh file, relative to the URDF's folder, scaled per axis.
fn mesh_pieces(filename: &str, scale: Option<[f64; 3]>, base_dir: &Path) -> Result<Vec<Vec<Point3<f64>>>, String> {
    if filename.contains("://") {
        return Err(format!(
            "mesh `{filename}`: URIs are not resolved; give a path relative to the URDF (see `binpick assets robot`)"
        ));
    }
    let file = base_dir.join(filename);
    let extension = file.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let (vertices, piece_of) = if extension == "ply" {
        let (mesh, pieces) = ply::read_mesh(&file).map_err(|e| e.to_string())?;
        (mesh.vertices, pieces)
    } else {
        let source = crate::assets::meshio::read(&file, 1.0).map_err(|e| e.to_string())?;
        (source.mesh.vertices, None)
    };
    let scale = Vector3::from(scale.unwrap_or([1.0; 3]));
    if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        return Err(format!("mesh `{filename}`: scale {:?} is degenerate", scale.as_slice()));
    }
    let count = piece_of.as_ref().and_then(|p| p.iter().max()).map_or(1, |&m| m as usize + 1);
    let mut pieces = vec![Vec::new(); count];
    for (i, v) in vertices.iter().enumerate() {
        let piece = piece_of.as_ref().map_or(0, |p| p[i] as usize);
        pieces[piece].push(Point3::from(v.coords.cast::<f64>().component_mul(&scale)));
    }
    pieces.retain(|p| !p.is_empty());
    if pieces.is_empty() {
        return Err(format!("mesh `{}` has no vertices", file.display()));
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn link_poses_from_the_joint_frames_match_k() {
        let model = RobotModel::load(&crate::config::project_file("robots/ur5/ur5.urdf")).unwrap();
        let mut q = [0.0; DOF];
        for k in 0..200 {
            q = std::array::from_fn(|i| ((k * 7 + i * 13) as f64 * 0.37).sin() * 3.0 + q[i] * 0.1);
            for (fast, slow) in model.link_poses(&q).iter().zip(model.link_poses_via_k(&q)) {
                assert!((fast.translation.vector - slow.translation.vector).norm() < 1e-12, "{q:?}");
                assert!(fast.rotation.angle_to(&slow.rotation) < 1e-12, "{q:?}");
            }
        }
    }

    const TWO_LINKS: &str = r#"<robot name="t">
        <link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
    </robot>"#;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn planner_threads_can_share_a_model() {
        fn shareable<T: Send + Sync>() {}
        shareable::<RobotModel>();
    }

    #[test]
    fn from_k_keeps_translation_and_rotation() {
        let pose = k::Isometry3::from_parts(
            k::Translation3::new(0.1, -0.2, 0.3),
            k::UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
        );
        let ours = from_k(&pose);
        let expected = pose_from(&[0.1, -0.2, 0.3], &[0.3, -1.1, 2.0]);
        assert!((ours.translation.vector - expected.translation.vector).norm() < 1e-12);
        assert!(ours.rotation.angle_to(&expected.rotation) < 1e-12);
    }

    #[test]
    fn primitives_give_hull_points_that_contain_the_shape() {
        let dir = Path::new(".");
        let pieces = |g| geometry_pieces(&g, dir).unwrap().remove(0);
        let cube = pieces(urdf_rs::Geometry::Box { size: urdf_rs::Vec3([0.2, 0.4, 0.6]) });
        assert_eq!(cube.len(), 8);
        assert!(cube.iter().all(|p| (p.x.abs(), p.y.abs(), p.z.abs()) == (0.1, 0.2, 0.3)));
        let ball = pieces(urdf_rs::Geometry::Sphere { radius: 0.1 });
        // Points lie outside the sphere (the hull contains it) but not far.
        assert!(ball.iter().all(|p| (0.1 - 1e-12..0.105).contains(&p.coords.norm())));
        let capsule = pieces(urdf_rs::Geometry::Capsule { radius: 0.1, length: 0.4 });
        let top = capsule.iter().map(|p| p.z).fold(f64::MIN, f64::max);
        assert!((0.3..0.305).contains(&top), "capsule reaches z {top}");
        let bad = geometry_pieces(&urdf_rs::Geometry::Cylinder { radius: -1.0, length: 1.0 }, dir);
        assert!(bad.unwrap_err().contains("cylinder radius -1"));
    }

    #[test]
    fn broken_trees_are_errors_not_panics() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            (TWO_LINKS.replace(r#"<link name="b"/>"#, r#"<link name="a"/>"#), "link `a` is defined twice"),
            (TWO_LINKS.replace(r#"<child link="b"/>"#, r#"<child link="c"/>"#), "names link `c`, which is not defined"),
            (TWO_LINKS.replace("</robot>", r#"<link name="c"/></robot>"#), "2 root links (a, c)"),
            (
                TWO_LINKS.replace(
                    "</robot>",
                    r#"<link name="c"/><link name="d"/>
                    <joint name="k" type="fixed"><parent link="c"/><child link="d"/></joint>
                    <joint name="l" type="fixed"><parent link="d"/><child link="c"/></joint></robot>"#,
                ),
                "links c, d form a cycle",
            ),
            (TWO_LINKS.into(), "no link named `tool0`"),
        ];
        for (text, expected) in cases {
            let path = write(dir.path(), "t.urdf", &text);
            let message = RobotModel::load(&path).unwrap_err().to_string();
            assert!(message.contains(expected) && message.contains("t.urdf"), "{message}");
        }
    }

    #[test]
    fn joints_off_the_arm_and_missing_limits_are_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let mut text = String::from(r#"<robot name="t"><link name="l0"/>"#);
        for i in 1..=6 {
            text += &format!(
                r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/>
                <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>"#,
                i - 1
            );
        }
        text += r#"<link name="tool0"/><joint name="f" type="fixed"><parent link="l6"/><child link="tool0"/></joint></robot>"#;
        let path = write(dir.path(), "arm.urdf", &text);
        let model = RobotModel::load(&path).unwrap();
        assert_eq!(model.joints().len(), 6);
        // No `base` link: the root is the reference frame; all axes z, so the flange stays put.
        assert!(model.flange(&[0.5; 6]).translation.vector.norm() < 1e-12);
        let limit = model.check_limits(&[0.0, 0.0, 1.5, 0.0, 0.0, 0.0]).unwrap_err().to_string();
        assert_eq!(limit, "joint 2 (j3) at 1.5000 rad is outside its limits [-1.0000, 1.0000]");

        let extra = text.replace(
            "</robot>",
            r#"<link name="x"/><joint name="side" type="revolute"><parent link="l2"/><child link="x"/>
            <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#,
        );
        let no_limit = text.replacen(r#"<limit lower="-1" upper="1" velocity="1" effort="1"/>"#, "", 1);
        let five = text.replacen(r#"type="revolute""#, r#"type="fixed""#, 1);
        let prismatic = text.replacen(r#"type="revolute""#, r#"type="prismatic""#, 1);
        for (text, expected) in [
            (extra, "joint `side`: moves, but is not between the root and `tool0`"),
            (no_limit, "joint `j1`: position limits [0, 0] are empty or missing"),
            (five, "5 revolute joints between the root and `tool0`, expected 6"),
            (prismatic, "joint `j1`: type Prismatic is not supported"),
        ] {
            let message = RobotModel::load(&write(dir.path(), "arm.urdf", &text)).unwrap_err().to_string();
            assert!(message.contains(expected) && message.contains("arm.urdf"), "{message}");
        }
    }
}
