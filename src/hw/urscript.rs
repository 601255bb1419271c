//! The URScript control program binpick uploads to the UR controller (secondary interface, TCP 30002, plain script
//! text) and its RTDE register protocol; also the check the emulator runs on an uploaded script.
//!
//! # Register protocol (registers 24..47 are the ones reserved for external clients)
//! | register | direction | meaning |
//! |---|---|---|
//! | `input_int_register_24` | client -> program | command: 0 idle, 1 servoj stream, 2 movej, 3 stopj |
//! | `input_int_register_25` | client -> program | sequence number: a command runs when this changes |
//! | `input_int_register_26` | client -> program | watchdog: changed by the client every cycle of a servoj / movej |
//! | `input_double_register_24..29` | client -> program | joint target, rad (servoj: read every cycle) |
//! | `output_int_register_24` | program -> client | status: 1 ready, 2 busy, 3 done, 4 watchdog fault, 5 bad command |
//! | `output_int_register_25` | program -> client | the sequence number the status refers to |
//!
//! The program starts by acknowledging the sequence number it finds, so a command left in the registers by an
//! earlier session never runs. While a servoj stream or a movej runs, the watchdog register must change at least
//! every `watchdog_s` seconds; otherwise the program runs `stopj` (a stream that stops must not leave the arm
//! coasting) and reports status 4 until the next command.
//!
//! # servoj
//! `servoj(q, 0, 0, t, lookahead_time, gain)` once per controller cycle with `t = get_steptime()` (8 ms on a CB3,
//! 2 ms on an e-Series), so each call blocks one cycle and the stream runs at the controller rate; a and v are unused
//! by servoj. `lookahead_time` 0.1 s (range 0.03..0.2; larger smooths more but lags more) and `gain` 300 (range
//! 100..2000; higher tracks more tightly, too high oscillates) are the values SDU's ur_rtde uses by default: the
//! streamed trajectory is already jerk-limited by Ruckig, so the controller only needs to follow it.

use std::fmt::Write as _;

/// The program text with `$NAME` placeholders for [`ProgramParams`].
pub const PROGRAM_TEMPLATE: &str = include_str!("binpick_control.script");
/// The marker line an uploaded script must carry (checked by the emulator).
pub const PROGRAM_MARKER: &str = "# binpick_control v1";

/// Command register (`input_int_register_N`).
pub const REG_COMMAND: usize = 24;
/// Sequence register (`input_int_register_N`).
pub const REG_SEQUENCE: usize = 25;
/// Watchdog register (`input_int_register_N`).
pub const REG_WATCHDOG: usize = 26;
/// First of six joint target registers (`input_double_register_N..N+5`).
pub const REG_TARGET: usize = 24;
/// Status register (`output_int_register_N`).
pub const REG_STATUS: usize = 24;
/// Acknowledged sequence register (`output_int_register_N`).
pub const REG_ACK: usize = 25;

/// What the command register asks of the program.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// 0: hold still, report ready.
    Idle = 0,
    /// 1: follow the streamed joint target with `servoj`, one target per controller cycle.
    Servoj = 1,
    /// 2: move to the joint target with `movej`, then report done.
    Movej = 2,
    /// 3: stop with `stopj`, then report done.
    Stopj = 3,
}

impl Command {
    /// The command a register code means; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Command> {
        [Command::Idle, Command::Servoj, Command::Movej, Command::Stopj].into_iter().find(|c| *c as i32 == code)
    }
}

/// What the status register reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// 0: the register's power-on value: no program has started.
    NotRunning = 0,
    /// 1: running and idle, waiting for a command.
    Ready = 1,
    /// 2: a `servoj` stream or a `movej` is under way.
    Busy = 2,
    /// 3: the last `movej` or `stopj` finished.
    Done = 3,
    /// 4: the client's watchdog register stopped changing; the arm was stopped.
    WatchdogFault = 4,
    /// 5: an unknown command code; the arm was stopped.
    BadCommand = 5,
}

impl Status {
    /// The status a register code means; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Status> {
        [Status::NotRunning, Status::Ready, Status::Busy, Status::Done, Status::WatchdogFault, Status::BadCommand]
            .into_iter()
            .find(|s| *s as i32 == code)
    }
}

/// The program's tuning, written into the script text as constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgramParams {
    /// servoj lookahead_time (s), in [0.03, 0.2].
    pub servo_lookahead: f64,
    /// servoj gain, in [100, 2000].
    pub servo_gain: f64,
    /// movej leading-joint speed (rad/s).
    pub movej_speed: f64,
    /// movej leading-joint acceleration (rad/s^2).
    pub movej_acceleration: f64,
    /// stopj deceleration (rad/s^2).
    pub stopj_deceleration: f64,
    /// Seconds without a watchdog change before the program stops the arm.
    pub watchdog_s: f64,
}

impl Default for ProgramParams {
    fn default() -> Self {
        ProgramParams {
            servo_lookahead: 0.1,
            servo_gain: 300.0,
            movej_speed: 0.5,
            movej_acceleration: 1.0,
            stopj_deceleration: 4.0,
            // 0.1 s: 12 cycles on a CB3; a client that misses that many cycles has lost the stream.
            watchdog_s: 0.1,
        }
    }
}

