//! `RobotiqGripper`: the `Gripper` port on a real Robotiq 2F-85 through its URCap socket (`hw::robotiq`). It
//! activates the gripper on connect (unless it is already active and fault-free, so reconnecting never runs the
//! calibration stroke on a held object), closes and opens with the configured speed and force, waits for the
//! fingers to stop, and reports the object status and the opening in metres.
//!
//! The port is synchronous: like `hw::ur_arm::UrArm`, the gripper owns a current-thread tokio runtime driven by a
//! dedicated thread and blocks on it. Between its own requests a [`FaultWatch`] can poll FLT on the same socket, so
//! that a fault while the arm moves (and nothing asks the gripper) stops the arm (`UrArm::set_interlock`).

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tokio::task::AbortHandle;

use serde::{Deserialize, Serialize};

use crate::cell::ports::{Gripper, GripperError, GripperState, ObjectStatus};
use crate::config::{ConfigFile, Invalid};
use crate::hw::robotiq::{self, GripperStatus, RobotiqClient, RobotiqError, RobotiqTiming, Var};
use crate::hw::runtime::RuntimeThread;

/// How often the fault watch polls FLT while the arm moves: a fault stops the arm within about this.
pub const FAULT_WATCH_PERIOD: Duration = Duration::from_millis(50);

/// How to drive the gripper and how to read its position.
///
/// The opening (metres between the finger pads) is linear in POS: `opening_at_open` at POS 0, zero at
/// `closed_position` and beyond. A 2F-85 opens 85 mm; its pads meet near POS 230 (calibrate per gripper: close on
/// nothing and read POS).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotiqGripperConfig {
    /// SPE, 0..255 (about 20..150 mm/s on a 2F-85).
    pub speed: u8,
    /// FOR, 0..255 (about 20..235 N).
    pub force: u8,
    /// Opening at POS 0 (m).
    pub opening_at_open: f64,
    /// POS at which the pads touch (opening 0), 1..=255.
    pub closed_position: u8,
    /// Longest wait for the fingers to stop after a move request (s).
    pub move_timeout_s: f64,
    /// Longest wait for activation (s); a real gripper takes a few seconds.
    pub activation_timeout_s: f64,
    /// Longest wait for one reply on the socket (s).
    pub reply_timeout_s: f64,
}

impl Default for RobotiqGripperConfig {
    fn default() -> Self {
        RobotiqGripperConfig {
            speed: 255,
            // About 100 N: firm on the usual bin objects without crushing light ones.
            force: 100,
            opening_at_open: 0.085,
            closed_position: 230,
            move_timeout_s: 5.0,
            activation_timeout_s: 10.0,
            reply_timeout_s: 2.0,
        }
    }
}

impl RobotiqGripperConfig {
    /// The opening (m) at finger position `pos`.
    pub fn opening(&self, pos: u8) -> f64 {
        let closed = f64::from(self.closed_position.max(1));
        self.opening_at_open * (1.0 - f64::from(pos) / closed).max(0.0)
    }

    fn timing(&self) -> RobotiqTiming {
        RobotiqTiming {
            reply_timeout: Duration::from_secs_f64(self.reply_timeout_s),
            activation_timeout: Duration::from_secs_f64(self.activation_timeout_s),
            move_timeout: Duration::from_secs_f64(self.move_timeout_s),
            ..RobotiqTiming::default()
        }
    }
}

impl ConfigFile for RobotiqGripperConfig {
    fn validate(&self) -> Result<(), Invalid> {
        if !(self.opening_at_open > 0.0 && self.opening_at_open <= 0.2) {
            return Err(Invalid::new("opening_at_open", self.opening_at_open, "must be in (0, 0.2] m"));
        }
        if self.closed_position == 0 {
            return Err(Invalid::new("closed_position", self.closed_position, "must be 1..=255"));
        }
        for (field, value) in [
            ("move_timeout_s", self.move_timeout_s),
            ("activation_timeout_s", self.activation_timeout_s),
            ("reply_timeout_s", self.reply_timeout_s),
        ] {
            if !(value > 0.0 && value <= 600.0) {
                return Err(Invalid::new(field, value, "must be in (0, 600] s"));
            }
        }
        Ok(())
    }
}

