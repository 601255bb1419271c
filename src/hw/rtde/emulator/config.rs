//! How the emulated controller behaves: version, protocol, cycle rate, speed limit, start-up state.

use std::f64::consts::FRAC_PI_2;

use crate::hw::rtde::packet::ControllerVersion;
use crate::hw::rtde::state::RobotMode;

/// How the emulated controller behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct EmulatorConfig {
    /// The URControl version reported to clients.
    pub controller_version: ControllerVersion,
    /// Highest protocol version accepted (set 1 to exercise a client's fallback).
    pub max_protocol: u16,
    /// Controller cycle rate (Hz): 125 on CB3, 500 on e-Series; requested output rates are capped at it.
    pub controller_frequency: f64,
    /// Joint speed limit of the emulated motion (rad/s), scaled by `speed_scaling`.
    pub max_joint_speed: f64,
    /// Joint positions at start-up (rad).
    pub initial_q: [f64; 6],
    /// Mode at start-up: `Running` (powered, brakes released) or, to exercise the dashboard, `PowerOff`.
    pub initial_robot_mode: RobotMode,
    /// `input_double_register_{base}..{base + 5}` hold the joint target the emulated program moves toward.
    pub joint_target_register: usize,
}

impl EmulatorConfig {
    /// A CB3 controller: 125 Hz, URControl 3.15.
    pub fn cb3() -> Self {
        EmulatorConfig {
            controller_version: ControllerVersion { major: 3, minor: 15, bugfix: 8, build: 106339 },
            max_protocol: 2,
            controller_frequency: 125.0,
            max_joint_speed: std::f64::consts::PI,
            // The usual home: upper arm up, forearm horizontal, wrist down.
            initial_q: [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
            initial_robot_mode: RobotMode::Running,
            joint_target_register: 24,
        }
    }

    /// An e-Series controller: 500 Hz, URControl 5.11.
    pub fn e_series() -> Self {
        EmulatorConfig {
            controller_version: ControllerVersion { major: 5, minor: 11, bugfix: 0, build: 108249 },
            controller_frequency: 500.0,
            ..EmulatorConfig::cb3()
        }
    }
}

impl Default for EmulatorConfig {
    fn default() -> Self {
        EmulatorConfig::cb3()
    }
}
