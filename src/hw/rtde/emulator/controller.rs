//! The controller model: joints, modes, registers, advanced once per cycle, and the values it streams.

use std::collections::HashMap;

use super::EmulatorConfig;
use super::program::Program;
use crate::hw::rtde::state::{RobotMode, RuntimeState, SafetyMode};
use crate::hw::rtde::types::{REGISTER_COUNT, Register, RtdeType, Value};
use crate::robot::ik::UR5;

/// `safety_status_bits` bit 0: normal mode.
pub(super) const SAFETY_BIT_NORMAL: u32 = 1 << 0;
/// `robot_status_bits`: bit 0 power on.
const ROBOT_STATUS_POWER_ON: u32 = 1 << 0;
/// `robot_status_bits`: bit 1 program running.
const ROBOT_STATUS_PROGRAM_RUNNING: u32 = 1 << 1;
/// `joint_mode` code of a running joint.
const JOINT_MODE_RUNNING: i32 = 253;

/// The controller's state, advanced once per controller cycle.
#[derive(Debug, Clone)]
pub(super) struct Controller {
    pub(super) time: f64,
    pub(super) q: [f64; 6],
    pub(super) qd: [f64; 6],
    /// Joint target; `None` until a client writes a target register (the program then moves toward it).
    pub(super) target: Option<[f64; 6]>,
    pub(super) robot_mode: RobotMode,
    pub(super) safety_mode: SafetyMode,
    pub(super) runtime_state: RuntimeState,
    pub(super) safety_status_bits: u32,
    pub(super) speed_scaling: f64,
    pub(super) speed_slider_mask: u32,
    pub(super) speed_slider_fraction: f64,
    pub(super) input_int: [i32; REGISTER_COUNT],
    pub(super) input_double: [f64; REGISTER_COUNT],
    pub(super) output_int: [i32; REGISTER_COUNT],
    pub(super) output_double: [f64; REGISTER_COUNT],
    /// Input variable -> the connection whose input recipe owns it.
    pub(super) owners: HashMap<String, u64>,
    /// The uploaded control program, once one runs; until then the register stand-in moves the joints.
    pub(super) program: Option<Program>,
    /// When (wall clock) the program last reported a watchdog fault.
    pub(super) watchdog_fault_at: Option<std::time::Instant>,
}

impl Controller {
    pub(super) fn new(config: &EmulatorConfig) -> Self {
        Controller {
            time: 0.0,
            q: config.initial_q,
            qd: [0.0; 6],
            target: None,
            robot_mode: config.initial_robot_mode,
            safety_mode: SafetyMode::Normal,
            // An unpowered controller has no program running.
            runtime_state: if config.initial_robot_mode == RobotMode::Running {
                RuntimeState::Playing
            } else {
                RuntimeState::Stopped
            },
            safety_status_bits: SAFETY_BIT_NORMAL,
            speed_scaling: 1.0,
            speed_slider_mask: 0,
            speed_slider_fraction: 1.0,
            input_int: [0; REGISTER_COUNT],
            input_double: [0.0; REGISTER_COUNT],
            output_int: [0; REGISTER_COUNT],
            output_double: [0.0; REGISTER_COUNT],
            owners: HashMap::new(),
            program: None,
            watchdog_fault_at: None,
        }
    }

    /// One controller cycle: joints move toward the target, each limited to the scaled joint speed.
    pub(super) fn step(&mut self, dt: f64, max_speed: f64) {
        self.time += dt;
        let moving = self.safety_mode == SafetyMode::Normal
            && self.runtime_state == RuntimeState::Playing
            && self.robot_mode == RobotMode::Running;
        if matches!(self.runtime_state, RuntimeState::Stopped | RuntimeState::Stopping) {
            // A stopped program is gone; the next one must be uploaded again.
            self.program = None;
        }
        if let Some(mut program) = self.program.take() {
            if moving {
                self.run_program(&mut program, dt, max_speed * self.speed_scaling);
            } else {
                // The program is paused (protective stop, pause): it does not run, the joints are held.
                self.qd = [0.0; 6];
            }
            self.program = Some(program);
            return;
        }
        let (Some(target), true) = (self.target, moving) else {
            self.qd = [0.0; 6];
            return;
        };
        let max_step = max_speed * self.speed_scaling * dt;
        for ((q, qd), goal) in self.q.iter_mut().zip(&mut self.qd).zip(target) {
            let step = (goal - *q).clamp(-max_step, max_step);
            *q += step;
            *qd = step / dt;
        }
    }

