//! An in-process dashboard server for tests. It greets like a UR controller, answers each line with the
//! controller's reply text, records what it was sent, and changes the shared emulated controller's modes (power,
//! brakes, program state, protective-stop unlock) so the RTDE stream shows the effect. A test can make it stop
//! answering (connections are accepted, lines read, nothing is sent: a hung server).

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::net::{TcpListener, TcpStream};
use tokio::task::JoinHandle;

use super::GREETING;
use super::command::{Command, robot_mode_name, safety_mode_name};
use crate::hw::rtde::emulator::ControllerHandle;
use crate::hw::rtde::{RobotMode, RuntimeState, SafetyMode};

struct Shared {
    controller: ControllerHandle,
    /// Programs on the emulated controller.
    programs: Vec<String>,
    loaded: Mutex<Option<String>>,
    received: Mutex<Vec<String>>,
    /// Cleared: greets nobody and answers nothing.
    answering: AtomicBool,
}

/// A running emulated dashboard server on 127.0.0.1; stops when dropped.
pub struct DashboardEmulator {
    addr: SocketAddr,
    shared: Arc<Shared>,
    task: JoinHandle<()>,
}

impl DashboardEmulator {
    /// Serves on 127.0.0.1:0, driving `controller`; `programs` are the `.urp` files `load` finds.
    pub async fn start(controller: ControllerHandle, programs: &[&str]) -> std::io::Result<DashboardEmulator> {
        let listener = TcpListener::bind("127.0.0.1:0").await?;
        let addr = listener.local_addr()?;
        let shared = Arc::new(Shared {
            controller,
            programs: programs.iter().map(|s| s.to_string()).collect(),
            loaded: Mutex::new(None),
            received: Mutex::new(Vec::new()),
            answering: AtomicBool::new(true),
        });
        let task = tokio::spawn(accept_loop(listener, shared.clone()));
        Ok(DashboardEmulator { addr, shared, task })
    }

    /// The emulated dashboard server's address (127.0.0.1, an ephemeral port).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Every line received, in order.
    pub fn received(&self) -> Vec<String> {
        self.shared.received.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Stops (or resumes) answering: while stopped, connections are accepted and lines read, but no greeting and
    /// no reply is sent, as from a hung dashboard server.
    pub fn set_answering(&self, answering: bool) {
        self.shared.answering.store(answering, Ordering::SeqCst);
    }

    /// The program the last successful `load` named.
    pub fn loaded_program(&self) -> Option<String> {
        self.shared.loaded.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

impl Drop for DashboardEmulator {
    fn drop(&mut self) {
        self.task.abort();
    }
}

async fn accept_loop(listener: TcpListener, shared: Arc<Shared>) {
    while let Ok((stream, _)) = listener.accept().await {
        tokio::spawn(serve(stream, shared.clone()));
    }
}

async fn serve(stream: TcpStream, shared: Arc<Shared>) {
    let (rd, mut wr) = stream.into_split();
    let answering = || shared.answering.load(Ordering::SeqCst);
    if answering() && wr.write_all(format!("{GREETING}\n").as_bytes()).await.is_err() {
        return;
    }
    let mut lines = BufReader::new(rd).lines();
    while let Ok(Some(line)) = lines.next_line().await {
        shared.received.lock().unwrap_or_else(|e| e.into_inner()).push(line.clone());
        if !answering() {
            continue;
        }
        let (reply, close) = answer(&shared, &line);
        if wr.write_all(format!("{reply}\n").as_bytes()).await.is_err() || close {
            return;
        }
    }
}

/// The reply to one line, and whether the server then closes the connection.
fn answer(shared: &Shared, line: &str) -> (String, bool) {
    let c = &shared.controller;
    let Some(command) = Command::parse(line) else {
        return (format!("could not understand: '{line}'"), false);
    };
    let ok = command.success_prefix().to_owned();
    let failed = format!("Failed to execute: {}", command.line());
    let mut loaded = shared.loaded.lock().unwrap_or_else(|e| e.into_inner());
    let reply = match &command {
        Command::PowerOn => {
            // Power comes up and the arm waits, brakes on, in IDLE.
            if matches!(c.robot_mode(), RobotMode::PowerOff | RobotMode::PowerOn) {
                c.set_robot_mode(RobotMode::Idle);
            }
            ok
        }
        Command::PowerOff => {
            c.set_robot_mode(RobotMode::PowerOff);
            c.set_runtime_state(RuntimeState::Stopped);
            ok
        }
        Command::BrakeRelease => {
            if c.robot_mode() == RobotMode::Idle {
                c.set_robot_mode(RobotMode::Running);
            }
            ok
        }
        Command::Load(file) if shared.programs.contains(file) => {
            *loaded = Some(file.clone());
            c.set_runtime_state(RuntimeState::Stopped);
            format!("Loading program: {file}")
        }
        Command::Load(file) => format!("File not found: {file}"),
        Command::Play => {
            let ready =
                loaded.is_some() && c.robot_mode() == RobotMode::Running && c.safety_mode() == SafetyMode::Normal;
            if ready {
                c.set_runtime_state(RuntimeState::Playing);
                ok
            } else {
                failed
            }
        }
        Command::Stop if loaded.is_some() => {
            c.set_runtime_state(RuntimeState::Stopped);
            ok
        }
        Command::Pause if c.runtime_state() == RuntimeState::Playing => {
            c.set_runtime_state(RuntimeState::Paused);
            ok
        }
        Command::Stop | Command::Pause => failed,
        Command::UnlockProtectiveStop if c.safety_mode() == SafetyMode::ProtectiveStop => {
            c.unlock_protective_stop();
            ok
        }
        Command::UnlockProtectiveStop => failed,
        Command::CloseSafetyPopup => ok,
        Command::RobotMode => format!("Robotmode: {}", robot_mode_name(c.robot_mode())),
        Command::SafetyStatus => format!("Safetystatus: {}", safety_mode_name(c.safety_mode())),
        Command::Quit => return (ok, true),
    };
    (reply, false)
}
