//! A friction grip: an object held between the two pads by their patches' friction alone.
//!
//! When the fingers stop on an object both pads touch, each pad's face is sampled against the
//! object's surface (rays along the closing line) and pressed with the grip force
//! ([`super::patch::advance`], [`super::patch::patch`]). The object is then bound to the palm by a rapier joint that holds it
//! rigidly where the pads do — along the closing line (the coupled, non-back-drivable fingers)
//! and in tilt across it (rigid-backed pads) — and by friction where they do not: sliding in the
//! pads' plane and turning about the closing line are velocity motors whose force and torque
//! are capped, step by step, at the patches' limit surface (`GripCapacity::limits`). A load the
//! friction cannot carry slides the object, as Coulomb friction does; once it has slid or
//! turned by more than `REVISIT_SLIP` / `REVISIT_TURN`, the patches are found again at the new
//! pose, and when a pad's face no longer meets the object the grip is gone.
//!
//! The pads' rapier contacts with the gripped object are switched off meanwhile (the grip is
//! those contacts); the palm, the finger sides, the arm and every other object still touch it.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector2, Vector3};
use rapier3d::prelude::*;

use super::GripperSpec;
use super::patch::{FaceSample, GripCapacity, PadRubber, Patch, advance, patch};
use crate::geometry::convert::{pose_from_rapier, pose_to_rapier};
use crate::sim::world::CellWorld;

/// Slip (m) and turn (rad) after which the patches are found again at the object's new pose.
const REVISIT_SLIP: f64 = 2e-3;
const REVISIT_TURN: f64 = 0.035;
/// Spacing of the samples of a pad's face, m.
const SAMPLE_STEP: f64 = 1e-3;
/// Rays start this far behind a pad's face, so that an object already pressed into the face
/// is measured (m).
const RAY_BACK: f64 = 5e-3;
/// A pad whose nearest gap exceeds this after a slip no longer touches the object (m): the
/// force-controlled fingers would follow it, but a surface that far off has left the pad.
const LOST_GAP: f64 = 2e-3;
/// Damping of the friction motors (N s/m, N m s/rad): high enough that below the cap they hold
/// like static friction (a creep of load / damping).
const HOLD_DAMPING: Real = 1e6;

/// Axes of the grip joint's frame: x along the closing line (TCP y), y along the approach (TCP
/// z), z across the fingers (TCP x). Slip is along y and z, turning about x.
const SLIP_AXES: [JointAxis; 3] = [JointAxis::LinY, JointAxis::LinZ, JointAxis::AngX];

/// The state of a grip, for traces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GripTrace {
    /// The gripped object's label.
    pub label: u32,
    /// Tangential friction force the pads can carry (N).
    pub capacity_force: f64,
    /// Friction torque about the closing line the pads can carry (N m).
    pub capacity_torque: f64,
    /// The friction the last step used: along the approach and across the fingers (N), and
    /// about the closing line (N m).
    pub load: [f64; 3],
    /// Used fraction of the limit surface, 0 (no load) to 1 (sliding).
    pub utilisation: f64,
    /// How far the object has slid in the pads since the grip formed (m).
    pub slip: f64,
    /// How far it has turned in the pads since the grip formed (rad).
    pub turn: f64,
    /// Contact area of each pad's patch, +y then -y (m^2).
    pub patch_area: [f64; 2],
    /// Torsion arm of each pad's patch, +y then -y (m).
    pub torsion_arm: [f64; 2],
    /// The pads' friction with this object.
    pub friction: f64,
}

/// An object held by friction: the joint binding it to the palm, capped by the pads' patches.
pub struct Grip {
    label: u32,
    body: RigidBodyHandle,
    joint: ImpulseJointHandle,
    palm: RigidBodyHandle,
    /// The grip frame in the palm's (flange) frame.
    frame_in_palm: Isometry3<f64>,
    /// The object in the grip frame when the grip formed, and when the patches were last found.
    formed: Isometry3<f64>,
    revisited: Isometry3<f64>,
    patches: [Patch; 2],
    capacity: GripCapacity,
    friction: f64,
    force: f64,
    rubber: PadRubber,
    /// Pad face extent: width (TCP x) and the face's span along TCP z (from, to).
    face: [f64; 3],
    load: [f64; 3],
}

