//! Collision checking of the UR5 with its gripper against the static cell (table, bin slabs,
//! scanner housing): configurations and joint-space segments. parry's glam types stay inside
//! this module (poses cross over by `geometry::convert`); the API is nalgebra.
//!
//! Each link's convex pieces and the gripper's boxes are parry convex polyhedra. A broad phase
//! (each piece's bounding sphere against each obstacle box) gives a lower bound on the
//! clearance and sends only near pairs to parry's exact GJK distance. Self-collision is not checked.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::details::distance_support_map_support_map;
use rapier3d::parry::shape::{ConvexPolyhedron, Cuboid};

use super::gripper_model::{GripperBox, GripperGeometry};
use super::model::{DOF, FLANGE_LINK, RobotModel};
pub use crate::config::Obstacle;
use crate::config::{CellConfig, ConfigError};
use crate::geometry::convert::pose_to_rapier;
use crate::geometry::shapes::box_corners;

/// Links that stand on the table by construction: their contact with it is not a collision.
pub const TABLE_CONTACT_LINKS: [&str; 2] = ["base_link", "shoulder_link"];
/// Largest Cartesian motion (m) of any robot point between two checked configurations of a
/// segment where the broad phase cannot prove more clearance: a 1 cm wall cannot be stepped
/// through.
pub const RESOLUTION: f64 = 0.004;

/// Position error (m) of parry's f32 poses and hulls within the UR5's reach.
const F32_ROUNDING: f64 = 1e-5;

/// Why the arm's collision model could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A convex piece of a link, the gripper or a held object spans no volume.
    #[error("link `{link}`: a convex piece of {points} points has no 3D hull")]
    DegeneratePiece {
        /// The link or part the piece belongs to.
        link: String,
        /// Number of points of the piece.
        points: usize,
    },
    /// The URDF has no `tool0` link.
    #[error("the robot model has no `{FLANGE_LINK}` link to attach the gripper to")]
    NoFlange,
    /// The TCP is so close to the flange that the fingers would have no length.
    #[error("the TCP lies {tcp_z:.3} m out of the flange, inside the gripper palm")]
    TcpInsidePalm {
        /// Distance of the TCP from the flange along its z axis, metres.
        tcp_z: f64,
    },
    /// An arm joint moves no link, so the motion bound of the links outboard of it is unknown.
    #[error("joint {joint} moves no link: cannot bound the motion of the links outboard of it")]
    NoLinkOnJoint {
        /// Index of the joint, 0 (base) to 5 (wrist 3).
        joint: usize,
    },
    /// The gripper's geometry file could not be loaded.
    #[error(transparent)]
    Geometry(#[from] ConfigError),
}

/// Which robot part touches which obstacle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Contact {
    /// A URDF link name, or `gripper palm` / `gripper finger +y` / `gripper finger -y`.
    pub link: String,
    /// The cell obstacle it touches.
    pub obstacle: Obstacle,
}

impl std::fmt::Display for Contact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} touches the {}", self.link, self.obstacle)
    }
}

/// The first colliding configuration found on a segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentContact {
    /// Fraction of the segment, 0 at its start, 1 at its end.
    pub s: f64,
    /// The colliding configuration, rad.
    pub q: [f64; DOF],
    /// The part that collides and what it touches.
    pub contact: Contact,
}

struct Piece {
    /// Index into [`RobotModel::link_poses`] of the link carrying it.
    link: usize,
    /// Index into `ArmCollision::parts` of its name.
    part: usize,
    /// Bounding sphere in the link frame.
    centre: Point3<f64>,
    radius: f64,
    shape: ConvexPolyhedron,
    /// Whether contact with the table is expected (see [`TABLE_CONTACT_LINKS`]).
    on_table: bool,
    /// R_i of this piece alone: how far its points can be from joint i's axis (0 for joints
    /// that do not move it).
    reach: [f64; DOF],
}

struct ObstacleBox {
    obstacle: Obstacle,
    /// Inverse of the centre pose in the base frame, for the broad phase.
    inverse: Isometry3<f64>,
    half: Vector3<f64>,
    parry_pose: Pose,
    shape: Cuboid,
}

/// A grasped object's convex pieces, fixed to the flange, for checks while it is carried.
pub struct HeldObject {
    pieces: Vec<Piece>,
}

/// Part name of a held object's pieces in contacts.
pub const HELD_OBJECT: &str = "held object";

