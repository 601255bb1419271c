//! `CellWorld`: the rapier world of the simulated cell — fixed table and bin, dynamic objects
//! built from their convex pieces — with settling until everything is at rest.

use nalgebra::{Isometry3, Point3};
use rapier3d::prelude::*;

use crate::assets::ObjectModel;
use crate::config::{CellConfig, PhysicsConfig};
use crate::geometry::BACKGROUND;
use crate::geometry::convert::{point_to_rapier, pose_from_rapier, pose_to_rapier, vector_from_rapier};
use crate::scene::SettleStats;

/// Why the simulated world could not be built or asked.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A convex piece of an object (or of an arm link) is flat or degenerate: rapier builds no hull.
    #[error("object `{id}`: convex piece {piece} has no solid hull ({points} points)")]
    BadPiece {
        /// The object's library id, or the link's name.
        id: String,
        /// The piece, from 0.
        piece: usize,
        /// Its points.
        points: usize,
    },
    /// No object carries this label.
    #[error("no object with label {0} in the world")]
    UnknownLabel(u32),
    /// A new object asked for the background's label (0) or one in use.
    #[error("label {0} is the background's or already taken")]
    LabelTaken(u32),
    /// The gripper geometry puts the TCP inside the palm, so the fingers cannot be placed.
    #[error("the TCP lies inside the gripper's palm: no room for the fingers")]
    TcpInsidePalm,
}

/// One dynamic object in the world. `label` is its scene instance index + 1 (cloud labels).
#[derive(Debug, Clone)]
pub struct SimObject {
    /// Scene instance index + 1, as in the cloud's labels.
    pub label: u32,
    /// The object's library id.
    pub id: String,
    body: RigidBodyHandle,
}

/// The solver group of the gripper's pads: a gripped object leaves it (see
/// [`CellWorld::exclude_from_pads`]).
pub(crate) const PAD_GROUP: Group = Group::GROUP_2;

/// Gauss-Seidel iterations of the one substep while the gripper holds an object (see
/// [`CellWorld::set_grip_solver`]).
const GRIP_PGS_ITERATIONS: usize = 16;

/// Natural frequency of firm contacts (Hz), see [`CellWorld::set_firm_contacts`].
const FIRM_CONTACT_HZ: Real = 1000.0;

/// The simulated cell's rapier world: obstacles, objects and (when attached) the arm and gripper bodies.
pub struct CellWorld {
    /// Shared with the simulated arm, which adds its link bodies.
    pub(crate) world: PhysicsWorld,
    physics: PhysicsConfig,
    objects: Vec<SimObject>,
    /// The table, bin and scanner-housing slabs.
    obstacles: Vec<ColliderHandle>,
}

