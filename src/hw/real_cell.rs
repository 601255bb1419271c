//! The real UR5 cell as `binpick cell` and `binpick cell calibrate` both open it: the config
//! (`config/ur5_cell.yaml`: the controller's address and ports, the safety limits, the Robotiq
//! and scanner adapters, the cell geometry file it names), the controller's address (`--host`
//! or `controller.host`; the shipped config names none, so nothing is contacted by accident),
//! reading the joints without moving anything, the operator's confirmation, power-on, and the
//! arm adapter behind the safety wrapper.

use std::io::{BufRead, Write};
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::cell::safety::{SafeArm, SafetyConfig, SafetyError, SafetyLimits};
use crate::cell::scene_run::CellRunError;
use crate::cell::{ArmError, GripperError, ScannerError};
use crate::config::{CellConfig, ConfigError, ConfigFile, Invalid, in_range, project_file, resolve};
use crate::hw::dashboard::{DashboardClient, DashboardError};
use crate::hw::ply_scanner::ScannerAdapterConfig;
use crate::hw::robotiq_gripper::RobotiqGripperConfig;
use crate::hw::rtde::{ClientConfig, RobotMode, RobotState, RtdeClient, RtdeError, SafetyMode};
use crate::hw::ur_arm::{ArmLimits, UrArm, UrArmConfig, UrArmError};
use crate::hw::urscript::ProgramParams;
use crate::robot::model::RobotModel;
use crate::robot::timing::Joints;

/// How far (rad, any joint) the arm may stand from the cell's home when a run starts.
pub const HOME_TOLERANCE: f64 = 0.02;
/// How long a dry run waits for the controller's joints before planning from home.
pub const DRY_RUN_RTDE_TIMEOUT: Duration = Duration::from_secs(2);
/// How long a run waits for the arm's state before it starts.
const PREFLIGHT_TIMEOUT: Duration = Duration::from_secs(3);
/// How long power-on and brake release may take.
const POWER_TIMEOUT: Duration = Duration::from_secs(60);

/// `config/ur5_cell.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealCellConfig {
    /// The cell config (`CellConfig`, like `config/sim.yaml`: table, bin, drop zone, robot,
    /// gripper geometry, grasping, trial protocol), relative to this file.
    pub cell: PathBuf,
    /// Where the UR controller is and how to drive it.
    pub controller: ControllerConfig,
    /// The limits every motion is checked against before it is sent.
    pub safety: SafetyConfig,
    /// The Robotiq 2F-85 adapter.
    pub gripper: RobotiqGripperConfig,
    /// The scanner adapter and its extrinsics.
    pub scanner: ScannerAdapterConfig,
}

/// Where the UR controller is and how to drive it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Host name or IP address of the controller; absent (or `null`) in the shipped config, so
    /// that a run needs `--host` or the user's own config to name one.
    #[serde(default)]
    pub host: Option<String>,
    /// RTDE port (30004 on a UR controller).
    pub rtde_port: u16,
    /// Secondary interface port, where the control program is uploaded (30002).
    pub secondary_port: u16,
    /// Dashboard server port (29999).
    pub dashboard_port: u16,
    /// Robotiq URCap socket port (63352).
    pub gripper_port: u16,
    /// Controller cycle (Hz): 125 on a CB3, 500 on an e-Series.
    pub frequency: f64,
    /// The control program stops the arm after this long (s) without the client's updates.
    pub watchdog_s: f64,
    /// The RTDE link counts as lost after this many periods without a package.
    pub lost_after_periods: u32,
    /// Power on and release the brakes through the dashboard before connecting.
    pub power_on: bool,
}

/// A section's own error, with the section's name in front of the field.
fn within(section: &str, result: Result<(), Invalid>) -> Result<(), Invalid> {
    result.map_err(|i| Invalid { field: format!("{section}.{}", i.field), ..i })
}

/// A host name or address a socket can be opened to (no blanks).
fn check_host(field: &str, host: &str) -> Result<(), Invalid> {
    if host.trim().is_empty() || host.contains(char::is_whitespace) {
        return Err(Invalid::new(field, host, "must be a host name or an IP address"));
    }
    Ok(())
}

