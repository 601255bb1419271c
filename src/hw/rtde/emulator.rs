//! An in-process UR controller RTDE server for tests, written from the byte-level spec: it negotiates protocol 1/2,
//! answers setup requests with the controller's real types (NOT_FOUND for unknown names, IN_USE for input registers
//! another client owns), streams output data packages at the requested rate, applies input packages to its
//! registers, and integrates joint motion toward a target written to six input double registers (a stand-in for
//! the control program). Tests can inject a protective stop, a silent stall and a disconnect.
//!
//! It also listens on an emulated secondary interface (TCP 30002): a script uploaded there that is binpick's control
//! program (`hw::urscript`: marker, protocol registers, parameters) replaces the stand-in and is executed cycle by
//! cycle as the script does it: servoj follows the streamed targets (velocity-limited), movej is a joint-space move
//! at the program's speed, stopj decelerates to rest, and a watchdog register that stops changing stops the arm and
//! reports a fault. Like the real interface, the secondary port replies nothing; a rejected script is only
//! recorded ([`Emulator::script_error`]), as the real controller only logs it.

use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use tokio::io::AsyncReadExt;
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{mpsc, watch};
use tokio::task::JoinHandle;
use tokio::time::MissedTickBehavior;

use super::error::RtdeError;
use super::frame::{read_packet, write_packet};
use super::packet::{ClientPacket, ControllerVersion, Protocol, ServerPacket, SetupType, TextMessage};
use super::recipe::{InputRecipe, OutputRecipe, accept_types};
use super::state::{RobotMode, RuntimeState, SAFETY_BIT_PROTECTIVE_STOP, SafetyMode};
use super::types::{REGISTER_COUNT, Register, RtdeType, Value, input_type, output_type};
use crate::hw::urscript::{
    Command, ProgramParams, REG_ACK, REG_COMMAND, REG_SEQUENCE, REG_STATUS, REG_TARGET, REG_WATCHDOG, Status,
};

/// Largest script the emulated secondary interface reads (the control program is ~4 kB).
const MAX_SCRIPT_BYTES: u64 = 1 << 20;
/// How long the secondary interface waits for a client to finish sending its script.
const SCRIPT_READ_TIMEOUT: Duration = Duration::from_secs(10);

/// `safety_status_bits` bit 0: normal mode.
const SAFETY_BIT_NORMAL: u32 = 1 << 0;
/// `robot_status_bits`: bit 0 power on.
const ROBOT_STATUS_POWER_ON: u32 = 1 << 0;
/// `robot_status_bits`: bit 1 program running.
const ROBOT_STATUS_PROGRAM_RUNNING: u32 = 1 << 1;
/// `joint_mode` code of a running joint.
const JOINT_MODE_RUNNING: i32 = 253;

/// How the emulated controller behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct EmulatorConfig {
    pub controller_version: ControllerVersion,
    /// Highest protocol version accepted (set 1 to exercise a client's fallback).
    pub max_protocol: u16,
    /// Controller cycle rate (Hz): 125 on CB3, 500 on e-Series; requested output rates are capped at it.
    pub controller_frequency: f64,
    /// Joint speed limit of the emulated motion (rad/s), scaled by `speed_scaling`.
    pub max_joint_speed: f64,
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

/// The controller's state, advanced once per controller cycle.
#[derive(Debug, Clone)]
struct Controller {
    time: f64,
    q: [f64; 6],
    qd: [f64; 6],
    /// Joint target; `None` until a client writes a target register (the program then moves toward it).
    target: Option<[f64; 6]>,
    robot_mode: RobotMode,
    safety_mode: SafetyMode,
    runtime_state: RuntimeState,
    safety_status_bits: u32,
    speed_scaling: f64,
    speed_slider_mask: u32,
    speed_slider_fraction: f64,
    input_int: [i32; REGISTER_COUNT],
    input_double: [f64; REGISTER_COUNT],
    output_int: [i32; REGISTER_COUNT],
    output_double: [f64; REGISTER_COUNT],
    /// Input variable -> the connection whose input recipe owns it.
    owners: HashMap<String, u64>,
    /// The uploaded control program, once one runs; until then the register stand-in moves the joints.
    program: Option<Program>,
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
struct Program {
    params: ProgramParams,
    mode: Mode,
    seq_done: i32,
    last_wd: i32,
    /// Seconds since the watchdog register last changed.
    quiet: f64,
}

impl Controller {
    fn new(config: &EmulatorConfig) -> Self {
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
        }
    }