impl CellWorld {
    /// A world holding the table and the bin, with gravity along -z.
    pub fn new(cell: &CellConfig) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        world.integration_parameters.dt = cell.physics.time_step as f32;
        // Merged (clustered) and recycled contact manifolds keep compound objects of a few
        // convex pieces jittering for seconds in a pile; exact manifolds let them rest.
        world.integration_parameters.contact_clustering = false;
        world.integration_parameters.contact_recycling = false;
        let p = cell.physics;
        let mut obstacles = Vec::new();
        for (_, half, pose) in cell.obstacles(false) {
            let h = half.cast::<f32>();
            let slab = ColliderBuilder::cuboid(h.x, h.y, h.z)
                .position(pose_to_rapier(&pose))
                .friction(p.friction as f32)
                .restitution(p.restitution as f32);
            obstacles.push(world.insert_collider(slab, None));
        }
        Self { world, physics: p, objects: Vec::new(), obstacles }
    }

    /// The dynamic objects, in insertion order.
    pub fn objects(&self) -> &[SimObject] {
        &self.objects
    }

    /// Adds a dynamic object at `pose` (its centre of mass) under the next free label.
    pub fn add_object(&mut self, model: &ObjectModel, pose: &Isometry3<f64>) -> Result<u32, SimError> {
        let label = self.objects.iter().map(|o| o.label).max().unwrap_or(0) + 1;
        self.insert_object(label, model, pose)?;
        Ok(label)
    }

    /// Adds a dynamic object at `pose` (its centre of mass) under `label` (1 or more, unused).
    pub fn insert_object(&mut self, label: u32, model: &ObjectModel, pose: &Isometry3<f64>) -> Result<(), SimError> {
        if label == BACKGROUND || self.objects.iter().any(|o| o.label == label) {
            return Err(SimError::LabelTaken(label));
        }
        let mut shapes = Vec::with_capacity(model.convex_pieces.len());
        for (piece, points) in model.convex_pieces.iter().enumerate() {
            let pts: Vec<Vector> = points.iter().map(point_to_rapier).collect();
            let hull = SharedShape::convex_hull(&pts).ok_or_else(|| SimError::BadPiece {
                id: model.info.id.clone(),
                piece,
                points: pts.len(),
            })?;
            shapes.push((Pose::IDENTITY, hull));
        }
        let body = RigidBodyBuilder::dynamic()
            .pose(pose_to_rapier(pose))
            .ccd_enabled(true)
            .angular_damping(self.physics.angular_damping as f32);
        let collider = ColliderBuilder::compound(shapes)
            .mass(model.info.mass as f32)
            .friction(self.physics.friction as f32)
            .restitution(self.physics.restitution as f32);
        let (body, _) = self.world.insert(body, collider);
        self.objects.push(SimObject { label, id: model.info.id.clone(), body });
        Ok(())
    }

    /// Label of the object a rigid body belongs to.
    pub(crate) fn label_of(&self, body: RigidBodyHandle) -> Option<u32> {
        self.objects.iter().find(|o| o.body == body).map(|o| o.label)
    }

    /// Stiffens every contact between moving bodies while the gripper holds something:
    /// rapier's default contacts (a 30 Hz spring on the lighter body's mass) let a 60 N pad
    /// sink through a 40 g object; firm ones are stiffer than a pile needs at rest, so they
    /// are used only then.
    pub(crate) fn set_firm_contacts(&mut self, firm: bool) {
        let hz = if firm { FIRM_CONTACT_HZ } else { SpringCoefficients::<Real>::contact_defaults().natural_frequency };
        self.world.integration_parameters.contact_softness.natural_frequency = hz;
    }

    /// Solves each step in one substep of several Gauss-Seidel iterations while the gripper
    /// holds an object by friction (`on`), in rapier's default substeps otherwise. The grip's
    /// friction is a velocity constraint capped at the friction force: with substeps, the whole
    /// velocity change of the kinematic palm at a step boundary lands in the first substep and
    /// meets a cap scaled down to that substep, so a grip would slip at a fraction of its
    /// friction; in one substep the cap bounds the step's impulse, as Coulomb friction does.
    /// The grip's sliding and turning rows are coupled through the lever from the patches to
    /// the centre of mass: `GRIP_PGS_ITERATIONS` Gauss-Seidel passes bring their residual creep
    /// below 0.1 mrad per step for a 0.5 kg bar held 6 cm off its centre (4 passes: 6 mrad).
    pub(crate) fn set_grip_solver(&mut self, on: bool) {
        let p = &mut self.world.integration_parameters;
        let defaults = IntegrationParameters::default();
        if on {
            p.num_solver_iterations = 1;
            p.num_internal_pgs_iterations = GRIP_PGS_ITERATIONS;
        } else {
            p.num_solver_iterations = defaults.num_solver_iterations;
            p.num_internal_pgs_iterations = defaults.num_internal_pgs_iterations;
        }
    }

    /// Simulated time step, seconds.
    pub fn time_step(&self) -> f64 {
        self.physics.time_step
    }

    /// The solver's substep, seconds: rapier reports joint and contact impulses per substep
    /// (no body here asks for additional solver iterations, so every island has the same).
    pub(crate) fn substep(&self) -> f64 {
        self.physics.time_step / self.world.integration_parameters.num_solver_iterations as f64
    }

    /// The rigid body of object `label`.
    pub(crate) fn handle(&self, label: u32) -> Result<RigidBodyHandle, SimError> {
        self.objects.iter().find(|o| o.label == label).map(|o| o.body).ok_or(SimError::UnknownLabel(label))
    }

    /// Every object's rigid body.
    pub(crate) fn object_bodies(&self) -> impl Iterator<Item = RigidBodyHandle> + '_ {
        self.objects.iter().map(|o| o.body)
    }

    /// The fixed slabs of the cell (table, bin, scanner housing).
    pub(crate) fn obstacle_colliders(&self) -> impl Iterator<Item = &Collider> + '_ {
        self.obstacles.iter().filter_map(|&c| self.world.colliders.get(c))
    }

    /// Takes a body's colliders out of the pads' contact solving (`exclude`) or puts them
    /// back: while the gripper holds an object by friction, the grip stands for those contacts.
    pub(crate) fn exclude_from_pads(&mut self, body: RigidBodyHandle, exclude: bool) {
        let filter = if exclude { Group::ALL.difference(PAD_GROUP) } else { Group::ALL };
        let groups = InteractionGroups::new(Group::ALL, filter, InteractionTestMode::And);
        let colliders: Vec<ColliderHandle> = self.world.bodies[body].colliders().to_vec();
        for c in colliders {
            if let Some(collider) = self.world.colliders.get_mut(c) {
                collider.set_solver_groups(groups);
            }
        }
    }

    /// Removes an object from the world (picked, or lost out of the bin).
    pub fn remove_object(&mut self, label: u32) -> Result<(), SimError> {
        let body = self.handle(label)?;
        self.world.remove_body(body);
        self.objects.retain(|o| o.label != label);
        Ok(())
    }

    /// Moves an object to `pose` at rest.
    pub fn set_object_pose(&mut self, label: u32, pose: &Isometry3<f64>) -> Result<(), SimError> {
        let handle = self.handle(label)?;
        let body = &mut self.world.bodies[handle];
        body.set_position(pose_to_rapier(pose), true);
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(Vector::ZERO, true);
        Ok(())
    }

    /// Pose of an object's centre-of-mass frame.
    pub fn object_pose(&self, label: u32) -> Result<Isometry3<f64>, SimError> {
        Ok(pose_from_rapier(self.world.bodies[self.handle(label)?].position()))
    }

    /// Position of an object's centre of mass (m, base frame).
    pub fn object_position(&self, label: u32) -> Result<Point3<f64>, SimError> {
        Ok(self.object_pose(label)?.translation.vector.into())
    }

    /// Advances the physics one time step (`physics.time_step`).
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Steps until every object has been slower than the rest thresholds for `rest_time`,
    /// or sleeps, or the time cap passes.
    pub fn settle(&mut self) -> SettleStats {
        let p = self.physics;
        let dt = p.time_step;
        let max_steps = (p.settle_time_cap / dt).ceil() as u32;
        let rest_steps = (p.rest_time / dt).ceil() as u32;
        let mut calm_steps = 0;
        for step in 1..=max_steps {
            self.world.step();
            let [linear, angular] = self.fastest();
            let calm = linear < p.rest_linear_speed && angular < p.rest_angular_speed;
            calm_steps = if calm { calm_steps + 1 } else { 0 };
            if calm_steps >= rest_steps {
                return SettleStats {
                    steps: step,
                    sim_time: step as f64 * dt,
                    at_rest: true,
                    residual_speed: [linear, angular],
                };
            }
        }
        for o in &self.objects {
            let [linear, angular] = speeds(&self.world.bodies[o.body]);
            if linear >= p.rest_linear_speed || angular >= p.rest_angular_speed {
                tracing::debug!(id = %o.id, linear, angular, "still moving at the settle time cap");
            }
        }
        SettleStats {
            steps: max_steps,
            sim_time: max_steps as f64 * dt,
            at_rest: false,
            residual_speed: self.fastest(),
        }
    }

    /// Largest linear and angular speed over the awake objects.
    fn fastest(&self) -> [f64; 2] {
        self.objects
            .iter()
            .map(|o| &self.world.bodies[o.body])
            .filter(|b| !b.is_sleeping())
            .map(speeds)
            .fold([0.0, 0.0], |[l, a], [bl, ba]| [l.max(bl), a.max(ba)])
    }
}

/// A body's linear (m/s) and angular (rad/s) speed.
fn speeds(body: &RigidBody) -> [f64; 2] {
    [vector_from_rapier(body.linvel()).norm(), vector_from_rapier(body.angvel()).norm()]
}
