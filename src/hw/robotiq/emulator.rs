//! An in-process Robotiq URCap socket server for tests: `SET` / `GET` lines answered as the URCap does, activation
//! through STA 1 to STA 3, and a simulated finger that travels at a speed set by SPE and stops on an object placed
//! in its stroke. Time advances with the wall clock, evaluated when a request arrives. Tests can inject a fault code
//! (the fingers stop), jam the fingers (they stop short and OBJ stays "moving") and read every exchange with its time.

use std::net::SocketAddr;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::net::{TcpListener, TcpStream};
use tokio::task::{JoinHandle, JoinSet};

use super::protocol::{ObjectStatus, Var};

/// Fault the gripper reports when asked to move before it is activated (Robotiq: "the activation bit must be set
/// prior to performing the action").
pub const FAULT_NOT_ACTIVATED: u8 = 0x07;

/// How the emulated gripper behaves.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotiqEmulatorConfig {
    /// From ACT 1 to STA 3 (a real 2F-85 takes a few seconds; tests want less).
    pub activation_time: Duration,
    /// Finger position (0..255) where an object blocks closing; `None` for an empty grasp.
    pub object_at: Option<u8>,
}

impl Default for RobotiqEmulatorConfig {
    fn default() -> Self {
        RobotiqEmulatorConfig { activation_time: Duration::from_millis(100), object_at: None }
    }
}

/// Finger travel in position units per second at SPE = `s`: a full stroke takes about 5 s at SPE 0 and about
/// 0.6 s at SPE 255, the 2F-85's 20..150 mm/s over its 85 mm stroke.
fn finger_rate(spe: u8) -> f64 {
    50.0 + f64::from(spe) * (380.0 / 255.0)
}

#[derive(Debug)]
struct Gripper {
    config: RobotiqEmulatorConfig,
    act: u8,
    gto: u8,
    pos_request: u8,
    spe: u8,
    force: u8,
    /// The taken request (PRE).
    pre: u8,
    sta: u8,
    flt: u8,
    obj: ObjectStatus,
    /// Finger position, 0..255.
    position: f64,
    activated_at: Option<Instant>,
    updated: Instant,
    /// Jammed: the fingers do not move, whatever is requested.
    stuck: bool,
    exchanges: Vec<Exchange>,
}

/// One line the gripper socket received, when, and its reply (`None`: not understood, no reply).
#[derive(Debug, Clone, PartialEq)]
pub struct Exchange {
    /// When the line was read.
    pub at: Instant,
    /// The line, without its newline.
    pub line: String,
    /// The reply sent, without its newline.
    pub reply: Option<String>,
}

impl Gripper {
    /// A gripper as it powers up: not activated, fingers open, nothing received.
    fn new(config: RobotiqEmulatorConfig, now: Instant) -> Self {
        Self {
            config,
            act: 0,
            gto: 0,
            pos_request: 0,
            spe: 0,
            force: 0,
            pre: 0,
            sta: 0,
            flt: 0,
            obj: ObjectStatus::AtPosition,
            position: 0.0,
            activated_at: None,
            updated: now,
            stuck: false,
            exchanges: Vec::new(),
        }
    }

    /// Advances the finger to `now`.
    fn update(&mut self, now: Instant) {
        let dt = now.saturating_duration_since(self.updated).as_secs_f64();
        self.updated = now;
        if let Some(t) = self.activated_at
            && self.sta == 1
            && now.saturating_duration_since(t) >= self.config.activation_time
        {
            self.sta = 3;
        }
        // A fault stops the fingers where they are, as a jam does.
        if self.sta != 3 || self.gto != 1 || self.obj != ObjectStatus::Moving || self.flt != 0 || self.stuck {
            return;
        }
        let target = f64::from(self.pre);
        let step = finger_rate(self.spe) * dt;
        let closing = target > self.position;
        let mut next = if closing { (self.position + step).min(target) } else { (self.position - step).max(target) };
        // Closing onto an object stops the fingers on it.
        if let Some(object) = self.config.object_at.map(f64::from)
            && closing
            && next >= object
            && self.position <= object
            && target > object
        {
            next = object;
            self.obj = ObjectStatus::StoppedClosing;
        } else if next == target {
            self.obj = ObjectStatus::AtPosition;
        }
        self.position = next;
    }

