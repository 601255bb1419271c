//! `binpick cell`: the real UR5 cell. Loads `config/ur5_cell.yaml` (the controller's address
//! and ports, the safety limits, the Robotiq and scanner adapters' configs, and the cell
//! geometry file it names), builds the real adapters behind the cell's ports, and runs one
//! scene of the trial protocol with `cell::scene_run`, logging as `binpick trials` does.
//!
//! - `--dry-run` connects nothing that moves: it captures with the scanner adapter, reads the
//!   arm's joints over RTDE when the controller answers (outputs only; no program, no inputs)
//!   or takes home, and runs one attempt over a recording arm (`cell::scene_run::dry_run`).
//! - Otherwise it prints what will run and waits for `y` on stdin (unless `--yes`), powers the
//!   arm on and releases the brakes through the dashboard only when `controller.power_on`
//!   says so, and never unlocks a protective stop: connecting during one is an error.
//! - The arm runs behind `cell::safety::SafeArm`; the planner plans at the speed cap.
//! - The referee is the operator (`cell::operator`); with `--yes`, the gripper's account.

use std::io::{BufRead, Write};
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::cell::Gripper;
use crate::cell::Pictures;
use crate::cell::attempt::{AttemptPorts, AttemptSetup};
use crate::cell::operator::{OperatorReferee, WitnessGripper};
use crate::cell::predictors::{PredictorFactory, PredictorKind};
use crate::cell::safety::{SafeArm, SafetyConfig, SafetyError, SafetyLimits};
use crate::cell::scene_run::{CellRunError, dry_run, run_cell_scene};
use crate::cell::trials::TrialPorts;
use crate::cell::{Arm, ArmError, GripperError, ScannerError};
use crate::config::{CellConfig, ConfigError, ConfigFile, Invalid, in_range, project_file, resolve};
use crate::hw::dashboard::{DashboardClient, DashboardError};
use crate::hw::ply_scanner::{ScannerAdapter, ScannerAdapterConfig};
use crate::hw::robotiq_gripper::{RobotiqGripper, RobotiqGripperConfig};
use crate::hw::rtde::{ClientConfig, RobotMode, RtdeClient, SafetyMode};
use crate::hw::ur_arm::{ArmLimits, UrArm, UrArmConfig, UrArmError};
use crate::hw::urscript::ProgramParams;
use crate::robot::plan::PickPlanner;
use crate::robot::timing::Joints;

/// How far (rad, any joint) the arm may stand from the cell's home when a run starts.
const HOME_TOLERANCE: f64 = 0.02;
/// How long the dry run waits for the controller's joints before planning from home.
const DRY_RUN_RTDE_TIMEOUT: Duration = Duration::from_secs(2);
/// How long power-on and brake release may take.
const POWER_TIMEOUT: Duration = Duration::from_secs(60);

/// `config/ur5_cell.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealCellConfig {
    /// The cell config (`CellConfig`, like `config/sim.yaml`: table, bin, drop zone, robot,
    /// gripper geometry, grasping, trial protocol), relative to this file.
    pub cell: PathBuf,
    pub controller: ControllerConfig,
    pub safety: SafetyConfig,
    pub gripper: RobotiqGripperConfig,
    pub scanner: ScannerAdapterConfig,
}

/// Where the UR controller is and how to drive it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Host name or IP address of the controller.
    pub host: String,
    /// RTDE (30004), secondary interface (30002), dashboard (29999), Robotiq URCap socket (63352).
    pub rtde_port: u16,
    pub secondary_port: u16,
    pub dashboard_port: u16,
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

impl ControllerConfig {
    fn addr(&self, port: u16) -> Result<SocketAddr, RealCellError> {
        let fail = |error: String| RealCellError::Address { host: self.host.clone(), port, error };
        (self.host.as_str(), port)
            .to_socket_addrs()
            .map_err(|e| fail(e.to_string()))?
            .next()
            .ok_or_else(|| fail("no address".into()))
    }
}