impl Grip {
    /// A grip on object `label` when both pads' faces, `opening` apart at `tcp`, meet it;
    /// `None` otherwise. The palm body carries the joint.
    pub fn form(
        world: &mut CellWorld,
        label: u32,
        palm: RigidBodyHandle,
        tcp: &Isometry3<f64>,
        opening: f64,
        spec: &GripperSpec,
    ) -> Option<Self> {
        let body = world.handle(label).ok()?;
        let g = &spec.geometry;
        let pad = &g.pad;
        let face = [g.finger_size[0], g.fingertip_past_tcp - pad.length, g.fingertip_past_tcp];
        let rubber = PadRubber { modulus: pad.modulus, thickness: pad.thickness };
        let patches = find_patches(world, body, tcp, opening, face, &rubber, spec.force)?;
        let friction = g.pad_friction;
        let capacity = GripCapacity::of(&patches, friction);
        // The grip frame: at the mean of the pressure centres on the closing line's plane.
        let centre = (patches[0].centre + patches[1].centre) / 2.0;
        let grip_in_tcp = Isometry3::from_parts(Vector3::new(centre.x, 0.0, centre.y).into(), joint_axes());
        let flange = tcp * spec.flange_to_tcp.inverse();
        let frame_in_palm = spec.flange_to_tcp * grip_in_tcp;
        let object = pose_from_rapier(world.world.bodies[body].position());
        let grip_world = flange * frame_in_palm;
        let formed = grip_world.inverse() * object;
        let mut joint = GenericJointBuilder::new(JointAxesMask::LIN_X | JointAxesMask::ANG_Y | JointAxesMask::ANG_Z)
            .local_frame1(pose_to_rapier(&frame_in_palm))
            .local_frame2(pose_to_rapier(&formed.inverse()))
            .contacts_enabled(false);
        let limits = capacity.limits([0.0; 3]);
        for (axis, limit) in SLIP_AXES.into_iter().zip(limits) {
            joint = joint
                .motor_model(axis, MotorModel::ForceBased)
                .motor_velocity(axis, 0.0, HOLD_DAMPING)
                .motor_max_force(axis, limit as f32);
        }
        let joint = world.world.impulse_joints.insert(palm, body, joint.build(), true);
        world.exclude_from_pads(body, true);
        world.set_grip_solver(true);
        Some(Self {
            label,
            body,
            joint,
            palm,
            frame_in_palm,
            formed,
            revisited: formed,
            patches,
            capacity,
            friction,
            force: spec.force,
            rubber,
            face,
            load: [0.0; 3],
        })
    }

    /// The gripped object's label.
    pub fn label(&self) -> u32 {
        self.label
    }

    /// Caps the friction motors for the coming step at what the limit surface leaves given the
    /// last step's load.
    pub fn before_step(&mut self, world: &mut CellWorld) {
        let limits = self.capacity.limits(self.load);
        if let Some(joint) = world.world.impulse_joints.get_mut(self.joint, true) {
            for (axis, limit) in SLIP_AXES.into_iter().zip(limits) {
                joint.data.set_motor_max_force(axis, limit as f32);
            }
        }
    }

    /// Reads the step's friction load and the slip; finds the patches again after a slip.
    /// False when the object has left a pad (the grip is gone).
    pub fn after_step(&mut self, world: &mut CellWorld, tcp: &Isometry3<f64>, opening: f64) -> bool {
        let dt = world.substep();
        if let Some(joint) = world.world.impulse_joints.get(self.joint) {
            self.load = SLIP_AXES.map(|axis| joint.data.motors[axis as usize].impulse as f64 / dt);
        }
        let now = self.object_in_grip(world);
        let (slid, turned) = difference(&self.revisited, &now);
        if slid < REVISIT_SLIP && turned < REVISIT_TURN {
            return true;
        }
        let Some(patches) = find_patches(world, self.body, tcp, opening, self.face, &self.rubber, self.force) else {
            return false;
        };
        self.capacity = GripCapacity::of(&patches, self.friction);
        self.patches = patches;
        self.revisited = now;
        true
    }

    /// Ends the grip: the joint goes, the pads touch the object again.
    pub fn release(self, world: &mut CellWorld) {
        world.world.impulse_joints.remove(self.joint, true);
        world.exclude_from_pads(self.body, false);
        world.set_grip_solver(false);
    }

    fn object_in_grip(&self, world: &CellWorld) -> Isometry3<f64> {
        let palm = pose_from_rapier(world.world.bodies[self.palm].position());
        let object = pose_from_rapier(world.world.bodies[self.body].position());
        (palm * self.frame_in_palm).inverse() * object
    }