    fn set(&mut self, var: Var, value: u8, now: Instant) {
        match var {
            Var::Act => {
                if value == 0 {
                    self.act = 0;
                    self.sta = 0;
                    self.gto = 0;
                    self.flt = 0;
                    self.activated_at = None;
                } else if self.act == 0 {
                    self.act = 1;
                    self.sta = 1;
                    self.activated_at = Some(now);
                }
            }
            Var::Gto => {
                if value == 1 && self.sta != 3 {
                    self.flt = FAULT_NOT_ACTIVATED;
                    return;
                }
                self.gto = value.min(1);
                if self.gto == 1 {
                    // A new go-to takes the position request and starts the fingers.
                    self.pre = self.pos_request;
                    self.obj = if f64::from(self.pre) == self.position {
                        ObjectStatus::AtPosition
                    } else {
                        ObjectStatus::Moving
                    };
                }
            }
            Var::Pos => self.pos_request = value,
            Var::Spe => self.spe = value,
            Var::For => self.force = value,
            // Status variables are read-only; the URCap acknowledges and ignores writes to them.
            Var::Sta | Var::Pre | Var::Obj | Var::Flt => {}
        }
    }

    fn get(&self, var: Var) -> Option<u8> {
        match var {
            Var::Act => Some(self.act),
            Var::Gto => Some(self.gto),
            // The finger position is known only once activated.
            Var::Pos => (self.sta == 3).then(|| self.position.round() as u8),
            Var::Spe => Some(self.spe),
            Var::For => Some(self.force),
            Var::Sta => Some(self.sta),
            Var::Pre => Some(self.pre),
            Var::Obj => Some(self.obj.code()),
            Var::Flt => Some(self.flt),
        }
    }

    /// The reply to one line; `None` for a line the URCap does not understand (it stays silent).
    fn answer(&mut self, line: &str, now: Instant) -> Option<String> {
        self.update(now);
        let mut words = line.split_whitespace();
        match words.next()? {
            "GET" => {
                let var = Var::parse(words.next()?)?;
                if words.next().is_some() {
                    return None;
                }
                Some(match self.get(var) {
                    Some(v) => format!("{} {v}", var.name()),
                    None => format!("{} ?", var.name()),
                })
            }
            "SET" => {
                let rest: Vec<&str> = words.collect();
                if rest.is_empty() || !rest.len().is_multiple_of(2) {
                    return None;
                }
                let mut parsed = Vec::new();
                for pair in rest.chunks(2) {
                    // Values beyond a register byte are clamped, as the gripper registers are bytes.
                    let value: i64 = pair[1].parse().ok()?;
                    parsed.push((Var::parse(pair[0])?, value.clamp(0, 255) as u8));
                }
                // GTO last, so `SET GTO 1 POS 200` moves to 200 like `SET POS 200 GTO 1`.
                parsed.sort_by_key(|(v, _)| *v == Var::Gto);
                for (var, value) in parsed {
                    self.set(var, value, now);
                }
                Some("ack".into())
            }
            _ => None,
        }
    }
}

/// A running emulated gripper socket on 127.0.0.1; stops, closing its connections, when dropped.
pub struct RobotiqEmulator {
    addr: SocketAddr,
    gripper: Arc<Mutex<Gripper>>,
    task: JoinHandle<()>,
}

impl RobotiqEmulator {
    /// Binds 127.0.0.1 on an ephemeral port and starts serving.
    pub async fn start(config: RobotiqEmulatorConfig) -> std::io::Result<RobotiqEmulator> {
        let listener = TcpListener::bind("127.0.0.1:0").await?;
        let addr = listener.local_addr()?;
        let gripper = Arc::new(Mutex::new(Gripper::new(config, Instant::now())));
        let task = tokio::spawn(accept_loop(listener, gripper.clone()));
        Ok(RobotiqEmulator { addr, gripper, task })
    }