/// The arm, its gripper and the static cell, ready for collision queries.
pub struct ArmCollision {
    model: RobotModel,
    pieces: Vec<Piece>,
    parts: Vec<String>,
    obstacles: Vec<ObstacleBox>,
    /// R_i: the farthest any collision point outboard of joint i can be from its axis.
    reach: [f64; DOF],
    /// Index of `tool0` in the model's link poses.
    flange: usize,
}

impl ArmCollision {
    /// The model's collision pieces plus the gripper on `tool0`, against the cell's table,
    /// bin slabs and scanner housing.
    pub fn new(model: RobotModel, cell: &CellConfig) -> Result<Self, CollisionError> {
        let mut parts = Vec::new();
        let mut pieces = Vec::new();
        for link in model.collisions() {
            let part = parts.len();
            parts.push(link.link.clone());
            let on_table = TABLE_CONTACT_LINKS.contains(&link.link.as_str());
            for points in &link.pieces {
                let points: Vec<Point3<f64>> = points.iter().map(|p| p.cast()).collect();
                let degenerate = || CollisionError::DegeneratePiece { link: link.link.clone(), points: points.len() };
                pieces.push(Piece::new(link.index, part, &points, on_table).ok_or_else(degenerate)?);
            }
        }
        let flange = model.link_names().position(|n| n == FLANGE_LINK).ok_or(CollisionError::NoFlange)?;
        let tcp_z = model.flange_to_tcp().translation.z;
        let geometry = GripperGeometry::load(&cell.gripper.geometry)?;
        // The fingers as the planner sees them: open, the gripper's whole stroke apart.
        let fingers = [true, false].map(|plus| geometry.finger(tcp_z, cell.gripper.stroke, plus));
        let [Some(plus), Some(minus)] = fingers else { return Err(CollisionError::TcpInsidePalm { tcp_z }) };
        for GripperBox { name, half, centre } in [geometry.palm(), plus, minus] {
            let part = parts.len();
            parts.push(name.to_owned());
            let corners = box_corners(&half, &Isometry3::translation(centre.x, centre.y, centre.z));
            let degenerate = || CollisionError::DegeneratePiece { link: name.into(), points: 8 };
            pieces.push(Piece::new(flange, part, &corners, false).ok_or_else(degenerate)?);
        }
        set_reach(&model, &mut pieces)?;
        let reach = std::array::from_fn(|i| pieces.iter().map(|p| p.reach[i]).fold(0.0, f64::max));
        parts.push(HELD_OBJECT.to_owned());
        Ok(Self { model, pieces, parts, obstacles: cell_obstacles(cell), reach, flange })
    }

    /// An object held by the gripper: its convex pieces as point sets in the TCP frame.
    pub fn hold(&self, pieces_in_tcp: &[Vec<Point3<f64>>]) -> Result<HeldObject, CollisionError> {
        let tcp = *self.model.flange_to_tcp();
        let part = self.parts.len() - 1;
        let mut pieces = Vec::with_capacity(pieces_in_tcp.len());
        for points in pieces_in_tcp {
            let in_flange: Vec<Point3<f64>> = points.iter().map(|p| tcp * p).collect();
            let degenerate = || CollisionError::DegeneratePiece { link: HELD_OBJECT.into(), points: points.len() };
            pieces.push(Piece::new(self.flange, part, &in_flange, false).ok_or_else(degenerate)?);
        }
        set_reach(&self.model, &mut pieces)?;
        Ok(HeldObject { pieces })
    }

    /// The robot model the checks use.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// R_i per joint (m): the Cartesian motion of any robot point between two configurations
    /// is at most `sum_i |dq_i| R_i` along the straight joint-space path.
    pub fn joint_reach(&self) -> [f64; DOF] {
        self.reach
    }

    /// Bound on how far (m) any robot point moves on the straight path from `a` to `b`.
    pub fn motion_bound(&self, a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
        (0..DOF).map(|i| (b[i] - a[i]).abs() * self.reach[i]).sum()
    }

    /// The first contact of the arm or gripper with the cell at `q`, if any.
    pub fn collides(&self, q: &[f64; DOF]) -> Option<Contact> {
        self.clearance(q).err()
    }

    /// A lower bound on the distance (m) between the robot at `q` and the cell (0 where
    /// pieces are near but not touching), or the first contact.
    pub fn clearance(&self, q: &[f64; DOF]) -> Result<f64, Contact> {
        let mut per_piece = Vec::with_capacity(self.pieces.len());
        self.piece_clearances(q, &[], &mut per_piece)?;
        Ok(per_piece.into_iter().fold(f64::INFINITY, f64::min))
    }

