//! Executing a planned pick over the ports: to the grasp, close, lift and carry, open, return.

use super::ports::{Arm, ArmError, Gripper, GripperError, GripperState, ObjectStatus};
use crate::robot::plan::{PickPlan, WaypointKind};

/// Why a pick stopped part-way.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExecuteError {
    /// The arm failed or refused a motion.
    #[error(transparent)]
    Arm(#[from] ArmError),
    /// The gripper failed.
    #[error(transparent)]
    Gripper(#[from] GripperError),
}

/// What the gripper said during a pick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickExecution {
    /// Once closed at the grasp.
    pub at_grasp: GripperState,
    /// On arriving over the drop zone, before opening.
    pub at_drop: GripperState,
}

impl PickExecution {
    /// The gripper held something from the grasp to the drop: it closed on an object and had
    /// not closed fully by the drop (fingers still settling on the object read as moving).
    pub fn carried(&self) -> bool {
        self.at_grasp.object == ObjectStatus::Holding && self.at_drop.object != ObjectStatus::AtPosition
    }
}

/// Runs `plan`: the arm to the grasp, the gripper closes, the arm lifts and carries to the
/// drop, the gripper opens, the arm returns. The arm must stand at the plan's start.
pub fn execute_pick(
    arm: &mut dyn Arm,
    gripper: &mut dyn Gripper,
    plan: &PickPlan,
) -> Result<PickExecution, ExecuteError> {
    let trajectory = &plan.trajectory;
    let end = trajectory.duration();
    let grasp = plan.time_of(WaypointKind::Grasp).unwrap_or(end);
    let drop = plan.time_of(WaypointKind::Drop).unwrap_or(end);
    let start = plan.waypoints[0];
    let actual = arm.configuration()?;
    if actual.iter().zip(&start).any(|(a, b)| (a - b).abs() > 1e-3) {
        return Err(ArmError::NotAtStart { actual, start }.into());
    }
    arm.execute(trajectory, [0.0, grasp])?;
    let at_grasp = gripper.close()?;
    arm.execute(trajectory, [grasp, drop])?;
    let at_drop = gripper.state()?;
    gripper.open()?;
    arm.execute(trajectory, [drop, end])?;
    Ok(PickExecution { at_grasp, at_drop })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::doubles::{ArmCall, GripperCall, RecordingArm, RecordingGripper};
    use crate::config::load_cell;
    use crate::geometry::PoseSpec;
    use crate::robot::plan::PickPlanner;

    fn bin_centre_plan() -> PickPlan {
        let cell = load_cell(None).unwrap();
        let home = cell.robot.home_deg.map(f64::to_radians);
        let grasp = PoseSpec { xyz: [0.5, 0.0, 0.06], rpy_deg: [180.0, 0.0, 0.0] }.isometry();
        PickPlanner::new(&cell).unwrap().plan(&grasp, &home).unwrap()
    }

    #[test]
    fn a_pick_runs_to_the_grasp_closes_carries_opens_and_returns() {
        let plan = bin_centre_plan();
        let mut arm = RecordingArm::at(plan.waypoints[0]);
        let held = GripperState { opening: 0.05, object: ObjectStatus::Holding };
        let mut gripper = RecordingGripper::closing_on(held);
        let run = execute_pick(&mut arm, &mut gripper, &plan).unwrap();
        assert!(run.carried());
        assert_eq!(gripper.calls, [GripperCall::Close, GripperCall::State, GripperCall::Open]);
        let spans: Vec<[f64; 2]> = arm
            .calls
            .iter()
            .filter_map(|c| if let ArmCall::Execute { span, .. } = c { Some(*span) } else { None })
            .collect();
        let grasp = plan.time_of(WaypointKind::Grasp).unwrap();
        let drop = plan.time_of(WaypointKind::Drop).unwrap();
        assert_eq!(spans, [[0.0, grasp], [grasp, drop], [drop, plan.trajectory.duration()]]);
        assert_eq!(arm.q, *plan.waypoints.last().unwrap(), "the arm ends where the plan ends");
    }

    #[test]
    fn an_empty_grasp_is_reported_and_an_arm_fault_stops_the_pick() {
        let plan = bin_centre_plan();
        let mut gripper = RecordingGripper::closing_on(GripperState { opening: 0.0, object: ObjectStatus::AtPosition });
        let run = execute_pick(&mut RecordingArm::at(plan.waypoints[0]), &mut gripper, &plan).unwrap();
        assert!(!run.carried());
        let mut arm = RecordingArm::at(plan.waypoints[0]);
        arm.fail_at = Some((1, "protective stop".into()));
        let mut gripper = RecordingGripper::closing_on(GripperState { opening: 0.05, object: ObjectStatus::Holding });
        let err = execute_pick(&mut arm, &mut gripper, &plan).unwrap_err();
        assert!(err.to_string().contains("protective stop"), "{err}");
        assert_eq!(gripper.calls, [GripperCall::Close], "nothing after the fault");
        let mut elsewhere = RecordingArm::at([0.0; 6]);
        assert!(matches!(
            execute_pick(&mut elsewhere, &mut RecordingGripper::closing_on(gripper.on_close), &plan),
            Err(ExecuteError::Arm(ArmError::NotAtStart { .. }))
        ));
    }
}
