//! The URCap socket's text protocol: variable names, `SET` lines, `GET` replies and the status codes they carry.

use super::client::RobotiqError;

/// A gripper variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Var {
    /// Activate (1) / reset (0).
    Act,
    /// Go to the requested position.
    Gto,
    /// Position request, 0 open .. 255 closed.
    Pos,
    /// Speed, 0..255.
    Spe,
    /// Force, 0..255.
    For,
    /// Gripper status: 0 reset, 1 activating, 3 active.
    Sta,
    /// Echo of the position request the gripper has taken.
    Pre,
    /// Object detection status.
    Obj,
    /// Fault code, 0 none.
    Flt,
}

impl Var {
    /// Every variable, for lookups by name.
    pub const ALL: [Var; 9] =
        [Var::Act, Var::Gto, Var::Pos, Var::Spe, Var::For, Var::Sta, Var::Pre, Var::Obj, Var::Flt];

    /// The name on the wire (`POS`).
    pub fn name(self) -> &'static str {
        match self {
            Var::Act => "ACT",
            Var::Gto => "GTO",
            Var::Pos => "POS",
            Var::Spe => "SPE",
            Var::For => "FOR",
            Var::Sta => "STA",
            Var::Pre => "PRE",
            Var::Obj => "OBJ",
            Var::Flt => "FLT",
        }
    }

    /// The variable a wire name names; `None` for any other name.
    pub fn parse(name: &str) -> Option<Var> {
        Var::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// `SET A 1 B 2 ...`, without the newline.
pub fn set_line(assignments: &[(Var, u8)]) -> String {
    let mut line = String::from("SET");
    for (var, value) in assignments {
        line.push_str(&format!(" {} {value}", var.name()));
    }
    line
}

/// Parses the reply to `GET <var>`: `Some(n)`, or `None` when the gripper answers `?` (not readable now);
/// [`RobotiqError::BadReply`] when it is not `<VAR> <n>` for this variable.
pub fn parse_get_reply(var: Var, reply: &str) -> Result<Option<u8>, RobotiqError> {
    let bad = || RobotiqError::BadReply { command: format!("GET {}", var.name()), reply: reply.to_owned() };
    let mut parts = reply.split_whitespace();
    match (parts.next(), parts.next(), parts.next()) {
        (Some(name), Some("?"), None) if name == var.name() => Ok(None),
        (Some(name), Some(n), None) if name == var.name() => n.parse().map(Some).map_err(|_| bad()),
        _ => Err(bad()),
    }
}

/// `OBJ`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjectStatus {
    /// Fingers moving toward the requested position.
    Moving,
    /// Stopped on an object while opening.
    StoppedOpening,
    /// Stopped on an object while closing: an object is held.
    StoppedClosing,
    /// At the requested position, no object.
    AtPosition,
}

impl ObjectStatus {
    /// The status an `OBJ` code means; `None` for a code above 3.
    pub fn from_code(code: u8) -> Option<ObjectStatus> {
        match code {
            0 => Some(ObjectStatus::Moving),
            1 => Some(ObjectStatus::StoppedOpening),
            2 => Some(ObjectStatus::StoppedClosing),
            3 => Some(ObjectStatus::AtPosition),
            _ => None,
        }
    }

    /// The `OBJ` code.
    pub fn code(self) -> u8 {
        match self {
            ObjectStatus::Moving => 0,
            ObjectStatus::StoppedOpening => 1,
            ObjectStatus::StoppedClosing => 2,
            ObjectStatus::AtPosition => 3,
        }
    }

    /// Whether the fingers stopped on an object (opening or closing).
    pub fn holds_object(self) -> bool {
        matches!(self, ObjectStatus::StoppedOpening | ObjectStatus::StoppedClosing)
    }
}

/// `STA`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripperStatus {
    /// 0: in reset (or automatic release).
    Reset,
    /// 1: activation in progress.
    Activating,
    /// 3: activated, ready to move.
    Active,
    /// A code this table does not know, kept as reported.
    Other(u8),
}

impl GripperStatus {
    /// The status a `STA` code means.
    pub fn from_code(code: u8) -> GripperStatus {
        match code {
            0 => GripperStatus::Reset,
            1 => GripperStatus::Activating,
            3 => GripperStatus::Active,
            other => GripperStatus::Other(other),
        }
    }

    /// The `STA` code.
    pub fn code(self) -> u8 {
        match self {
            GripperStatus::Reset => 0,
            GripperStatus::Activating => 1,
            GripperStatus::Active => 3,
            GripperStatus::Other(c) => c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_replies() {
        assert_eq!(
            set_line(&[(Var::Pos, 255), (Var::Spe, 128), (Var::For, 10), (Var::Gto, 1)]),
            "SET POS 255 SPE 128 FOR 10 GTO 1"
        );
        assert_eq!(parse_get_reply(Var::Pos, "POS 17").ok(), Some(Some(17)));
        assert_eq!(parse_get_reply(Var::Pos, "POS ?").ok(), Some(None));
        assert!(
            matches!(parse_get_reply(Var::Pos, "OBJ 3"), Err(RobotiqError::BadReply { command, reply })
                if command == "GET POS" && reply == "OBJ 3"),
            "a reply for another variable"
        );
        assert!(parse_get_reply(Var::Pos, "POS 256").is_err(), "out of the byte range");
        assert!(parse_get_reply(Var::Pos, "ack").is_err());
        for v in Var::ALL {
            assert_eq!(Var::parse(v.name()), Some(v));
        }
        assert_eq!(ObjectStatus::from_code(2), Some(ObjectStatus::StoppedClosing));
        assert_eq!(ObjectStatus::from_code(4), None);
    }
}
