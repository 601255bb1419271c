//! The simulated cell's arm and gripper behind the `Arm` and `Gripper` ports. Both move
//! bodies of one rapier world, so they share it: `SimRig` owns the world, the arm, the
//! gripper and the robot model, and the two port handles borrow it in turn.

use std::cell::RefCell;
use std::rc::Rc;

use super::arm::{ArmContact, SimArm};
use super::gripper::{GripperSpec, SimGripper};
use super::world::{CellWorld, SimError};
use crate::cell::{Arm, ArmError, Gripper, GripperError, GripperState, ObjectStatus};
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;

/// Longest wait for the gripper to close or open, seconds.
const GRIPPER_TIMEOUT: f64 = 2.0;

pub struct SimRig {
    pub world: CellWorld,
    pub model: RobotModel,
    pub arm: SimArm,
    pub gripper: SimGripper,
    /// Every contact of an arm link with an object so far.
    pub contacts: Vec<ArmContact>,
}

impl SimRig {
    /// Puts the arm at `q` into `world`, the open gripper on its TCP.
    pub fn new(mut world: CellWorld, model: RobotModel, q: &[f64; 6], gripper: GripperSpec) -> Result<Self, SimError> {
        let arm = SimArm::attach(&mut world, &model, q)?;
        let gripper = SimGripper::attach(&mut world, &model.tcp(q), gripper).ok_or(SimError::TcpInsidePalm)?;
        Ok(Self { world, model, arm, gripper, contacts: Vec::new() })
    }

    /// The rig as an `Arm` and a `Gripper` port sharing it.
    pub fn into_ports(self) -> (Rc<RefCell<SimRig>>, SimArmPort, SimGripperPort) {
        let rig = Rc::new(RefCell::new(self));
        (rig.clone(), SimArmPort(rig.clone()), SimGripperPort(rig))
    }

    /// Steps with the arm still until the gripper stops (after a few steps to let it start).
    fn wait_for_gripper(&mut self) -> Result<GripperState, GripperError> {
        let q = self.arm.configuration();
        let dt = self.world.time_step();
        let mut waited = 0.0;
        while waited < GRIPPER_TIMEOUT {
            self.arm.move_to(&mut self.world, &self.model, &q);
            self.world.step();
            waited += dt;
            if self.gripper.update(&self.world) != ObjectStatus::Moving && waited > 10.0 * dt {
                return Ok(self.gripper.state(&self.world));
            }
        }
        Err(GripperError::Timeout(GRIPPER_TIMEOUT))
    }
}

pub struct SimArmPort(Rc<RefCell<SimRig>>);
pub struct SimGripperPort(Rc<RefCell<SimRig>>);

impl Arm for SimArmPort {
    fn configuration(&mut self) -> Result<[f64; 6], ArmError> {
        Ok(self.0.borrow().arm.configuration())
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        let rig = &mut *self.0.borrow_mut();
        let contacts = rig.arm.follow(&mut rig.world, &rig.model, trajectory, span, Some(&mut rig.gripper));
        rig.contacts.extend(contacts);
        Ok(())
    }
}

impl Gripper for SimGripperPort {
    fn close(&mut self) -> Result<GripperState, GripperError> {
        let rig = &mut *self.0.borrow_mut();
        rig.gripper.close(&mut rig.world);
        rig.wait_for_gripper()
    }

    fn open(&mut self) -> Result<GripperState, GripperError> {
        let rig = &mut *self.0.borrow_mut();
        rig.gripper.open(&mut rig.world);
        rig.wait_for_gripper()
    }

    fn state(&mut self) -> Result<GripperState, GripperError> {
        let rig = self.0.borrow();
        Ok(rig.gripper.state(&rig.world))
    }
}
