//! Test controls: what tests read and inject (registers, stops, stalls, lost inputs, disconnects), what the
//! controller received and sent; the dashboard's handle.

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Instant;

use super::controller::SAFETY_BIT_NORMAL;
use super::{Emulator, EmulatorConfig, Shared, lock};
use crate::hw::rtde::state::{
    RobotMode, RuntimeState, SAFETY_BIT_EMERGENCY_STOP, SAFETY_BIT_PROTECTIVE_STOP, SafetyMode,
};
use crate::hw::rtde::types::{Register, Value};
use crate::hw::urscript::{REG_COMMAND, REG_SEQUENCE, REG_STATUS, REG_TARGET, Status};

/// One input package as the controller read it, in the terms of binpick's control program (`hw::urscript`): the
/// command and sequence registers and the joint target, each `None` when the recipe does not carry it.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceivedInputs {
    /// When the package was read.
    pub at: Instant,
    /// `input_int_register_24`: 0 idle, 1 servoj, 2 movej, 3 stopj.
    pub command: Option<i32>,
    /// `input_int_register_25`: a command runs when it changes.
    pub sequence: Option<i32>,
    /// `input_double_register_24..29` (rad).
    pub target: Option<[f64; 6]>,
}

impl ReceivedInputs {
    pub(super) fn of(names: &[String], values: &[Value]) -> ReceivedInputs {
        let (mut command, mut sequence, mut target) = (None, None, [None; 6]);
        for (name, value) in names.iter().zip(values) {
            match (Register::parse(name), *value) {
                (Some(Register::InputInt(REG_COMMAND)), Value::Int32(v)) => command = Some(v),
                (Some(Register::InputInt(REG_SEQUENCE)), Value::Int32(v)) => sequence = Some(v),
                (Some(Register::InputDouble(i)), Value::Double(v)) if (REG_TARGET..REG_TARGET + 6).contains(&i) => {
                    target[i - REG_TARGET] = Some(v);
                }
                _ => {}
            }
        }
        let target = target.iter().all(Option::is_some).then(|| target.map(|v| v.unwrap_or_default()));
        ReceivedInputs { at: Instant::now(), command, sequence, target }
    }
}

impl Emulator {
    /// The emulated RTDE interface's address (127.0.0.1, an ephemeral port).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The emulated secondary interface (TCP 30002 on a real controller): URScript text in, nothing out.
    pub fn secondary_addr(&self) -> SocketAddr {
        self.secondary_addr
    }

    /// The last script received on the secondary interface.
    pub fn uploaded_script(&self) -> Option<String> {
        lock(&self.shared.scripts).last.clone()
    }

    /// Why the last script did not start, if it did not.
    pub fn script_error(&self) -> Option<String> {
        lock(&self.shared.scripts).error.clone()
    }

    /// The control program's status register, while the program runs.
    pub fn program_status(&self) -> Option<Status> {
        let c = self.shared.lock();
        c.program.as_ref().map(|_| Status::from_code(c.output_int[REG_STATUS]).unwrap_or(Status::NotRunning))
    }

    /// Current joint speeds (rad/s).
    pub fn joint_speeds(&self) -> [f64; 6] {
        self.shared.lock().qd
    }

    /// `output_int_register_n` as the control program last wrote it; `None` for an index >= 48.
    pub fn output_int_register(&self, n: usize) -> Option<i32> {
        self.shared.lock().output_int.get(n).copied()
    }

    /// The configuration the emulator was started with.
    pub fn config(&self) -> &EmulatorConfig {
        &self.shared.config
    }

    /// Current joint positions (rad).
    pub fn joints(&self) -> [f64; 6] {
        self.shared.lock().q
    }

    /// Controller time (s), advanced one cycle at a time.
    pub fn time(&self) -> f64 {
        self.shared.lock().time
    }

    /// `input_double_register_n` as a client last wrote it; `None` for an index >= 48.
    pub fn input_double_register(&self, n: usize) -> Option<f64> {
        self.shared.lock().input_double.get(n).copied()
    }

    /// `input_int_register_n` as a client last wrote it; `None` for an index >= 48.
    pub fn input_int_register(&self, n: usize) -> Option<i32> {
        self.shared.lock().input_int.get(n).copied()
    }

    /// What the control program would report; `false` for an index >= 48.
    pub fn set_output_int_register(&self, n: usize, value: i32) -> bool {
        self.shared.lock().output_int.get_mut(n).map(|r| *r = value).is_some()
    }

    /// What the control program would report in a double register; `false` for an index >= 48.
    pub fn set_output_double_register(&self, n: usize, value: f64) -> bool {
        self.shared.lock().output_double.get_mut(n).map(|r| *r = value).is_some()
    }