impl ConfigFile for RealCellConfig {
    fn resolve_paths(&mut self, base: &Path) {
        resolve(base, &mut self.cell);
        self.scanner.resolve_paths(base);
    }

    fn validate(&self) -> Result<(), Invalid> {
        let c = &self.controller;
        if let Some(host) = &c.host {
            check_host("controller.host", host)?;
        }
        let ports = [
            ("controller.rtde_port", c.rtde_port),
            ("controller.secondary_port", c.secondary_port),
            ("controller.dashboard_port", c.dashboard_port),
            ("controller.gripper_port", c.gripper_port),
        ];
        for (i, (field, port)) in ports.iter().enumerate() {
            if *port == 0 || ports[..i].iter().any(|(_, p)| p == port) {
                return Err(Invalid::new(*field, port, "must be non-zero and differ from the other ports"));
            }
        }
        in_range("controller.frequency", c.frequency, 1.0, 500.0)?;
        in_range("controller.watchdog_s", c.watchdog_s, 0.02, 1.0)?;
        if !(1..=1000).contains(&c.lost_after_periods) {
            return Err(Invalid::new("controller.lost_after_periods", c.lost_after_periods, "must be 1..=1000"));
        }
        self.safety.validate("safety")?;
        within("gripper", self.gripper.validate())?;
        within("scanner", self.scanner.validate())
    }
}

/// The real cell's config and the cell config it names.
#[derive(Debug, Clone, PartialEq)]
pub struct RealCell {
    /// The real-cell config file loaded.
    pub path: PathBuf,
    /// Its contents, paths resolved.
    pub config: RealCellConfig,
    /// The cell config it names.
    pub cell: CellConfig,
}

impl RealCell {
    /// Loads and validates both files; errors name the file, the field and the value.
    pub fn load(path: &Path) -> Result<RealCell, ConfigError> {
        let config: RealCellConfig = crate::config::load(path)?;
        let cell = crate::config::load_cell(Some(&config.cell))?;
        let (stroke, opening) = (cell.gripper.stroke, config.gripper.opening_at_open);
        if (stroke - opening).abs() > 0.005 {
            return Err(ConfigError::Invalid {
                path: path.into(),
                field: "gripper.opening_at_open".into(),
                value: format!("{opening:?}"),
                reason: format!("differs from the stroke {stroke} m of {}", config.cell.display()),
            });
        }
        let (scanner, extrinsics) = (cell.scanner.pose.xyz, config.scanner.scanner_to_base.xyz);
        if (0..3).map(|i| (scanner[i] - extrinsics[i]).powi(2)).sum::<f64>().sqrt() > 0.05 {
            // The planner keeps the arm off the housing at the cell's scanner pose.
            tracing::warn!(
                ?scanner,
                ?extrinsics,
                "the cell's scanner.pose is not where the extrinsics put the scanner"
            );
        }
        Ok(RealCell { path: path.into(), config, cell })
    }

    /// Loads the config (default `config/ur5_cell.yaml`) and settles the controller's address:
    /// `host` (from `--host`) or the config's `controller.host`, else [`RealCellError::NoHost`]
    /// before anything is contacted. The address chosen is written into the config's
    /// `controller.host`, so what is recorded of a run names it.
    pub fn open(path: Option<&Path>, host: Option<&str>) -> Result<(RealCell, Controller), RealCellError> {
        let path = path.map_or_else(|| project_file("config/ur5_cell.yaml"), Path::to_path_buf);
        let mut real = RealCell::load(&path)?;
        if let Some(host) = host {
            check_host("--host", host).map_err(|i| RealCellError::Options(i.to_string()))?;
            real.config.controller.host = Some(host.to_string());
        }
        let Some(host) = real.config.controller.host.clone() else {
            return Err(RealCellError::NoHost { path });
        };
        let controller = Controller { host, config: real.config.controller.clone() };
        Ok((real, controller))
    }
}

/// The controller of a run: its address, settled by [`RealCell::open`], and the config's ports.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// Host name or IP address of the controller.
    pub host: String,
    /// Its ports and driving parameters.
    pub config: ControllerConfig,
}

impl Controller {
    fn addr(&self, port: u16) -> Result<SocketAddr, RealCellError> {
        let fail = |error: String| RealCellError::Address { host: self.host.clone(), port, error };
        (self.host.as_str(), port)
            .to_socket_addrs()
            .map_err(|e| fail(e.to_string()))?
            .next()
            .ok_or_else(|| fail("no address".into()))
    }