    /// Lower bounds on each piece's distance to the cell, into `out`, or the first contact.
    fn piece_clearances(&self, q: &[f64; DOF], held: &[Piece], out: &mut Vec<f64>) -> Result<(), Contact> {
        out.clear();
        let links = self.model.link_poses(q);
        for piece in self.pieces.iter().chain(held) {
            let pose = &links[piece.link];
            let centre = pose * piece.centre;
            let mut parry_pose = None;
            let mut clearance = f64::INFINITY;
            for (k, obstacle) in self.obstacles.iter().enumerate() {
                if piece.on_table && k == 0 {
                    continue;
                }
                let gap = obstacle.distance_to(&centre) - piece.radius;
                if gap > 0.0 {
                    clearance = clearance.min(gap);
                    continue;
                }
                let piece_pose = *parry_pose.get_or_insert_with(|| pose_to_rapier(pose));
                let pos12 = piece_pose.inv_mul(&obstacle.parry_pose);
                // GJK distance, 0 when the shapes overlap; less the f32 rounding of the poses.
                let distance = distance_support_map_support_map(&pos12, &piece.shape, &obstacle.shape) as f64;
                if distance <= 0.0 {
                    return Err(Contact { link: self.parts[piece.part].clone(), obstacle: obstacle.obstacle });
                }
                clearance = clearance.min((distance - F32_ROUNDING).max(0.0));
            }
            out.push(clearance);
        }
        Ok(())
    }

    /// A contact on the straight joint-space path from `a` to `b` (both ends included), or
    /// `None` when the whole path is clear. The search runs from `b` back to `a`, so the
    /// contact reported is the one nearest `b`: the planner's segments end in or near the bin,
    /// where contacts are, so a rejection costs few checks. Steps so that no piece moves more
    /// than its proven clearance, or [`RESOLUTION`] where the broad phase proves none.
    pub fn first_collision(&self, a: &[f64; DOF], b: &[f64; DOF]) -> Option<SegmentContact> {
        self.first_collision_holding(None, a, b)
    }

    /// [`Self::first_collision`] with `held` carried by the gripper.
    pub fn first_collision_holding(
        &self,
        held: Option<&HeldObject>,
        a: &[f64; DOF],
        b: &[f64; DOF],
    ) -> Option<SegmentContact> {
        let held = held.map_or(&[][..], |h| &h.pieces);
        let mut clearances = Vec::with_capacity(self.pieces.len() + held.len());
        let mut s: f64 = 1.0;
        loop {
            let q: [f64; DOF] = std::array::from_fn(|i| a[i] + s * (b[i] - a[i]));
            if let Err(contact) = self.piece_clearances(&q, held, &mut clearances) {
                return Some(SegmentContact { s, q, contact });
            }
            let step = self.pieces.iter().chain(held).zip(&clearances).fold(f64::INFINITY, |step, (piece, &c)| {
                let travel: f64 = (0..DOF).map(|i| (b[i] - a[i]).abs() * piece.reach[i]).sum();
                if travel > 0.0 { step.min(c.max(RESOLUTION) / travel) } else { step }
            });
            if s <= 0.0 || step.is_infinite() {
                return None;
            }
            s = (s - step).max(0.0);
        }
    }

    /// The first contact among a dense sequence of configurations (a trajectory's samples), as
    /// (index, contact). A configuration needs no check while every piece's motion bound
    /// since the last checked one stays within that piece's clearance there; the motion
    /// between consecutive configurations is taken as straight.
    pub fn first_collision_in(&self, configurations: &[[f64; DOF]]) -> Option<(usize, Contact)> {
        self.first_collision_in_holding(None, configurations)
    }

    /// [`Self::first_collision_in`] with `held` carried by the gripper.
    pub fn first_collision_in_holding(
        &self,
        held: Option<&HeldObject>,
        configurations: &[[f64; DOF]],
    ) -> Option<(usize, Contact)> {
        let held = held.map_or(&[][..], |h| &h.pieces);
        let mut budgets = Vec::with_capacity(self.pieces.len() + held.len());
        for (index, q) in configurations.iter().enumerate() {
            if index > 0 {
                let p = &configurations[index - 1];
                for (piece, budget) in self.pieces.iter().chain(held).zip(&mut budgets) {
                    *budget -= (0..DOF).map(|i| (q[i] - p[i]).abs() * piece.reach[i]).sum::<f64>();
                }
            }
            let unproven = index == 0 || budgets.iter().any(|&b| b < 0.0);
            if unproven && let Err(contact) = self.piece_clearances(q, held, &mut budgets) {
                return Some((index, contact));
            }
        }
        None
    }
}

