//! The simulated Robotiq 2F-85: a kinematic palm on the TCP and two kinematic fingers driven by
//! one actuator, so they move symmetrically about the TCP as the real linkage makes them, at
//! the configured speed, until the pads press with the configured force.
//!
//! What holds an object is the pads' friction, modelled in [`grip`]: when the fingers stop on
//! an object both pads touch, each pad's compliant patch is found on the object's surface
//! ([`patch`]), and the object is bound to the gripper by friction only — it slides along the
//! pads and turns about the closing line as soon as the load leaves the patches' limit
//! surface. With `contact: rigid-points` (a diagnosis mode) the pads hold by rapier's point
//! contacts alone, as before this model.
//!
//! Like the Robotiq's OBJ register, the gripper reports whether it stopped on an object; that
//! is its own account, not the simulator's truth (see `sim::referee`).
//!
//! # Frame
//! The gripper frame is the TCP frame: z is the approach direction (out of the flange), the
//! pads close along y, the TCP is midway between the pads' centres.

pub mod grip;
pub mod patch;

use std::collections::VecDeque;

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;

use self::grip::{Grip, GripTrace};
use super::world::{CellWorld, PAD_GROUP};
use crate::cell::{GripperState, ObjectStatus};
use crate::config::{CellConfig, ConfigError, ContactModel};
use crate::geometry::convert::{pose_to_rapier, vector_from_rapier};
use crate::robot::gripper_model::{GripperBox, GripperGeometry};

/// Geometry and drive of the gripper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperSpec {
    /// Palm, fingers and pads.
    pub geometry: GripperGeometry,
    /// The TCP in the flange frame (a translation along z: the fingers close along flange y).
    pub flange_to_tcp: Isometry3<f64>,
    /// Largest inner distance between the pads (the 2F-85's stroke).
    pub stroke: f64,
    /// Force each pad presses with once the fingers stop on an object, N (the 2F-85: 20-235 N).
    pub force: f64,
    /// Speed of each finger while opening or closing, m/s.
    pub speed: f64,
    /// How the pads hold what they touch.
    pub contact: ContactModel,
}

impl GripperSpec {
    /// The cell's 2F-85: its geometry file, stroke, force and speed, and the robot's TCP.
    pub fn from_cell(cell: &CellConfig) -> Result<Self, ConfigError> {
        let g = &cell.gripper;
        Ok(Self {
            geometry: GripperGeometry::load(&g.geometry)?,
            flange_to_tcp: cell.robot.flange_to_tcp.isometry(),
            stroke: g.stroke,
            force: g.force,
            speed: g.speed,
            contact: g.contact,
        })
    }

    fn tcp_z(&self) -> f64 {
        self.flange_to_tcp.translation.z
    }
}

/// Fingers that moved less than this over the last `SPEED_WINDOW` steps count as stopped (m).
const STILL: f64 = 1e-5;
const SPEED_WINDOW: usize = 8;
/// Within this of the end of travel (m) the pads count as at position.
const AT_POSITION: f64 = 1e-3;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Command {
    Open,
    Close,
}

/// What one pad touches after a step: the objects, and the normal force from rapier's contacts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PadContacts {
    /// Labels of the objects in contact (sorted, unique).
    pub objects: Vec<u32>,
    /// Contact points with objects and the cell.
    pub points: usize,
    /// Force from rapier's contacts along the pad's outward normal, N: what resists closing
    /// (positive) or opening (negative).
    pub force: f64,
}

/// The simulated 2F-85's bodies in a [`CellWorld`] and its actuator's state.
pub struct SimGripper {
    spec: GripperSpec,
    palm: RigidBodyHandle,
    /// The +y and -y fingers (kinematic bodies) and their colliders.
    fingers: [(RigidBodyHandle, ColliderHandle); 2],
    command: Command,
    /// Inner distance between the pads, m.
    opening: f64,
    /// The TCP as last commanded.
    tcp: Isometry3<f64>,
    /// Openings over the last `SPEED_WINDOW` steps, oldest first.
    recent: VecDeque<f64>,
    /// What each pad touched in the last step.
    pads: [PadContacts; 2],
    grip: Option<Grip>,
    status: ObjectStatus,
}

