//! An in-process UR controller RTDE server for tests, written from the byte-level spec: it negotiates protocol 1/2,
//! answers setup requests with the controller's real types (NOT_FOUND for unknown names, IN_USE for input registers
//! another client owns), streams output data packages at the requested rate, applies input packages to its
//! registers, and integrates joint motion toward a target written to six input double registers (a stand-in for
//! the control program). Tests can inject a protective stop, an emergency stop, a stopped program, a silent stall,
//! input packages that stop reaching the program, and a disconnect, and read what the controller received and sent
//! (for the fault matrix: what was commanded after a fault).
//!
//! It also listens on an emulated secondary interface (TCP 30002): a script uploaded there that is binpick's control
//! program (`hw::urscript`: marker, protocol registers, parameters) replaces the stand-in and is executed cycle by
//! cycle as the script does it: servoj follows the streamed targets (velocity-limited), movej is a joint-space move
//! at the program's speed, stopj decelerates to rest, and a watchdog register that stops changing stops the arm and
//! reports a fault. Like the real interface, the secondary port replies nothing; a rejected script is only
//! recorded ([`Emulator::script_error`]), as the real controller only logs it.
//!
//! One thing a file: `config` (how the controller behaves), `controller` (the controller model, cycle by cycle),
//! `program` (the URScript control-program interpreter), `session` (the RTDE session server), `secondary` (the
//! secondary port), `controls` (what tests read and inject).

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use tokio::net::TcpListener;
use tokio::sync::watch;
use tokio::task::JoinHandle;
use tokio::time::MissedTickBehavior;

mod config;
mod controller;
mod controls;
mod program;
mod secondary;
mod session;

pub use config::EmulatorConfig;
pub use controller::ur5_tcp_pose;
pub use controls::{ControllerHandle, ReceivedInputs};

use controller::Controller;
use secondary::{ScriptLog, secondary_loop};
use session::accept_loop;

struct Shared {
    config: EmulatorConfig,
    controller: Mutex<Controller>,
    /// Bumped to make every open connection close.
    disconnect: watch::Sender<u64>,
    /// While set, no data packages are sent (a silent link: sockets stay open).
    stalled: AtomicBool,
    /// While set, input packages are read but not applied: the client's updates no longer reach the program.
    inputs_lost: AtomicBool,
    /// Every input package read, applied or not.
    received: Mutex<Vec<ReceivedInputs>>,
    /// When each data package was handed to a connection's writer.
    sent: Mutex<Vec<Instant>>,
    next_conn: AtomicU64,
    connections: AtomicU64,
    scripts: Mutex<ScriptLog>,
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
            inputs_lost: AtomicBool::new(false),
            received: Mutex::new(Vec::new()),
            sent: Mutex::new(Vec::new()),
            next_conn: AtomicU64::new(1),
            connections: AtomicU64::new(0),
            scripts: Mutex::new(ScriptLog::default()),
        });
        let clock = tokio::spawn(run_clock(shared.clone()));
        let accept = tokio::spawn(accept_loop(listener, shared.clone()));
        let scripts = tokio::spawn(secondary_loop(secondary, shared.clone()));
        Ok(Emulator { addr, secondary_addr, shared, tasks: vec![clock, accept, scripts] })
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
