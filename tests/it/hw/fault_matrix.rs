//! The fault matrix of the real-cell path (issue 18): `binpick cell` (`hw::ur_cell`, in process,
//! `--yes`) against the RTDE controller, dashboard and Robotiq emulators and a scanner command,
//! with one row per fault at each stage where it can happen. Every row checks four things:
//!
//! 1. the arm ends stopped: once the fault is visible to binpick (the first package, reply or
//!    silence that shows it; a gripper fault within 0.5 s), the controller receives no new
//!    motion command and at most the two servoj updates that answer packages sent before, no
//!    script; the gripper no move; the dashboard nothing; and the arm is at rest when the run
//!    returns;
//! 2. the reason is logged: the attempt's line and the summary name it (`cell_fault`), or, for
//!    the faults that end the run before or outside an attempt, the command's error does;
//! 3. no earlier log line is lost or changed: every log file of the run directory (which holds
//!    an earlier scene run) keeps its bytes as a prefix, after the fault and after the next run;
//! 4. the next run refuses or resumes as docs/cell.md says: a stop left locked, or an arm left
//!    away from home, is refused before anything is sent; otherwise a scene run is appended.
//!
//! `cargo test --release --test it fault_matrix -- --nocapture` prints the table (and writes it
//! to `target/tmp/fault-matrix.md`); `BINPICK_FAULT_WORKERS` sets how many rows run at once,
//! `BINPICK_FAULT_ROWS=<text>` runs the rows whose "fault at stage" contains the text.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use super::emulated_cell::{self, Controller, write_scan};
use binpick::cell::NoPictures;
use binpick::cell::predictors::{PredictorBuildError, PredictorFactory, PredictorKind};
use binpick::cell::trial_log::{FileDisk, LogDisk};
use binpick::config::load_cell;
use binpick::grasp::Grasp;
use binpick::grasp::predictor::{GraspPredictor, Observation, PredictError};
use binpick::hw::rtde::EmulatorConfig;
use binpick::hw::rtde::emulator::ur5_tcp_pose;
use binpick::hw::ur_cell::{CellOptions, run_logging_to};
use binpick::hw::urscript::Command;

/// Where in a run a fault happens: the stages of an attempt, and before and after one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Start,
    Capture,
    Predict,
    Plan,
    Approach,
    Close,
    Lift,
    Carry,
    Release,
    Log,
}

const STAGES: [Stage; 10] = [
    Stage::Start,
    Stage::Capture,
    Stage::Predict,
    Stage::Plan,
    Stage::Approach,
    Stage::Close,
    Stage::Lift,
    Stage::Carry,
    Stage::Release,
    Stage::Log,
];

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::Start => "start",
            Stage::Capture => "capture",
            Stage::Predict => "predict",
            Stage::Plan => "plan",
            Stage::Approach => "approach",
            Stage::Close => "close",
            Stage::Lift => "lift",
            Stage::Carry => "carry",
            Stage::Release => "release",
            Stage::Log => "log",
        }
    }

    /// When a fault at this stage is injected.
    fn when(self, fault: Fault) -> &'static str {
        match (self, fault) {
            (Stage::Start, _) => "before the run",
            (Stage::Capture, _) => "as the capture command starts",
            (Stage::Predict, _) => "as the predictor starts",
            (Stage::Plan, _) => "as the predictor returns (filter, NMS, planner next)",
            (Stage::Approach, _) => "the arm 0.02 rad from home",
            (Stage::Close, _) => "the close request at the gripper",
            (Stage::Lift, _) => "the flange 1 cm above where it closed",
            (Stage::Carry, _) => "the flange 10 cm across from where it closed",
            (Stage::Release, Fault::Watchdog) => "the return move 0.01 rad under way",
            (Stage::Release, _) => "the open request at the gripper",
            (Stage::Log, _) => "in the second attempt's line",
        }
    }
}

/// What goes wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fault {
    LinkLost,
    Stalled,
    ProtectiveStop,
    EmergencyStop,
    ProgramStopped,
    Watchdog,
    DashboardSilent,
    RobotiqFlt,
    RobotiqTimeout,
    ScannerFails,
    ScannerHangs,
    ScannerEmpty,
    ScannerNan,
    DiskFull,
}

const FAULTS: [Fault; 14] = [
    Fault::LinkLost,
    Fault::Stalled,
    Fault::ProtectiveStop,
    Fault::EmergencyStop,
    Fault::ProgramStopped,
    Fault::Watchdog,
    Fault::DashboardSilent,
    Fault::RobotiqFlt,
    Fault::RobotiqTimeout,
    Fault::ScannerFails,
    Fault::ScannerHangs,
    Fault::ScannerEmpty,
    Fault::ScannerNan,
    Fault::DiskFull,
];

/// How the next run must go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Next {
    /// It starts and appends a scene run.
    Resumes,
    /// It stops before anything is sent, with an error saying this.
    Refuses(&'static str),
}

/// Why a fault other than the dashboard's and the disk's has no row at start and log.
const NOT_AN_ATTEMPT_STAGE: &str = "start holds the dashboard and log the disk, which nothing else uses";

const ARM_STAGES: [Stage; 8] = [
    Stage::Capture,
    Stage::Predict,
    Stage::Plan,
    Stage::Approach,
    Stage::Close,
    Stage::Lift,
    Stage::Carry,
    Stage::Release,
];

