//! `UrArm`: the `Arm` port on a real UR controller. It connects RTDE, uploads the control program
//! (`hw::urscript`) over the secondary interface, and executes a timed trajectory by streaming one servoj target per
//! controller cycle while bumping the watchdog register. The whole span is validated (finite, within the robot
//! model's joint limits, no step between samples above the joint speed) before the first sample is sent; protective
//! and emergency stops, a stopped program, the program's watchdog fault and a lost link end the motion with
//! `ArmError::Fault` naming the reason.
//!
//! The port is synchronous: `UrArm` owns a current-thread tokio runtime driven by a dedicated thread (so the RTDE
//! receive task keeps running between calls and `configuration()` reads a fresh state), and blocks on it.

use std::net::SocketAddr;
use std::time::Duration;

use tokio::io::AsyncWriteExt;
use tokio::net::TcpStream;

use crate::cell::ports::{Arm, ArmError};
use crate::hw::rtde::{
    ClientConfig, InputRecipe, RobotMode, RobotState, RtdeClient, RtdeError, RuntimeState, SafetyMode, Value,
};
use crate::hw::runtime::RuntimeThread;
use crate::hw::urscript::{Command, ProgramParams, REG_ACK, REG_STATUS, ScriptError, Status};
use crate::robot::model::RobotModel;
use crate::robot::timing::{Joints, TimedTrajectory};

/// The secondary interface's TCP port on a UR controller.
pub const SECONDARY_PORT: u16 = 30002;
/// Largest number of samples one span may take (about 22 hours at 125 Hz): a guard against a bad span.
const MAX_SPAN_SAMPLES: f64 = 1e7;

/// What the adapter reads from the controller every cycle.
const OUTPUTS: [&str; 8] = [
    "timestamp",
    "actual_q",
    "robot_mode",
    "safety_mode",
    "runtime_state",
    "safety_status_bits",
    "output_int_register_24",
    "output_int_register_25",
];

/// The control program's input registers, in the order the adapter writes them.
pub const INPUTS: [&str; 9] = [
    "input_int_register_24",
    "input_int_register_25",
    "input_int_register_26",
    "input_double_register_24",
    "input_double_register_25",
    "input_double_register_26",
    "input_double_register_27",
    "input_double_register_28",
    "input_double_register_29",
];

/// Joint position and speed limits, rad and rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmLimits {
    /// Lowest position of each joint (rad).
    pub lower: Joints,
    /// Highest position of each joint (rad).
    pub upper: Joints,
    /// Top speed of each joint (rad/s).
    pub velocity: Joints,
}

impl ArmLimits {
    /// The limits the robot model's URDF gives.
    pub fn from_model(model: &RobotModel) -> ArmLimits {
        let j = model.joints();
        ArmLimits {
            lower: std::array::from_fn(|i| j[i].lower),
            upper: std::array::from_fn(|i| j[i].upper),
            velocity: std::array::from_fn(|i| j[i].velocity),
        }
    }
}

/// Where the controller is and how to drive it.
#[derive(Debug, Clone, PartialEq)]
pub struct UrArmConfig {
    /// RTDE interface (TCP 30004 on a controller).
    pub rtde: SocketAddr,
    /// Secondary interface the program is uploaded to (TCP 30002).
    pub secondary: SocketAddr,
    /// Controller cycle rate (Hz): 125 on a CB3, 500 on an e-Series; samples are streamed at this rate.
    pub frequency: f64,
    /// The RTDE client's timeouts.
    pub client: ClientConfig,
    /// Parameters baked into the uploaded control program.
    pub program: ProgramParams,
    /// Every streamed set point is checked against these.
    pub limits: ArmLimits,
    /// A step between samples may be this factor above `velocity * period` (rounding in the timing).
    pub jump_factor: f64,
    /// How far (rad) the arm may be from a span's start when it begins.
    pub start_tolerance: f64,
    /// How close (rad, every joint) the arm must come to a span's end.
    pub arrival_tolerance: f64,
    /// How long after the last sample the arm may take to arrive.
    pub settle_timeout: Duration,
    /// How long the uploaded program may take to report ready.
    pub ready_timeout: Duration,
}

impl UrArmConfig {
    /// Defaults for a CB3 at `rtde` / `secondary`.
    pub fn new(rtde: SocketAddr, secondary: SocketAddr, limits: ArmLimits) -> UrArmConfig {
        UrArmConfig {
            rtde,
            secondary,
            frequency: 125.0,
            client: ClientConfig::default(),
            program: ProgramParams::default(),
            limits,
            jump_factor: 1.05,
            start_tolerance: 0.01,
            arrival_tolerance: 1e-3,
            settle_timeout: Duration::from_secs(2),
            ready_timeout: Duration::from_secs(5),
        }
    }
}