/// What a Robotiq fault code (FLT) means, after the 2F-85 manual.
pub fn fault_description(code: u8) -> &'static str {
    match code {
        0x05 => "action delayed: the activation must complete first",
        0x07 => "the activation bit must be set before moving",
        0x08 => "maximum operating temperature exceeded",
        0x09 => "no communication for at least 1 s",
        0x0A => "under minimum operating voltage",
        0x0B => "automatic release in progress",
        0x0C => "internal fault",
        0x0D => "activation fault: check for interference",
        0x0E => "overcurrent",
        0x0F => "automatic release completed",
        _ => "unknown fault",
    }
}

fn port_error(e: RobotiqError, move_timeout_s: f64) -> GripperError {
    match e {
        RobotiqError::Unfinished { what: "move" | "position request", .. } => GripperError::Timeout(move_timeout_s),
        RobotiqError::Fault { code } => {
            GripperError::Fault(format!("fault 0x{code:02X} (FLT {code}): {}", fault_description(code)))
        }
        other => GripperError::Fault(other.to_string()),
    }
}

fn object_status(s: robotiq::ObjectStatus) -> ObjectStatus {
    match s {
        robotiq::ObjectStatus::Moving => ObjectStatus::Moving,
        robotiq::ObjectStatus::StoppedOpening => ObjectStatus::StoppedOpening,
        robotiq::ObjectStatus::StoppedClosing => ObjectStatus::Holding,
        robotiq::ObjectStatus::AtPosition => ObjectStatus::AtPosition,
    }
}

/// The client, shared by the port's calls and the fault watch (one request at a time).
type SharedClient = Arc<tokio::sync::Mutex<RobotiqClient>>;

/// A Robotiq 2F-85 behind the `Gripper` port.
pub struct RobotiqGripper {
    config: RobotiqGripperConfig,
    client: Option<SharedClient>,
    runtime: RuntimeThread,
    watch: Option<AbortHandle>,
}

/// What the fault watch found: the first gripper error while polling, kept.
#[derive(Clone, Default)]
pub struct FaultWatch(Arc<Mutex<Option<String>>>);

impl FaultWatch {
    /// The fault (or the lost socket) seen, if any: "gripper fault: fault 0x0E (FLT 14): overcurrent".
    pub fn tripped(&self) -> Option<String> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

impl RobotiqGripper {
    /// Connects to the URCap socket at `addr` (TCP 63352 on the controller) and activates the gripper if it is
    /// not active and fault-free already.
    pub fn connect(addr: SocketAddr, config: &RobotiqGripperConfig) -> Result<RobotiqGripper, GripperError> {
        config
            .validate()
            .map_err(|i| GripperError::Fault(format!("config {} = {}: {}", i.field, i.value, i.reason)))?;
        // Drives the I/O and timers during calls.
        let runtime = RuntimeThread::start("robotiq-gripper")
            .map_err(|e| GripperError::Fault(format!("starting the gripper's runtime: {e}")))?;
        let mut gripper = RobotiqGripper { config: config.clone(), client: None, runtime, watch: None };
        let timing = config.timing();
        let client = gripper.runtime.block_on(async {
            let mut client = RobotiqClient::connect(addr, timing).await?;
            let active = client.status().await? == Some(GripperStatus::Active);
            if !(active && client.get(Var::Flt).await? == Some(0)) {
                client.activate().await?;
            }
            Ok::<_, RobotiqError>(client)
        });
        // Activation that does not finish is a fault (with the client's message), not a move timeout.
        let client = client.map_err(|e| match port_error(e, config.move_timeout_s) {
            GripperError::Fault(m) => GripperError::Fault(format!("connecting to the gripper at {addr}: {m}")),
            other => other,
        })?;
        tracing::info!(%addr, "Robotiq gripper active");
        gripper.client = Some(Arc::new(tokio::sync::Mutex::new(client)));
        Ok(gripper)
    }