    pub(super) fn value(&self, name: &str, ty: RtdeType) -> Value {
        if let Some(reg) = Register::parse(name) {
            return match reg {
                Register::InputInt(i) => Value::Int32(self.input_int[i]),
                Register::InputDouble(i) => Value::Double(self.input_double[i]),
                Register::OutputInt(i) => Value::Int32(self.output_int[i]),
                Register::OutputDouble(i) => Value::Double(self.output_double[i]),
            };
        }
        match name {
            "timestamp" => Value::Double(self.time),
            "actual_q" => Value::Vector6d(self.q),
            "actual_qd" | "target_qd" => Value::Vector6d(self.qd),
            "target_q" => Value::Vector6d(self.target.unwrap_or(self.q)),
            "actual_TCP_pose" => Value::Vector6d(ur5_tcp_pose(&self.q)),
            "target_TCP_pose" => Value::Vector6d(ur5_tcp_pose(&self.target.unwrap_or(self.q))),
            "robot_mode" => Value::Int32(self.robot_mode.code()),
            "joint_mode" => Value::Vector6Int32([JOINT_MODE_RUNNING; 6]),
            "safety_mode" | "safety_status" => Value::Int32(self.safety_mode.code()),
            "runtime_state" => Value::Uint32(self.runtime_state.code()),
            "robot_status_bits" => Value::Uint32(self.robot_status_bits()),
            "safety_status_bits" => Value::Uint32(self.safety_status_bits),
            "speed_scaling" | "target_speed_fraction" => Value::Double(self.speed_scaling),
            // TCP speed and force, currents, voltages, temperatures, I/O, payload: zero in this emulator.
            _ => Value::zero(ty),
        }
    }

    fn robot_status_bits(&self) -> u32 {
        let powered =
            matches!(self.robot_mode, RobotMode::PowerOn | RobotMode::Idle | RobotMode::Backdrive | RobotMode::Running);
        let running = self.runtime_state == RuntimeState::Playing;
        (if powered { ROBOT_STATUS_POWER_ON } else { 0 }) | (if running { ROBOT_STATUS_PROGRAM_RUNNING } else { 0 })
    }

    pub(super) fn apply_input(&mut self, name: &str, value: Value, target_base: usize) {
        match (name, Register::parse(name), value) {
            ("speed_slider_mask", _, Value::Uint32(m)) => self.speed_slider_mask = m,
            ("speed_slider_fraction", _, Value::Double(f)) => self.speed_slider_fraction = f,
            (_, Some(Register::InputInt(i)), Value::Int32(v)) => self.input_int[i] = v,
            (_, Some(Register::InputDouble(i)), Value::Double(v)) => {
                self.input_double[i] = v;
                // Once the control program runs, it alone decides what the target registers mean.
                if self.program.is_none() && (target_base..target_base + 6).contains(&i) {
                    // The first target write starts from where the arm is, so unwritten joints stay put.
                    let target = self.target.get_or_insert(self.q);
                    target[i - target_base] = v;
                }
            }
            _ => {}
        }
    }
}

/// UR5 forward kinematics (`robot::ik`'s standard DH, [`UR5`]): TCP pose as x, y, z and a rotation vector.
pub fn ur5_tcp_pose(q: &[f64; 6]) -> [f64; 6] {
    let t = UR5.forward(q);
    let p = t.translation.vector;
    let r = t.rotation.scaled_axis();
    [p.x, p.y, p.z, r.x, r.y, r.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ur5_zero_pose_matches_the_dh_parameters() {
        let p = ur5_tcp_pose(&[0.0; 6]);
        // x = a2 + a3, y = -(d4 + d6), z = d1 - d5 for the stretched-out arm.
        assert!((p[0] - (-0.81725)).abs() < 1e-9, "{p:?}");
        assert!((p[1] - (-0.19145)).abs() < 1e-9, "{p:?}");
        assert!((p[2] - (0.089159 - 0.09465)).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn joints_move_toward_the_target_at_the_speed_limit() {
        let config = EmulatorConfig::cb3();
        let mut c = Controller::new(&config);
        let q0 = c.q;
        c.apply_input("input_double_register_24", Value::Double(q0[0] + 1.0), 24);
        c.step(0.008, 1.0);
        assert!((c.q[0] - (q0[0] + 0.008)).abs() < 1e-12, "limited by 1 rad/s");
        assert_eq!(c.q[1..], q0[1..], "unwritten joints stay put");
        for _ in 0..200 {
            c.step(0.008, 1.0);
        }
        assert!((c.q[0] - (q0[0] + 1.0)).abs() < 1e-12, "reaches the target and stops there");
        c.apply_input("input_double_register_24", Value::Double(0.0), 24);
        c.safety_mode = SafetyMode::ProtectiveStop;
        let before = c.q;
        c.step(0.008, 1.0);
        assert_eq!(c.q, before, "no motion in a protective stop");
    }
}