/// Why a script is not the control program, or its parameters are unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScriptError {
    /// The script lacks the marker line of binpick's control program.
    #[error("script lacks the control program marker {PROGRAM_MARKER:?}")]
    NoMarker,
    /// The script never reads or writes a register the protocol needs (the register's call).
    #[error("script never uses {0}, which the register protocol needs")]
    MissingRegister(String),
    /// A tuning constant is absent from the script or not a number.
    #[error("script constant {name} is missing or not a number")]
    MissingConstant {
        /// The constant's name in the script.
        name: &'static str,
    },
    /// A program parameter is outside its valid range.
    #[error("program parameter {name} = {value} is outside {range}")]
    BadParam {
        /// The constant's name in the script.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, as text.
        range: &'static str,
    },
}

/// The constants, in script order: name, accessor, valid range (inclusive) and its text.
type ParamField = (&'static str, fn(&mut ProgramParams) -> &mut f64, f64, f64, &'static str);
const FIELDS: [ParamField; 6] = [
    ("SERVO_LOOKAHEAD", |p| &mut p.servo_lookahead, 0.03, 0.2, "[0.03, 0.2] s"),
    ("SERVO_GAIN", |p| &mut p.servo_gain, 100.0, 2000.0, "[100, 2000]"),
    ("MOVEJ_V", |p| &mut p.movej_speed, 1e-3, std::f64::consts::PI, "(0, pi] rad/s"),
    ("MOVEJ_A", |p| &mut p.movej_acceleration, 1e-3, 40.0, "(0, 40] rad/s^2"),
    ("STOPJ_A", |p| &mut p.stopj_deceleration, 0.1, 40.0, "[0.1, 40] rad/s^2"),
    ("WATCHDOG_S", |p| &mut p.watchdog_s, 1e-3, 5.0, "(0, 5] s"),
];

impl ProgramParams {
    /// Checks every parameter against its valid range.
    pub fn validate(&self) -> Result<(), ScriptError> {
        let mut p = *self;
        for (name, field, lo, hi, range) in FIELDS {
            let value = *field(&mut p);
            if !(lo..=hi).contains(&value) {
                return Err(ScriptError::BadParam { name, value, range });
            }
        }
        Ok(())
    }

    /// The script to upload: the program template with these parameters.
    pub fn render(&self) -> Result<String, ScriptError> {
        self.validate()?;
        let mut p = *self;
        let mut text = PROGRAM_TEMPLATE.to_owned();
        for (name, field, ..) in FIELDS {
            let mut value = String::new();
            // `{:?}` keeps a decimal point, so URScript reads a float, and round-trips exactly.
            let _ = write!(value, "{:?}", *field(&mut p));
            text = text.replace(&format!("${name}"), &value);
        }
        Ok(text)
    }

    /// Checks that `script` is the control program (marker, every protocol register) and reads its parameters back.
    pub fn parse(script: &str) -> Result<ProgramParams, ScriptError> {
        if !script.lines().any(|l| l.trim() == PROGRAM_MARKER || l.trim().starts_with(&format!("{PROGRAM_MARKER}:"))) {
            return Err(ScriptError::NoMarker);
        }
        let mut needed: Vec<String> = [REG_COMMAND, REG_SEQUENCE, REG_WATCHDOG]
            .iter()
            .map(|r| format!("read_input_integer_register({r})"))
            .collect();
        needed.extend((REG_TARGET..REG_TARGET + 6).map(|r| format!("read_input_float_register({r})")));
        needed.extend([REG_STATUS, REG_ACK].iter().map(|r| format!("write_output_integer_register({r},")));
        if let Some(missing) = needed.into_iter().find(|n| !script.contains(n.as_str())) {
            return Err(ScriptError::MissingRegister(missing.trim_end_matches(',').to_owned()));
        }
        let mut params = ProgramParams::default();
        for (name, field, ..) in FIELDS {
            let value = script
                .lines()
                .filter_map(|l| l.trim().strip_prefix(name)?.trim_start().strip_prefix('='))
                .find_map(|v| v.trim().parse::<f64>().ok())
                .ok_or(ScriptError::MissingConstant { name })?;
            *field(&mut params) = value;
        }
        params.validate()?;
        Ok(params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rendered_program_parses_back_to_its_parameters() {
        let params = ProgramParams { watchdog_s: 0.4, servo_gain: 500.0, ..ProgramParams::default() };
        let text = params.render().unwrap();
        assert!(!text.contains('$'), "every placeholder is filled");
        assert_eq!(ProgramParams::parse(&text).unwrap(), params);
    }

    #[test]
    fn foreign_or_broken_scripts_are_rejected() {
        let text = ProgramParams::default().render().unwrap();
        assert_eq!(ProgramParams::parse("def f():\n  movej([0,0,0,0,0,0])\nend\n"), Err(ScriptError::NoMarker));
        let no_watchdog = text.replace("read_input_integer_register(26)", "0");
        assert_eq!(
            ProgramParams::parse(&no_watchdog),
            Err(ScriptError::MissingRegister("read_input_integer_register(26)".into()))
        );
        let bad = ProgramParams { servo_gain: 5000.0, ..ProgramParams::default() };
        assert!(matches!(bad.render(), Err(ScriptError::BadParam { name: "SERVO_GAIN", .. })));
        assert!(matches!(
            ProgramParams::parse(&text.replace("WATCHDOG_S = 0.1", "WATCHDOG_S = x")),
            Err(ScriptError::MissingConstant { name: "WATCHDOG_S" })
        ));
    }

    #[test]
    fn codes_round_trip() {
        assert_eq!(Command::from_code(1), Some(Command::Servoj));
        assert_eq!(Command::from_code(9), None);
        assert_eq!(Status::from_code(4), Some(Status::WatchdogFault));
    }
}
