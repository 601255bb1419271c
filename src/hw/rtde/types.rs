//! RTDE data types (names, wire sizes, big-endian values) and the table of controller variables binpick uses, with
//! the types a UR controller reports for them.

use super::error::RtdeError;

/// An RTDE wire type, as named in setup replies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RtdeType {
    /// `BOOL`: one byte, non-zero is true.
    Bool,
    /// `UINT8`.
    Uint8,
    /// `UINT32`.
    Uint32,
    /// `UINT64`.
    Uint64,
    /// `INT32`.
    Int32,
    /// `DOUBLE`: an IEEE 754 f64.
    Double,
    /// `VECTOR3D`: three f64.
    Vector3d,
    /// `VECTOR6D`: six f64 (joint vectors, poses).
    Vector6d,
    /// `VECTOR6INT32`: six i32.
    Vector6Int32,
    /// `VECTOR6UINT32`: six u32.
    Vector6Uint32,
}

impl RtdeType {
    /// Every type, for lookups by name.
    pub const ALL: [RtdeType; 10] = [
        RtdeType::Bool,
        RtdeType::Uint8,
        RtdeType::Uint32,
        RtdeType::Uint64,
        RtdeType::Int32,
        RtdeType::Double,
        RtdeType::Vector3d,
        RtdeType::Vector6d,
        RtdeType::Vector6Int32,
        RtdeType::Vector6Uint32,
    ];

    /// The name used on the wire ("VECTOR6D").
    pub fn name(self) -> &'static str {
        match self {
            RtdeType::Bool => "BOOL",
            RtdeType::Uint8 => "UINT8",
            RtdeType::Uint32 => "UINT32",
            RtdeType::Uint64 => "UINT64",
            RtdeType::Int32 => "INT32",
            RtdeType::Double => "DOUBLE",
            RtdeType::Vector3d => "VECTOR3D",
            RtdeType::Vector6d => "VECTOR6D",
            RtdeType::Vector6Int32 => "VECTOR6INT32",
            RtdeType::Vector6Uint32 => "VECTOR6UINT32",
        }
    }

    /// The type of a wire name; `None` for a name RTDE does not define.
    pub fn from_name(name: &str) -> Option<RtdeType> {
        RtdeType::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Bytes on the wire.
    pub fn size(self) -> usize {
        match self {
            RtdeType::Bool | RtdeType::Uint8 => 1,
            RtdeType::Uint32 | RtdeType::Int32 => 4,
            RtdeType::Uint64 | RtdeType::Double => 8,
            RtdeType::Vector3d => 24,
            RtdeType::Vector6d => 48,
            RtdeType::Vector6Int32 | RtdeType::Vector6Uint32 => 24,
        }
    }
}

/// One RTDE value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A `BOOL`.
    Bool(bool),
    /// A `UINT8`.
    Uint8(u8),
    /// A `UINT32`.
    Uint32(u32),
    /// A `UINT64`.
    Uint64(u64),
    /// An `INT32`.
    Int32(i32),
    /// A `DOUBLE`.
    Double(f64),
    /// A `VECTOR3D`.
    Vector3d([f64; 3]),
    /// A `VECTOR6D`.
    Vector6d([f64; 6]),
    /// A `VECTOR6INT32`.
    Vector6Int32([i32; 6]),
    /// A `VECTOR6UINT32`.
    Vector6Uint32([u32; 6]),
}

impl Value {
    /// The wire type of this value.
    pub fn rtde_type(&self) -> RtdeType {
        match self {
            Value::Bool(_) => RtdeType::Bool,
            Value::Uint8(_) => RtdeType::Uint8,
            Value::Uint32(_) => RtdeType::Uint32,
            Value::Uint64(_) => RtdeType::Uint64,
            Value::Int32(_) => RtdeType::Int32,
            Value::Double(_) => RtdeType::Double,
            Value::Vector3d(_) => RtdeType::Vector3d,
            Value::Vector6d(_) => RtdeType::Vector6d,
            Value::Vector6Int32(_) => RtdeType::Vector6Int32,
            Value::Vector6Uint32(_) => RtdeType::Vector6Uint32,
        }
    }

    /// The zero value of a type.
    pub fn zero(ty: RtdeType) -> Value {
        match ty {
            RtdeType::Bool => Value::Bool(false),
            RtdeType::Uint8 => Value::Uint8(0),
            RtdeType::Uint32 => Value::Uint32(0),
            RtdeType::Uint64 => Value::Uint64(0),
            RtdeType::Int32 => Value::Int32(0),
            RtdeType::Double => Value::Double(0.0),
            RtdeType::Vector3d => Value::Vector3d([0.0; 3]),
            RtdeType::Vector6d => Value::Vector6d([0.0; 6]),
            RtdeType::Vector6Int32 => Value::Vector6Int32([0; 6]),
            RtdeType::Vector6Uint32 => Value::Vector6Uint32([0; 6]),
        }
    }

