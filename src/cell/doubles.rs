//! Test doubles of the ports that record what they were asked and answer as scripted.

use super::ports::{Arm, ArmError, Capture, Gripper, GripperError, GripperState, ObjectStatus, Scanner, ScannerError};
use crate::robot::timing::TimedTrajectory;

/// One call to a recording arm.
#[derive(Debug, Clone, PartialEq)]
pub enum ArmCall {
    /// `configuration()`.
    Configuration,
    /// The span executed and the configuration it ended in.
    Execute {
        /// Start and end in the trajectory (s).
        span: [f64; 2],
        /// The joints at the span's end (rad).
        end: [f64; 6],
    },
}

/// An arm that jumps to the end of every span it is sent and records the calls (a dry run's
/// arm, too).
#[derive(Debug, Clone)]
pub struct RecordingArm {
    /// The joints now (rad).
    pub q: [f64; 6],
    /// Every call, in order.
    pub calls: Vec<ArmCall>,
    /// The trajectory of the last `execute`.
    pub last_trajectory: Option<TimedTrajectory>,
    /// Fail the n-th `execute` (0-based) with this fault.
    pub fail_at: Option<(usize, String)>,
}

impl RecordingArm {
    /// An arm standing at `q` (rad) that has been asked nothing.
    pub fn at(q: [f64; 6]) -> Self {
        Self { q, calls: Vec::new(), last_trajectory: None, fail_at: None }
    }
}

impl Arm for RecordingArm {
    fn configuration(&mut self) -> Result<[f64; 6], ArmError> {
        self.calls.push(ArmCall::Configuration);
        Ok(self.q)
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        let executed = self.calls.iter().filter(|c| matches!(c, ArmCall::Execute { .. })).count();
        if let Some((n, fault)) = &self.fail_at
            && *n == executed
        {
            return Err(ArmError::Fault(fault.clone()));
        }
        self.q = trajectory.state_at(span[1]).0;
        self.calls.push(ArmCall::Execute { span, end: self.q });
        self.last_trajectory = Some(trajectory.clone());
        Ok(())
    }
}

/// One call to a recording gripper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripperCall {
    /// `close()`.
    Close,
    /// `open()`.
    Open,
    /// `state()`.
    State,
}

/// A gripper that answers `close` with a scripted state and records the calls.
#[derive(Debug, Clone)]
pub struct RecordingGripper {
    /// What `close` reports.
    pub on_close: GripperState,
    /// What `state` reports now.
    pub state: GripperState,
    /// Every call, in order.
    pub calls: Vec<GripperCall>,
}

impl RecordingGripper {
    /// A gripper standing open (85 mm, nothing held) whose `close` reports `on_close`.
    pub fn closing_on(on_close: GripperState) -> Self {
        Self { on_close, state: GripperState { opening: 0.085, object: ObjectStatus::AtPosition }, calls: Vec::new() }
    }
}

impl Gripper for RecordingGripper {
    fn close(&mut self) -> Result<GripperState, GripperError> {
        self.calls.push(GripperCall::Close);
        self.state = self.on_close;
        Ok(self.state)
    }

    fn open(&mut self) -> Result<GripperState, GripperError> {
        self.calls.push(GripperCall::Open);
        self.state = GripperState { opening: 0.085, object: ObjectStatus::AtPosition };
        Ok(self.state)
    }

    fn state(&mut self) -> Result<GripperState, GripperError> {
        self.calls.push(GripperCall::State);
        Ok(self.state)
    }
}

/// A scanner that answers every capture with a scripted one (or a fault) and counts captures.
#[derive(Debug, Clone)]
pub struct RecordingScanner {
    /// What every capture returns.
    pub answer: Result<Capture, ScannerError>,
    /// Captures taken so far.
    pub captures: usize,
}

impl RecordingScanner {
    /// A scanner that has taken no capture and answers every one with `answer`.
    pub fn answering(answer: Result<Capture, ScannerError>) -> Self {
        Self { answer, captures: 0 }
    }
}

impl Scanner for RecordingScanner {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        self.captures += 1;
        self.answer.clone()
    }
}
