//! The URScript interpreter: binpick's uploaded control program (`hw::urscript`) run cycle by cycle.

use super::controller::Controller;
use crate::hw::rtde::state::{RobotMode, RuntimeState, SafetyMode};
use crate::hw::urscript::{
    Command, ProgramParams, REG_ACK, REG_COMMAND, REG_SEQUENCE, REG_STATUS, REG_TARGET, REG_WATCHDOG, ScriptError,
    Status,
};

/// Why the emulated controller did not start an uploaded script.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum LoadError {
    /// The script is not the control program, or its parameters are unusable.
    #[error(transparent)]
    Script(#[from] ScriptError),
    /// The arm is not running (powered, brakes released).
    #[error("robot mode is {0:?}, a program needs Running")]
    RobotMode(RobotMode),
    /// The safety system is not in normal mode.
    #[error("safety mode is {0:?}, a program needs Normal")]
    SafetyMode(SafetyMode),
}

/// What the emulated control program is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Idle,
    Servoj,
    /// A synchronised joint move: `progress` (rad) along the leading joint's `length`, at `speed` (rad/s).
    Movej {
        start: [f64; 6],
        goal: [f64; 6],
        length: f64,
        progress: f64,
        speed: f64,
    },
    /// stopj blocks until the arm is at rest, then the status is written.
    Stopping {
        then: Option<Status>,
    },
}

/// The control program's variables, as in `binpick_control.script`.
#[derive(Debug, Clone)]
pub(super) struct Program {
    params: ProgramParams,
    mode: Mode,
    seq_done: i32,
    last_wd: i32,
    /// Seconds since the watchdog register last changed.
    quiet: f64,
}

impl Controller {
    /// Starts an uploaded script if it is the control program (a new script replaces a running one).
    pub(super) fn load_script(&mut self, script: &str) -> Result<(), LoadError> {
        let params = ProgramParams::parse(script)?;
        if self.robot_mode != RobotMode::Running {
            return Err(LoadError::RobotMode(self.robot_mode));
        }
        if self.safety_mode != SafetyMode::Normal {
            return Err(LoadError::SafetyMode(self.safety_mode));
        }
        let seq_done = self.input_int[REG_SEQUENCE];
        self.output_int[REG_ACK] = seq_done;
        self.output_int[REG_STATUS] = Status::Ready as i32;
        self.runtime_state = RuntimeState::Playing;
        self.target = None;
        self.qd = [0.0; 6];
        let last_wd = self.input_int[REG_WATCHDOG];
        self.program = Some(Program { params, mode: Mode::Idle, seq_done, last_wd, quiet: 0.0 });
        Ok(())
    }

    fn register_target(&self) -> [f64; 6] {
        std::array::from_fn(|j| self.input_double[REG_TARGET + j])
    }

