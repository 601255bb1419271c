//! The emulated controller the real-cell command tests run against: the RTDE controller (which
//! runs the uploaded program), the dashboard and the Robotiq socket on 127.0.0.1, and the
//! real-cell config that points at them, and the scan the scanner command copies.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::support::OnRuntimeThread;
use binpick::assets::ObjectLibrary;
use binpick::config::{load_cell, project_file};
use binpick::hw::dashboard::DashboardEmulator;
use binpick::hw::robotiq::emulator::{RobotiqEmulator, RobotiqEmulatorConfig};
use binpick::hw::rtde::{Emulator, EmulatorConfig};
use binpick::scene::SceneSet;
use binpick::sim::SimScanner;

/// The three emulators on one runtime thread, so the blocking adapters run on the test thread.
pub struct Controller(OnRuntimeThread<(Arc<Emulator>, DashboardEmulator, RobotiqEmulator)>);

impl Controller {
    pub fn start(config: EmulatorConfig) -> Controller {
        Controller(OnRuntimeThread::start(async {
            let emu = Emulator::start(config).await.unwrap();
            let dashboard = DashboardEmulator::start(emu.controller(), &[]).await.unwrap();
            // Something 2/3 into the stroke: the gripper closes on it (OBJ 2).
            let gripper = RobotiqEmulatorConfig { object_at: Some(150), ..RobotiqEmulatorConfig::default() };
            (Arc::new(emu), dashboard, RobotiqEmulator::start(gripper).await.unwrap())
        }))
    }

    pub fn emu(&self) -> &Emulator {
        &self.0.get().0
    }

    pub fn shared(&self) -> Arc<Emulator> {
        self.0.get().0.clone()
    }

    pub fn dashboard(&self) -> &DashboardEmulator {
        &self.0.get().1
    }

    pub fn robotiq(&self) -> &RobotiqEmulator {
        &self.0.get().2
    }
}

/// `ur5_cell.yaml` for the emulators, written into `dir`: the shipped file with the controller
/// at 127.0.0.1 on their ports, the cell config by its absolute path, a 0.4 s watchdog and a
/// 25-period link window for a loaded machine; then each `(key, line)` of `lines` replaces the
/// line with that key (`("host", "  host: null".into())` keeps the shipped absence of a host).
pub fn write_config(dir: &Path, c: &Controller, lines: &[(&str, String)]) -> PathBuf {
    let shipped = std::fs::read_to_string(project_file("config/ur5_cell.yaml")).unwrap();
    let port = |addr: std::net::SocketAddr| addr.port().to_string();
    let cell = project_file("config/sim.yaml");
    let mut text = String::new();
    for line in shipped.lines() {
        let key = line.split(':').next().unwrap_or_default().trim();
        let value = match (lines.iter().find(|(k, _)| *k == key), key) {
            (Some((_, replaced)), _) => replaced.clone(),
            (None, "cell") => format!("cell: {}", cell.display()),
            (None, "host") => "  host: 127.0.0.1".into(),
            (None, "rtde_port") => format!("  rtde_port: {}", port(c.emu().addr())),
            (None, "secondary_port") => format!("  secondary_port: {}", port(c.emu().secondary_addr())),
            (None, "dashboard_port") => format!("  dashboard_port: {}", port(c.dashboard().addr())),
            (None, "gripper_port") => format!("  gripper_port: {}", port(c.robotiq().addr())),
            (None, "watchdog_s") => "  watchdog_s: 0.4".into(),
            (None, "lost_after_periods") => "  lost_after_periods: 25".into(),
            _ => line.to_string(),
        };
        text.push_str(&value);
        text.push('\n');
    }
    let path = dir.join("ur5_cell.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

/// A scan of the paper's first novel bin as the scanner would save it: in the scanner frame
/// (the cell's scanner pose), metres.
pub fn write_scan(dir: &Path) -> PathBuf {
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let set = SceneSet::load(&project_file("scenes/paper-novel.yaml")).unwrap();
    let spec = set.find(Some("novel-a"), cell.seeds.scenes).unwrap();
    let scene = binpick::sim::settle::generate(&cell, &library, &spec).unwrap();
    let mut cloud =
        SimScanner::new(&cell).capture(&scene.scan_objects().unwrap(), scene.capture_seed(&cell, 0)).unwrap();
    let to_scanner = cell.scanner.isometry().inverse().cast::<f32>();
    cloud.points.iter_mut().for_each(|p| *p = to_scanner * *p);
    if let Some(normals) = &mut cloud.normals {
        normals.iter_mut().for_each(|n| *n = to_scanner.rotation * *n);
    }
    let path = dir.join("scan.ply");
    binpick::render::write_cloud(&path, &cloud).unwrap();
    path
}

/// The `source:` line of a scanner that runs `command` (`{out}` is the PLY to write).
pub fn scanner_command(command: &str) -> (&'static str, String) {
    ("source", format!("  source: {{ kind: command, run: \"{command}\", timeout_s: 20 }}"))
}
