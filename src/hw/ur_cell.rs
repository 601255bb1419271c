//! `binpick cell`: one scene of the trial protocol on the real UR5 cell, logged as `binpick
//! trials` logs (`cell::scene_run`). The cell is opened as every real-cell command opens it
//! (`hw::real_cell`: the config, the controller's address from `--host` or `controller.host`,
//! the confirmation, power-on, the arm behind the safety wrapper).
//!
//! - `--dry-run` connects nothing that moves: it captures with the scanner adapter, reads the
//!   arm's joints over RTDE when the controller answers (outputs only; no program, no inputs)
//!   or takes home, and runs one attempt over a recording arm (`cell::scene_run::dry_run`).
//! - Otherwise it refuses a stop or an arm away from home before anything is sent (reading the
//!   arm's state, outputs only), prints what will run and waits for `y` on stdin (unless
//!   `--yes`), powers the arm on and releases the brakes through the dashboard only when
//!   `controller.power_on` says so, and never unlocks a protective stop.
//! - The arm runs behind `cell::safety::SafeArm`; the planner plans at the speed cap; the
//!   gripper's fault watch stops the arm when the gripper faults during a motion.
//! - The referee is the operator (`cell::operator`); with `--yes`, the gripper's account.

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::sync::Arc;

use serde::Serialize;

use crate::cell::Pictures;
use crate::cell::attempt::{AttemptPorts, AttemptSetup};
use crate::cell::operator::{OperatorReferee, WitnessGripper};
use crate::cell::predictors::{PredictorFactory, PredictorKind};
use crate::cell::safety::SafetyLimits;
use crate::cell::scene_run::{dry_run, run_cell_scene};
use crate::cell::trial_log::{FileDisk, LogDisk};
use crate::cell::trials::TrialPorts;
use crate::cell::{Arm, Gripper};
use crate::config::CellConfig;
use crate::hw::ply_scanner::ScannerAdapter;
use crate::hw::real_cell::{
    Controller, DRY_RUN_RTDE_TIMEOUT, RealCell, RealCellConfig, RealCellError, away_from_home, check_home, confirm,
};
use crate::hw::robotiq_gripper::{FAULT_WATCH_PERIOD, RobotiqGripper};
use crate::robot::plan::PickPlanner;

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
    /// The run folder: the attempt log, the pictures, the report.
    pub out: PathBuf,
    /// Which grasp predictor proposes the grasps.
    pub predictor: PredictorKind,
    /// With `--predictor command`: the command line (see `binpick trials --help`).
    pub command: Option<String>,
    /// With `--predictor granet`: the model folder (default: models/granet-6k-tuned).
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

/// What a run will do, shown before the operator confirms it.
fn what_will_run(
    options: &CellOptions,
    controller: &Controller,
    config: &RealCellConfig,
    cell: &CellConfig,
    predictor: &str,
    seed: u64,
) -> String {
    let w = &config.safety.workspace;
    format!(
        "binpick cell: the real UR5 cell\n\
         {}\
         \x20 speed cap   {:.0} % of the joint speed limits (planned at the cap; faster trajectories are refused)\n\
         \x20 workspace   TCP in x [{}, {}], y [{}, {}], z [{}, {}] m\n\
         \x20 scene       {} with {}, seed {seed}, at most {} attempts\n\
         \x20 predictor   {}\n\
         \x20 referee     {}\n\
         \x20 log         {} (appends a scene run)\n",
        controller.describe(),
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
    run_logging_to(options, input, output, pictures, predictors, Arc::new(FileDisk))
}

/// [`run`], appending the run directory's lines through `disk` (the fault matrix's disk that
/// fills up).
pub fn run_logging_to(
    options: &CellOptions,
    input: &mut dyn BufRead,
    output: &mut dyn Write,
    pictures: &dyn Pictures,
    predictors: &dyn PredictorFactory,
    disk: Arc<dyn LogDisk>,
) -> Result<String, RealCellError> {
    if options.yes && options.objects.is_none() && !options.dry_run {
        return Err(RealCellError::Options("--yes needs --objects: nobody is there to count them".into()));
    }
    let (RealCell { config, cell, .. }, controller) =
        RealCell::open(options.config.as_deref(), options.host.as_deref())?;
    let predictor = predictors
        .make(options.predictor, options.command.as_deref(), options.model.as_deref())
        .map_err(|e| RealCellError::Options(e.to_string()))?;
    let planned_cell = config.safety.plan_at_cap(&cell);
    let planner = PickPlanner::new(&planned_cell).map_err(|e| RealCellError::Setup(e.into()))?;
    let setup = AttemptSetup::from_cell(&planned_cell, &planner)?;
    let limits = SafetyLimits::new(planner.model(), config.safety);
    limits.check_cell(&cell)?;
    let seed = options.seed.unwrap_or(cell.seeds.scenes);
    let home = cell.robot.home_deg.map(f64::to_radians);

    if options.dry_run {
        let mut scanner = ScannerAdapter::new(&config.scanner)?;
        let (start, from) = match controller.read_joints(DRY_RUN_RTDE_TIMEOUT) {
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

    // A stop or an arm left away from home (a fault in the last run) refuses before anything
    // is sent; the arm is checked again once connected, before the gripper is touched.
    controller.preflight(&home)?;
    let summary = what_will_run(options, &controller, &config, &cell, predictor.name(), seed);
    if !confirm(&summary, options.yes, input, output)? {
        return Ok("not started\n".into());
    }
    let mut arm = controller.connect_arm(planner.model(), limits)?;
    check_home(&arm.configuration()?, &home)?;
    let mut scanner = ScannerAdapter::new(&config.scanner)?;
    let mut robotiq = RobotiqGripper::connect(controller.gripper()?, &config.gripper)?;
    // A gripper fault while the arm moves (nothing asks the gripper then) stops the arm.
    let watch = robotiq.fault_watch(FAULT_WATCH_PERIOD)?;
    arm.inner_mut().set_interlock(Box::new(move || watch.tripped()));
    robotiq.open()?;
    let mut gripper = WitnessGripper::new(robotiq);
    let answers = (!options.yes).then_some(input);
    let mut referee = OperatorReferee::new(answers, &mut *output, options.objects, gripper.account());
    let attempt =
        AttemptPorts { scanner: &mut scanner, predictor: predictor.as_ref(), arm: &mut arm, gripper: &mut gripper };
    let record = RunRecord { options, config: &config, planned_cell: &planned_cell };
    let ports = TrialPorts { attempt, referee: &mut referee };
    let (dir, scene) = (&options.out, &options.scene);
    let outcome = run_cell_scene(&setup, &planned_cell.trials, dir, scene, seed, ports, &record, pictures, disk)?;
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