impl Fault {
    fn name(self) -> &'static str {
        match self {
            Fault::LinkLost => "RTDE link lost",
            Fault::Stalled => "RTDE packets stalled",
            Fault::ProtectiveStop => "protective stop",
            Fault::EmergencyStop => "emergency stop",
            Fault::ProgramStopped => "program stopped",
            Fault::Watchdog => "watchdog",
            Fault::DashboardSilent => "dashboard not answering",
            Fault::RobotiqFlt => "Robotiq fault",
            Fault::RobotiqTimeout => "Robotiq timeout",
            Fault::ScannerFails => "scanner command fails",
            Fault::ScannerHangs => "scanner command hangs",
            Fault::ScannerEmpty => "scanner: empty cloud",
            Fault::ScannerNan => "scanner: NaN cloud",
            Fault::DiskFull => "disk fills while logging",
        }
    }

    /// How the emulators (or the test) make it happen.
    fn how(self) -> &'static str {
        match self {
            Fault::LinkLost => "the controller closes every RTDE connection",
            Fault::Stalled => "no more output packages, sockets left open",
            Fault::ProtectiveStop => "safety mode 3, status bit 2, program paused, joints held; left locked",
            Fault::EmergencyStop => "safety mode 7, status bit 7, program stopped, joints held; left locked",
            Fault::ProgramStopped => "runtime state stopped: the program is gone, joints held",
            Fault::Watchdog => "the client's input packages stop reaching the program, whose watchdog (0.4 s) expires",
            Fault::DashboardSilent => "connections accepted, no greeting, no reply (with `power_on: true`)",
            Fault::RobotiqFlt => "FLT 0x0E (overcurrent), the fingers stop",
            Fault::RobotiqTimeout => "the fingers jam: OBJ stays 0 (moving), `move_timeout_s` 1.5 s",
            Fault::ScannerFails => "the command exits 3 with a message on stderr",
            Fault::ScannerHangs => "the command sleeps past `timeout_s` (1 s)",
            Fault::ScannerEmpty => "a valid PLY with no vertex",
            Fault::ScannerNan => "a binary PLY whose every point is NaN",
            Fault::DiskFull => {
                "the log's disk fills: the append writes half the line, then ENOSPC (os error 28) for it and every later one"
            }
        }
    }

    /// Whether the fault can happen at `stage`, or why not.
    fn applies(self, stage: Stage) -> Result<(), &'static str> {
        let arm = ARM_STAGES.contains(&stage);
        match self {
            Fault::LinkLost | Fault::Stalled | Fault::ProtectiveStop | Fault::EmergencyStop | Fault::ProgramStopped
                if arm =>
            {
                Ok(())
            }
            Fault::Watchdog if matches!(stage, Stage::Approach | Stage::Lift | Stage::Carry | Stage::Release) => Ok(()),
            Fault::Watchdog if arm => Err("the program's watchdog runs only during a motion; the arm is idle here"),
            Fault::DashboardSilent if stage == Stage::Start => Ok(()),
            Fault::DashboardSilent => Err("the dashboard is used only before the first attempt, to power on"),
            // The fault watch reads the gripper all along, not only when it moves.
            Fault::RobotiqFlt if arm => Ok(()),
            Fault::RobotiqTimeout if matches!(stage, Stage::Close | Stage::Release) => Ok(()),
            Fault::RobotiqTimeout if arm => {
                Err("no gripper move in this stage (a timeout is a move that does not end)")
            }
            Fault::ScannerFails | Fault::ScannerHangs | Fault::ScannerEmpty | Fault::ScannerNan
                if stage == Stage::Capture =>
            {
                Ok(())
            }
            Fault::ScannerFails | Fault::ScannerHangs | Fault::ScannerEmpty | Fault::ScannerNan if arm => {
                Err("the scanner runs only at the capture")
            }
            Fault::DiskFull if stage == Stage::Log => Ok(()),
            Fault::DiskFull if arm => Err("nothing is written during an attempt; its line is written once it ends"),
            _ => Err(NOT_AN_ATTEMPT_STAGE),
        }
    }

    /// What the logged reason (or the command's error) must say.
    fn reason(self) -> &'static [&'static str] {
        match self {
            Fault::LinkLost | Fault::Stalled => &["arm fault: connection to the controller lost"],
            Fault::ProtectiveStop => &["arm fault: protective stop"],
            Fault::EmergencyStop => &["arm fault: emergency stop"],
            Fault::ProgramStopped => &["arm fault: the control program is not running"],
            Fault::Watchdog => &["arm fault: the control program's watchdog stopped the arm"],
            Fault::DashboardSilent => &["dashboard: dashboard gave no reply"],
            Fault::RobotiqFlt => &["gripper fault: fault 0x0E (FLT 14): overcurrent"],
            Fault::RobotiqTimeout => &["the gripper did not stop within 1.5 s"],
            Fault::ScannerFails => &["scanner fault", "failed (exit status: 3)", "no frame from the camera"],
            Fault::ScannerHangs => &["scanner fault", "did not finish within 1 s (killed)"],
            Fault::ScannerEmpty | Fault::ScannerNan => &["scanner fault", "no valid point"],
            Fault::DiskFull => &["attempts.jsonl", "No space left on device"],
        }
    }

    /// Whether the run ends with an error (no attempt line can hold the reason) rather than a
    /// scene run halted by the fault.
    fn aborts_the_run(self) -> bool {
        matches!(self, Fault::DashboardSilent | Fault::DiskFull)
    }

    /// The next run, by docs/cell.md: a stop stays until the operator clears it and is refused;
    /// an arm the fault stopped away from home is refused; otherwise the run resumes.
    fn next_run(self, stage: Stage) -> Next {
        match (self, stage) {
            (Fault::ProtectiveStop, _) => Next::Refuses("in a protective stop"),
            (Fault::EmergencyStop, _) => Next::Refuses("in an emergency stop"),
            (_, Stage::Start | Stage::Capture | Stage::Predict | Stage::Plan | Stage::Log) => Next::Resumes,
            _ => Next::Refuses("not at the cell's home"),
        }
    }

    /// How soon binpick must see the fault where that is up to binpick: a gripper answers only
    /// when asked, so the fault watch must ask often enough (every 50 ms) while the arm moves.
    /// Elsewhere the moment is the controller's (its next package) or binpick's own timeout.
    fn seen_within(self) -> Option<Duration> {
        (self == Fault::RobotiqFlt).then_some(Duration::from_millis(500))
    }

    /// Objects in the bin: two where the fault hits the second attempt.
    fn objects(self) -> usize {
        if self == Fault::DiskFull { 2 } else { 1 }
    }
}

