//! The simulated cell's arm and gripper behind the `Arm` and `Gripper` ports. Both move
//! bodies of one rapier world, so they share it: `SimRig` owns the world, the arm, the
//! gripper and the robot model, and the two port handles borrow it in turn.

use std::cell::RefCell;
use std::rc::Rc;

use super::arm::{ArmContact, SimArm};
use super::gripper::{GripperSpec, SimGripper};
use super::trace::{Phase, PickTrace};
use super::world::{CellWorld, SimError};
use crate::cell::observer::CellStep;
use crate::cell::{Arm, ArmError, Gripper, GripperError, GripperState, ObjectStatus};
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;

/// Longest wait for the gripper to close or open, seconds.
const GRIPPER_TIMEOUT: f64 = 2.0;

/// The simulated cell's world with its arm, gripper and robot model.
pub struct SimRig {
    /// The rapier world, objects included.
    pub world: CellWorld,
    /// The UR5's kinematics.
    pub model: RobotModel,
    /// The arm's link bodies.
    pub arm: SimArm,
    /// The gripper's bodies.
    pub gripper: SimGripper,
    /// Every contact of an arm link with an object so far.
    pub contacts: Vec<ArmContact>,
    /// A physics trace of every step, when one is wanted (`with_trace`).
    pub trace: Option<PickTrace>,
    /// The cell step by step for an observer, when one is wanted (`with_steps`).
    pub steps: Option<StepLog>,
    /// Which phase the arm's next move belongs to: a carry while the gripper is closed, the
    /// return right after it opened, an approach otherwise.
    closed: bool,
    moves_since_open: Option<usize>,
}

impl SimRig {
    /// Puts the arm at `q` into `world`, the open gripper on its TCP.
    pub fn new(mut world: CellWorld, model: RobotModel, q: &[f64; 6], gripper: GripperSpec) -> Result<Self, SimError> {
        let arm = SimArm::attach(&mut world, &model, q)?;
        let gripper = SimGripper::attach(&mut world, &model.tcp(q), gripper).ok_or(SimError::TcpInsidePalm)?;
        Ok(Self {
            world,
            model,
            arm,
            gripper,
            contacts: Vec::new(),
            trace: None,
            steps: None,
            closed: false,
            moves_since_open: None,
        })
    }

    /// The trace recorded so far, and a fresh one from now on (`None` without `with_trace`).
    pub fn take_trace(&mut self) -> Option<PickTrace> {
        self.trace.as_mut().map(std::mem::take)
    }

    /// The rig recording a physics trace of every step from now on.
    pub fn with_trace(mut self) -> Self {
        self.trace = Some(PickTrace::new());
        self
    }

    /// The rig recording the cell (arm, gripper, objects) at most `rate` times per simulated
    /// second from now on, for an observer (`cell::observer`); it only reads the world.
    pub fn with_steps(mut self, rate: f64) -> Self {
        self.steps = Some(StepLog::new(rate));
        self
    }

    /// The steps recorded so far, oldest first, and none from now on (empty without `with_steps`).
    pub fn take_steps(&mut self) -> Vec<CellStep> {
        self.steps.as_mut().map(|log| std::mem::take(&mut log.steps)).unwrap_or_default()
    }

    /// Records the cell as it stands now, whatever the rate (at a capture, say).
    pub fn record_step_now(&mut self) {
        let q = self.arm.configuration();
        if let Some(steps) = &mut self.steps {
            let step = steps.snapshot(&self.world, &self.model, &q, Some(&self.gripper));
            steps.steps.push(step);
        }
    }

    fn set_phase(&mut self, phase: Phase) {
        if let Some(trace) = &mut self.trace {
            trace.set_phase(phase);
        }
    }

    /// Steps the world once with the arm and the gripper where they are.
    fn step_still(&mut self) {
        let q = self.arm.configuration();
        self.arm.move_to(&mut self.world, &self.model, &q);
        self.gripper.move_tcp(&mut self.world, &self.model.tcp(&q));
        self.world.step();
        self.gripper.update(&mut self.world);
        if let Some(trace) = &mut self.trace {
            trace.record(&self.world, &self.gripper);
        }
        if let Some(steps) = &mut self.steps {
            steps.record(&self.world, &self.model, &q, Some(&self.gripper));
        }
    }