/// What went wrong driving the arm; each becomes `ArmError::Fault` with this message at the port.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UrArmError {
    /// The RTDE link failed.
    #[error(transparent)]
    Rtde(#[from] RtdeError),
    /// The control program could not be generated from its parameters.
    #[error("control program: {0}")]
    Script(#[from] ScriptError),
    /// Sending the control program to the secondary interface failed.
    #[error("uploading the control program to {addr}: {error}")]
    Upload {
        /// The secondary interface's address.
        addr: SocketAddr,
        /// The socket error.
        error: std::io::Error,
    },
    /// The adapter's tokio runtime could not be started.
    #[error("starting the arm's runtime: {0}")]
    Runtime(std::io::Error),
    /// The configured controller rate (Hz) is not finite or outside (0, 500].
    #[error("controller rate {0} Hz must be finite and in (0, 500]")]
    BadFrequency(f64),
    /// The uploaded program did not set its status register to ready in time.
    #[error("the control program did not report ready within {ms} ms (status register {status:?})")]
    NotReady {
        /// The ready timeout, milliseconds.
        ms: u128,
        /// The last status register value, if any was read.
        status: Option<i32>,
    },
    /// A span to execute (start, end, s) is not finite, ordered, or has too many samples.
    #[error("span [{0}, {1}] s is not a finite, ordered interval of at most 1e7 samples")]
    BadSpan(f64, f64),
    /// A set point has a NaN or infinite joint; nothing was sent.
    #[error("trajectory refused: at t = {t:.3} s joint {} is {value}, not finite", .joint + 1)]
    NonFinite {
        /// Time in the span (s).
        t: f64,
        /// The joint, 0-based.
        joint: usize,
        /// Its value.
        value: f64,
    },
    /// A set point is outside a joint's limits; nothing was sent.
    #[error("trajectory refused: at t = {t:.3} s joint {} at {value:.4} rad is outside [{lower:.4}, {upper:.4}]", .joint + 1)]
    OutOfLimits {
        /// Time in the span (s).
        t: f64,
        /// The joint, 0-based.
        joint: usize,
        /// Its position (rad).
        value: f64,
        /// The joint's lower limit (rad).
        lower: f64,
        /// The joint's upper limit (rad).
        upper: f64,
    },
    /// Two set points are farther apart than the joint's speed allows in one period; nothing was sent.
    #[error("trajectory refused: at t = {t:.3} s joint {} steps {step:.4} rad in one sample, its speed allows {max:.4}", .joint + 1)]
    Jump {
        /// Time in the span (s).
        t: f64,
        /// The joint, 0-based.
        joint: usize,
        /// The step (rad).
        step: f64,
        /// The largest step allowed (rad).
        max: f64,
    },
    /// The arm does not stand at the span's first set point; nothing was sent.
    #[error("the arm is at {actual:?}, not at the span's start {start:?}")]
    NotAtStart {
        /// The arm's joints (rad).
        actual: Joints,
        /// The span's first set point (rad).
        start: Joints,
    },
    /// The controller reports a protective stop (its safety mode code).
    #[error("protective stop (safety mode {0}): the arm stopped")]
    ProtectiveStop(i32),
    /// The controller reports an emergency stop (its safety mode code).
    #[error("emergency stop (safety mode {0}): the arm stopped")]
    EmergencyStop(i32),
    /// Another safety mode than normal or reduced.
    #[error("safety mode {0:?}: the arm stopped")]
    Safety(SafetyMode),
    /// The arm is not in robot mode `Running` (unpowered, brakes engaged, ...).
    #[error("robot mode {0:?}, not running")]
    RobotMode(RobotMode),
    /// The controller's program is not playing.
    #[error("the control program is not running (runtime state {0:?})")]
    ProgramStopped(RuntimeState),
    /// The control program stopped the arm because the client's updates stopped coming.
    #[error("the control program's watchdog stopped the arm: it missed the client's updates")]
    Watchdog,
    /// The control program refused a command it was sent.
    #[error("the control program rejected a command")]
    BadCommand,
    /// The RTDE link is gone, or no robot state came in time.
    #[error("connection to the controller lost ({0}); the control program's watchdog stops the arm")]
    ConnectionLost(String),
    /// A robot state lacks the named output.
    #[error("no robot state with {0}")]
    MissingField(&'static str),
    /// The arm did not come within the arrival tolerance of the span's end in time.
    #[error("the arm did not reach the span's end within {ms} ms: joint error {error:.4} rad > {tolerance} rad")]
    NotArrived {
        /// The timeout that ran out, milliseconds.
        ms: u128,
        /// The largest joint error left (rad).
        error: f64,
        /// The arrival tolerance (rad).
        tolerance: f64,
    },
    /// An [`Interlock`] vetoed the motion (its reason).
    #[error("{0}: the arm stopped")]
    Interlock(String),
}

/// Another device's veto on motion, checked every controller cycle of a motion: `Some(reason)`
/// stops the arm (the gripper's fault watch, `RobotiqGripper::fault_watch`).
pub type Interlock = Box<dyn Fn() -> Option<String> + Send>;

impl From<UrArmError> for ArmError {
    fn from(e: UrArmError) -> ArmError {
        match e {
            UrArmError::NotAtStart { actual, start } => ArmError::NotAtStart { actual, start },
            other => ArmError::Fault(other.to_string()),
        }
    }
}

/// One set point to stream: the time in the span (s) and the joints (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetPoint {
    /// Time in the span (s).
    pub t: f64,
    /// Joint positions (rad).
    pub q: Joints,
}

/// The span's set points at `frequency` from `span[0]`, the last exactly at `span[1]`.
pub fn span_set_points(
    trajectory: &TimedTrajectory,
    span: [f64; 2],
    frequency: f64,
) -> Result<Vec<SetPoint>, UrArmError> {
    let [a, b] = span;
    if !(a.is_finite() && b.is_finite() && a <= b && (b - a) * frequency < MAX_SPAN_SAMPLES) {
        return Err(UrArmError::BadSpan(a, b));
    }
    let dt = 1.0 / frequency;
    let times = (0u64..).map(|k| a + k as f64 * dt).take_while(|&t| t < b - 1e-9 * dt);
    Ok(times.chain(std::iter::once(b)).map(|t| SetPoint { t, q: trajectory.state_at(t).0 }).collect())
}

/// Every set point finite and within the limits, and no step between neighbours above what the joint speed allows
/// (`velocity * interval * jump_factor`).
pub fn validate_set_points(points: &[SetPoint], limits: &ArmLimits, jump_factor: f64) -> Result<(), UrArmError> {
    for (i, p) in points.iter().enumerate() {
        for j in 0..6 {
            let value = p.q[j];
            if !value.is_finite() {
                return Err(UrArmError::NonFinite { t: p.t, joint: j, value });
            }
            let (lower, upper) = (limits.lower[j], limits.upper[j]);
            if !(lower..=upper).contains(&value) {
                return Err(UrArmError::OutOfLimits { t: p.t, joint: j, value, lower, upper });
            }
            if let Some(prev) = i.checked_sub(1).map(|k| &points[k]) {
                let step = (value - prev.q[j]).abs();
                let max = limits.velocity[j] * (p.t - prev.t).abs() * jump_factor + 1e-9;
                // Both samples are finite here (checked above), so the comparison is total.
                if step > max {
                    return Err(UrArmError::Jump { t: p.t, joint: j, step, max });
                }
            }
        }
    }
    Ok(())
}

/// The RTDE link and the register protocol's counters.
struct Link {
    client: RtdeClient,
    inputs: InputRecipe,
    seq: i32,
    watchdog: i32,
}

impl Link {
    async fn send(&mut self, command: Command, target: &Joints) -> Result<(), UrArmError> {
        self.watchdog = self.watchdog.wrapping_add(1);
        let mut values = vec![Value::Int32(command as i32), Value::Int32(self.seq), Value::Int32(self.watchdog)];
        values.extend(target.iter().map(|q| Value::Double(*q)));
        self.client.send_inputs(&self.inputs, &values).await.map_err(lost)
    }

    /// A new command: the sequence number changes, so the program acts on it.
    async fn command(&mut self, command: Command, target: &Joints) -> Result<(), UrArmError> {
        self.seq = self.seq.wrapping_add(1);
        self.send(command, target).await
    }

    /// The next state that arrives from now on: a decision to move is never taken on a package
    /// that was waiting from before (the last one before a silent link, say).
    async fn fresh_state(&mut self, patience: Duration) -> Result<RobotState, UrArmError> {
        self.client.skip_pending();
        self.next_state(patience).await
    }

    async fn next_state(&mut self, patience: Duration) -> Result<RobotState, UrArmError> {
        match tokio::time::timeout(patience, self.client.next_state()).await {
            Ok(state) => state.map_err(lost),
            Err(_) => Err(UrArmError::ConnectionLost(format!("no robot state for {} ms", patience.as_millis()))),
        }
    }
}

fn lost(e: RtdeError) -> UrArmError {
    match e {
        RtdeError::ConnectionLost { detail } => UrArmError::ConnectionLost(detail),
        RtdeError::Io(e) => UrArmError::ConnectionLost(e.to_string()),
        other => UrArmError::Rtde(other),
    }
}

fn joints(state: &RobotState) -> Result<Joints, UrArmError> {
    state.actual_q.ok_or(UrArmError::MissingField("actual_q"))
}

fn register(state: &RobotState, n: usize) -> Option<i32> {
    state.output_int_registers.get(&n).copied()
}

/// A safety or robot mode that forbids motion, as an error.
fn check_robot(state: &RobotState) -> Result<(), UrArmError> {
    let code = state.safety_mode.map_or(0, SafetyMode::code);
    // Emergency stops first: the status bits and the mode may not change in the same package.
    if state.is_emergency_stopped() {
        return Err(UrArmError::EmergencyStop(code));
    }
    if state.is_protective_stopped() {
        return Err(UrArmError::ProtectiveStop(code));
    }
    match state.safety_mode {
        Some(SafetyMode::Normal | SafetyMode::Reduced) => {}
        Some(m) => return Err(UrArmError::Safety(m)),
        None => return Err(UrArmError::MissingField("safety_mode")),
    }
    match state.robot_mode {
        Some(RobotMode::Running) => {}
        Some(m) => return Err(UrArmError::RobotMode(m)),
        None => return Err(UrArmError::MissingField("robot_mode")),
    }
    Ok(())
}

/// A state that forbids motion, as an error; the program's fault statuses count only for command `seq`.
fn check(state: &RobotState, seq: i32) -> Result<(), UrArmError> {
    check_robot(state)?;
    match state.runtime_state {
        Some(RuntimeState::Playing) => {}
        Some(s) => return Err(UrArmError::ProgramStopped(s)),
        None => return Err(UrArmError::MissingField("runtime_state")),
    }
    if register(state, REG_ACK) == Some(seq) {
        match register(state, REG_STATUS).and_then(Status::from_code) {
            Some(Status::WatchdogFault) => return Err(UrArmError::Watchdog),
            Some(Status::BadCommand) => return Err(UrArmError::BadCommand),
            _ => {}
        }
    }
    Ok(())
}

fn max_error(a: &Joints, b: &Joints) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// A UR arm behind the `Arm` port.
pub struct UrArm {
    config: UrArmConfig,
    link: Option<Link>,
    runtime: RuntimeThread,
    interlock: Option<Interlock>,
}

impl UrArm {
    /// Connects RTDE, uploads the control program and waits for it to report ready.
    pub fn connect(config: UrArmConfig) -> Result<UrArm, UrArmError> {
        if !(config.frequency > 0.0 && config.frequency <= 500.0) {
            return Err(UrArmError::BadFrequency(config.frequency));
        }
        let script = config.program.render()?;
        // Drives the I/O and timers, and the RTDE receive task, between and during calls.
        let runtime = RuntimeThread::start("ur-arm-rtde").map_err(UrArmError::Runtime)?;
        let mut arm = UrArm { config, link: None, runtime, interlock: None };
        let link = arm.runtime.handle().clone().block_on(arm.start(&script))?;
        arm.link = Some(link);
        Ok(arm)
    }

    async fn start(&self, script: &str) -> Result<Link, UrArmError> {
        let c = &self.config;
        let mut client = RtdeClient::connect(c.rtde, c.client.clone()).await?;
        client.setup_outputs(&OUTPUTS, c.frequency).await?;
        let inputs = client.setup_inputs(&INPUTS).await?;
        client.start().await?;
        let patience = self.patience();
        let mut link = Link { client, inputs, seq: 0, watchdog: 0 };
        let state = link.next_state(patience).await?;
        // A stop, or an arm that is not running, refuses before anything is sent or uploaded.
        check_robot(&state)?;
        let q = joints(&state)?;
        // Idle, with a sequence number the old program (if any) has not seen and the arm's own position as target.
        link.seq = register(&state, REG_ACK).unwrap_or(0);
        link.command(Command::Idle, &q).await?;
        upload(c.secondary, script).await?;
        let begin = tokio::time::Instant::now();
        loop {
            let state = link.next_state(patience).await?;
            // A stop while the program starts is reported as such; the runtime state is not checked here, as no
            // program may have been running before the upload.
            check_robot(&state)?;
            let status = register(&state, REG_STATUS);
            if status == Some(Status::Ready as i32) && register(&state, REG_ACK) == Some(link.seq) {
                check(&state, link.seq)?;
                tracing::info!(rtde = %c.rtde, "binpick control program ready");
                return Ok(link);
            }
            if begin.elapsed() > c.ready_timeout {
                return Err(UrArmError::NotReady { ms: c.ready_timeout.as_millis(), status });
            }
        }
    }

    /// The longest wait for one state: the client's own link-loss window, doubled.
    fn patience(&self) -> Duration {
        Duration::from_secs_f64(2.0 * f64::from(self.config.client.lost_after_periods.max(1)) / self.config.frequency)
    }

    /// Checks `interlock` before and during every motion: once it gives a reason, the motion
    /// stops with it (`UrArmError::Interlock`) and no other starts.
    pub fn set_interlock(&mut self, interlock: Interlock) {
        self.interlock = Some(interlock);
    }

    /// The latest robot state.
    pub fn state(&self) -> Option<RobotState> {
        self.link.as_ref().and_then(|l| l.client.latest())
    }

    /// Runs the span: validates it, streams it as servoj targets, waits for arrival.
    pub fn run_span(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), UrArmError> {
        let points = span_set_points(trajectory, span, self.config.frequency)?;
        validate_set_points(&points, &self.config.limits, self.config.jump_factor)?;
        let handle = self.runtime.handle().clone();
        let (config, patience) = (self.config.clone(), self.patience());
        let (link, interlock) = (connected(&mut self.link)?, self.interlock.as_ref());
        let result = handle.block_on(stream(link, &config, patience, &points, interlock));
        if let Err(e) = &result {
            if !matches!(e, UrArmError::NotAtStart { .. }) {
                tracing::error!(error = %e, "UR arm: span aborted");
            }
            // A stopj command the program runs as soon as it can (after a protective stop is cleared, too), so a
            // paused stream never resumes; on a dead link the program's watchdog does the same.
            let q = link.client.latest().and_then(|s| s.actual_q).unwrap_or(points[0].q);
            let _ = handle.block_on(link.command(Command::Stopj, &q));
        }
        result
    }

    /// A joint-space move (`movej` at the program's speed) to `goal`, for large moves outside a planned trajectory.
    pub fn move_joints(&mut self, goal: Joints, timeout: Duration) -> Result<(), UrArmError> {
        validate_set_points(&[SetPoint { t: 0.0, q: goal }], &self.config.limits, self.config.jump_factor)?;
        let handle = self.runtime.handle().clone();
        let (tolerance, patience) = (self.config.arrival_tolerance, self.patience());
        let (link, interlock) = (connected(&mut self.link)?, self.interlock.as_ref());
        handle.block_on(async {
            check(&link.fresh_state(patience).await?, link.seq)?;
            check_interlock(interlock)?;
            link.command(Command::Movej, &goal).await?;
            let begin = tokio::time::Instant::now();
            loop {
                let state = link.next_state(patience).await?;
                check(&state, link.seq)?;
                let q = joints(&state)?;
                if let Err(e) = check_interlock(interlock) {
                    link.command(Command::Stopj, &q).await?;
                    return Err(e);
                }
                let done = register(&state, REG_ACK) == Some(link.seq)
                    && register(&state, REG_STATUS) == Some(Status::Done as i32);
                if done && max_error(&q, &goal) <= tolerance {
                    return link.command(Command::Idle, &q).await;
                }
                if begin.elapsed() > timeout {
                    let ms = timeout.as_millis();
                    return Err(UrArmError::NotArrived { ms, error: max_error(&q, &goal), tolerance });
                }
                link.send(Command::Movej, &goal).await?;
            }
        })
    }
}

fn connected(link: &mut Option<Link>) -> Result<&mut Link, UrArmError> {
    link.as_mut().ok_or_else(|| UrArmError::ConnectionLost("not connected".into()))
}

fn check_interlock(interlock: Option<&Interlock>) -> Result<(), UrArmError> {
    match interlock.and_then(|veto| veto()) {
        Some(reason) => Err(UrArmError::Interlock(reason)),
        None => Ok(()),
    }
}

async fn upload(addr: SocketAddr, script: &str) -> Result<(), UrArmError> {
    let fail = |error| UrArmError::Upload { addr, error };
    let mut stream = tokio::time::timeout(Duration::from_secs(3), TcpStream::connect(addr))
        .await
        .map_err(|_| fail(std::io::Error::new(std::io::ErrorKind::TimedOut, "connect timed out")))?
        .map_err(fail)?;
    stream.write_all(script.as_bytes()).await.map_err(fail)?;
    // The controller answers nothing; closing the write side ends the script.
    stream.shutdown().await.map_err(fail)
}

/// Streams `points`, one per controller cycle, indexed by controller time so a late client skips rather than
/// stretches the trajectory; then holds the last target until the arm is within tolerance.
async fn stream(
    link: &mut Link,
    config: &UrArmConfig,
    patience: Duration,
    points: &[SetPoint],
    interlock: Option<&Interlock>,
) -> Result<(), UrArmError> {
    let (first, last) = (points[0].q, points[points.len() - 1].q);
    let state = link.fresh_state(patience).await?;
    check(&state, link.seq)?;
    check_interlock(interlock)?;
    let actual = joints(&state)?;
    if max_error(&actual, &first) > config.start_tolerance {
        return Err(UrArmError::NotAtStart { actual, start: first });
    }
    link.command(Command::Servoj, &first).await?;
    let t0 = state.timestamp.ok_or(UrArmError::MissingField("timestamp"))?;
    let span_s = points[points.len() - 1].t - points[0].t;
    loop {
        let state = link.next_state(patience).await?;
        check(&state, link.seq)?;
        check_interlock(interlock)?;
        let q = joints(&state)?;
        let elapsed = state.timestamp.ok_or(UrArmError::MissingField("timestamp"))? - t0;
        // The target for the coming cycle.
        let k = ((elapsed * config.frequency).round().max(0.0) as usize + 1).min(points.len() - 1);
        link.send(Command::Servoj, &points[k].q).await?;
        if k == points.len() - 1 {
            let error = max_error(&q, &last);
            if error <= config.arrival_tolerance {
                return link.command(Command::Idle, &last).await;
            }
            if elapsed - span_s > config.settle_timeout.as_secs_f64() {
                let ms = config.settle_timeout.as_millis();
                return Err(UrArmError::NotArrived { ms, error, tolerance: config.arrival_tolerance });
            }
        }
    }
}

impl Arm for UrArm {
    fn configuration(&mut self) -> Result<Joints, ArmError> {
        let link = connected(&mut self.link)?;
        if let Some(e) = link.client.lost() {
            return Err(lost(e).into());
        }
        let state = link.client.latest().ok_or(UrArmError::MissingField("actual_q"))?;
        Ok(joints(&state)?)
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        Ok(self.run_span(trajectory, span)?)
    }
}

impl Drop for UrArm {
    fn drop(&mut self) {
        // The client's sockets go while the runtime still runs; then the runtime thread ends.
        drop(self.link.take());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> ArmLimits {
        ArmLimits { lower: [-1.0; 6], upper: [1.0; 6], velocity: [1.0; 6] }
    }

    fn points(qs: &[[f64; 6]]) -> Vec<SetPoint> {
        qs.iter().enumerate().map(|(i, q)| SetPoint { t: i as f64 * 0.01, q: *q }).collect()
    }

    #[test]
    fn validation_names_nan_limit_and_jump() {
        let ok = points(&[[0.0; 6], [0.01; 6], [0.02; 6]]);
        validate_set_points(&ok, &limits(), 1.05).unwrap();
        let mut nan = ok.clone();
        nan[1].q[2] = f64::NAN;
        assert!(matches!(validate_set_points(&nan, &limits(), 1.05), Err(UrArmError::NonFinite { joint: 2, .. })));
        let mut out = ok.clone();
        out[2].q[5] = 1.5;
        assert!(matches!(validate_set_points(&out, &limits(), 1.05), Err(UrArmError::OutOfLimits { joint: 5, .. })));
        let mut jump = ok;
        jump[2].q[0] = 0.05;
        let e = validate_set_points(&jump, &limits(), 1.05).unwrap_err();
        assert!(matches!(e, UrArmError::Jump { joint: 0, .. }), "{e}");
        assert!(e.to_string().contains("joint 1 steps 0.0400 rad"), "{e}");
    }

    #[test]
    fn a_fault_keeps_its_reason_at_the_port() {
        let e: ArmError = UrArmError::ProtectiveStop(3).into();
        assert!(e.to_string().contains("protective stop"), "{e}");
    }
}
