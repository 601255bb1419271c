//! Dashboard commands as text lines, the reply each expects on success, and the mode names in replies.

use crate::hw::rtde::{RobotMode, SafetyMode};

/// A dashboard command.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Command {
    /// Powers the arm on (brakes stay engaged).
    PowerOn,
    /// Powers the arm off.
    PowerOff,
    /// Releases the brakes of a powered arm.
    BrakeRelease,
    /// Load a program (`.urp`) from the controller's program folder.
    Load(String),
    /// Starts the loaded program.
    Play,
    /// Stops the running program.
    Stop,
    /// Pauses the running program.
    Pause,
    /// Leaves a protective stop. Only on an explicit operator command: the cause must be inspected first.
    UnlockProtectiveStop,
    /// Closes the safety pop-up on the teach pendant.
    CloseSafetyPopup,
    /// Asks for the arm's mode (`Robotmode: RUNNING`).
    RobotMode,
    /// Asks for the safety mode (`Safetystatus: NORMAL`).
    SafetyStatus,
    /// Ends the session; the server closes the connection.
    Quit,
}

impl Command {
    /// The line sent, without the newline.
    pub fn line(&self) -> String {
        match self {
            Command::PowerOn => "power on".into(),
            Command::PowerOff => "power off".into(),
            Command::BrakeRelease => "brake release".into(),
            Command::Load(file) => format!("load {file}"),
            Command::Play => "play".into(),
            Command::Stop => "stop".into(),
            Command::Pause => "pause".into(),
            Command::UnlockProtectiveStop => "unlock protective stop".into(),
            Command::CloseSafetyPopup => "close safety popup".into(),
            Command::RobotMode => "robotmode".into(),
            Command::SafetyStatus => "safetystatus".into(),
            Command::Quit => "quit".into(),
        }
    }

    /// Parses a received line (the server's side); `None` for anything the server does not understand.
    pub fn parse(line: &str) -> Option<Command> {
        let line = line.trim_end_matches(['\r', '\n']);
        Some(match line {
            "power on" => Command::PowerOn,
            "power off" => Command::PowerOff,
            "brake release" => Command::BrakeRelease,
            "play" => Command::Play,
            "stop" => Command::Stop,
            "pause" => Command::Pause,
            "unlock protective stop" => Command::UnlockProtectiveStop,
            "close safety popup" => Command::CloseSafetyPopup,
            "robotmode" => Command::RobotMode,
            "safetystatus" => Command::SafetyStatus,
            "quit" => Command::Quit,
            _ => Command::Load(line.strip_prefix("load ").filter(|f| !f.is_empty())?.to_owned()),
        })
    }

    /// The start of the reply that means the command was carried out.
    pub fn success_prefix(&self) -> &'static str {
        match self {
            Command::PowerOn => "Powering on",
            Command::PowerOff => "Powering off",
            Command::BrakeRelease => "Brake releasing",
            Command::Load(_) => "Loading program:",
            Command::Play => "Starting program",
            Command::Stop => "Stopped",
            Command::Pause => "Pausing program",
            Command::UnlockProtectiveStop => "Protective stop releasing",
            Command::CloseSafetyPopup => "closing safety popup",
            Command::RobotMode => "Robotmode: ",
            Command::SafetyStatus => "Safetystatus: ",
            Command::Quit => "Disconnected",
        }
    }
}

const ROBOT_MODES: [(RobotMode, &str); 9] = [
    (RobotMode::NoController, "NO_CONTROLLER"),
    (RobotMode::Disconnected, "DISCONNECTED"),
    (RobotMode::ConfirmSafety, "CONFIRM_SAFETY"),
    (RobotMode::Booting, "BOOTING"),
    (RobotMode::PowerOff, "POWER_OFF"),
    (RobotMode::PowerOn, "POWER_ON"),
    (RobotMode::Idle, "IDLE"),
    (RobotMode::Backdrive, "BACKDRIVE"),
    (RobotMode::Running, "RUNNING"),
];

const SAFETY_MODES: [(SafetyMode, &str); 9] = [
    (SafetyMode::Normal, "NORMAL"),
    (SafetyMode::Reduced, "REDUCED"),
    (SafetyMode::ProtectiveStop, "PROTECTIVE_STOP"),
    (SafetyMode::Recovery, "RECOVERY"),
    (SafetyMode::SafeguardStop, "SAFEGUARD_STOP"),
    (SafetyMode::SystemEmergencyStop, "SYSTEM_EMERGENCY_STOP"),
    (SafetyMode::RobotEmergencyStop, "ROBOT_EMERGENCY_STOP"),
    (SafetyMode::Violation, "VIOLATION"),
    (SafetyMode::Fault, "FAULT"),
];

/// The dashboard's name for a robot mode (`RUNNING`); `UNKNOWN` for a code the table lacks.
pub(crate) fn robot_mode_name(mode: RobotMode) -> &'static str {
    ROBOT_MODES.iter().find(|(m, _)| *m == mode).map_or("UNKNOWN", |(_, n)| n)
}

/// The robot mode a dashboard reply names; `None` for a name the table lacks.
pub fn robot_mode_from_name(name: &str) -> Option<RobotMode> {
    ROBOT_MODES.iter().find(|(_, n)| *n == name).map(|(m, _)| *m)
}

/// The dashboard's name for a safety mode (`NORMAL`); `UNDEFINED_SAFETY_MODE` for a code the table lacks.
pub(crate) fn safety_mode_name(mode: SafetyMode) -> &'static str {
    SAFETY_MODES.iter().find(|(m, _)| *m == mode).map_or("UNDEFINED_SAFETY_MODE", |(_, n)| n)
}

/// The safety mode a dashboard reply names; `None` for a name the table lacks.
pub fn safety_mode_from_name(name: &str) -> Option<SafetyMode> {
    SAFETY_MODES.iter().find(|(_, n)| *n == name).map(|(m, _)| *m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_parse_back() {
        let all = [
            Command::PowerOn,
            Command::PowerOff,
            Command::BrakeRelease,
            Command::Load("pick.urp".into()),
            Command::Play,
            Command::Stop,
            Command::Pause,
            Command::UnlockProtectiveStop,
            Command::CloseSafetyPopup,
            Command::RobotMode,
            Command::SafetyStatus,
            Command::Quit,
        ];
        for c in all {
            assert_eq!(Command::parse(&format!("{}\n", c.line())), Some(c.clone()), "{c:?}");
        }
        assert_eq!(Command::parse("load "), None);
        assert_eq!(Command::parse("power  on"), None);
        assert_eq!(Command::parse("robotmode").unwrap().line(), "robotmode", "docs/cell.md spelling");
    }

    #[test]
    fn mode_names_round_trip() {
        for (m, n) in ROBOT_MODES {
            assert_eq!(robot_mode_from_name(robot_mode_name(m)), Some(m), "{n}");
        }
        for (m, n) in SAFETY_MODES {
            assert_eq!(safety_mode_from_name(safety_mode_name(m)), Some(m), "{n}");
        }
        assert_eq!(robot_mode_from_name("running"), None);
    }
}