    /// Appends the big-endian wire form.
    pub fn encode(&self, out: &mut Vec<u8>) {
        match self {
            Value::Bool(b) => out.push(u8::from(*b)),
            Value::Uint8(v) => out.push(*v),
            Value::Uint32(v) => out.extend_from_slice(&v.to_be_bytes()),
            Value::Uint64(v) => out.extend_from_slice(&v.to_be_bytes()),
            Value::Int32(v) => out.extend_from_slice(&v.to_be_bytes()),
            Value::Double(v) => out.extend_from_slice(&v.to_be_bytes()),
            Value::Vector3d(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            Value::Vector6d(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            Value::Vector6Int32(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
            Value::Vector6Uint32(v) => v.iter().for_each(|x| out.extend_from_slice(&x.to_be_bytes())),
        }
    }

    /// Decodes a value of `ty` from exactly `ty.size()` bytes. The caller checks the length; a short slice is an
    /// error rather than a panic all the same.
    pub fn decode(ty: RtdeType, bytes: &[u8]) -> Result<Value, RtdeError> {
        if bytes.len() != ty.size() {
            return Err(RtdeError::Truncated { kind: 'U', need: ty.size(), got: bytes.len() });
        }
        let f64_at = |i: usize| f64::from_be_bytes(arr8(&bytes[8 * i..8 * i + 8]));
        let u32_at = |i: usize| u32::from_be_bytes(arr4(&bytes[4 * i..4 * i + 4]));
        Ok(match ty {
            // Any non-zero byte is true, as in UR's own clients.
            RtdeType::Bool => Value::Bool(bytes[0] != 0),
            RtdeType::Uint8 => Value::Uint8(bytes[0]),
            RtdeType::Uint32 => Value::Uint32(u32_at(0)),
            RtdeType::Uint64 => Value::Uint64(u64::from_be_bytes(arr8(bytes))),
            RtdeType::Int32 => Value::Int32(u32_at(0) as i32),
            RtdeType::Double => Value::Double(f64_at(0)),
            RtdeType::Vector3d => Value::Vector3d(std::array::from_fn(f64_at)),
            RtdeType::Vector6d => Value::Vector6d(std::array::from_fn(f64_at)),
            RtdeType::Vector6Int32 => Value::Vector6Int32(std::array::from_fn(|i| u32_at(i) as i32)),
            RtdeType::Vector6Uint32 => Value::Vector6Uint32(std::array::from_fn(u32_at)),
        })
    }
}

fn arr8(b: &[u8]) -> [u8; 8] {
    std::array::from_fn(|i| b[i])
}

fn arr4(b: &[u8]) -> [u8; 4] {
    std::array::from_fn(|i| b[i])
}

/// Number of general-purpose int / double registers per direction (0-23 are shared with fieldbuses, 24-47 are for
/// external clients).
pub const REGISTER_COUNT: usize = 48;

/// Which register family a variable name addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Register {
    /// `input_int_register_N`: an i32 a client writes.
    InputInt(usize),
    /// `input_double_register_N`: an f64 a client writes.
    InputDouble(usize),
    /// `output_int_register_N`: an i32 the controller's program writes.
    OutputInt(usize),
    /// `output_double_register_N`: an f64 the controller's program writes.
    OutputDouble(usize),
}

impl Register {
    /// Parses `input_int_register_24` and friends; `None` for other names or an index >= 48.
    pub fn parse(name: &str) -> Option<Register> {
        type Family = (&'static str, fn(usize) -> Register);
        let families: [Family; 4] = [
            ("input_int_register_", Register::InputInt),
            ("input_double_register_", Register::InputDouble),
            ("output_int_register_", Register::OutputInt),
            ("output_double_register_", Register::OutputDouble),
        ];
        families.into_iter().find_map(|(prefix, make)| {
            let digits = name.strip_prefix(prefix)?;
            // Reject "+1", "01" and the like: the controller knows only the plain decimal names.
            if digits.is_empty() || (digits.len() > 1 && digits.starts_with('0')) {
                return None;
            }
            if !digits.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            let n: usize = digits.parse().ok()?;
            (n < REGISTER_COUNT).then(|| make(n))
        })
    }

    /// The register's wire type: `INT32` or `DOUBLE`.
    pub fn rtde_type(self) -> RtdeType {
        match self {
            Register::InputInt(_) | Register::OutputInt(_) => RtdeType::Int32,
            Register::InputDouble(_) | Register::OutputDouble(_) => RtdeType::Double,
        }
    }
}

/// Controller output variables (readable with setup outputs) other than registers, with their reported types: the
/// set of UR's RTDE guide that clients ask for (SDU's ur_rtde requests all of these by default; a controller answers
/// NOT_FOUND for none of them from CB3 3.15 / e-Series 5.11 on).
pub const OUTPUT_VARIABLES: &[(&str, RtdeType)] = &[
    ("timestamp", RtdeType::Double),
    ("target_q", RtdeType::Vector6d),
    ("target_qd", RtdeType::Vector6d),
    ("target_qdd", RtdeType::Vector6d),
    ("target_current", RtdeType::Vector6d),
    ("target_moment", RtdeType::Vector6d),
    ("actual_q", RtdeType::Vector6d),
    ("actual_qd", RtdeType::Vector6d),
    ("actual_current", RtdeType::Vector6d),
    ("joint_control_output", RtdeType::Vector6d),
    ("actual_TCP_pose", RtdeType::Vector6d),
    ("actual_TCP_speed", RtdeType::Vector6d),
    ("actual_TCP_force", RtdeType::Vector6d),
    ("target_TCP_pose", RtdeType::Vector6d),
    ("target_TCP_speed", RtdeType::Vector6d),
    ("joint_temperatures", RtdeType::Vector6d),
    ("actual_execution_time", RtdeType::Double),
    ("robot_mode", RtdeType::Int32),
    ("joint_mode", RtdeType::Vector6Int32),
    ("safety_mode", RtdeType::Int32),
    ("safety_status", RtdeType::Int32),
    ("actual_tool_accelerometer", RtdeType::Vector3d),
    ("runtime_state", RtdeType::Uint32),
    ("robot_status_bits", RtdeType::Uint32),
    ("safety_status_bits", RtdeType::Uint32),
    ("speed_scaling", RtdeType::Double),
    ("target_speed_fraction", RtdeType::Double),
    ("actual_momentum", RtdeType::Double),
    ("actual_main_voltage", RtdeType::Double),
    ("actual_robot_voltage", RtdeType::Double),
    ("actual_robot_current", RtdeType::Double),
    ("actual_joint_voltage", RtdeType::Vector6d),
    ("actual_digital_input_bits", RtdeType::Uint64),
    ("actual_digital_output_bits", RtdeType::Uint64),
    ("standard_analog_input0", RtdeType::Double),
    ("standard_analog_input1", RtdeType::Double),
    ("standard_analog_output0", RtdeType::Double),
    ("standard_analog_output1", RtdeType::Double),
    ("payload", RtdeType::Double),
    ("payload_cog", RtdeType::Vector3d),
    ("payload_inertia", RtdeType::Vector6d),
    ("ft_raw_wrench", RtdeType::Vector6d),
];

/// The type a controller reports for an output variable (setup outputs), `None` where it answers NOT_FOUND.
/// Input registers are readable as outputs too.
pub fn output_type(name: &str) -> Option<RtdeType> {
    if let Some(reg) = Register::parse(name) {
        return Some(reg.rtde_type());
    }
    OUTPUT_VARIABLES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The type of a writable input variable (setup inputs), `None` where the controller answers NOT_FOUND: only the
/// input registers and the speed slider are writable here.
pub fn input_type(name: &str) -> Option<RtdeType> {
    match name {
        "speed_slider_mask" => Some(RtdeType::Uint32),
        "speed_slider_fraction" => Some(RtdeType::Double),
        _ => match Register::parse(name)? {
            reg @ (Register::InputInt(_) | Register::InputDouble(_)) => Some(reg.rtde_type()),
            _ => None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_sizes_match_the_spec() {
        for ty in RtdeType::ALL {
            assert_eq!(RtdeType::from_name(ty.name()), Some(ty));
            let mut out = Vec::new();
            Value::zero(ty).encode(&mut out);
            assert_eq!(out.len(), ty.size(), "{}", ty.name());
        }
        assert_eq!(RtdeType::from_name("VECTOR6d"), None);
        assert_eq!(RtdeType::Vector6d.size(), 48);
        assert_eq!(RtdeType::Vector6Int32.size(), 24);
    }

    #[test]
    fn values_are_big_endian() {
        let mut out = Vec::new();
        Value::Int32(-2).encode(&mut out);
        assert_eq!(out, [0xff, 0xff, 0xff, 0xfe]);
        out.clear();
        Value::Double(1.0).encode(&mut out);
        assert_eq!(out, [0x3f, 0xf0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(Value::decode(RtdeType::Int32, &[0xff, 0xff, 0xff, 0xfe]).unwrap(), Value::Int32(-2));
        assert!(Value::decode(RtdeType::Double, &[0; 7]).is_err());
    }

    #[test]
    fn variable_table_types() {
        assert_eq!(output_type("actual_q"), Some(RtdeType::Vector6d));
        assert_eq!(output_type("actual_TCP_pose"), Some(RtdeType::Vector6d));
        assert_eq!(output_type("robot_mode"), Some(RtdeType::Int32));
        assert_eq!(output_type("runtime_state"), Some(RtdeType::Uint32));
        assert_eq!(output_type("output_int_register_24"), Some(RtdeType::Int32));
        assert_eq!(output_type("input_double_register_47"), Some(RtdeType::Double));
        assert_eq!(output_type("output_int_register_48"), None);
        assert_eq!(output_type("output_int_register_07"), None);
        assert_eq!(output_type("actual_tcp_pose"), None, "names are case-sensitive");
        assert_eq!(input_type("input_double_register_24"), Some(RtdeType::Double));
        assert_eq!(input_type("output_int_register_24"), None, "outputs are not writable");
        assert_eq!(input_type("actual_q"), None);
    }
}
