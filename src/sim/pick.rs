//! Running a planned pick in the simulated cell: the arm follows the trajectory carrying the
//! gripper, which closes at the grasp (the arm waiting until it holds or stops) and opens at
//! the drop.

use super::arm::{ArmContact, SimArm};
use super::gripper::{GripperStatus, SimGripper};
use super::world::CellWorld;
use crate::robot::model::RobotModel;
use crate::robot::plan::{PickPlan, WaypointKind};

/// Longest wait for the gripper to close or open, seconds.
const GRIPPER_TIMEOUT: f64 = 2.0;

/// What happened during a simulated pick.
#[derive(Debug, Clone)]
pub struct PickRun {
    /// The gripper's status and opening once it had closed at the grasp.
    pub at_grasp: (GripperStatus, f64),
    /// Whether it still held something on reaching the drop.
    pub held_at_drop: bool,
    /// Every contact of an arm link with an object on the way.
    pub contacts: Vec<ArmContact>,
    /// Simulated time, seconds.
    pub sim_time: f64,
}

/// Runs `plan` with `arm` and `gripper` (attached to `world`, the arm at the plan's start).
pub fn run_pick(
    world: &mut CellWorld,
    model: &RobotModel,
    plan: &PickPlan,
    arm: &mut SimArm,
    gripper: &mut SimGripper,
) -> PickRun {
    let trajectory = &plan.trajectory;
    let end = trajectory.duration();
    let grasp = plan.time_of(WaypointKind::Grasp).unwrap_or(end);
    let drop = plan.time_of(WaypointKind::Drop).unwrap_or(end);
    let mut contacts = arm.follow(world, model, trajectory, [0.0, grasp], Some(gripper));
    gripper.close(world);
    let mut waited = wait_for_gripper(world, model, arm, gripper);
    let at_grasp = (gripper.status(), gripper.opening(world));
    contacts.extend(arm.follow(world, model, trajectory, [grasp, drop], Some(gripper)));
    let held_at_drop = gripper.status() == GripperStatus::Holding;
    gripper.open(world);
    waited += wait_for_gripper(world, model, arm, gripper);
    contacts.extend(arm.follow(world, model, trajectory, [drop, end], Some(gripper)));
    contacts.sort();
    contacts.dedup();
    PickRun { at_grasp, held_at_drop, contacts, sim_time: end + waited }
}

/// Steps with the arm still until the gripper stops moving (or the timeout); the time waited.
fn wait_for_gripper(world: &mut CellWorld, model: &RobotModel, arm: &mut SimArm, gripper: &mut SimGripper) -> f64 {
    let q = arm.configuration();
    let dt = world.time_step();
    let mut waited = 0.0;
    // A few steps first: the pads need a moment to start moving.
    while waited < GRIPPER_TIMEOUT {
        arm.move_to(world, model, &q);
        world.step();
        waited += dt;
        if gripper.update(world) != GripperStatus::Moving && waited > 10.0 * dt {
            break;
        }
    }
    waited
}
