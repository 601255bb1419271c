//! The simulated two-finger gripper (the 2F-85's boxes of `robot::gripper_model`): a
//! kinematic palm that follows the tool centre point, and two dynamic fingers on prismatic joints
//! driven by force-limited velocity motors, so an object is held by friction alone and can
//! slip. It reports its opening and, like the Robotiq's OBJ register, whether it stopped on
//! an object. While it is closed the world's contacts are firm (see
//! `CellWorld::set_firm_contacts`): at rapier's default softness the pads sink through a light
//! object.
//!
//! # Frame
//! The gripper frame is the TCP frame: z is the approach direction (out of the flange), the
//! pads close along y, the TCP is midway between the pads' centres.

use nalgebra::Isometry3;
use rapier3d::prelude::*;

use super::convert::{pose_from_rapier, pose_to_rapier};
use super::world::CellWorld;
use crate::cell::{GripperState, ObjectStatus};
use crate::config::{CellConfig, ConfigError};
use crate::robot::gripper_model::{GripperBox, GripperGeometry};

/// Geometry and drive of the gripper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperSpec {
    pub geometry: GripperGeometry,
    /// The TCP in the flange frame (a translation along z: the fingers close along flange y).
    pub flange_to_tcp: Isometry3<f64>,
    /// Largest inner distance between the pads (the 2F-85's stroke).
    pub stroke: f64,
    /// Grip force limit of each finger's motor, N (the 2F-85: about 20-235 N).
    pub force: f64,
    /// Finger speed while opening or closing, m/s (the 2F-85: 0.02-0.15 m/s).
    pub speed: f64,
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
        })
    }
}

/// Pads whose opening changed slower than this (m/s) over the last `SPEED_WINDOW` steps
/// count as stopped. A window, not one step: pads squeezing an object jitter by more than a
/// step's worth of 1 mm/s in the contact solver while going nowhere.
const STOPPED_SPEED: f64 = 5e-3;
const SPEED_WINDOW: usize = 8;
/// Within this of the end of travel (m) the pads count as at position.
const AT_POSITION: f64 = 1e-3;
/// Damping of the force-based velocity motors (N s/m): high, so the force limit sets the grip.
const MOTOR_DAMPING: f32 = 1e4;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Command {
    Open,
    Close,
}

pub struct SimGripper {
    spec: GripperSpec,
    palm: RigidBodyHandle,
    pads: [RigidBodyHandle; 2],
    joints: [ImpulseJointHandle; 2],
    command: Command,
    /// Openings at the last `SPEED_WINDOW` updates (oldest first), and the status the last gave.
    recent: std::collections::VecDeque<f64>,
    status: ObjectStatus,
}

impl SimGripper {
    /// Adds an open gripper to the world with its TCP at `tcp`; `None` when the TCP lies
    /// inside the palm.
    pub fn attach(world: &mut CellWorld, tcp: &Isometry3<f64>, spec: GripperSpec) -> Option<Self> {
        let g = &spec.geometry;
        let tcp_z = spec.flange_to_tcp.translation.z;
        let open = [true, false].map(|plus| g.finger(tcp_z, spec.stroke, plus));
        let [Some(plus), Some(minus)] = open else { return None };
        let w = &mut world.world;
        // The palm's body frame is the flange frame; each finger's is the finger box's centre.
        let flange = tcp * spec.flange_to_tcp.inverse();
        let palm = w.insert_body(RigidBodyBuilder::kinematic_position_based().pose(pose_to_rapier(&flange)));
        let box_collider = |b: &GripperBox| {
            let h = b.half.cast::<f32>();
            ColliderBuilder::cuboid(h.x, h.y, h.z)
        };
        let palm_box = g.palm();
        let c = palm_box.centre;
        w.insert_collider(
            box_collider(&palm_box).position(pose_to_rapier(&Isometry3::translation(c.x, c.y, c.z))),
            Some(palm),
        );
        let travel = [g.finger_size[1] / 2.0, spec.stroke / 2.0 + g.finger_size[1] / 2.0];
        let mut pads = [RigidBodyHandle::invalid(); 2];
        let mut joints = [ImpulseJointHandle::invalid(); 2];
        for (i, (finger, side)) in [(plus, 1.0f32), (minus, -1.0)].into_iter().enumerate() {
            let c = finger.centre;
            let pose = flange * Isometry3::translation(c.x, c.y, c.z);
            let pad = w.insert_body(RigidBodyBuilder::dynamic().pose(pose_to_rapier(&pose)).ccd_enabled(true));
            let collider = box_collider(&finger).mass(g.finger_mass as f32).friction(g.pad_friction as f32);
            w.insert_collider(collider, Some(pad));
            // Each finger slides along its side of flange y, its position the centre's offset.
            let joint = PrismaticJointBuilder::new(Vector::Y * side)
                .local_anchor1(Vector::new(0.0, 0.0, c.z as f32))
                .local_anchor2(Vector::ZERO)
                .limits([travel[0] as f32, travel[1] as f32])
                // Force-based: the damping is in N s/m, so `motor_max_force` is a real force.
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(spec.speed as f32, MOTOR_DAMPING)
                .motor_max_force(spec.force as f32)
                .contacts_enabled(false);
            joints[i] = w.impulse_joints.insert(palm, pad, joint, true);
            pads[i] = pad;
        }
        let status = ObjectStatus::AtPosition;
        let recent = std::collections::VecDeque::from([spec.stroke]);
        Some(Self { spec, palm, pads, joints, command: Command::Open, recent, status })
    }