impl Piece {
    fn new(link: usize, part: usize, points: &[Point3<f64>], on_table: bool) -> Option<Self> {
        let (lo, hi) =
            points.iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), p| {
                (lo.inf(&p.coords), hi.sup(&p.coords))
            });
        let centre = Point3::from((lo + hi) / 2.0);
        let radius = points.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
        let hull: Vec<Vector> = points.iter().map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32)).collect();
        // f32 rounding of the hull: grow the sphere so it still bounds the piece.
        let radius = radius + F32_ROUNDING;
        let shape = ConvexPolyhedron::from_convex_hull(&hull)?;
        Some(Self { link, part, centre, radius, shape, on_table, reach: [0.0; DOF] })
    }
}

impl ObstacleBox {
    fn new(obstacle: Obstacle, half: Vector3<f64>, pose: Isometry3<f64>) -> Self {
        let shape = Cuboid::new(Vector::new(half.x as f32, half.y as f32, half.z as f32));
        Self { obstacle, inverse: pose.inverse(), half, parry_pose: pose_to_rapier(&pose), shape }
    }

    /// Distance from a base-frame point to the box (0 inside).
    fn distance_to(&self, p: &Point3<f64>) -> f64 {
        let local = self.inverse * p;
        local.coords.abs().zip_map(&self.half, |v, h| (v - h).max(0.0)).norm()
    }
}

/// Table (first: see `on_table`), bin floor and walls, scanner housing.
fn cell_obstacles(cell: &CellConfig) -> Vec<ObstacleBox> {
    cell.obstacles(true).into_iter().map(|(obstacle, half, pose)| ObstacleBox::new(obstacle, half, pose)).collect()
}