    /// The RTDE interface.
    pub fn rtde(&self) -> Result<SocketAddr, RealCellError> {
        self.addr(self.config.rtde_port)
    }

    /// The Robotiq URCap socket.
    pub fn gripper(&self) -> Result<SocketAddr, RealCellError> {
        self.addr(self.config.gripper_port)
    }

    /// The arm's joints, reading RTDE outputs only (no program, no inputs: nothing moves).
    pub fn read_joints(&self, timeout: Duration) -> Result<Joints, RealCellError> {
        read_joints(self.rtde()?, self.config.frequency, timeout)
    }

    /// Before anything is sent: reads the arm's state (RTDE outputs only) and refuses a
    /// protective or emergency stop (naming it: only the operator clears one, at the pendant),
    /// then an arm away from `home`. So a run after a fault refuses before it uploads, powers
    /// on or touches the gripper.
    pub fn preflight(&self, home: &Joints) -> Result<(), RealCellError> {
        let fail =
            |e: RealCellError| RealCellError::NotReady(format!("reading the arm's state from {}: {e}", self.host));
        let outputs = ["actual_q", "safety_mode", "safety_status_bits"];
        let state =
            read_state(self.rtde().map_err(fail)?, self.config.frequency, PREFLIGHT_TIMEOUT, &outputs).map_err(fail)?;
        let q = state.actual_q.ok_or_else(|| fail(RealCellError::MissingOutput { name: "actual_q" }))?;
        if state.is_emergency_stopped() || state.is_protective_stopped() {
            let which = if state.is_emergency_stopped() { "an emergency stop" } else { "a protective stop" };
            return Err(RealCellError::NotReady(format!(
                "the arm is in {which} (safety mode {}): clear it at the teach pendant (binpick never unlocks a stop)",
                state.safety_mode.map_or(0, SafetyMode::code)
            )));
        }
        check_home(&q, home)
    }

    /// The controller and power-on lines of what a run will do.
    pub fn describe(&self) -> String {
        let c = &self.config;
        format!(
            "\x20 controller  {} (RTDE {}, secondary {}, dashboard {}, gripper {}), {} Hz\n\
             \x20 power on    {}\n",
            self.host,
            c.rtde_port,
            c.secondary_port,
            c.dashboard_port,
            c.gripper_port,
            c.frequency,
            if c.power_on { "yes, through the dashboard" } else { "no: the arm must be powered, brakes released" },
        )
    }

    /// Powers the arm on when `controller.power_on` says so, connects the arm adapter (which
    /// uploads the control program) and puts it behind the safety limits.
    pub fn connect_arm<'m>(
        &self,
        model: &RobotModel,
        limits: SafetyLimits<'m>,
    ) -> Result<SafeArm<'m, UrArm>, RealCellError> {
        let c = &self.config;
        if c.power_on {
            power_on(self.addr(c.dashboard_port)?)?;
        }
        let arm = UrArm::connect(UrArmConfig {
            frequency: c.frequency,
            client: ClientConfig { lost_after_periods: c.lost_after_periods, ..ClientConfig::default() },
            program: ProgramParams { watchdog_s: c.watchdog_s, ..ProgramParams::default() },
            ..UrArmConfig::new(self.rtde()?, self.addr(c.secondary_port)?, ArmLimits::from_model(model))
        })?;
        Ok(SafeArm::new(arm, limits))
    }
}