    /// Moves the TCP to `tcp` over the next step (the palm is kinematic; the fingers follow).
    pub fn move_tcp(&self, world: &mut CellWorld, tcp: &Isometry3<f64>) {
        let flange = tcp * self.spec.flange_to_tcp.inverse();
        world.world.bodies[self.palm].set_next_kinematic_position(pose_to_rapier(&flange));
    }

    pub fn close(&mut self, world: &mut CellWorld) {
        self.drive(world, Command::Close);
    }

    pub fn open(&mut self, world: &mut CellWorld) {
        self.drive(world, Command::Open);
    }

    fn drive(&mut self, world: &mut CellWorld, command: Command) {
        self.command = command;
        world.set_firm_contacts(command == Command::Close);
        let speed = match command {
            Command::Open => self.spec.speed,
            Command::Close => -self.spec.speed,
        } as f32;
        for &j in &self.joints {
            if let Some(joint) = world.world.impulse_joints.get_mut(j, true) {
                joint.data.set_motor_velocity(JointAxis::LinX, speed, MOTOR_DAMPING);
            }
        }
    }

    /// Inner distance between the pads, metres.
    pub fn opening(&self, world: &CellWorld) -> f64 {
        let palm = pose_from_rapier(world.world.bodies[self.palm].position());
        let y = self.pads.map(|p| {
            let centre = pose_from_rapier(world.world.bodies[p].position()).translation.vector;
            palm.inverse_transform_point(&centre.into()).y
        });
        (y[0] - y[1]) - self.spec.geometry.finger_size[1]
    }

    /// Object detection from how fast the opening changes (the pads' solver velocities
    /// include what the contacts cancel, so they are no measure). Call after every world step.
    pub fn update(&mut self, world: &CellWorld) -> ObjectStatus {
        let opening = self.opening(world);
        let oldest = self.recent.front().copied().unwrap_or(opening);
        let speed = (opening - oldest).abs() / (self.recent.len() as f64 * world.time_step());
        if self.recent.len() == SPEED_WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(opening);
        self.status = match self.command {
            _ if speed > STOPPED_SPEED => ObjectStatus::Moving,
            Command::Close if opening > AT_POSITION => ObjectStatus::Holding,
            Command::Open if opening < self.spec.stroke - AT_POSITION => ObjectStatus::StoppedOpening,
            _ => ObjectStatus::AtPosition,
        };
        self.status
    }

    /// The status of the last `update`.
    pub fn status(&self) -> ObjectStatus {
        self.status
    }

    /// Opening and status, as the `Gripper` port reports them.
    pub fn state(&self, world: &CellWorld) -> GripperState {
        GripperState { opening: self.opening(world), object: self.status }
    }

