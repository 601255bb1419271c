//! The simulated UR5 in the rapier world: one kinematic body per link, built from the link's
//! convex collision pieces and moved along the configurations it is given (or a timed
//! trajectory), so the arm pushes the objects it touches; those contacts are reported.

use std::collections::BTreeSet;

use rapier3d::prelude::*;

use super::gripper::SimGripper;
use super::rig::StepLog;
use super::trace::PickTrace;
use super::world::{CellWorld, SimError};
use crate::geometry::convert::{point_to_rapier, pose_to_rapier};
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;

/// An arm link touching an object, by link name and object label.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct ArmContact {
    /// The URDF link's name.
    pub link: String,
    /// The object's label.
    pub label: u32,
}

/// One link: its name, its place in `RobotModel::link_poses`, and its body.
#[derive(Debug, Clone)]
struct LinkBody {
    name: String,
    pose_index: usize,
    body: RigidBodyHandle,
}

/// The arm's link bodies in a [`CellWorld`], and the configuration they stand at.
pub struct SimArm {
    links: Vec<LinkBody>,
    q: [f64; 6],
}

impl SimArm {
    /// Adds the arm's links to the world at configuration `q`.
    pub fn attach(world: &mut CellWorld, model: &RobotModel, q: &[f64; 6]) -> Result<Self, SimError> {
        let poses = model.link_poses(q);
        let mut links = Vec::new();
        for link in model.collisions() {
            let mut shapes = Vec::with_capacity(link.pieces.len());
            for (piece, points) in link.pieces.iter().enumerate() {
                let pts: Vec<Vector> = points.iter().map(point_to_rapier).collect();
                let hull = SharedShape::convex_hull(&pts).ok_or_else(|| SimError::BadPiece {
                    id: link.link.clone(),
                    piece,
                    points: pts.len(),
                })?;
                shapes.push((Pose::IDENTITY, hull));
            }
            let body = RigidBodyBuilder::kinematic_position_based().pose(pose_to_rapier(&poses[link.index]));
            let (body, _) = world.world.insert(body, ColliderBuilder::compound(shapes));
            links.push(LinkBody { name: link.link.clone(), pose_index: link.index, body });
        }
        Ok(Self { links, q: *q })
    }

    /// The configuration last commanded.
    pub fn configuration(&self) -> [f64; 6] {
        self.q
    }

    /// Moves every link to its pose at `q` over the next step (rapier derives the velocities
    /// that push touched objects).
    pub fn move_to(&mut self, world: &mut CellWorld, model: &RobotModel, q: &[f64; 6]) {
        let poses = model.link_poses(q);
        for link in &self.links {
            world.world.bodies[link.body].set_next_kinematic_position(pose_to_rapier(&poses[link.pose_index]));
        }
        self.q = *q;
    }

    /// Links now touching objects.
    pub fn contacts(&self, world: &CellWorld) -> Vec<ArmContact> {
        let link_of = |collider: ColliderHandle| {
            let body = world.world.colliders.get(collider)?.parent()?;
            self.links.iter().find(|l| l.body == body)
        };
        let label_of = |collider: ColliderHandle| world.label_of(world.world.colliders.get(collider)?.parent()?);
        let mut found = BTreeSet::new();
        for pair in world.world.narrow_phase.contact_pairs().filter(|p| p.has_any_active_contact()) {
            let (a, b) = (pair.collider1, pair.collider2);
            for (arm, other) in [(a, b), (b, a)] {
                if let (Some(link), Some(label)) = (link_of(arm), label_of(other)) {
                    found.insert(ArmContact { link: link.name.clone(), label });
                }
            }
        }
        found.into_iter().collect()
    }

    /// Steps the world while the arm follows `trajectory` from `t_from` to `t_to` (seconds of
    /// the trajectory), carrying `gripper` on its TCP, and returns every contact seen; `trace`
    /// and `step_log` record every step when given.
    #[allow(clippy::too_many_arguments)]
    pub fn follow(
        &mut self,
        world: &mut CellWorld,
        model: &RobotModel,
        trajectory: &TimedTrajectory,
        [t_from, t_to]: [f64; 2],
        mut gripper: Option<&mut SimGripper>,
        mut trace: Option<&mut PickTrace>,
        mut step_log: Option<&mut StepLog>,
    ) -> Vec<ArmContact> {
        let dt = world.time_step();
        let steps = ((t_to - t_from) / dt).ceil().max(0.0) as usize;
        let mut seen = BTreeSet::new();
        for k in 1..=steps {
            let t = (t_from + k as f64 * dt).min(t_to);
            let (q, _, _) = trajectory.state_at(t);
            self.move_to(world, model, &q);
            if let Some(g) = gripper.as_deref_mut() {
                g.move_tcp(world, &model.tcp(&q));
            }
            world.step();
            if let Some(g) = gripper.as_deref_mut() {
                g.update(world);
            }
            if let (Some(trace), Some(g)) = (trace.as_deref_mut(), gripper.as_deref()) {
                trace.record(world, g);
            }
            if let Some(log) = step_log.as_deref_mut() {
                log.record(world, model, &q, gripper.as_deref());
            }
            seen.extend(self.contacts(world));
        }
        seen.into_iter().collect()
    }
}