impl SimGripper {
    /// Adds an open gripper to the world with its TCP at `tcp`; `None` when the TCP lies
    /// inside the palm.
    pub fn attach(world: &mut CellWorld, tcp: &Isometry3<f64>, spec: GripperSpec) -> Option<Self> {
        let g = &spec.geometry;
        let fingers = [true, false].map(|plus| g.finger(spec.tcp_z(), spec.stroke, plus));
        let [Some(plus), Some(minus)] = fingers else { return None };
        let w = &mut world.world;
        // The palm's body frame is the flange frame; each finger's is the finger box's centre.
        let flange = tcp * spec.flange_to_tcp.inverse();
        let palm = w.insert_body(RigidBodyBuilder::kinematic_position_based().pose(pose_to_rapier(&flange)));
        let palm_box = g.palm();
        let c = palm_box.centre;
        w.insert_collider(
            box_collider(&palm_box).position(pose_to_rapier(&Isometry3::translation(c.x, c.y, c.z))),
            Some(palm),
        );
        let fingers = [plus, minus].map(|finger| {
            let c = finger.centre;
            let body = RigidBodyBuilder::kinematic_position_based()
                .pose(pose_to_rapier(&(flange * Isometry3::translation(c.x, c.y, c.z))));
            let body = w.insert_body(body);
            // Pads in their own solver group, so that a gripped object can be taken out of
            // their contacts (the grip holds it instead).
            let collider = box_collider(&finger)
                .friction(g.pad_friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .solver_groups(InteractionGroups::new(PAD_GROUP, Group::ALL, InteractionTestMode::And));
            (body, w.insert_collider(collider, Some(body)))
        });
        Some(Self {
            spec,
            palm,
            fingers,
            command: Command::Open,
            opening: spec.stroke,
            tcp: *tcp,
            recent: VecDeque::from([spec.stroke]),
            pads: Default::default(),
            grip: None,
            status: ObjectStatus::AtPosition,
        })
    }

    /// Moves the TCP to `tcp` over the next step and the fingers as the drive takes them: the
    /// palm and fingers are kinematic, and rapier derives the velocities that push what they
    /// touch. Call once before every world step.
    pub fn move_tcp(&mut self, world: &mut CellWorld, tcp: &Isometry3<f64>) {
        self.tcp = *tcp;
        let step = self.spec.speed * world.time_step();
        match self.command {
            // A grip stops the fingers; so does pressing with the full force (on something
            // the pads cannot hold, or something pinned), until the resistance gives way.
            Command::Close if self.grip.is_none() && !self.pressing(1.0) => {
                self.opening = (self.opening - step).max(0.0)
            }
            Command::Open if !self.pressing(-1.0) => self.opening = (self.opening + step).min(self.spec.stroke),
            _ => {}
        }
        let flange = tcp * self.spec.flange_to_tcp.inverse();
        let w = &mut world.world;
        w.bodies[self.palm].set_next_kinematic_position(pose_to_rapier(&flange));
        let g = &self.spec.geometry;
        for (plus, (body, _)) in [true, false].into_iter().zip(self.fingers) {
            if let Some(finger) = g.finger(self.spec.tcp_z(), self.opening, plus) {
                let c = finger.centre;
                let pose = flange * Isometry3::translation(c.x, c.y, c.z);
                w.bodies[body].set_next_kinematic_position(pose_to_rapier(&pose));
            }
        }
        if let Some(grip) = &mut self.grip {
            grip.before_step(world);
        }
    }

    /// Starts closing; the fingers stop on an object or fully closed.
    pub fn close(&mut self, world: &mut CellWorld) {
        self.command = Command::Close;
        world.set_firm_contacts(true);
    }

    /// Starts opening, releasing any grip.
    pub fn open(&mut self, world: &mut CellWorld) {
        self.command = Command::Open;
        if let Some(grip) = self.grip.take() {
            grip.release(world);
        }
        world.set_firm_contacts(false);
    }

    /// Inner distance between the pads, metres.
    pub fn opening(&self) -> f64 {
        self.opening
    }

    /// Reads the step's contacts, forms, keeps or loses the grip, and returns the object
    /// detection of the drive (stopped on an object or not). Call after every world step.
    pub fn update(&mut self, world: &mut CellWorld) -> ObjectStatus {
        let [plus, minus] = self.fingers.map(|(_, collider)| collider);
        self.pads = [pad_contacts(world, plus, &self.tcp, 1.0), pad_contacts(world, minus, &self.tcp, -1.0)];
        let slid_off = self.grip.as_mut().is_some_and(|grip| !grip.after_step(world, &self.tcp, self.opening));
        if slid_off && let Some(grip) = self.grip.take() {
            tracing::debug!(label = grip.label(), "the object slid off the pads");
            grip.release(world);
        }
        if self.command == Command::Close
            && self.grip.is_none()
            && self.pressing(1.0)
            && self.spec.contact == ContactModel::SoftFinger
        {
            self.grip = self.try_grip(world);
        }
        if self.recent.len() == SPEED_WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(self.opening);
        let moved = self.recent.iter().fold(0.0f64, |m, o| m.max((o - self.opening).abs()));
        self.status = match self.command {
            _ if moved > STILL => ObjectStatus::Moving,
            Command::Close if self.opening > AT_POSITION => ObjectStatus::Holding,
            Command::Open if self.opening < self.spec.stroke - AT_POSITION => ObjectStatus::StoppedOpening,
            _ => ObjectStatus::AtPosition,
        };
        self.status
    }

    /// Whether the last step's contacts resist the drive with its full force: closing
    /// (`direction` 1) or opening (-1). One actuator drives both fingers, so the resistance of
    /// both counts against twice the force each pad presses with.
    fn pressing(&self, direction: f64) -> bool {
        self.pads.iter().map(|p| (direction * p.force).max(0.0)).sum::<f64>() >= 2.0 * self.spec.force
    }

    /// A grip on an object both pads touch (the first, by label, whose surface both pads'
    /// faces meet).
    fn try_grip(&self, world: &mut CellWorld) -> Option<Grip> {
        let [plus, minus] = &self.pads;
        let both = plus.objects.iter().filter(|l| minus.objects.contains(l));
        for &label in both {
            if let Some(grip) = Grip::form(world, label, self.palm, &self.tcp, self.opening, &self.spec) {
                return Some(grip);
            }
        }
        None
    }

    /// The status of the last `update`.
    pub fn status(&self) -> ObjectStatus {
        self.status
    }

    /// Opening and status, as the `Gripper` port reports them.
    pub fn state(&self) -> GripperState {
        GripperState { opening: self.opening, object: self.status }
    }

    /// The TCP pose as last commanded.
    pub fn tcp(&self) -> Isometry3<f64> {
        self.tcp
    }

    /// What each pad (+y, -y) touched in the last step.
    pub fn pad_contacts(&self) -> &[PadContacts; 2] {
        &self.pads
    }

    /// The grip's state, when the gripper holds an object by friction.
    pub fn grip(&self, world: &CellWorld) -> Option<GripTrace> {
        self.grip.as_ref().map(|g| g.trace_at(world))
    }
}

fn box_collider(b: &GripperBox) -> ColliderBuilder {
    let h = b.half.cast::<f32>();
    ColliderBuilder::cuboid(h.x, h.y, h.z)
}

/// What the pad on the `side` (+1: +y, -1: -y) touches: objects by label, contact points, and
/// the force its solved contacts put on it along its outward normal.
fn pad_contacts(world: &CellWorld, collider: ColliderHandle, tcp: &Isometry3<f64>, side: f64) -> PadContacts {
    let w = &world.world;
    let outward: Vector3<f64> = tcp.rotation * Vector3::new(0.0, side, 0.0);
    let dt = world.substep();
    let mut out = PadContacts::default();
    for pair in w.narrow_phase.contact_pairs_with(collider).filter(|p| p.has_any_active_contact()) {
        let other = if pair.collider1 == collider { pair.collider2 } else { pair.collider1 };
        let label = w.colliders.get(other).and_then(|c| c.parent()).and_then(|b| world.label_of(b));
        if let Some(label) = label {
            out.objects.push(label);
        }
        for m in pair.manifolds() {
            out.points += m.points.len();
            // A pair left out of the solver (a gripped object) keeps stale impulses.
            if m.data.solver_flags.contains(SolverFlags::COMPUTE_RIGID_IMPULSES) {
                // The normal points from collider 1 to collider 2; contacts push them apart.
                let sign = if pair.collider1 == collider { -1.0 } else { 1.0 };
                let impulse: f64 = m.points.iter().map(|p| p.data.impulse as f64).sum();
                out.force += sign * impulse * vector_from_rapier(m.data.normal).dot(&outward) / dt;
            }
        }
    }
    out.objects.sort_unstable();
    out.objects.dedup();
    out
}

#[cfg(test)]
mod tests;