    /// The TCP pose as the palm now is.
    pub fn tcp(&self, world: &CellWorld) -> Isometry3<f64> {
        pose_from_rapier(world.world.bodies[self.palm].position()) * self.spec.flange_to_tcp
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_cell;
    use crate::scene::generate::tests::box_library;
    use nalgebra::{UnitQuaternion, Vector3};

    /// Steps until the gripper stops moving (or `max_steps`), then returns its status.
    fn run_until_still(world: &mut CellWorld, gripper: &mut SimGripper, max_steps: usize) -> ObjectStatus {
        for step in 0..max_steps {
            world.step();
            let status = gripper.update(world);
            if step > 10 && status != ObjectStatus::Moving {
                return status;
            }
        }
        gripper.status()
    }

    fn down_at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Vector3::new(x, y, z).into(),
            UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
        )
    }

    fn spec() -> GripperSpec {
        GripperSpec::from_cell(&load_cell(None).unwrap()).unwrap()
    }

    /// A 4 x 6 x 3 cm box of `mass` (None: its own) settled on the bin floor, and a top-down
    /// TCP with the pads' centre 5 mm above the box's: (world, box label, box centre, TCP).
    fn box_on_floor(mass: Option<f64>) -> (CellWorld, u32, nalgebra::Point3<f64>, Isometry3<f64>) {
        let cell = load_cell(None).unwrap();
        let (_dir, library) = box_library(1);
        let mut model = library.model("box-0").unwrap();
        model.info.mass = mass.unwrap_or(model.info.mass);
        let mut world = CellWorld::new(&cell);
        let floor = cell.bin.inner_box().0.z;
        let label = world.add_object(&model, &Isometry3::translation(0.5, 0.0, floor + 0.015)).unwrap();
        world.settle();
        let centre = world.object_position(label).unwrap();
        let tcp = down_at(centre.x, centre.y, centre.z + 0.005);
        (world, label, centre, tcp)
    }

    #[test]
    fn closing_on_a_box_holds_it_through_lift_and_transfer() {
        let (mut world, label, centre, mut tcp) = box_on_floor(None);
        let spec = GripperSpec::from_cell(&load_cell(None).unwrap()).unwrap();
        let mut gripper = SimGripper::attach(&mut world, &tcp, spec).unwrap();
        gripper.close(&mut world);
        let status = run_until_still(&mut world, &mut gripper, 400);
        let width = gripper.opening(&world);
        assert_eq!(status, ObjectStatus::Holding);
        assert!((width - 0.06).abs() < 0.003, "closed on the 6 cm side at {width} m");
        // Lift 20 cm in 1 s, carry 30 cm sideways in 1.5 s, hold still for 0.2 s.
        let moves =
            [(200, Vector3::new(0.0, 0.0, 0.001)), (300, Vector3::new(-0.001, 0.0, 0.0)), (40, Vector3::zeros())];
        for (steps, delta) in moves {
            for _ in 0..steps {
                tcp.translation.vector += delta;
                gripper.move_tcp(&mut world, &tcp);
                world.step();
                gripper.update(&world);
            }
        }
        let held = world.object_position(label).unwrap();
        let offset = held.coords - gripper.tcp(&world).translation.vector;
        assert!(offset.norm() < 0.02, "the box slipped {offset} from the TCP");
        assert!(held.z > centre.z + 0.18, "lifted to {}", held.z);
        assert_eq!(gripper.status(), ObjectStatus::Holding);
    }

    #[test]
    fn closing_on_nothing_reports_no_object() {
        let cell = load_cell(None).unwrap();
        let mut world = CellWorld::new(&cell);
        let mut gripper = SimGripper::attach(&mut world, &down_at(0.5, 0.0, 0.4), spec()).unwrap();
        assert!((gripper.opening(&world) - 0.085).abs() < 1e-6);
        gripper.close(&mut world);
        assert_eq!(run_until_still(&mut world, &mut gripper, 400), ObjectStatus::AtPosition);
        assert!(gripper.opening(&world) < 0.002, "{}", gripper.opening(&world));
        gripper.open(&mut world);
        assert_eq!(run_until_still(&mut world, &mut gripper, 400), ObjectStatus::AtPosition);
        assert!((gripper.opening(&world) - 0.085).abs() < 0.002);
    }

    /// How far a box of `mass` rises when a gripper of `force` closes on it and lifts 20 cm.
    fn lift_with(mass: f64, force: f64) -> f64 {
        let (mut world, label, centre, mut tcp) = box_on_floor(Some(mass));
        let mut gripper = SimGripper::attach(&mut world, &tcp, GripperSpec { force, ..spec() }).unwrap();
        gripper.close(&mut world);
        assert_eq!(run_until_still(&mut world, &mut gripper, 400), ObjectStatus::Holding);
        for _ in 0..200 {
            tcp.translation.vector.z += 0.001;
            gripper.move_tcp(&mut world, &tcp);
            world.step();
            gripper.update(&world);
        }
        world.object_position(label).unwrap().z - centre.z
    }

    #[test]
    fn the_grip_force_decides_whether_a_heavy_object_slips() {
        // Friction holds about 2 x force x 0.85 (pad 1.0 and object 0.7, averaged): a 4 kg
        // box (39 N) slips from a 20 N grip (34 N) and stays in a 100 N one (170 N).
        let weak = lift_with(4.0, 20.0);
        let strong = lift_with(4.0, 100.0);
        assert!(weak < 0.05, "the 4 kg box rose {weak} m in a 20 N grip");
        assert!(strong > 0.18, "the 4 kg box rose only {strong} m in a 100 N grip");
    }

    #[test]
    fn holding_one_object_leaves_its_neighbours_at_rest() {
        let cell = load_cell(None).unwrap();
        let (_dir, library) = box_library(3);
        let mut world = CellWorld::new(&cell);
        let floor = cell.bin.inner_box().0.z;
        let held = world
            .add_object(&library.model("box-0").unwrap(), &Isometry3::translation(0.5, 0.0, floor + 0.015))
            .unwrap();
        let others = [(0.6, 0.08), (0.38, -0.08)].map(|(x, y)| {
            let model = library.model("box-1").unwrap();
            world.add_object(&model, &Isometry3::translation(x, y, floor + 0.03)).unwrap()
        });
        world.settle();
        let before = others.map(|l| world.object_position(l).unwrap());
        let centre = world.object_position(held).unwrap();
        let mut gripper =
            SimGripper::attach(&mut world, &down_at(centre.x, centre.y, centre.z + 0.005), spec()).unwrap();
        gripper.close(&mut world);
        assert_eq!(run_until_still(&mut world, &mut gripper, 400), ObjectStatus::Holding);
        for _ in 0..200 {
            world.step();
        }
        for (label, start) in others.iter().zip(before) {
            let moved = (world.object_position(*label).unwrap() - start).norm();
            assert!(moved < 2e-3, "object {label} moved {moved} m while its neighbour was held");
        }
    }
}
