//! The typed robot state decoded from an output data package, and the controller's mode enums.

use std::collections::BTreeMap;

use super::error::RtdeError;
use super::recipe::OutputRecipe;
use super::types::{Register, Value, output_type};

macro_rules! code_enum {
    ($(#[$m:meta])* $name:ident($raw:ty) { $($(#[$vm:meta])* $variant:ident = $code:expr),* $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $($(#[$vm])* $variant,)*
            /// A code this table does not know, kept as reported.
            Other($raw),
        }

        impl $name {
            /// The variant for a code as the controller reports it.
            pub fn from_code(code: $raw) -> Self {
                match code {
                    $($code => $name::$variant,)*
                    other => $name::Other(other),
                }
            }

            /// The controller's code for this variant.
            pub fn code(self) -> $raw {
                match self {
                    $($name::$variant => $code,)*
                    $name::Other(c) => c,
                }
            }
        }
    };
}

code_enum!(
    /// `robot_mode` (INT32).
    RobotMode(i32) {
        /// No controller is running.
        NoController = -1,
        /// The controller has no connection to the arm.
        Disconnected = 0,
        /// The safety configuration waits for confirmation.
        ConfirmSafety = 1,
        /// The arm is booting.
        Booting = 2,
        /// The arm is powered off.
        PowerOff = 3,
        /// The arm is powered on, brakes engaged.
        PowerOn = 4,
        /// Powered, brakes released, not running.
        Idle = 5,
        /// Brakes released for backdriving.
        Backdrive = 6,
        /// Running normally: programs may move the arm.
        Running = 7,
    }
);

code_enum!(
    /// `safety_mode` (INT32).
    SafetyMode(i32) {
        /// Normal safety limits.
        Normal = 1,
        /// Reduced safety limits are in force.
        Reduced = 2,
        /// A protective stop: the arm stopped on a safety limit or a collision.
        ProtectiveStop = 3,
        /// Recovery mode: the arm is outside its limits and may only be moved back.
        Recovery = 4,
        /// A safeguard stop from a safety input.
        SafeguardStop = 5,
        /// An emergency stop from a system safety input.
        SystemEmergencyStop = 6,
        /// An emergency stop from the robot's own emergency stop button.
        RobotEmergencyStop = 7,
        /// A safety violation.
        Violation = 8,
        /// A safety fault.
        Fault = 9,
    }
);

code_enum!(
    /// `runtime_state` (UINT32): the state of the controller's program.
    RuntimeState(u32) {
        /// The program is stopping.
        Stopping = 0,
        /// No program runs.
        Stopped = 1,
        /// A program runs.
        Playing = 2,
        /// The program is pausing.
        Pausing = 3,
        /// The program is paused.
        Paused = 4,
        /// The program is resuming.
        Resuming = 5,
    }
);

/// `safety_status_bits`: bit 2 protective stop.
pub const SAFETY_BIT_PROTECTIVE_STOP: u32 = 1 << 2;
/// `safety_status_bits`: bit 7 emergency stop.
pub const SAFETY_BIT_EMERGENCY_STOP: u32 = 1 << 7;

/// What one output data package said; fields absent from the recipe are `None` / empty.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotState {
    /// Controller time since start-up (s).
    pub timestamp: Option<f64>,
    /// Measured joint positions, base to wrist 3 (rad).
    pub actual_q: Option<[f64; 6]>,
    /// Measured joint velocities (rad/s).
    pub actual_qd: Option<[f64; 6]>,
    /// Commanded joint positions (rad).
    pub target_q: Option<[f64; 6]>,
    /// Commanded joint velocities (rad/s).
    pub target_qd: Option<[f64; 6]>,
    /// x, y, z (m) and rotation vector (rad), base frame.
    pub actual_tcp_pose: Option<[f64; 6]>,
    /// Measured TCP velocity: linear (m/s) and angular (rad/s), base frame.
    pub actual_tcp_speed: Option<[f64; 6]>,
    /// Generalised force at the TCP: force (N) and torque (N m), base frame.
    pub actual_tcp_force: Option<[f64; 6]>,
    /// The arm's mode.
    pub robot_mode: Option<RobotMode>,
    /// The safety system's mode.
    pub safety_mode: Option<SafetyMode>,
    /// The state of the controller's program.
    pub runtime_state: Option<RuntimeState>,
    /// `robot_status_bits`: power on, program running, teach button, power button.
    pub robot_status_bits: Option<u32>,
    /// `safety_status_bits` (see [`SAFETY_BIT_PROTECTIVE_STOP`], [`SAFETY_BIT_EMERGENCY_STOP`]).
    pub safety_status_bits: Option<u32>,
    /// The speed scaling the trajectory limiter applies, 0 to 1.
    pub speed_scaling: Option<f64>,
    /// `input_int_register_N` values by N.
    pub input_int_registers: BTreeMap<usize, i32>,
    /// `input_double_register_N` values by N.
    pub input_double_registers: BTreeMap<usize, f64>,
    /// `output_int_register_N` values by N.
    pub output_int_registers: BTreeMap<usize, i32>,
    /// `output_double_register_N` values by N.
    pub output_double_registers: BTreeMap<usize, f64>,
    /// Recipe fields without a typed slot above, in recipe order.
    pub other: Vec<(String, Value)>,
}