/// Everything that stops a real-cell command. The errors of the ports and the calibration
/// say what failed themselves (`scanner fault: ..`, `pose 3: arm fault: ..`); the others get
/// a prefix, and carry no source so that a printed chain does not repeat them.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RealCellError {
    /// A config file is missing, unreadable or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Neither `--host` nor `controller.host` names the controller; nothing was contacted.
    #[error(
        "{path} names no controller: pass --host HOST, or set controller.host to the controller's \
         host name or IP address in your copy of the config (--config FILE); the shipped config names none"
    )]
    NoHost {
        /// The real-cell config loaded.
        path: PathBuf,
    },
    /// A command-line option is invalid (or invalid with the others).
    #[error("{0}")]
    Options(String),
    /// The planner or the robot model could not be built from the config, or a record could
    /// not be encoded: its own error.
    #[error(transparent)]
    Setup(Box<dyn std::error::Error + Send + Sync>),
    /// The cell's geometry does not fit the safety workspace.
    #[error("the cell does not fit the safety workspace: {0}")]
    Safety(SafetyError),
    /// The controller's host and port do not resolve to an address.
    #[error("{host}:{port}: {error}")]
    Address {
        /// The controller's host.
        host: String,
        /// The port asked for.
        port: u16,
        /// Why it did not resolve.
        error: String,
    },
    /// Powering on through the dashboard failed.
    #[error("dashboard: {0}")]
    Dashboard(DashboardError),
    /// The arm is not ready to run: stopped, unpowered, or its state could not be read.
    #[error("{0}")]
    NotReady(String),
    /// Reading the robot state over RTDE failed.
    #[error(transparent)]
    Rtde(#[from] RtdeError),
    /// No robot state arrived over RTDE within the timeout.
    #[error("no robot state within {ms} ms")]
    StateTimeout {
        /// The timeout, milliseconds.
        ms: u64,
    },
    /// The robot state lacks an output it was asked for.
    #[error("no {name} in the robot state")]
    MissingOutput {
        /// The RTDE output name.
        name: &'static str,
    },
    /// Connecting the arm adapter (program upload, RTDE setup) failed.
    #[error("arm: {0}")]
    Arm(UrArmError),
    /// The arm failed while a command drove it.
    #[error(transparent)]
    ArmPort(#[from] ArmError),
    /// The gripper failed.
    #[error(transparent)]
    Gripper(#[from] GripperError),
    /// The scanner failed.
    #[error(transparent)]
    Scanner(#[from] ScannerError),
    /// The pick loop stopped.
    #[error(transparent)]
    Run(#[from] CellRunError),
    /// The calibration failed. Boxed: a calibration error carries joint vectors, and this type travels in every
    /// result.
    #[error(transparent)]
    Calib(Box<crate::calib::CalibError>),
    /// A planned calibration move breaks the safety limits; nothing moved.
    #[error("move {index} of the calibration is refused by the safety limits: {error}")]
    MoveRefused {
        /// The move's index in the plan.
        index: usize,
        /// The limit it breaks.
        error: SafetyError,
    },
    /// Writing the calibrated extrinsics into the config failed; the config is untouched.
    #[error("updating {path}: {reason}; nothing written, paste the line by hand")]
    UpdateConfig {
        /// The config file.
        path: PathBuf,
        /// Why it could not be updated.
        reason: String,
    },
    /// An output folder could not be created.
    #[error("creating {path}: {error}")]
    Create {
        /// The folder.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// An output file could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    /// The arm is farther than [`HOME_TOLERANCE`] from the cell's home on some joint.
    #[error("the arm stands at {actual_deg:?} deg, not at the cell's home {home_deg:?} deg: move it home first")]
    NotAtHome {
        /// The arm's joints (degrees, one decimal).
        actual_deg: Joints,
        /// The cell's home (degrees, one decimal).
        home_deg: Joints,
    },
    /// Reading the operator's answer or writing to the terminal failed.
    #[error("terminal: {0}")]
    Terminal(std::io::Error),
    /// The tokio runtime could not be started.
    #[error("starting a runtime: {0}")]
    Runtime(std::io::Error),
}

impl From<SafetyError> for RealCellError {
    fn from(e: SafetyError) -> Self {
        RealCellError::Safety(e)
    }
}

impl From<DashboardError> for RealCellError {
    fn from(e: DashboardError) -> Self {
        RealCellError::Dashboard(e)
    }
}

impl From<crate::calib::CalibError> for RealCellError {
    fn from(e: crate::calib::CalibError) -> Self {
        RealCellError::Calib(Box::new(e))
    }
}

impl From<UrArmError> for RealCellError {
    fn from(e: UrArmError) -> Self {
        RealCellError::Arm(e)
    }
}

/// Whether `q` stands farther than [`HOME_TOLERANCE`] from `home` on any joint.
pub fn away_from_home(q: &Joints, home: &Joints) -> bool {
    q.iter().zip(home).any(|(a, h)| (a - h).abs() > HOME_TOLERANCE)
}

/// Refuses joints `q` farther than [`HOME_TOLERANCE`] from `home` (a run starts at home).
pub fn check_home(q: &Joints, home: &Joints) -> Result<(), RealCellError> {
    if away_from_home(q, home) {
        let deg = |q: Joints| q.map(|v| (v.to_degrees() * 10.0).round() / 10.0);
        return Err(RealCellError::NotAtHome { actual_deg: deg(*q), home_deg: deg(*home) });
    }
    Ok(())
}

fn runtime() -> Result<tokio::runtime::Runtime, RealCellError> {
    tokio::runtime::Builder::new_current_thread().enable_all().build().map_err(RealCellError::Runtime)
}

/// The arm's joints over RTDE, reading outputs only (nothing that moves).
pub fn read_joints(addr: SocketAddr, frequency: f64, timeout: Duration) -> Result<Joints, RealCellError> {
    let state = read_state(addr, frequency, timeout, &["actual_q"])?;
    state.actual_q.ok_or(RealCellError::MissingOutput { name: "actual_q" })
}

/// One robot state with `outputs` over RTDE, reading outputs only (nothing that moves).
pub fn read_state(
    addr: SocketAddr,
    frequency: f64,
    timeout: Duration,
    outputs: &[&str],
) -> Result<RobotState, RealCellError> {
    let read = async {
        let config = ClientConfig { connect_timeout: timeout, ..ClientConfig::default() };
        let mut client = RtdeClient::connect(addr, config).await?;
        client.setup_outputs(outputs, frequency).await?;
        client.start().await?;
        Ok::<_, RealCellError>(client.next_state().await?)
    };
    let timed_out = || RealCellError::StateTimeout { ms: timeout.as_millis() as u64 };
    runtime()?.block_on(async { tokio::time::timeout(timeout, read).await.unwrap_or_else(|_| Err(timed_out())) })
}

/// Powers on and releases the brakes, waiting for each; refuses during a protective or
/// emergency stop (clearing one is the operator's decision, at the pendant).
fn power_on(addr: SocketAddr) -> Result<(), RealCellError> {
    runtime()?.block_on(async {
        let mut dashboard = DashboardClient::connect(addr, Duration::from_secs(3)).await?;
        let safety = dashboard.safety_status().await?;
        if !matches!(safety, SafetyMode::Normal | SafetyMode::Reduced) {
            return Err(RealCellError::NotReady(format!(
                "safety status {safety:?}: clear it at the teach pendant (binpick never unlocks a protective stop)"
            )));
        }
        for (command, wanted) in [("power on", RobotMode::Idle), ("brake release", RobotMode::Running)] {
            let mode = dashboard.robot_mode().await?;
            if mode == RobotMode::Running {
                return Ok(());
            }
            if command == "power on" {
                dashboard.power_on().await?;
            } else {
                dashboard.brake_release().await?;
            }
            let begin = tokio::time::Instant::now();
            loop {
                let mode = dashboard.robot_mode().await?;
                if mode == wanted || mode == RobotMode::Running {
                    break;
                }
                if begin.elapsed() > POWER_TIMEOUT {
                    let s = POWER_TIMEOUT.as_secs();
                    return Err(RealCellError::NotReady(format!(
                        "after `{command}` the robot is {mode:?} after {s} s"
                    )));
                }
                tokio::time::sleep(Duration::from_millis(200)).await;
            }
        }
        Ok(())
    })
}

/// Shows `summary`, then (unless `yes`) asks for `y` on `input`; whether to start.
pub fn confirm(
    summary: &str,
    yes: bool,
    input: &mut dyn BufRead,
    output: &mut dyn Write,
) -> Result<bool, RealCellError> {
    output.write_all(summary.as_bytes()).map_err(RealCellError::Terminal)?;
    if yes {
        return Ok(true);
    }
    write!(output, "The arm will move. Keep the emergency stop at hand. Type y to start: ")
        .and_then(|()| output.flush())
        .map_err(RealCellError::Terminal)?;
    let mut line = String::new();
    input.read_line(&mut line).map_err(RealCellError::Terminal)?;
    Ok(line.trim().eq_ignore_ascii_case("y"))
}