    /// One controller cycle: joints move toward the target, each limited to the scaled joint speed.
    fn step(&mut self, dt: f64, max_speed: f64) {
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

    /// Starts an uploaded script if it is the control program (a new script replaces a running one).
    fn load_script(&mut self, script: &str) -> Result<(), String> {
        let params = ProgramParams::parse(script).map_err(|e| e.to_string())?;
        if self.robot_mode != RobotMode::Running {
            return Err(format!("robot mode is {:?}, a program needs Running", self.robot_mode));
        }
        if self.safety_mode != SafetyMode::Normal {
            return Err(format!("safety mode is {:?}, a program needs Normal", self.safety_mode));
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
    fn run_program(&mut self, p: &mut Program, dt: f64, max_speed: f64) {
        if let Mode::Stopping { then } = p.mode
            && self.qd.iter().all(|v| *v == 0.0)
        {
            p.mode = Mode::Idle;
            if let Some(status) = then {
                self.output_int[REG_STATUS] = status as i32;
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

    fn value(&self, name: &str, ty: RtdeType) -> Value {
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

    fn apply_input(&mut self, name: &str, value: Value, target_base: usize) {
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

/// UR5 forward kinematics (standard DH, `docs/robot.md`): TCP pose as x, y, z and a rotation vector.
pub fn ur5_tcp_pose(q: &[f64; 6]) -> [f64; 6] {
    const D: [f64; 6] = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    const A: [f64; 6] = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let mut t = Isometry3::identity();
    for i in 0..6 {
        t *= Isometry3::from_parts(
            Translation3::new(0.0, 0.0, D[i]),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[i]),
        ) * Isometry3::from_parts(
            Translation3::new(A[i], 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), ALPHA[i]),
        );
    }
    let p = t.translation.vector;
    let r = t.rotation.scaled_axis();
    [p.x, p.y, p.z, r.x, r.y, r.z]
}

struct Shared {
    config: EmulatorConfig,
    controller: Mutex<Controller>,
    /// Bumped to make every open connection close.
    disconnect: watch::Sender<u64>,
    /// While set, no data packages are sent (a silent link: sockets stay open).
    stalled: AtomicBool,
    next_conn: AtomicU64,
    connections: AtomicU64,
    scripts: Mutex<ScriptLog>,
}

/// What the emulated secondary interface received.
#[derive(Debug, Default)]
struct ScriptLog {
    last: Option<String>,
    error: Option<String>,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Controller> {
        // A panicked test thread must not hide the state from the others.
        self.controller.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// A running emulated controller on 127.0.0.1; stops when dropped.
pub struct Emulator {
    addr: SocketAddr,
    secondary_addr: SocketAddr,
    shared: Arc<Shared>,
    tasks: Vec<JoinHandle<()>>,
}

impl Emulator {
    /// Binds 127.0.0.1:0 and starts the controller clock and the accept loop on the current tokio runtime.
    pub async fn start(config: EmulatorConfig) -> std::io::Result<Emulator> {
        Emulator::start_at(config, SocketAddr::from(([127, 0, 0, 1], 0))).await
    }

    /// As [`Emulator::start`], with the RTDE interface on `rtde` (for clients that only connect to port 30004);
    /// the secondary interface takes a free port on the same address.
    pub async fn start_at(config: EmulatorConfig, rtde: SocketAddr) -> std::io::Result<Emulator> {
        let listener = TcpListener::bind(rtde).await?;
        let addr = listener.local_addr()?;
        let secondary = TcpListener::bind(SocketAddr::new(rtde.ip(), 0)).await?;
        let secondary_addr = secondary.local_addr()?;
        let shared = Arc::new(Shared {
            controller: Mutex::new(Controller::new(&config)),
            config,
            disconnect: watch::channel(0).0,
            stalled: AtomicBool::new(false),
            next_conn: AtomicU64::new(1),
            connections: AtomicU64::new(0),
            scripts: Mutex::new(ScriptLog::default()),
        });
        let clock = tokio::spawn(run_clock(shared.clone()));
        let accept = tokio::spawn(accept_loop(listener, shared.clone()));
        let scripts = tokio::spawn(secondary_loop(secondary, shared.clone()));
        Ok(Emulator { addr, secondary_addr, shared, tasks: vec![clock, accept, scripts] })
    }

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

    pub fn output_int_register(&self, n: usize) -> Option<i32> {
        self.shared.lock().output_int.get(n).copied()
    }

    pub fn config(&self) -> &EmulatorConfig {
        &self.shared.config
    }

    /// Current joint positions.
    pub fn joints(&self) -> [f64; 6] {
        self.shared.lock().q
    }

    /// Controller time (s), advanced one cycle at a time.
    pub fn time(&self) -> f64 {
        self.shared.lock().time
    }

    pub fn input_double_register(&self, n: usize) -> Option<f64> {
        self.shared.lock().input_double.get(n).copied()
    }

    pub fn input_int_register(&self, n: usize) -> Option<i32> {
        self.shared.lock().input_int.get(n).copied()
    }

    /// What the control program would report; `false` for an index >= 48.
    pub fn set_output_int_register(&self, n: usize, value: i32) -> bool {
        self.shared.lock().output_int.get_mut(n).map(|r| *r = value).is_some()
    }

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
}

/// The controller modes another emulated interface (the dashboard server) reads and drives.
#[derive(Clone)]
pub struct ControllerHandle(Arc<Shared>);

impl ControllerHandle {
    pub fn robot_mode(&self) -> RobotMode {
        self.0.lock().robot_mode
    }

    pub fn set_robot_mode(&self, mode: RobotMode) {
        self.0.lock().robot_mode = mode;
    }

    pub fn safety_mode(&self) -> SafetyMode {
        self.0.lock().safety_mode
    }

    pub fn runtime_state(&self) -> RuntimeState {
        self.0.lock().runtime_state
    }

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

impl Drop for Emulator {
    fn drop(&mut self) {
        self.disconnect_all();
        self.tasks.iter().for_each(JoinHandle::abort);
    }
}

async fn run_clock(shared: Arc<Shared>) {
    let dt = 1.0 / shared.config.controller_frequency;
    let mut tick = tokio::time::interval(Duration::from_secs_f64(dt));
    // Burst catches up after a stall of the test machine, so controller time keeps pace with the wall clock.
    tick.set_missed_tick_behavior(MissedTickBehavior::Burst);
    loop {
        tick.tick().await;
        shared.lock().step(dt, shared.config.max_joint_speed);
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The secondary interface: each connection sends script text and closes (or goes quiet); the script then runs.
async fn secondary_loop(listener: TcpListener, shared: Arc<Shared>) {
    while let Ok((stream, _)) = listener.accept().await {
        let shared = shared.clone();
        tokio::spawn(async move {
            let mut bytes = Vec::new();
            let mut limited = stream.take(MAX_SCRIPT_BYTES);
            // A client that keeps the socket open is done when it goes quiet; the script so far counts.
            let _ = tokio::time::timeout(SCRIPT_READ_TIMEOUT, limited.read_to_end(&mut bytes)).await;
            if bytes.is_empty() {
                return;
            }
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let result = shared.lock().load_script(&text);
            if let Err(e) = &result {
                tracing::warn!("emulated secondary interface: script not started: {e}");
            }
            let mut log = lock(&shared.scripts);
            log.last = Some(text);
            log.error = result.err();
        });
    }
}

async fn accept_loop(listener: TcpListener, shared: Arc<Shared>) {
    let mut conns = Vec::new();
    while let Ok((stream, _)) = listener.accept().await {
        let id = shared.next_conn.fetch_add(1, Ordering::SeqCst);
        conns.retain(|h: &JoinHandle<()>| !h.is_finished());
        conns.push(tokio::spawn(serve(stream, id, shared.clone())));
    }
}

/// Per-connection protocol state.
struct Session {
    id: u64,
    proto: Protocol,
    output: Option<OutputRecipe>,
    output_valid: bool,
    next_output_id: u8,
    inputs: HashMap<u8, (InputRecipe, bool)>,
    next_input_id: u8,
    stream: Option<JoinHandle<()>>,
}

async fn serve(stream: TcpStream, id: u64, shared: Arc<Shared>) {
    let _ = stream.set_nodelay(true);
    shared.connections.fetch_add(1, Ordering::SeqCst);
    let (mut rd, mut wr) = stream.into_split();
    let (tx, mut rx) = mpsc::channel::<Vec<u8>>(1024);
    let writer = tokio::spawn(async move {
        while let Some(p) = rx.recv().await {
            if write_packet(&mut wr, &p).await.is_err() {
                break;
            }
        }
    });
    let mut session = Session {
        id,
        proto: Protocol::V1,
        output: None,
        output_valid: false,
        next_output_id: 1,
        inputs: HashMap::new(),
        next_input_id: 1,
        stream: None,
    };
    let mut disconnect = shared.disconnect.subscribe();
    loop {
        tokio::select! {
            _ = disconnect.changed() => break,
            packet = read_packet(&mut rd) => match packet {
                Ok(p) => {
                    if handle(&p, &mut session, &shared, &tx).await.is_err() {
                        break;
                    }
                }
                Err(RtdeError::ConnectionLost { .. } | RtdeError::Io(_)) => break,
                // A bad size field: the stream cannot be re-framed, as on the real controller.
                Err(e) => {
                    let _ = send_text(&tx, session.proto, TextMessage::ERROR, &e.to_string()).await;
                    break;
                }
            },
        }
    }
    if let Some(s) = session.stream.take() {
        s.abort();
    }
    writer.abort();
    shared.lock().owners.retain(|_, owner| *owner != id);
    shared.connections.fetch_sub(1, Ordering::SeqCst);
}

type Tx = mpsc::Sender<Vec<u8>>;

async fn send(tx: &Tx, proto: Protocol, packet: ServerPacket) -> Result<(), ()> {
    let bytes = packet.encode(proto).map_err(|_| ())?;
    tx.send(bytes).await.map_err(|_| ())
}

async fn send_text(tx: &Tx, proto: Protocol, level: u8, message: &str) -> Result<(), ()> {
    // Keep within the u8 length of protocol 2, cut at a character boundary.
    let mut end = message.len().min(255);
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    let message = message[..end].to_owned();
    let m = TextMessage { message, source: "RTDE".into(), level };
    send(tx, proto, ServerPacket::TextMessage(m)).await
}

/// Answers one client packet. `Err` only when the connection's writer is gone.
async fn handle(bytes: &[u8], s: &mut Session, shared: &Arc<Shared>, tx: &Tx) -> Result<(), ()> {
    let packet = match ClientPacket::decode(bytes, s.proto) {
        Ok(p) => p,
        Err(e) => return send_text(tx, s.proto, TextMessage::ERROR, &format!("rejected packet: {e}")).await,
    };
    let config = &shared.config;
    match packet {
        ClientPacket::RequestProtocolVersion(v) => {
            let accepted = (1..=config.max_protocol).contains(&v) && v <= 2;
            if accepted {
                s.proto = if v == 2 { Protocol::V2 } else { Protocol::V1 };
            }
            send(tx, s.proto, ServerPacket::ProtocolVersionAccepted(accepted)).await
        }
        ClientPacket::GetUrControlVersion => {
            send(tx, s.proto, ServerPacket::UrControlVersion(config.controller_version)).await
        }
        ClientPacket::SetupOutputs { frequency, names } => {
            let max = config.controller_frequency;
            let frequency = match frequency {
                Some(f) if f > 0.0 && f <= max => f,
                Some(f) => {
                    let msg = format!("output frequency {f} Hz outside (0, {max}], using {max} Hz");
                    send_text(tx, s.proto, TextMessage::WARNING, &msg).await?;
                    max
                }
                None => max,
            };
            let types: Vec<SetupType> =
                names.iter().map(|n| output_type(n).map_or(SetupType::NotFound, SetupType::Type)).collect();
            s.output_valid = accept_types(&names, &types).is_ok();
            let id = s.next_output_id;
            s.next_output_id = s.next_output_id.wrapping_add(1).max(1);
            let rtde_types =
                types.iter().map(|t| if let SetupType::Type(t) = t { *t } else { RtdeType::Uint8 }).collect();
            s.output = Some(OutputRecipe { id: Some(id), names, types: rtde_types, frequency });
            let recipe_id = (s.proto == Protocol::V2).then_some(id);
            send(tx, s.proto, ServerPacket::SetupOutputsReply { recipe_id, types }).await
        }
        ClientPacket::SetupInputs { names } => {
            let types: Vec<SetupType> = {
                let c = shared.lock();
                names
                    .iter()
                    .map(|n| match input_type(n) {
                        None => SetupType::NotFound,
                        Some(_) if c.owners.get(n).is_some_and(|o| *o != s.id) => SetupType::InUse,
                        Some(t) => SetupType::Type(t),
                    })
                    .collect()
            };
            let valid = accept_types(&names, &types).is_ok();
            if valid {
                let mut c = shared.lock();
                for n in &names {
                    c.owners.insert(n.clone(), s.id);
                }
            }
            let id = s.next_input_id;
            s.next_input_id = s.next_input_id.wrapping_add(1).max(1);
            let rtde_types =
                types.iter().map(|t| if let SetupType::Type(t) = t { *t } else { RtdeType::Uint8 }).collect();
            s.inputs.insert(id, (InputRecipe { id, names, types: rtde_types }, valid));
            send(tx, s.proto, ServerPacket::SetupInputsReply { recipe_id: id, types }).await
        }
        ClientPacket::Start => {
            let accepted = s.output.is_some() && s.output_valid;
            // The reply goes out before the first data package: both use the same ordered channel.
            send(tx, s.proto, ServerPacket::StartAccepted(accepted)).await?;
            if let (true, None, Some(recipe)) = (accepted, &s.stream, &s.output) {
                s.stream = Some(tokio::spawn(stream_outputs(recipe.clone(), s.proto, shared.clone(), tx.clone())));
            }
            Ok(())
        }
        ClientPacket::Pause => {
            if let Some(h) = s.stream.take() {
                h.abort();
            }
            send(tx, s.proto, ServerPacket::PauseAccepted(true)).await
        }
        ClientPacket::Data { recipe_id, payload } => {
            let Some((recipe, valid)) = s.inputs.get(&recipe_id) else {
                return send_text(tx, s.proto, TextMessage::ERROR, &format!("unknown input recipe {recipe_id}")).await;
            };
            if !valid {
                return send_text(tx, s.proto, TextMessage::ERROR, &format!("input recipe {recipe_id} is invalid"))
                    .await;
            }
            match recipe.decode(recipe_id, &payload) {
                Ok(values) => {
                    let mut c = shared.lock();
                    for (name, v) in recipe.names.iter().zip(values) {
                        c.apply_input(name, v, config.joint_target_register);
                    }
                    if c.speed_slider_mask & 1 != 0 {
                        c.speed_scaling = c.speed_slider_fraction.clamp(0.0, 1.0);
                    }
                    Ok(())
                }
                Err(e) => send_text(tx, s.proto, TextMessage::ERROR, &e.to_string()).await,
            }
        }
        ClientPacket::TextMessage(m) => {
            tracing::info!(source = %m.source, level = m.level, "RTDE emulator got a client message: {}", m.message);
            Ok(())
        }
    }
}

async fn stream_outputs(recipe: OutputRecipe, proto: Protocol, shared: Arc<Shared>, tx: Tx) {
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / recipe.frequency));
    // After a stall of the test machine, resume at the rate rather than bursting stale packages.
    tick.set_missed_tick_behavior(MissedTickBehavior::Delay);
    let recipe_id = if proto == Protocol::V2 { recipe.id } else { None };
    loop {
        tick.tick().await;
        if shared.stalled.load(Ordering::SeqCst) {
            continue;
        }
        let values: Vec<Value> = {
            let c = shared.lock();
            recipe.names.iter().zip(&recipe.types).map(|(n, t)| c.value(n, *t)).collect()
        };
        let Ok(payload) = recipe.encode(&values) else { return };
        if send(&tx, proto, ServerPacket::Data { recipe_id, payload }).await.is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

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