/// A section's own error, with the section's name in front of the field.
fn within(section: &str, result: Result<(), Invalid>) -> Result<(), Invalid> {
    result.map_err(|i| Invalid { field: format!("{section}.{}", i.field), ..i })
}

impl ConfigFile for RealCellConfig {
    fn resolve_paths(&mut self, base: &Path) {
        resolve(base, &mut self.cell);
        self.scanner.resolve_paths(base);
    }

    fn validate(&self) -> Result<(), Invalid> {
        let c = &self.controller;
        if c.host.trim().is_empty() || c.host.contains(char::is_whitespace) {
            return Err(Invalid::new("controller.host", &c.host, "must be a host name or an IP address"));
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
    pub path: PathBuf,
    pub config: RealCellConfig,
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
}

#[derive(Debug, thiserror::Error)]
pub enum RealCellError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{0}")]
    Options(String),
    #[error("{0}")]
    Setup(String),
    #[error("the cell does not fit the safety workspace: {0}")]
    Safety(#[from] SafetyError),
    #[error("{host}:{port}: {error}")]
    Address { host: String, port: u16, error: String },
    #[error("dashboard: {0}")]
    Dashboard(#[from] DashboardError),
    #[error("{0}")]
    NotReady(String),
    #[error("arm: {0}")]
    Arm(#[from] UrArmError),
    #[error("arm: {0}")]
    ArmPort(#[from] ArmError),
    #[error("gripper: {0}")]
    Gripper(#[from] GripperError),
    #[error("scanner: {0}")]
    Scanner(#[from] ScannerError),
    #[error(transparent)]
    Run(#[from] CellRunError),
    #[error("the arm stands at {actual_deg:?} deg, not at the cell's home {home_deg:?} deg: move it home first")]
    NotAtHome { actual_deg: Joints, home_deg: Joints },
    #[error("terminal: {0}")]
    Terminal(std::io::Error),
    #[error("starting a runtime: {0}")]
    Runtime(std::io::Error),
}

/// The options of a real-cell run (`binpick cell`), recorded in `cell_runs.jsonl`.
#[derive(Debug, Clone, Serialize)]
pub struct CellOptions {
    /// Real-cell config (default: config/ur5_cell.yaml).
    pub config: Option<PathBuf>,
    /// Controller host, instead of the config's `controller.host`.
    pub host: Option<String>,
    /// Capture, predict, filter and plan one attempt; write dry-run.png and dry-run.json into
    /// --out; move nothing.
    pub dry_run: bool,
    /// Start without asking, and take the gripper's account of every attempt as the referee's
    /// answer (needs --objects).
    pub yes: bool,
    pub out: PathBuf,
    pub predictor: PredictorKind,
    /// With `--predictor command`: the command line (see `binpick trials --help`).
    pub command: Option<String>,
    /// With `--predictor granet`: the model folder (default: models/granet-cpu).
    pub model: Option<PathBuf>,
    /// The scene's name in the log.
    pub scene: String,
    /// Objects in the bin at the start (default: asked).
    pub objects: Option<usize>,
    /// Seed of the workspace samples (default: the cell config's seeds.scenes).
    pub seed: Option<u64>,
}

/// What `cell_runs.jsonl` records of a run.
#[derive(Serialize)]
struct RunRecord<'a> {
    options: &'a CellOptions,
    config: &'a RealCellConfig,
    /// The cell as planned: robot limits at the speed cap.
    planned_cell: &'a CellConfig,
}

fn away_from_home(q: &Joints, home: &Joints) -> bool {
    q.iter().zip(home).any(|(a, h)| (a - h).abs() > HOME_TOLERANCE)
}

fn runtime() -> Result<tokio::runtime::Runtime, RealCellError> {
    tokio::runtime::Builder::new_current_thread().enable_all().build().map_err(RealCellError::Runtime)
}

/// The arm's joints over RTDE, reading outputs only (nothing that moves).
pub fn read_joints(addr: SocketAddr, frequency: f64, timeout: Duration) -> Result<Joints, String> {
    let read = async {
        let config = ClientConfig { connect_timeout: timeout, ..ClientConfig::default() };
        let mut client = RtdeClient::connect(addr, config).await.map_err(|e| e.to_string())?;
        client.setup_outputs(&["actual_q"], frequency).await.map_err(|e| e.to_string())?;
        client.start().await.map_err(|e| e.to_string())?;
        let state = client.next_state().await.map_err(|e| e.to_string())?;
        state.actual_q.ok_or_else(|| "no actual_q in the robot state".to_string())
    };
    let runtime = runtime().map_err(|e| e.to_string())?;
    runtime.block_on(async { tokio::time::timeout(timeout, read).await.unwrap_or_else(|_| Err("timed out".into())) })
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

fn ask_yes(input: &mut dyn BufRead, output: &mut dyn Write) -> Result<bool, RealCellError> {
    write!(output, "The arm will move. Keep the emergency stop at hand. Type y to start: ")
        .and_then(|()| output.flush())
        .map_err(RealCellError::Terminal)?;
    let mut line = String::new();
    input.read_line(&mut line).map_err(RealCellError::Terminal)?;
    Ok(line.trim().eq_ignore_ascii_case("y"))
}

/// What a run will do, shown before the operator confirms it.
fn what_will_run(
    options: &CellOptions,
    config: &RealCellConfig,
    cell: &CellConfig,
    predictor: &str,
    seed: u64,
) -> String {
    let (controller, w) = (&config.controller, &config.safety.workspace);
    format!(
        "binpick cell: the real UR5 cell\n\
         \x20 controller  {} (RTDE {}, secondary {}, dashboard {}, gripper {}), {} Hz\n\
         \x20 power on    {}\n\
         \x20 speed cap   {:.0} % of the joint speed limits (planned at the cap; faster trajectories are refused)\n\
         \x20 workspace   TCP in x [{}, {}], y [{}, {}], z [{}, {}] m\n\
         \x20 scene       {} with {}, seed {seed}, at most {} attempts\n\
         \x20 predictor   {}\n\
         \x20 referee     {}\n\
         \x20 log         {} (appends a scene run)\n",
        controller.host,
        controller.rtde_port,
        controller.secondary_port,
        controller.dashboard_port,
        controller.gripper_port,
        controller.frequency,
        if controller.power_on { "yes, through the dashboard" } else { "no: the arm must be powered, brakes released" },
        config.safety.max_speed_fraction * 100.0,
        w.min[0],
        w.max[0],
        w.min[1],
        w.max[1],
        w.min[2],
        w.max[2],
        options.scene,
        options.objects.map_or_else(|| "the objects you count".into(), |n| format!("{n} objects")),
        cell.trials.max_attempts,
        predictor,
        if options.yes { "the gripper's account (--yes)" } else { "you, after every attempt" },
        options.out.display(),
    )
}

/// `binpick cell`: returns the summary to print. Questions go to `output`, answers come from
/// `input` (stdin and stdout for the binary).
pub fn run(
    options: &CellOptions,
    input: &mut dyn BufRead,
    output: &mut dyn Write,
    pictures: &dyn Pictures,
    predictors: &dyn PredictorFactory,
) -> Result<String, RealCellError> {
    let path = options.config.clone().unwrap_or_else(|| project_file("config/ur5_cell.yaml"));
    let RealCell { mut config, cell, .. } = RealCell::load(&path)?;
    if let Some(host) = &options.host {
        config.controller.host = host.clone();
    }
    if options.yes && options.objects.is_none() && !options.dry_run {
        return Err(RealCellError::Options("--yes needs --objects: nobody is there to count them".into()));
    }
    let predictor = predictors
        .make(options.predictor, options.command.as_deref(), options.model.as_deref())
        .map_err(|e| RealCellError::Options(e.to_string()))?;
    let planned_cell = config.safety.plan_at_cap(&cell);
    let planner = PickPlanner::new(&planned_cell).map_err(|e| RealCellError::Setup(e.to_string()))?;
    let setup = AttemptSetup::from_cell(&planned_cell, &planner)?;
    let limits = SafetyLimits::new(planner.model(), config.safety);
    limits.check_cell(&cell)?;
    let seed = options.seed.unwrap_or(cell.seeds.scenes);
    let controller = &config.controller;
    let home = cell.robot.home_deg.map(f64::to_radians);

    if options.dry_run {
        let mut scanner = ScannerAdapter::new(&config.scanner)?;
        let (start, from) =
            match read_joints(controller.addr(controller.rtde_port)?, controller.frequency, DRY_RUN_RTDE_TIMEOUT) {
                Ok(q) => (q, format!("the arm's joints, read from {}", controller.host)),
                Err(e) => (home, format!("home: the controller at {} did not answer: {e}", controller.host)),
            };
        let scene = (options.scene.as_str(), seed);
        let run =
            dry_run(&setup, &mut scanner, predictor.as_ref(), &limits, start, &from, scene, &options.out, pictures)?;
        let files: Vec<String> = run.files.iter().map(|p| p.display().to_string()).collect();
        let away = if away_from_home(&start, &home) {
            "the arm is not at home: a real run would refuse to start\n"
        } else {
            ""
        };
        return Ok(format!("{}{away}wrote {}\n", run.describe(), files.join(", ")));
    }

    let summary = what_will_run(options, &config, &cell, predictor.name(), seed);
    output.write_all(summary.as_bytes()).map_err(RealCellError::Terminal)?;
    if !options.yes && !ask_yes(input, output)? {
        return Ok("not started\n".into());
    }

    if controller.power_on {
        power_on(controller.addr(controller.dashboard_port)?)?;
    }
    let mut scanner = ScannerAdapter::new(&config.scanner)?;
    let mut robotiq = RobotiqGripper::connect(controller.addr(controller.gripper_port)?, &config.gripper)?;
    let arm = UrArm::connect(UrArmConfig {
        frequency: controller.frequency,
        client: ClientConfig { lost_after_periods: controller.lost_after_periods, ..ClientConfig::default() },
        program: ProgramParams { watchdog_s: controller.watchdog_s, ..ProgramParams::default() },
        ..UrArmConfig::new(
            controller.addr(controller.rtde_port)?,
            controller.addr(controller.secondary_port)?,
            ArmLimits::from_model(planner.model()),
        )
    })?;
    let mut arm = SafeArm::new(arm, limits);
    let actual = arm.configuration()?;
    if away_from_home(&actual, &home) {
        let deg = |q: Joints| q.map(|v| (v.to_degrees() * 10.0).round() / 10.0);
        return Err(RealCellError::NotAtHome { actual_deg: deg(actual), home_deg: deg(home) });
    }
    robotiq.open()?;
    let mut gripper = WitnessGripper::new(robotiq);
    let answers = (!options.yes).then_some(input);
    let mut referee = OperatorReferee::new(answers, &mut *output, options.objects, gripper.account());
    let attempt =
        AttemptPorts { scanner: &mut scanner, predictor: predictor.as_ref(), arm: &mut arm, gripper: &mut gripper };
    let record = RunRecord { options, config: &config, planned_cell: &planned_cell };
    let ports = TrialPorts { attempt, referee: &mut referee };
    let outcome =
        run_cell_scene(&setup, &planned_cell.trials, &options.out, &options.scene, seed, ports, &record, pictures)?;
    let r = &outcome.result;
    let mut text = format!(
        "{}\n\nscene `{}`: {} attempts, {} successes, {} of {} objects removed; ended by {:?}\n",
        outcome.summary, r.run.scene, r.attempts, r.successes, r.removed, r.objects, r.ended_by
    );
    if let Some(fault) = &outcome.fault {
        text += &format!("halted: {fault}\n");
    }
    text += &format!("run directory {}\n", options.out.display());
    Ok(text)
}