    /// The rig as an `Arm` and a `Gripper` port sharing it.
    pub fn into_ports(self) -> (Rc<RefCell<SimRig>>, SimArmPort, SimGripperPort) {
        let rig = Rc::new(RefCell::new(self));
        (rig.clone(), SimArmPort(rig.clone()), SimGripperPort(rig))
    }

    /// Steps with the arm still until the gripper stops (after a few steps to let it start).
    fn wait_for_gripper(&mut self) -> Result<GripperState, GripperError> {
        let dt = self.world.time_step();
        let mut waited = 0.0;
        while waited < GRIPPER_TIMEOUT {
            self.step_still();
            waited += dt;
            if self.gripper.status() != ObjectStatus::Moving && waited > 10.0 * dt {
                return Ok(self.gripper.state());
            }
        }
        Err(GripperError::Timeout(GRIPPER_TIMEOUT))
    }
}

/// The cell step by step at a bounded rate: what an observer of the simulation is given.
#[derive(Debug)]
pub struct StepLog {
    /// Seconds of simulated time between recorded steps at least.
    every: f64,
    /// Simulated time since the log began, s.
    time: f64,
    /// When the next step is recorded, s.
    next: f64,
    /// The steps recorded, oldest first.
    pub steps: Vec<CellStep>,
}

impl StepLog {
    /// A log keeping at most `rate` steps per simulated second (every step for a rate that is
    /// not positive and finite).
    pub fn new(rate: f64) -> Self {
        let every = if rate.is_finite() && rate > 0.0 { 1.0 / rate } else { 0.0 };
        Self { every, time: 0.0, next: 0.0, steps: Vec::new() }
    }

    /// After a physics step: the clock moves on, and the cell is recorded when it is time.
    pub fn record(&mut self, world: &CellWorld, model: &RobotModel, q: &[f64; 6], gripper: Option<&SimGripper>) {
        self.time += world.time_step();
        // A step's own rounding must not skip it: a hair early counts as on time.
        if self.time + 1e-9 >= self.next {
            self.next = self.time + self.every;
            let step = self.snapshot(world, model, q, gripper);
            self.steps.push(step);
        }
    }

    /// The cell as it stands now, at the log's clock.
    fn snapshot(&self, world: &CellWorld, model: &RobotModel, q: &[f64; 6], gripper: Option<&SimGripper>) -> CellStep {
        let objects =
            world.objects().iter().filter_map(|o| Some((o.label, world.object_pose(o.label).ok()?))).collect();
        CellStep {
            t: self.time,
            q: *q,
            tcp: gripper.map_or_else(|| model.tcp(q), SimGripper::tcp),
            opening: gripper.map_or(0.0, SimGripper::opening),
            objects,
        }
    }
}

/// The rig's arm as an [`Arm`] port.
pub struct SimArmPort(Rc<RefCell<SimRig>>);
/// The rig's gripper as a [`Gripper`] port.
pub struct SimGripperPort(Rc<RefCell<SimRig>>);

impl Arm for SimArmPort {
    fn configuration(&mut self) -> Result<[f64; 6], ArmError> {
        Ok(self.0.borrow().arm.configuration())
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        let rig = &mut *self.0.borrow_mut();
        let phase = match (rig.closed, rig.moves_since_open) {
            (true, _) => Phase::Carry,
            (false, Some(0)) => Phase::Return,
            _ => Phase::Approach,
        };
        rig.moves_since_open = rig.moves_since_open.map(|n| n + 1);
        rig.set_phase(phase);
        let contacts = rig.arm.follow(
            &mut rig.world,
            &rig.model,
            trajectory,
            span,
            Some(&mut rig.gripper),
            rig.trace.as_mut(),
            rig.steps.as_mut(),
        );
        rig.contacts.extend(contacts);
        Ok(())
    }
}

impl Gripper for SimGripperPort {
    fn close(&mut self) -> Result<GripperState, GripperError> {
        let rig = &mut *self.0.borrow_mut();
        rig.set_phase(Phase::Close);
        rig.closed = true;
        rig.moves_since_open = None;
        rig.gripper.close(&mut rig.world);
        rig.wait_for_gripper()
    }

    fn open(&mut self) -> Result<GripperState, GripperError> {
        let rig = &mut *self.0.borrow_mut();
        rig.set_phase(Phase::Open);
        rig.closed = false;
        rig.moves_since_open = Some(0);
        rig.gripper.open(&mut rig.world);
        rig.wait_for_gripper()
    }

    fn state(&mut self) -> Result<GripperState, GripperError> {
        Ok(self.0.borrow().gripper.state())
    }
}