    /// Polls FLT every `period` between the port's own requests, until a fault (or any error on the socket)
    /// is seen; the watch keeps it. One watch at a time: a new one replaces the last.
    pub fn fault_watch(&mut self, period: Duration) -> Result<FaultWatch, GripperError> {
        let client = self.client.clone().ok_or_else(|| GripperError::Fault("not connected".into()))?;
        let found = FaultWatch::default();
        let timeout = self.config.move_timeout_s;
        let task = self.runtime.handle().spawn({
            let found = found.clone();
            async move {
                loop {
                    tokio::time::sleep(period).await;
                    let polled = client.lock().await.check_fault().await;
                    if let Err(e) = polled {
                        *found.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(port_error(e, timeout).to_string());
                        return;
                    }
                }
            }
        });
        if let Some(old) = self.watch.replace(task.abort_handle()) {
            old.abort();
        }
        Ok(found)
    }

    /// Moves to `position` and reads where the fingers stopped.
    fn move_to(&mut self, position: u8) -> Result<GripperState, GripperError> {
        let (speed, force, timeout) = (self.config.speed, self.config.force, self.config.move_timeout_s);
        let client = self.client.clone().ok_or_else(|| GripperError::Fault("not connected".into()))?;
        let moved = self.runtime.block_on(async {
            let mut client = client.lock().await;
            let object = client.move_to(position, speed, force).await?;
            Ok::<_, RobotiqError>((object, read_position(&mut client).await?))
        });
        let (object, pos) = moved.map_err(|e| port_error(e, timeout))?;
        Ok(GripperState { opening: self.config.opening(pos), object: object_status(object) })
    }
}

/// POS, which a gripper that is not active answers with `?`.
async fn read_position(client: &mut RobotiqClient) -> Result<u8, RobotiqError> {
    client.check_fault().await?;
    match client.get(Var::Pos).await? {
        Some(pos) => Ok(pos),
        None => Err(RobotiqError::BadReply { command: "GET POS".into(), reply: "POS ? (not active)".into() }),
    }
}

impl Gripper for RobotiqGripper {
    fn close(&mut self) -> Result<GripperState, GripperError> {
        self.move_to(255)
    }

    fn open(&mut self) -> Result<GripperState, GripperError> {
        self.move_to(0)
    }

    fn state(&mut self) -> Result<GripperState, GripperError> {
        let timeout = self.config.move_timeout_s;
        let client = self.client.clone().ok_or_else(|| GripperError::Fault("not connected".into()))?;
        let read = self.runtime.block_on(async {
            let mut client = client.lock().await;
            let pos = read_position(&mut client).await?;
            let obj = client.get(Var::Obj).await?.unwrap_or(robotiq::ObjectStatus::Moving.code());
            let obj = robotiq::ObjectStatus::from_code(obj).ok_or(RobotiqError::UnknownObjectStatus { code: obj })?;
            Ok::<_, RobotiqError>((pos, obj))
        });
        let (pos, obj) = read.map_err(|e| port_error(e, timeout))?;
        Ok(GripperState { opening: self.config.opening(pos), object: object_status(obj) })
    }
}

impl Drop for RobotiqGripper {
    fn drop(&mut self) {
        // The watch and the socket go while the runtime still runs; then the runtime thread ends.
        if let Some(watch) = self.watch.take() {
            watch.abort();
        }
        drop(self.client.take());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opening_is_linear_in_pos_and_zero_past_the_closed_position() {
        let c = RobotiqGripperConfig::default();
        assert_eq!(c.opening(0), 0.085);
        assert!((c.opening(115) - 0.0425).abs() < 1e-12);
        assert_eq!(c.opening(230), 0.0);
        assert_eq!(c.opening(255), 0.0);
    }

    #[test]
    fn a_fault_names_its_code_and_a_move_timeout_is_a_timeout() {
        let e = port_error(RobotiqError::Fault { code: 0x0E }, 5.0);
        assert!(e.to_string().contains("0x0E") && e.to_string().contains("overcurrent"), "{e}");
        let e = port_error(RobotiqError::Unfinished { what: "move", ms: 5000, sta: None, obj: Some(0) }, 5.0);
        assert_eq!(e, GripperError::Timeout(5.0));
        let bad = RobotiqGripperConfig { closed_position: 0, ..Default::default() };
        assert_eq!(bad.validate().unwrap_err().field, "closed_position");
    }
}