impl RobotState {
    /// Decodes a data package by its recipe.
    pub fn decode(recipe: &OutputRecipe, recipe_id: Option<u8>, payload: &[u8]) -> Result<RobotState, RtdeError> {
        RobotState::from_values(&recipe.names, &recipe.decode(recipe_id, payload)?)
    }

    /// Builds the state from named values; a known variable with the wrong type is an error.
    pub fn from_values(names: &[String], values: &[Value]) -> Result<RobotState, RtdeError> {
        if names.len() != values.len() {
            return Err(RtdeError::TypeCount { expected: names.len(), got: values.len() });
        }
        let mut s = RobotState::default();
        for (name, v) in names.iter().zip(values) {
            if let Some(ty) = output_type(name)
                && ty != v.rtde_type()
            {
                return Err(RtdeError::TypeMismatch {
                    name: name.clone(),
                    expected: ty.name(),
                    got: v.rtde_type().name(),
                });
            }
            match (name.as_str(), *v) {
                ("timestamp", Value::Double(x)) => s.timestamp = Some(x),
                ("actual_q", Value::Vector6d(x)) => s.actual_q = Some(x),
                ("actual_qd", Value::Vector6d(x)) => s.actual_qd = Some(x),
                ("target_q", Value::Vector6d(x)) => s.target_q = Some(x),
                ("target_qd", Value::Vector6d(x)) => s.target_qd = Some(x),
                ("actual_TCP_pose", Value::Vector6d(x)) => s.actual_tcp_pose = Some(x),
                ("actual_TCP_speed", Value::Vector6d(x)) => s.actual_tcp_speed = Some(x),
                ("actual_TCP_force", Value::Vector6d(x)) => s.actual_tcp_force = Some(x),
                ("robot_mode", Value::Int32(x)) => s.robot_mode = Some(RobotMode::from_code(x)),
                ("safety_mode", Value::Int32(x)) => s.safety_mode = Some(SafetyMode::from_code(x)),
                ("runtime_state", Value::Uint32(x)) => s.runtime_state = Some(RuntimeState::from_code(x)),
                ("robot_status_bits", Value::Uint32(x)) => s.robot_status_bits = Some(x),
                ("safety_status_bits", Value::Uint32(x)) => s.safety_status_bits = Some(x),
                ("speed_scaling", Value::Double(x)) => s.speed_scaling = Some(x),
                (name, v) => match (Register::parse(name), v) {
                    (Some(Register::InputInt(i)), Value::Int32(x)) => {
                        s.input_int_registers.insert(i, x);
                    }
                    (Some(Register::InputDouble(i)), Value::Double(x)) => {
                        s.input_double_registers.insert(i, x);
                    }
                    (Some(Register::OutputInt(i)), Value::Int32(x)) => {
                        s.output_int_registers.insert(i, x);
                    }
                    (Some(Register::OutputDouble(i)), Value::Double(x)) => {
                        s.output_double_registers.insert(i, x);
                    }
                    _ => s.other.push((name.to_owned(), v)),
                },
            }
        }
        Ok(s)
    }

    /// Protective stop, by safety mode or by status bit (whichever the recipe carries).
    pub fn is_protective_stopped(&self) -> bool {
        self.safety_mode == Some(SafetyMode::ProtectiveStop)
            || self.safety_status_bits.is_some_and(|b| b & SAFETY_BIT_PROTECTIVE_STOP != 0)
    }

    /// Emergency stop, by safety mode or by status bit.
    pub fn is_emergency_stopped(&self) -> bool {
        matches!(self.safety_mode, Some(SafetyMode::SystemEmergencyStop | SafetyMode::RobotEmergencyStop))
            || self.safety_status_bits.is_some_and(|b| b & SAFETY_BIT_EMERGENCY_STOP != 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hw::rtde::types::RtdeType;

    #[test]
    fn decodes_a_recipe_into_typed_fields() {
        let recipe = OutputRecipe {
            id: Some(3),
            names: ["actual_q", "robot_mode", "safety_mode", "output_int_register_24", "safety_status_bits"]
                .map(String::from)
                .to_vec(),
            types: vec![RtdeType::Vector6d, RtdeType::Int32, RtdeType::Int32, RtdeType::Int32, RtdeType::Uint32],
            frequency: 125.0,
        };
        let q = [0.1, -1.2, 1.3, -1.4, 1.5, 0.6];
        let payload = recipe
            .encode(&[Value::Vector6d(q), Value::Int32(7), Value::Int32(3), Value::Int32(-5), Value::Uint32(0b100)])
            .unwrap();
        let s = RobotState::decode(&recipe, Some(3), &payload).unwrap();
        assert_eq!(s.actual_q, Some(q));
        assert_eq!(s.robot_mode, Some(RobotMode::Running));
        assert_eq!(s.safety_mode, Some(SafetyMode::ProtectiveStop));
        assert_eq!(s.output_int_registers.get(&24), Some(&-5));
        assert!(s.is_protective_stopped() && !s.is_emergency_stopped());
        assert_eq!(s.actual_qd, None);
        assert!(RobotState::decode(&recipe, Some(4), &payload).is_err());
    }

    #[test]
    fn a_known_variable_with_the_wrong_type_is_an_error() {
        let e = RobotState::from_values(&["robot_mode".into()], &[Value::Double(7.0)]).unwrap_err();
        assert!(e.to_string().contains("robot_mode"), "{e}");
        assert_eq!(RobotMode::from_code(42), RobotMode::Other(42));
        assert_eq!(SafetyMode::Fault.code(), 9);
    }
}