/// R_i of each piece and joint, from the model at q = 0. Joint i's axis passes through a point `p_i`
/// fixed in the bodies on both its sides; for a point x on body j > i,
/// `dist(x, axis_i) <= dist(p_{i+1}, axis_i) + sum_{k=i+1}^{j-1} |p_{k+1} - p_k| + |x - p_j|`,
/// every term a constant of the rigid bodies, so the bound holds in every configuration.
fn set_reach(model: &RobotModel, pieces: &mut [Piece]) -> Result<(), CollisionError> {
    let q0 = [0.0; DOF];
    let rest = model.link_poses(&q0);
    // The links each joint moves, and the joint's axis (point, unit direction) at q0.
    let mut moved = Vec::new();
    for i in 0..DOF {
        let mut q = q0;
        q[i] = std::f64::consts::FRAC_PI_2;
        let turned = model.link_poses(&q);
        let links: Vec<bool> = rest
            .iter()
            .zip(&turned)
            .map(|(a, b)| {
                (a.translation.vector - b.translation.vector).norm() > 1e-9 || a.rotation.angle_to(&b.rotation) > 1e-9
            })
            .collect();
        moved.push((links, turned));
    }
    // Body of a link: the last joint that moves it (0 for links no joint moves).
    let body: Vec<usize> =
        (0..rest.len()).map(|l| (0..DOF).rev().find(|&i| moved[i].0[l]).map_or(0, |i| i + 1)).collect();
    let mut axes = Vec::new();
    for (i, (_, turned)) in moved.iter().enumerate() {
        let l = (0..rest.len()).find(|&l| body[l] == i + 1).ok_or(CollisionError::NoLinkOnJoint { joint: i })?;
        let motion = turned[l] * rest[l].inverse();
        let direction = motion.rotation.axis().ok_or(CollisionError::NoLinkOnJoint { joint: i })?;
        // The rotation's fixed points: (I - R) p = t, least-squares for the axis' nearest point.
        let system = Matrix3::identity() - motion.rotation.to_rotation_matrix().matrix();
        let point = system.svd(true, true).solve(&motion.translation.vector, 1e-9).unwrap_or_else(|_| Vector3::zeros());
        axes.push((Point3::from(point), direction.into_inner()));
    }
    let from_axis = |x: &Point3<f64>, (p, a): &(Point3<f64>, Vector3<f64>)| {
        let d = x - p;
        (d - a * d.dot(a)).norm()
    };
    for piece in pieces {
        let j = body[piece.link];
        let pose = &rest[piece.link];
        for v in piece.shape.points() {
            let x = pose * Point3::new(v.x as f64, v.y as f64, v.z as f64);
            for i in 0..j {
                let bound = if i + 1 == j {
                    from_axis(&x, &axes[i])
                } else {
                    let chain: f64 = (i + 1..j - 1).map(|k| (axes[k + 1].0 - axes[k].0).norm()).sum();
                    from_axis(&axes[i + 1].0, &axes[i]) + chain + (x - axes[j - 1].0).norm()
                };
                piece.reach[i] = f64::max(piece.reach[i], bound);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::robot::ik::Ur5;

    fn shipped() -> (ArmCollision, [f64; DOF]) {
        let cell = crate::config::load_cell(None).unwrap();
        let collision = ArmCollision::new(RobotModel::from_cell(&cell).unwrap(), &cell).unwrap();
        (collision, cell.robot.home_deg.map(f64::to_radians))
    }

    /// IK for a top-down TCP pose, nearest `near`.
    fn top_down(c: &ArmCollision, x: f64, z: f64, near: &[f64; DOF]) -> [f64; DOF] {
        let tcp = Isometry3::from_parts(
            Translation3::new(x, 0.0, z),
            UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
        );
        let ur5 = Ur5::new(c.model.joint_range());
        let solutions = ur5.inverse(&(tcp * c.model.flange_to_tcp().inverse()), near);
        let travel = |q: &[f64; DOF]| q.iter().zip(near).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        *solutions.as_slice().iter().min_by(|a, b| travel(a).total_cmp(&travel(b))).unwrap()
    }

    #[test]
    fn motion_bound_holds_for_every_hull_point() {
        let (c, _) = shipped();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..200 {
            let a: [f64; DOF] = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
            let b: [f64; DOF] = std::array::from_fn(|i| a[i] + rng.random_range(-0.02..0.02));
            let (pa, pb) = (c.model.link_poses(&a), c.model.link_poses(&b));
            for piece in &c.pieces {
                let bound: f64 = (0..DOF).map(|i| (b[i] - a[i]).abs() * piece.reach[i]).sum();
                assert!(bound <= c.motion_bound(&a, &b) + 1e-12);
                for v in piece.shape.points() {
                    let x = Point3::new(v.x as f64, v.y as f64, v.z as f64);
                    let moved = (pb[piece.link] * x - pa[piece.link] * x).norm();
                    assert!(moved <= bound * 1.0001 + 1e-9, "{}: moved {moved} > bound {bound}", c.parts[piece.part]);
                }
            }
        }
    }

    #[test]
    fn arm_through_the_table_collides_but_base_links_on_it_do_not() {
        let (c, home) = shipped();
        assert_eq!(c.collides(&home), None, "home is clear");
        let mut down = home;
        down[1] = 0.6; // upper arm below horizontal: into the table
        let contact = c.collides(&down).expect("upper arm in the table");
        assert_eq!(contact.obstacle, Obstacle::Table);
        assert!(!TABLE_CONTACT_LINKS.contains(&contact.link.as_str()), "{contact}");
    }

    #[test]
    fn a_segment_cannot_step_through_a_bin_wall() {
        let (c, _) = shipped();
        // An elbow-up arm over the bin (the planner's bin-centre grasp).
        let over_bin = [12.61, -98.98, -114.55, -56.47, 90.0, -94.39].map(f64::to_radians);
        let inside = top_down(&c, 0.55, 0.10, &over_bin);
        let outside = top_down(&c, 0.80, 0.10, &inside);
        assert_eq!(c.collides(&inside), None);
        assert_eq!(c.collides(&outside), None);
        let hit = c.first_collision(&inside, &outside).expect("the fingers cross the +x wall");
        assert_eq!(hit.contact.obstacle, Obstacle::BinWall("+x"), "{}", hit.contact);
        assert!(hit.s > 0.0 && hit.s < 1.0);
        // Lifted above the rim (walls 16 cm high, fingertips 1 cm below the TCP) the same move is clear.
        let (high_in, high_out) = (top_down(&c, 0.55, 0.25, &over_bin), top_down(&c, 0.80, 0.25, &over_bin));
        assert_eq!(c.first_collision(&high_in, &high_out), None);
    }
}