    /// One cycle of the control program's main loop, in the script's order: new command, watchdog, motion.
    pub(super) fn run_program(&mut self, p: &mut Program, dt: f64, max_speed: f64) {
        if let Mode::Stopping { then } = p.mode
            && self.qd.iter().all(|v| *v == 0.0)
        {
            p.mode = Mode::Idle;
            if let Some(status) = then {
                self.output_int[REG_STATUS] = status as i32;
                if status == Status::WatchdogFault {
                    self.watchdog_fault_at = Some(std::time::Instant::now());
                }
            }
        }
        let seq = self.input_int[REG_SEQUENCE];
        if seq != p.seq_done && !matches!(p.mode, Mode::Stopping { .. }) {
            if matches!(p.mode, Mode::Movej { .. }) && self.qd.iter().any(|v| *v != 0.0) {
                // `kill mover; stopj`: the new command is read once the arm is at rest.
                p.mode = Mode::Stopping { then: None };
            } else {
                p.seq_done = seq;
                p.last_wd = self.input_int[REG_WATCHDOG];
                p.quiet = 0.0;
                self.output_int[REG_ACK] = seq;
                let (mode, status) = match Command::from_code(self.input_int[REG_COMMAND]) {
                    Some(Command::Idle) => (Mode::Idle, Some(Status::Ready)),
                    Some(Command::Servoj) => (Mode::Servoj, Some(Status::Busy)),
                    // The real movej raises a runtime error on a non-finite target; here it is a rejected command.
                    Some(Command::Movej) if self.register_target().iter().any(|q| !q.is_finite()) => {
                        (Mode::Stopping { then: Some(Status::BadCommand) }, None)
                    }
                    Some(Command::Movej) => {
                        let (start, goal) = (self.q, self.register_target());
                        let length = start.iter().zip(&goal).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
                        (Mode::Movej { start, goal, length, progress: 0.0, speed: 0.0 }, Some(Status::Busy))
                    }
                    Some(Command::Stopj) => (Mode::Stopping { then: Some(Status::Done) }, None),
                    None => (Mode::Stopping { then: Some(Status::BadCommand) }, None),
                };
                p.mode = mode;
                if let Some(status) = status {
                    self.output_int[REG_STATUS] = status as i32;
                }
            }
        }
        if matches!(p.mode, Mode::Servoj | Mode::Movej { .. }) {
            let wd = self.input_int[REG_WATCHDOG];
            if wd != p.last_wd {
                p.last_wd = wd;
                p.quiet = 0.0;
            } else {
                p.quiet += dt;
            }
            if p.quiet > p.params.watchdog_s {
                tracing::warn!(quiet_s = p.quiet, "emulated control program: watchdog expired, stopping the arm");
                p.mode = Mode::Stopping { then: Some(Status::WatchdogFault) };
            }
        }
        match &mut p.mode {
            Mode::Idle => self.qd = [0.0; 6],
            Mode::Servoj => {
                let goal = self.register_target();
                self.target = Some(goal);
                let max_step = max_speed * dt;
                for ((q, qd), goal) in self.q.iter_mut().zip(&mut self.qd).zip(goal) {
                    // A NaN target holds the joint (clamp passes NaN through; the real servoj would refuse).
                    let step = if goal.is_finite() { (goal - *q).clamp(-max_step, max_step) } else { 0.0 };
                    *q += step;
                    *qd = step / dt;
                }
            }
            Mode::Movej { start, goal, length, progress, speed } => {
                self.target = Some(*goal);
                let (v, a) = (p.params.movej_speed.min(max_speed), p.params.movej_acceleration);
                let remaining = *length - *progress;
                // Trapezoid on the leading joint: accelerate, cruise, brake so as to stop at the goal.
                *speed = v.min(*speed + a * dt).min((2.0 * a * remaining).sqrt());
                let next = (*progress + *speed * dt).min(*length);
                let arrived = next >= *length - 1e-12;
                let s = if arrived { 1.0 } else { next / *length };
                for j in 0..6 {
                    let q = start[j] + (goal[j] - start[j]) * s;
                    self.qd[j] = if arrived { 0.0 } else { (q - self.q[j]) / dt };
                    self.q[j] = q;
                }
                *progress = next;
                if arrived {
                    p.mode = Mode::Idle;
                    self.output_int[REG_STATUS] = Status::Done as i32;
                }
            }
            Mode::Stopping { .. } => {
                let dv = p.params.stopj_deceleration * dt;
                for (q, qd) in self.q.iter_mut().zip(&mut self.qd) {
                    *qd = if qd.abs() <= dv { 0.0 } else { *qd - dv * qd.signum() };
                    *q += *qd * dt;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::hw::rtde::emulator::EmulatorConfig;
    use crate::hw::rtde::types::Value;

    fn with_program(params: ProgramParams) -> Controller {
        let mut c = Controller::new(&EmulatorConfig::cb3());
        // A command left over from an earlier session: the new program must not run it.
        c.input_int[REG_COMMAND] = Command::Movej as i32;
        c.input_int[REG_SEQUENCE] = 7;
        c.input_double[REG_TARGET..REG_TARGET + 6].copy_from_slice(&c.q);
        c.input_double[REG_TARGET] = 1.0;
        c.load_script(&params.render().unwrap()).unwrap();
        c
    }

    #[test]
    fn the_program_ignores_stale_commands_and_runs_movej_then_stopj() {
        let dt = 0.008;
        let mut c = with_program(ProgramParams { movej_speed: 1.0, movej_acceleration: 2.0, ..Default::default() });
        let q0 = c.q;
        for _ in 0..50 {
            c.step(dt, PI);
        }
        assert_eq!(c.q, q0, "a stale command does not run");
        assert_eq!(c.output_int[REG_STATUS], Status::Ready as i32);
        assert_eq!(c.output_int[REG_ACK], 7);

        // movej of 1 rad at 1 rad/s, 2 rad/s^2: 0.5 s accelerating and braking + 0.5 s cruising = 1.5 s.
        c.input_int[REG_SEQUENCE] = 8;
        let mut steps = 0;
        let mut top_speed: f64 = 0.0;
        while c.output_int[REG_STATUS] != Status::Done as i32 && steps < 1000 {
            c.input_int[REG_WATCHDOG] = steps;
            c.step(dt, PI);
            top_speed = top_speed.max(c.qd[0].abs());
            steps += 1;
        }
        assert!((steps as f64 * dt - 1.5).abs() < 0.05, "movej took {} s", steps as f64 * dt);
        assert!((top_speed - 1.0).abs() < 1e-9, "cruises at MOVEJ_V: {top_speed}");
        assert!((c.q[0] - 1.0).abs() < 1e-12 && c.q[1..] == q0[1..], "{:?}", c.q);

        // A servoj stream at full speed, then stopj: the arm decelerates at STOPJ_A, not at once.
        c.input_int[REG_COMMAND] = Command::Servoj as i32;
        c.input_int[REG_SEQUENCE] = 9;
        c.input_double[REG_TARGET] = -2.0;
        for wd in 0..20 {
            c.input_int[REG_WATCHDOG] = wd;
            c.step(dt, PI);
        }
        assert!((c.qd[0] + PI).abs() < 1e-9, "servoj follows at the speed limit: {}", c.qd[0]);
        c.input_int[REG_COMMAND] = Command::Stopj as i32;
        c.input_int[REG_SEQUENCE] = 10;
        let mut steps = 0;
        while c.output_int[REG_STATUS] != Status::Done as i32 && steps < 1000 {
            c.step(dt, PI);
            steps += 1;
        }
        // pi rad/s at 4 rad/s^2: about 0.79 s to rest.
        assert!((steps as f64 * dt - PI / 4.0).abs() < 0.05, "stopj took {} s", steps as f64 * dt);
        assert_eq!(c.qd, [0.0; 6]);
    }

    #[test]
    fn an_unknown_command_is_reported_and_the_program_ignores_the_old_target_registers() {
        let mut c = with_program(ProgramParams::default());
        let q0 = c.q;
        c.apply_input("input_double_register_25", Value::Double(0.0), 24);
        c.input_int[REG_COMMAND] = 42;
        c.input_int[REG_SEQUENCE] = 8;
        for _ in 0..10 {
            c.step(0.008, PI);
        }
        assert_eq!(c.q, q0, "the stand-in target is gone once the program runs");
        assert_eq!(c.output_int[REG_STATUS], Status::BadCommand as i32);
        assert!(Controller::new(&EmulatorConfig::cb3()).load_script("def f():\nend\n").is_err());
    }
}