    /// The emulated socket's address.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    fn lock(&self) -> MutexGuard<'_, Gripper> {
        self.gripper.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Finger position now (0 open .. 255 closed).
    pub fn position(&self) -> f64 {
        let mut g = self.lock();
        g.update(Instant::now());
        g.position
    }

    /// Places (or removes) an object in the stroke.
    pub fn set_object(&self, at: Option<u8>) {
        self.lock().config.object_at = at;
    }

    /// Makes the gripper report a fault code; the fingers stop.
    pub fn inject_fault(&self, code: u8) {
        let mut g = self.lock();
        g.update(Instant::now());
        g.flt = code;
    }

    /// Jams (or frees) the fingers: while jammed they do not move and a move never finishes (OBJ stays 0).
    pub fn set_stuck(&self, stuck: bool) {
        let mut g = self.lock();
        g.update(Instant::now());
        g.stuck = stuck;
    }

    /// Every line received, in order.
    pub fn received(&self) -> Vec<String> {
        self.lock().exchanges.iter().map(|e| e.line.clone()).collect()
    }

    /// Every line received with its time and reply, in order.
    pub fn exchanges(&self) -> Vec<Exchange> {
        self.lock().exchanges.clone()
    }
}

impl Drop for RobotiqEmulator {
    fn drop(&mut self) {
        self.task.abort();
    }
}

async fn accept_loop(listener: TcpListener, gripper: Arc<Mutex<Gripper>>) {
    // The connections live in this set, so aborting the loop (dropping the emulator) closes them too.
    let mut connections = JoinSet::new();
    while let Ok((stream, _)) = listener.accept().await {
        connections.spawn(serve(stream, gripper.clone()));
        while connections.try_join_next().is_some() {}
    }
}

async fn serve(stream: TcpStream, gripper: Arc<Mutex<Gripper>>) {
    let (rd, mut wr) = stream.into_split();
    let mut lines = BufReader::new(rd).lines();
    while let Ok(Some(line)) = lines.next_line().await {
        let reply = {
            let mut g = gripper.lock().unwrap_or_else(|e| e.into_inner());
            let at = Instant::now();
            let reply = g.answer(&line, at);
            g.exchanges.push(Exchange { at, line, reply: reply.clone() });
            reply
        };
        if let Some(reply) = reply
            && wr.write_all(format!("{reply}\n").as_bytes()).await.is_err()
        {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gripper(object_at: Option<u8>, t0: Instant) -> Gripper {
        Gripper::new(RobotiqEmulatorConfig { activation_time: Duration::from_millis(100), object_at }, t0)
    }

    #[test]
    fn the_finger_travels_at_the_set_speed_and_stops_on_the_object() {
        let t0 = Instant::now();
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        let mut g = gripper(Some(100), t0);
        assert_eq!(g.answer("SET ACT 1", at(0)).as_deref(), Some("ack"));
        assert_eq!(g.answer("GET STA", at(50)).as_deref(), Some("STA 1"), "still activating");
        assert_eq!(g.answer("GET STA", at(100)).as_deref(), Some("STA 3"));
        assert_eq!(g.answer("SET GTO 1 POS 255 SPE 255", at(100)).as_deref(), Some("ack"), "GTO applies last");
        assert_eq!(g.answer("GET PRE", at(100)).as_deref(), Some("PRE 255"));
        g.update(at(200));
        assert!((g.position - finger_rate(255) * 0.1).abs() < 1e-6, "{}", g.position);
        assert_eq!(g.obj, ObjectStatus::Moving);
        g.update(at(2000));
        assert_eq!((g.position, g.obj), (100.0, ObjectStatus::StoppedClosing));
        assert_eq!(g.answer("GET OBJ", at(2000)).as_deref(), Some("OBJ 2"));
        assert_eq!(g.answer("GET BOGUS", at(2000)), None, "not understood: no reply");
        assert_eq!(g.answer("SET POS", at(2000)), None);
    }
}