/// The files a case needs, shared by all: the scan, the faulty scans, an earlier finished run.
struct Shared {
    dir: tempfile::TempDir,
    scan: PathBuf,
    empty: PathBuf,
    nan: PathBuf,
    template: PathBuf,
}

/// A PLY with no vertex, and one whose every point is NaN (binary, as a PhoXi saves).
fn write_faulty_scans(dir: &Path) -> (PathBuf, PathBuf) {
    let header = |n: usize| {
        format!(
            "ply\nformat binary_little_endian 1.0\nelement vertex {n}\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        )
    };
    let empty = dir.join("empty.ply");
    std::fs::write(&empty, header(0)).unwrap();
    let mut bytes = header(500).into_bytes();
    bytes.extend((0..1500).flat_map(|_| f32::NAN.to_le_bytes()));
    let nan = dir.join("nan.ply");
    std::fs::write(&nan, bytes).unwrap();
    (empty, nan)
}

fn home() -> [f64; 6] {
    load_cell(None).unwrap().robot.home_deg.map(f64::to_radians)
}

/// `ur5_cell.yaml` for a case: full speed, short timeouts, `scanner` as the capture command.
fn write_config(dir: &Path, c: &Controller, scanner: &str, scanner_timeout_s: f64, power_on: bool) -> PathBuf {
    let lines = [
        ("source", format!("  source: {{ kind: command, run: \"{scanner}\", timeout_s: {scanner_timeout_s} }}")),
        ("unit", "  unit: metres".into()),
        ("power_on", format!("  power_on: {power_on}")),
        ("max_speed_fraction", "  max_speed_fraction: 1.0".into()),
        ("lost_after_periods", "  lost_after_periods: 50".into()),
        ("move_timeout_s", "  move_timeout_s: 1.5".into()),
    ];
    emulated_cell::write_config(dir, c, &lines)
}

fn options(config: &Path, out: &Path, objects: usize) -> CellOptions {
    CellOptions {
        config: Some(config.into()),
        host: None,
        dry_run: false,
        yes: true,
        out: out.into(),
        predictor: PredictorKind::Baseline,
        command: None,
        model: None,
        scene: "bin".into(),
        objects: Some(objects),
        seed: None,
    }
}

/// What the run has reached where the emulators cannot see it: the predictor's hooks set it.
#[derive(Default)]
struct Probe {
    predict_started: AtomicBool,
    predict_done: AtomicBool,
    injected: AtomicBool,
}

impl Probe {
    /// Holds the run until the fault is in (bounded, so a broken case cannot hang the suite).
    fn wait_for_injection(&self) {
        let begin = Instant::now();
        while !self.injected.load(Ordering::SeqCst) && begin.elapsed() < Duration::from_secs(10) {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}

/// The baseline's grasps, computed once per observation and reused by every case (the matrix
/// is about faults, not grasps): keeps 60 rows within a CI budget.
fn memo_grasps(observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
    static MEMO: OnceLock<Mutex<HashMap<u64, Vec<Grasp>>>> = OnceLock::new();
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    for p in &observation.cloud().points {
        p.coords.iter().for_each(|c| c.to_bits().hash(&mut hasher));
    }
    observation.viewpoint().coords.iter().for_each(|c| c.to_bits().hash(&mut hasher));
    let key = hasher.finish();
    let memo = MEMO.get_or_init(Mutex::default);
    if let Some(grasps) = memo.lock().unwrap().get(&key) {
        return Ok(grasps.clone());
    }
    let grasps = binpick::app::predictors::baseline(0).unwrap().predict(observation)?;
    memo.lock().unwrap().insert(key, grasps.clone());
    Ok(grasps)
}

/// The baseline (memoised), telling the probe when it starts and returns, and held there until
/// the fault is in when the case's stage is predict or plan.
struct ProbedPredictor {
    probe: Arc<Probe>,
    stage: Stage,
}

impl GraspPredictor for ProbedPredictor {
    fn name(&self) -> &str {
        "baseline"
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        self.probe.predict_started.store(true, Ordering::SeqCst);
        if self.stage == Stage::Predict {
            self.probe.wait_for_injection();
        }
        let grasps = memo_grasps(observation);
        self.probe.predict_done.store(true, Ordering::SeqCst);
        if self.stage == Stage::Plan {
            self.probe.wait_for_injection();
        }
        grasps
    }
}

struct Predictors {
    probe: Arc<Probe>,
    stage: Stage,
}

impl PredictorFactory for Predictors {
    fn make(
        &self,
        _: PredictorKind,
        _: Option<&str>,
        _: Option<&std::path::Path>,
    ) -> Result<Box<dyn GraspPredictor>, PredictorBuildError> {
        Ok(Box::new(ProbedPredictor { probe: self.probe.clone(), stage: self.stage }))
    }
}

/// ENOSPC, as the kernel reports a full disk.
const ENOSPC: i32 = 28;

/// A disk that fills during the `at`-th append to `file`: that append writes the first half of
/// its bytes (a short write), and it and every later append fail with ENOSPC.
struct FillingDisk {
    file: &'static str,
    at: usize,
    appends: AtomicUsize,
    filled: Mutex<Option<Instant>>,
}

impl LogDisk for FillingDisk {
    fn append(&self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        let mut filled = self.filled.lock().unwrap();
        if filled.is_some() {
            return Err(std::io::Error::from_raw_os_error(ENOSPC));
        }
        if path.file_name().is_some_and(|n| n == self.file)
            && self.appends.fetch_add(1, Ordering::SeqCst) + 1 == self.at
        {
            FileDisk.append(path, &bytes[..bytes.len() / 2])?;
            *filled = Some(Instant::now());
            return Err(std::io::Error::from_raw_os_error(ENOSPC));
        }
        FileDisk.append(path, bytes)
    }
}

/// The log files of a run directory and their bytes (missing: empty).
fn log_files(dir: &Path) -> Vec<(&'static str, Vec<u8>)> {
    ["attempts.jsonl", "scenes.jsonl", "cell_runs.jsonl", "attempts.interrupted.jsonl"]
        .into_iter()
        .map(|name| (name, std::fs::read(dir.join(name)).unwrap_or_default()))
        .collect()
}

/// Each file of `before` is a prefix of its bytes in `after`.
fn kept_as_prefix(before: &[(&str, Vec<u8>)], after: &[(&str, Vec<u8>)]) -> Result<(), String> {
    for ((name, old), (_, new)) in before.iter().zip(after) {
        if !new.starts_with(old) {
            return Err(format!("{name} lost or changed a line"));
        }
    }
    Ok(())
}

fn complete_lines(bytes: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(bytes);
    let mut lines: Vec<String> = text.split_inclusive('\n').filter(|l| l.ends_with('\n')).map(String::from).collect();
    lines.retain(|l| !l.trim().is_empty());
    lines
}

fn last_json_line(bytes: &[u8]) -> Option<serde_json::Value> {
    complete_lines(bytes).last().and_then(|l| serde_json::from_str(l).ok())
}

fn max_error(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn flange(q: &[f64; 6]) -> [f64; 3] {
    let p = ur5_tcp_pose(q);
    [p[0], p[1], p[2]]
}

/// The gripper lines that move it: `SET` with `GTO 1`, or activation.
fn is_gripper_move(line: &str) -> bool {
    line.starts_with("SET") && (line.contains("GTO 1") || line.contains("ACT"))
}

/// Whether `line` is a `SET` that moves the fingers to `pos`.
fn is_move_to(line: &str, pos: u8) -> bool {
    let words: Vec<&str> = line.split_whitespace().collect();
    words.first() == Some(&"SET") && words.windows(2).any(|w| w[0] == "POS" && w[1] == pos.to_string())
}

/// Watches the emulators (and the probe, the scanner's marker) for the case's stage, then
/// injects the fault; returns when it did, or `None` once the run ended first.
fn inject_at_stage(
    c: &Controller,
    case: &Case,
    probe: &Probe,
    marker: &Path,
    go: &Path,
    ended: &AtomicBool,
) -> Option<Instant> {
    let home = home();
    // The joints (and the exchange's index) when the close reached the gripper; the joints when
    // the open did.
    let mut closed: Option<([f64; 6], usize)> = None;
    let mut opened: Option<[f64; 6]> = None;
    loop {
        if ended.load(Ordering::SeqCst) {
            return None;
        }
        let q = c.emu().joints();
        let exchanges = c.robotiq().exchanges();
        if closed.is_none()
            && let Some(i) = exchanges.iter().position(|e| is_move_to(&e.line, 255))
        {
            closed = Some((q, i));
        }
        if let Some((_, i)) = closed
            && opened.is_none()
            && exchanges[i..].iter().any(|e| is_move_to(&e.line, 0))
        {
            opened = Some(q);
        }
        let reached = match case.stage {
            // Injected before the run, and by the disk itself.
            Stage::Start | Stage::Log => return None,
            Stage::Capture => marker.exists(),
            Stage::Predict => probe.predict_started.load(Ordering::SeqCst),
            Stage::Plan => probe.predict_done.load(Ordering::SeqCst),
            Stage::Approach => max_error(&q, &home) > 0.02,
            Stage::Close => closed.is_some(),
            Stage::Lift => closed.is_some_and(|(at, _)| flange(&q)[2] - flange(&at)[2] > 0.01),
            Stage::Carry => closed.is_some_and(|(at, _)| {
                let (a, b) = (flange(&at), flange(&q));
                (a[0] - b[0]).hypot(a[1] - b[1]) > 0.10
            }),
            Stage::Release if case.fault == Fault::Watchdog => opened.is_some_and(|at| max_error(&q, &at) > 0.01),
            Stage::Release => opened.is_some(),
        };
        if reached {
            let at = Instant::now();
            inject(c, case.fault);
            probe.injected.store(true, Ordering::SeqCst);
            std::fs::write(go, "").unwrap();
            return Some(at);
        }
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn inject(c: &Controller, fault: Fault) {
    match fault {
        Fault::LinkLost => c.emu().disconnect_all(),
        Fault::Stalled => c.emu().set_stalled(true),
        Fault::ProtectiveStop => c.emu().inject_protective_stop(),
        Fault::EmergencyStop => c.emu().inject_emergency_stop(),
        Fault::ProgramStopped => c.emu().stop_program(),
        Fault::Watchdog => c.emu().set_inputs_lost(true),
        Fault::DashboardSilent => c.dashboard().set_answering(false),
        Fault::RobotiqFlt => c.robotiq().inject_fault(0x0E),
        Fault::RobotiqTimeout => c.robotiq().set_stuck(true),
        // The scanner command and the disk are the fault themselves.
        Fault::ScannerFails | Fault::ScannerHangs | Fault::ScannerEmpty | Fault::ScannerNan | Fault::DiskFull => {}
    }
}

/// Clears what would pass by itself (a cable plugged back, a freed disk, a fixed scanner); the
/// stops, a stopped program and a gripper fault stay.
fn clear_transient(c: &Controller, fault: Fault) {
    match fault {
        Fault::Stalled => c.emu().set_stalled(false),
        Fault::Watchdog => c.emu().set_inputs_lost(false),
        Fault::DashboardSilent => c.dashboard().set_answering(true),
        Fault::RobotiqTimeout => c.robotiq().set_stuck(false),
        _ => {}
    }
}

/// One (fault, stage) pair.
#[derive(Debug, Clone, Copy)]
struct Case {
    fault: Fault,
    stage: Stage,
}

/// What a row found; each check is `Err` with what went wrong when it failed.
struct Row {
    case: Case,
    /// From the fault to the first moment binpick could see it.
    seen_after_ms: Option<f64>,
    /// The logged reason, or the command's error.
    reason: String,
    /// What the cell was sent after the fault was visible; the arm at the end.
    stopped: Result<String, String>,
    logged: Result<(), String>,
    earlier: Result<(), String>,
    next: Result<String, String>,
    wall_s: f64,
}

impl Row {
    fn failed(case: Case, why: String) -> Row {
        Row {
            case,
            seen_after_ms: None,
            reason: String::new(),
            stopped: Err(why.clone()),
            logged: Err(why.clone()),
            earlier: Err(why.clone()),
            next: Err(why),
            wall_s: 0.0,
        }
    }

    fn passed(&self) -> bool {
        self.stopped.is_ok() && self.logged.is_ok() && self.earlier.is_ok() && self.next.is_ok()
    }
}

/// What the controller, the gripper and the dashboard received from `since` on: an error
/// naming each motion command (beyond the servoj updates in flight), or a description.
fn commands_after(c: &Controller, since: Instant) -> Result<String, String> {
    let inputs = c.emu().inputs_received();
    let (mut violations, mut updates) = (Vec::new(), 0);
    for pair in inputs.windows(2) {
        let (prev, this) = (&pair[0], &pair[1]);
        if this.at < since {
            continue;
        }
        let moving = [Command::Servoj, Command::Movej].iter().any(|m| this.command == Some(*m as i32));
        if moving && this.sequence != prev.sequence {
            violations.push(format!("a new command {:?} (sequence {:?})", this.command, this.sequence));
        } else if this.command == Some(Command::Servoj as i32) && this.target != prev.target {
            updates += 1;
        }
    }
    // The answers to packages sent before the fault showed: one, two when the client lags.
    if updates > 2 {
        violations.push(format!("{updates} servoj updates"));
    }
    let scripts = c.emu().scripts_received_at().iter().filter(|t| **t >= since).count();
    if scripts > 0 {
        violations.push(format!("{scripts} scripts uploaded"));
    }
    let exchanges = c.robotiq().exchanges();
    let moves: Vec<&str> =
        exchanges.iter().filter(|e| e.at >= since && is_gripper_move(&e.line)).map(|e| e.line.as_str()).collect();
    if !moves.is_empty() {
        violations.push(format!("gripper {moves:?}"));
    }
    let dashboard = c.dashboard().received();
    if !dashboard.is_empty() {
        violations.push(format!("dashboard {dashboard:?}"));
    }
    if violations.is_empty() {
        Ok(if updates > 0 { format!("{updates} servoj update(s) in flight") } else { "nothing".into() })
    } else {
        Err(format!("after the fault: {}", violations.join(", ")))
    }
}

/// When binpick could first see the fault: the first package sent after it (a stop, a stopped
/// program, the program's watchdog fault), the gripper's first fault reply, or the fault itself
/// (a silence, a closed socket, a jam, a command or a write that fails).
fn seen_at(c: &Controller, fault: Fault, at: Instant) -> Instant {
    match fault {
        Fault::ProtectiveStop | Fault::EmergencyStop | Fault::ProgramStopped => {
            c.emu().first_package_sent_after(at).unwrap_or(at)
        }
        Fault::Watchdog => c.emu().watchdog_fault_at().and_then(|t| c.emu().first_package_sent_after(t)).unwrap_or(at),
        Fault::RobotiqFlt => c
            .robotiq()
            .exchanges()
            .into_iter()
            .find(|e| e.at >= at && e.line == "GET FLT" && e.reply.as_deref() != Some("FLT 0"))
            .map_or(at, |e| e.at),
        _ => at,
    }
}

/// The arm at rest (every joint speed zero) with its joints unchanged for 200 ms.
fn at_rest(c: &Controller) -> Result<[f64; 6], String> {
    let begin = Instant::now();
    while c.emu().joint_speeds().iter().any(|v| *v != 0.0) {
        if begin.elapsed() > Duration::from_secs(3) {
            return Err(format!("still moving 3 s after the run: {:?} rad/s", c.emu().joint_speeds()));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let q = c.emu().joints();
    std::thread::sleep(Duration::from_millis(200));
    let moved = max_error(&q, &c.emu().joints());
    if moved > 0.0 {
        return Err(format!("moved {moved} rad while at rest"));
    }
    Ok(q)
}

/// The capture command of a case, and its timeout (s).
/// `marker` is created as the capture starts; a capture held for the fault waits for `go`.
fn scanner_command(fault: Fault, stage: Stage, (marker, go): (&Path, &Path), shared: &Shared) -> (String, f64) {
    let (marker, go, scan) = (marker.display(), go.display(), shared.scan.display());
    let command = match (fault, stage) {
        (Fault::ScannerFails, _) => {
            format!("touch {marker}; echo no frame from the camera >&2; exit 3; cp {scan} {{out}}")
        }
        (Fault::ScannerHangs, _) => format!("touch {marker}; sleep 30; cp {scan} {{out}}"),
        (Fault::ScannerEmpty, _) => format!("touch {marker}; cp {} {{out}}", shared.empty.display()),
        (Fault::ScannerNan, _) => format!("touch {marker}; cp {} {{out}}", shared.nan.display()),
        // Held until the fault is in, so that it happens during the capture.
        (_, Stage::Capture) => format!("touch {marker}; while [ ! -e {go} ]; do sleep 0.005; done; cp {scan} {{out}}"),
        _ => format!("cp {scan} {{out}}"),
    };
    (command, if fault == Fault::ScannerHangs { 1.0 } else { 20.0 })
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        if entry.file_type().unwrap().is_file() {
            std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
        }
    }
}

/// Runs `binpick cell` in process on `disk`; its summary or its error.
fn cell_run(options: &CellOptions, predictors: &Predictors, disk: Arc<dyn LogDisk>) -> Result<String, String> {
    let (mut input, mut output) = (Cursor::new(Vec::new()), Vec::new());
    run_logging_to(options, &mut input, &mut output, &NoPictures, predictors, disk).map_err(|e| e.to_string())
}

/// Check 2: the attempt's line and the summary (or the command's error) name the fault.
fn check_logged(
    fault: Fault,
    result: &Result<String, String>,
    files: &[(&str, Vec<u8>)],
) -> (String, Result<(), String>) {
    let names_it = |text: &str| fault.reason().iter().all(|r| text.contains(r));
    if fault.aborts_the_run() {
        return match result {
            Err(e) if names_it(e) => (e.clone(), Ok(())),
            Err(e) => (e.clone(), Err(format!("the error does not say {:?}", fault.reason()))),
            Ok(text) => (String::new(), Err(format!("the run did not stop: {text}"))),
        };
    }
    let text = match result {
        Ok(text) => text,
        Err(e) => return (e.clone(), Err(format!("the run failed instead of halting: {e}"))),
    };
    let attempt = last_json_line(&files[0].1).unwrap_or_default();
    let reason = attempt["end"]["reason"].as_str().unwrap_or_default().to_string();
    let scene = last_json_line(&files[1].1).unwrap_or_default();
    let checked = if !names_it(&reason) {
        Err(format!("the attempt's reason {reason:?} does not say {:?}", fault.reason()))
    } else if scene["ended_by"] != "cell_fault" {
        Err(format!("the scene run ended by {}", scene["ended_by"]))
    } else if !text.contains(&format!("halted: {reason}")) {
        Err(format!("the summary does not say `halted: {reason}`"))
    } else {
        Ok(())
    };
    (reason, checked)
}

/// Check 4 for a refused run: the error says `why`, and nothing was sent, moved or written.
fn check_refused(
    c: &Controller,
    why: &str,
    result: &Result<String, String>,
    before: Snapshot,
) -> Result<String, String> {
    let e = match result {
        Err(e) if e.contains(why) => e,
        Err(e) => return Err(format!("refused, not saying {why:?}: {e}")),
        Ok(text) => return Err(format!("ran, where it must refuse ({why}): {text}")),
    };
    let now = Snapshot::of(c);
    if now.sent != before.sent {
        return Err(format!("refused ({e}), but sent: {}", now.sent.describe_change(&before.sent)));
    }
    if max_error(&now.joints, &before.joints) > 0.0 {
        return Err(format!("refused ({e}), but the arm moved"));
    }
    Ok(format!("refused: {why}, nothing sent"))
}

/// How much each device had received, and where the arm stood.
#[derive(Clone, Copy, PartialEq)]
struct Counts {
    inputs: usize,
    scripts: usize,
    gripper: usize,
    dashboard: usize,
}

impl Counts {
    fn describe_change(&self, before: &Counts) -> String {
        format!(
            "{} input packages, {} scripts, {} gripper lines, {} dashboard lines",
            self.inputs - before.inputs,
            self.scripts - before.scripts,
            self.gripper - before.gripper,
            self.dashboard - before.dashboard
        )
    }
}

#[derive(Clone, Copy)]
struct Snapshot {
    sent: Counts,
    joints: [f64; 6],
}

impl Snapshot {
    fn of(c: &Controller) -> Snapshot {
        let sent = Counts {
            inputs: c.emu().inputs_received().len(),
            scripts: c.emu().scripts_received_at().len(),
            gripper: c.robotiq().exchanges().len(),
            dashboard: c.dashboard().received().len(),
        };
        Snapshot { sent, joints: c.emu().joints() }
    }
}

/// Check 4 for a resumed run: it appended a scene run that emptied the bin.
fn check_resumed(
    result: &Result<String, String>,
    before: &[(&str, Vec<u8>)],
    now: &[(&str, Vec<u8>)],
) -> Result<String, String> {
    let text = result.as_ref().map_err(|e| format!("did not resume: {e}"))?;
    let (scenes_before, scenes_now) = (complete_lines(&before[1].1).len(), complete_lines(&now[1].1));
    let last = scenes_now.last().and_then(|l| serde_json::from_str::<serde_json::Value>(l).ok()).unwrap_or_default();
    if scenes_now.len() != scenes_before + 1 || last["ended_by"] != "bin_empty" {
        return Err(format!("resumed, but the scene runs are not one more ending bin_empty: {text}"));
    }
    Ok(format!("resumed: scene run {} appended", last["index"]))
}

/// Check 3 after the next run: the files before the fault are prefixes still, and every
/// complete attempt line written by the faulted run is in `attempts.jsonl` or (its scene run
/// unfinished) in `attempts.interrupted.jsonl`.
fn check_kept(first: &[(&str, Vec<u8>)], faulted: &[(&str, Vec<u8>)], now: &[(&str, Vec<u8>)]) -> Result<(), String> {
    kept_as_prefix(first, now)?;
    let kept: Vec<String> = complete_lines(&now[0].1).into_iter().chain(complete_lines(&now[3].1)).collect();
    match complete_lines(&faulted[0].1).into_iter().find(|l| !kept.contains(l)) {
        Some(line) => Err(format!("the next run lost the attempt line {}", &line[..line.len().min(80)])),
        None => Ok(()),
    }
}

fn run_case(case: Case, shared: &Shared) -> Row {
    let begin = Instant::now();
    let c = Controller::start(EmulatorConfig { initial_q: home(), ..EmulatorConfig::cb3() });
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    copy_dir(&shared.template, &out);
    let (marker, go) = (dir.path().join("capturing"), dir.path().join("go"));
    let (command, timeout_s) = scanner_command(case.fault, case.stage, (&marker, &go), shared);
    let power_on = case.fault == Fault::DashboardSilent;
    let config = write_config(dir.path(), &c, &command, timeout_s, power_on);
    let first = log_files(&out);
    let probe = Arc::new(Probe::default());
    let predictors = Predictors { probe: probe.clone(), stage: case.stage };
    let filling =
        Arc::new(FillingDisk { file: "attempts.jsonl", at: 2, appends: AtomicUsize::new(0), filled: Mutex::new(None) });
    let disk: Arc<dyn LogDisk> = if case.fault == Fault::DiskFull { filling.clone() } else { Arc::new(FileDisk) };
    let started = Instant::now();
    if case.stage == Stage::Start {
        inject(&c, case.fault);
    }
    let ended = AtomicBool::new(false);
    let run_options = options(&config, &out, case.fault.objects());
    let samples = Mutex::new(Vec::new());
    let (result, injected_at) = std::thread::scope(|s| {
        let watcher = s.spawn(|| inject_at_stage(&c, &case, &probe, &marker, &go, &ended));
        s.spawn(|| {
            while !ended.load(Ordering::SeqCst) {
                samples.lock().unwrap().push((Instant::now(), c.emu().joints()));
                std::thread::sleep(Duration::from_millis(2));
            }
        });
        let result = cell_run(&run_options, &predictors, disk);
        ended.store(true, Ordering::SeqCst);
        (result, watcher.join().unwrap())
    });
    let fault_at = match case.stage {
        Stage::Start => Some(started),
        Stage::Log => *filling.filled.lock().unwrap(),
        _ => injected_at,
    };
    let Some(fault_at) = fault_at else {
        return Row::failed(case, format!("the run ended before the stage was reached: {result:?}"));
    };
    let seen = seen_at(&c, case.fault, fault_at);
    let late = case.fault.seen_within().filter(|bound| seen.saturating_duration_since(fault_at) > *bound);
    let commands = match late {
        Some(bound) => Err(format!("seen later than {} ms after the fault", bound.as_millis())),
        None => commands_after(&c, seen),
    };
    let samples = samples.into_inner().unwrap();
    let at_seen = samples.iter().rev().find(|(t, _)| *t <= seen).or(samples.first()).map(|(_, q)| *q);
    let moved = samples
        .iter()
        .filter(|(t, _)| *t >= seen)
        .map(|(_, q)| at_seen.map_or(0.0, |a| max_error(q, &a)))
        .fold(0.0, f64::max);
    let stopped = commands
        .and_then(|commands| at_rest(&c).map(|_| format!("at rest, moved {:.0} mrad; sent {commands}", moved * 1e3)));
    let faulted = log_files(&out);
    let (reason, logged) = check_logged(case.fault, &result, &faulted);
    let reason = tidy(&reason, dir.path(), shared);

    // The next run: the transient faults gone, the latched ones left; a working scanner.
    clear_transient(&c, case.fault);
    let scan = format!("cp {} {{out}}", shared.scan.display());
    let config = write_config(dir.path(), &c, &scan, 20.0, power_on);
    let before_next = Snapshot::of(&c);
    let next_result = cell_run(&options(&config, &out, 1), &predictors, Arc::new(FileDisk));
    let now = log_files(&out);
    let next = match case.fault.next_run(case.stage) {
        Next::Refuses(why) => check_refused(&c, why, &next_result, before_next)
            .and_then(|text| if now == faulted { Ok(text) } else { Err(format!("{text}, but the log changed")) }),
        Next::Resumes => check_resumed(&next_result, &faulted, &now),
    };
    let earlier = kept_as_prefix(&first, &faulted).and_then(|()| check_kept(&first, &faulted, &now));
    Row {
        case,
        seen_after_ms: Some(seen.saturating_duration_since(fault_at).as_secs_f64() * 1e3),
        reason,
        stopped,
        logged,
        earlier,
        next,
        wall_s: begin.elapsed().as_secs_f64(),
    }
}

/// `text` without the paths that change from run to run: the case's folder, the shared files',
/// the scanner adapter's own.
fn tidy(text: &str, case_dir: &Path, shared: &Shared) -> String {
    let text = text.replace(&case_dir.display().to_string(), "<case>");
    let mut text = text.replace(&shared.dir.path().display().to_string(), "<files>");
    if let Some(start) = text.find("binpick-scan") {
        let end = text[start..].find('/').map_or(text.len(), |i| start + i);
        text.replace_range(start..end, "binpick-scan*");
    }
    text
}

/// One finished scene run (one object, picked), the earlier history every case starts from.
fn write_template(dir: &Path, scan: &Path) -> PathBuf {
    let c = Controller::start(EmulatorConfig { initial_q: home(), ..EmulatorConfig::cb3() });
    let config = write_config(dir, &c, &format!("cp {} {{out}}", scan.display()), 20.0, false);
    let out = dir.join("template");
    let predictors = Predictors { probe: Arc::default(), stage: Stage::Start };
    let text = cell_run(&options(&config, &out, 1), &predictors, Arc::new(FileDisk)).unwrap();
    assert!(text.contains("ended by BinEmpty"), "{text}");
    out
}

/// Every applicable pair, or those whose "fault at stage" contains `BINPICK_FAULT_ROWS`.
fn cases() -> Vec<Case> {
    let only = std::env::var("BINPICK_FAULT_ROWS").unwrap_or_default();
    FAULTS
        .iter()
        .flat_map(|&fault| {
            STAGES.iter().filter(move |&&stage| fault.applies(stage).is_ok()).map(move |&stage| Case { fault, stage })
        })
        .filter(|c| format!("{} at {}", c.fault.name(), c.stage.name()).contains(&only))
        .collect()
}

fn cell(check: &Result<impl AsRef<str>, String>) -> String {
    match check {
        Ok(text) => text.as_ref().replace('|', "/"),
        Err(e) => format!("**FAIL** {}", e.replace('|', "/")),
    }
}

fn short(text: &str, n: usize) -> String {
    let text = text.replace('|', "/").replace('\n', " ");
    if text.chars().count() <= n { text } else { format!("{}...", text.chars().take(n).collect::<String>()) }
}

/// The matrix as markdown: the rows, the grid of what applies, and how each fault is made.
fn table(rows: &[Row]) -> String {
    let mut t = String::from(
        "| fault | stage | injected | seen after | reason logged | the arm after the fault | earlier lines | next run | result |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let ok = |c: &Result<(), String>| cell(&c.clone().map(|()| "kept"));
        t += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.case.fault.name(),
            r.case.stage.name(),
            r.case.stage.when(r.case.fault),
            r.seen_after_ms.map_or_else(|| "-".into(), |ms| format!("{ms:.0} ms")),
            match &r.logged {
                Ok(()) => short(&r.reason, 80),
                Err(e) => format!("**FAIL** {}: {}", short(e, 100), short(&r.reason, 70)),
            },
            cell(&r.stopped),
            ok(&r.earlier),
            short(&cell(&r.next), 200),
            if r.passed() { "pass" } else { "**FAIL**" },
        );
    }
    t += "\n| fault | how it is made |";
    t += &STAGES.iter().map(|s| format!(" {} |", s.name())).collect::<String>();
    t += "\n|---|---|";
    t += &"---|".repeat(STAGES.len());
    t += "\n";
    let mut notes = String::new();
    for fault in FAULTS {
        t += &format!("| {} | {} |", fault.name(), fault.how());
        for stage in STAGES {
            let row = rows.iter().find(|r| r.case.fault == fault && r.case.stage == stage);
            t += match (row, fault.applies(stage)) {
                (Some(r), _) if r.passed() => " pass |",
                (Some(_), _) => " **FAIL** |",
                (None, Ok(())) => " not run |",
                (None, Err(_)) => " - |",
            };
        }
        t += "\n";
        let mut why: Vec<(&str, Vec<&str>)> = Vec::new();
        for stage in STAGES {
            if let Err(reason) = fault.applies(stage)
                && reason != NOT_AN_ATTEMPT_STAGE
            {
                match why.iter_mut().find(|(r, _)| *r == reason) {
                    Some((_, stages)) => stages.push(stage.name()),
                    None => why.push((reason, vec![stage.name()])),
                }
            }
        }
        if !why.is_empty() {
            let why: Vec<String> = why.iter().map(|(r, s)| format!("{}: {r}", s.join(", "))).collect();
            notes += &format!("- {}: not at {}.\n", fault.name(), why.join("; "));
        }
    }
    t + &format!("\nWhere a fault does not apply (start and log: {NOT_AN_ATTEMPT_STAGE}):\n\n") + &notes
}

#[test]
fn fault_matrix() {
    let dir = tempfile::tempdir().unwrap();
    let scan = write_scan(dir.path());
    let (empty, nan) = write_faulty_scans(dir.path());
    let template = write_template(dir.path(), &scan);
    let shared = Arc::new(Shared { scan, empty, nan, template, dir });
    let cases = Arc::new(cases());
    let workers: usize = std::env::var("BINPICK_FAULT_WORKERS").ok().and_then(|n| n.parse().ok()).unwrap_or(8);
    let next = Arc::new(AtomicUsize::new(0));
    let (tx, rx) = std::sync::mpsc::channel();
    let begin = Instant::now();
    for _ in 0..workers.max(1) {
        let (shared, cases, next, tx) = (shared.clone(), cases.clone(), next.clone(), tx.clone());
        std::thread::spawn(move || {
            loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&case) = cases.get(i) else { return };
                let row = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(case, &shared)))
                    .unwrap_or_else(|p| {
                        let why = p
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                        Row::failed(case, format!("panicked: {}", why.unwrap_or_default()))
                    });
                if tx.send((i, row)).is_err() {
                    return;
                }
            }
        });
    }
    let mut rows: Vec<Option<Row>> = (0..cases.len()).map(|_| None).collect();
    for _ in 0..cases.len() {
        // Every port has a timeout: a case that does not end in two minutes hangs somewhere.
        let (i, row) = rx.recv_timeout(Duration::from_secs(120)).expect("a fault-matrix case hangs");
        rows[i] = Some(row);
    }
    let rows: Vec<Row> = rows.into_iter().flatten().collect();
    let passed = rows.iter().filter(|r| r.passed()).count();
    let slowest = rows.iter().max_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let text = format!(
        "{}\n{passed} of {} rows pass ({} rows at a time, {:.0} s; the slowest, {}, {:.0} s).\n",
        table(&rows),
        rows.len(),
        workers,
        begin.elapsed().as_secs_f64(),
        slowest.map_or_else(String::new, |r| format!("{} at {}", r.case.fault.name(), r.case.stage.name())),
        slowest.map_or(0.0, |r| r.wall_s),
    );
    println!("{text}");
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fault-matrix.md");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(passed, rows.len(), "failing rows in {}", path.display());
}