    /// A protective stop: safety mode 3, status bit 2, the program pauses and the joints stop.
    pub fn inject_protective_stop(&self) {
        let mut c = self.shared.lock();
        c.safety_mode = SafetyMode::ProtectiveStop;
        c.safety_status_bits = (c.safety_status_bits & !SAFETY_BIT_NORMAL) | SAFETY_BIT_PROTECTIVE_STOP;
        c.runtime_state = RuntimeState::Paused;
        c.qd = [0.0; 6];
    }

    /// An emergency stop (the pendant's button): safety mode 7 (robot emergency stop), status bit 7, the program
    /// stops and the joints are held. Only the pendant clears it.
    pub fn inject_emergency_stop(&self) {
        let mut c = self.shared.lock();
        c.safety_mode = SafetyMode::RobotEmergencyStop;
        c.safety_status_bits = (c.safety_status_bits & !SAFETY_BIT_NORMAL) | SAFETY_BIT_EMERGENCY_STOP;
        c.runtime_state = RuntimeState::Stopped;
        c.qd = [0.0; 6];
    }

    /// The program stops (the pendant's stop button, a runtime error in the script): runtime state stopped, the
    /// joints are held and the program is gone (the next one must be uploaded).
    pub fn stop_program(&self) {
        let mut c = self.shared.lock();
        c.runtime_state = RuntimeState::Stopped;
        c.qd = [0.0; 6];
    }

    /// While set, input packages are read but not applied, as when the client's updates stop reaching the
    /// controller: a running servoj or movej then trips the program's watchdog.
    pub fn set_inputs_lost(&self, lost: bool) {
        self.shared.inputs_lost.store(lost, Ordering::SeqCst);
    }

    /// Every input package read since the start, applied or not, in order.
    pub fn inputs_received(&self) -> Vec<ReceivedInputs> {
        lock(&self.shared.received).clone()
    }

    /// When the first data package at or after `since` was sent (to any connection).
    pub fn first_package_sent_after(&self, since: Instant) -> Option<Instant> {
        lock(&self.shared.sent).iter().copied().find(|t| *t >= since)
    }

    /// When each script arrived on the secondary interface.
    pub fn scripts_received_at(&self) -> Vec<Instant> {
        lock(&self.shared.scripts).arrived.clone()
    }

    /// When the control program last reported a watchdog fault.
    pub fn watchdog_fault_at(&self) -> Option<Instant> {
        self.shared.lock().watchdog_fault_at
    }

    /// What "unlock protective stop" does: normal safety mode; the program stays paused until played.
    pub fn clear_protective_stop(&self) {
        self.controller().unlock_protective_stop();
    }

    /// Resumes the (emulated) program after a pause.
    pub fn play(&self) {
        self.shared.lock().runtime_state = RuntimeState::Playing;
    }

    /// Closes every open client connection (a controller reboot or a pulled cable noticed by TCP).
    pub fn disconnect_all(&self) {
        self.shared.disconnect.send_modify(|n| *n += 1);
    }

    /// Stops (or resumes) data packages while keeping sockets open: a link that dies silently.
    pub fn set_stalled(&self, stalled: bool) {
        self.shared.stalled.store(stalled, Ordering::SeqCst);
    }

    /// Connections open now.
    pub fn connections(&self) -> u64 {
        self.shared.connections.load(Ordering::SeqCst)
    }

    /// Connections accepted since the start, closed or not.
    pub fn accepted(&self) -> u64 {
        self.shared.next_conn.load(Ordering::SeqCst) - 1
    }
}

/// The controller modes another emulated interface (the dashboard server) reads and drives.
#[derive(Clone)]
pub struct ControllerHandle(Arc<Shared>);

impl ControllerHandle {
    /// The arm's mode.
    pub fn robot_mode(&self) -> RobotMode {
        self.0.lock().robot_mode
    }

    /// Sets the arm's mode (power on, brake release, power off).
    pub fn set_robot_mode(&self, mode: RobotMode) {
        self.0.lock().robot_mode = mode;
    }

    /// The safety system's mode.
    pub fn safety_mode(&self) -> SafetyMode {
        self.0.lock().safety_mode
    }

    /// The state of the controller's program.
    pub fn runtime_state(&self) -> RuntimeState {
        self.0.lock().runtime_state
    }

    /// Sets the state of the controller's program (play, pause, stop).
    pub fn set_runtime_state(&self, state: RuntimeState) {
        self.0.lock().runtime_state = state;
    }

    /// Leaves a protective stop (the program stays paused).
    pub fn unlock_protective_stop(&self) {
        let mut c = self.0.lock();
        c.safety_mode = SafetyMode::Normal;
        c.safety_status_bits = SAFETY_BIT_NORMAL;
    }
}

impl Emulator {
    /// A handle on the controller state for the dashboard emulator.
    pub fn controller(&self) -> ControllerHandle {
        ControllerHandle(self.shared.clone())
    }
}