    /// The grip's state now.
    pub fn trace_at(&self, world: &CellWorld) -> GripTrace {
        let (slip, turn) = difference(&self.formed, &self.object_in_grip(world));
        let max = [self.capacity.force, self.capacity.force, self.capacity.torque];
        let utilisation =
            (0..3).map(|i| if max[i] > 0.0 { (self.load[i] / max[i]).powi(2) } else { 0.0 }).sum::<f64>().sqrt();
        GripTrace {
            label: self.label,
            capacity_force: self.capacity.force,
            capacity_torque: self.capacity.torque,
            load: self.load,
            utilisation,
            slip,
            turn,
            patch_area: self.patches.each_ref().map(|p| p.area),
            torsion_arm: self.patches.each_ref().map(|p| p.torsion_arm),
            friction: self.friction,
        }
    }
}

/// The grip joint's axes in the TCP frame: x the closing line (TCP y), y the approach (TCP z),
/// z across the fingers (TCP x).
fn joint_axes() -> UnitQuaternion<f64> {
    let m = Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// Translation and rotation angle between two poses.
fn difference(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let d = a.inverse() * b;
    (d.translation.vector.norm(), d.rotation.angle())
}

/// Both pads' patches on the object `body`, or `None` when a pad's face does not meet it.
fn find_patches(
    world: &CellWorld,
    body: RigidBodyHandle,
    tcp: &Isometry3<f64>,
    opening: f64,
    face: [f64; 3],
    rubber: &PadRubber,
    force: f64,
) -> Option<[Patch; 2]> {
    let plus = pad_patch(world, body, tcp, opening, face, rubber, force, 1.0)?;
    let minus = pad_patch(world, body, tcp, opening, face, rubber, force, -1.0)?;
    Some([plus, minus])
}

/// The patch the pad on the `side` (+1: +y, -1: -y) of the TCP makes on the object `body`.
/// The pad's face is sampled against everything in reach — the object, its neighbours, the
/// cell — each sample against what it meets first, and the grip force is shared over all of it
/// (`patch::advance`): only the object's share holds the object.
#[allow(clippy::too_many_arguments)]
fn pad_patch(
    world: &CellWorld,
    body: RigidBodyHandle,
    tcp: &Isometry3<f64>,
    opening: f64,
    [width, from, to]: [f64; 3],
    rubber: &PadRubber,
    force: f64,
    side: f64,
) -> Option<Patch> {
    let w = &world.world;
    let colliders_of = |b: RigidBodyHandle| -> Vec<&Collider> {
        w.bodies[b].colliders().iter().filter_map(|&c| w.colliders.get(c)).collect()
    };
    let target = colliders_of(body);
    let others: Vec<&Collider> =
        world.object_bodies().filter(|&b| b != body).flat_map(colliders_of).chain(world.obstacle_colliders()).collect();
    let inward = tcp.rotation * Vector3::new(0.0, -side, 0.0);
    let dir = Vector::new(inward.x as f32, inward.y as f32, inward.z as f32);
    let (nu, nv) =
        ((width / SAMPLE_STEP).round().max(1.0) as usize, ((to - from) / SAMPLE_STEP).round().max(1.0) as usize);
    let (du, dv) = (width / nu as f64, (to - from) / nv as f64);
    let reach = (RAY_BACK + LOST_GAP + rubber.thickness) as f32;
    let first_hit = |colliders: &[&Collider], ray: &Ray| {
        colliders
            .iter()
            .filter_map(|c| c.shape().cast_ray(c.position(), ray, reach, true))
            .fold(f32::INFINITY, f32::min)
    };
    let gap = |hit: f32| if hit.is_finite() { hit as f64 - RAY_BACK } else { f64::INFINITY };
    let mut on_target = Vec::with_capacity(nu * nv);
    let mut everything = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let at = Vector2::new(-width / 2.0 + (i as f64 + 0.5) * du, from + (j as f64 + 0.5) * dv);
            let origin = tcp * Point3::new(at.x, side * (opening / 2.0 + RAY_BACK), at.y);
            let ray = Ray::new(Vector::new(origin.x as f32, origin.y as f32, origin.z as f32), dir);
            let (mine, theirs) = (first_hit(&target, &ray), first_hit(&others, &ray));
            let nearest = mine.min(theirs);
            everything.push(FaceSample { at, gap: gap(nearest) });
            if mine.is_finite() && mine <= theirs {
                on_target.push(FaceSample { at, gap: gap(mine) });
            }
        }
    }
    let nearest = on_target.iter().map(|s| s.gap).fold(f64::INFINITY, f64::min);
    if nearest > LOST_GAP {
        return None;
    }
    let d = advance(&everything, du * dv, rubber, force)?;
    patch(&on_target, du * dv, rubber, d)
}
