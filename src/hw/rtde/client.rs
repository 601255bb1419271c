//! An async RTDE client: connects, negotiates protocol 2 (falling back to 1), reads the controller version, sets up
//! output and input recipes, starts and pauses streaming, and runs a receive task that decodes data packages into
//! [`RobotState`], publishes the latest on a watch channel, logs text messages with `tracing`, and declares the link
//! lost when no package arrives for a few periods.

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU8, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use tokio::net::TcpStream;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::sync::{mpsc, watch};
use tokio::task::JoinHandle;

use super::error::RtdeError;
use super::frame::{read_packet, write_packet};
use super::packet::{ClientPacket, ControllerVersion, Protocol, ServerPacket, TextMessage};
use super::recipe::{InputRecipe, OutputRecipe, accept_types};
use super::state::RobotState;
use super::types::Value;

/// Text messages kept for [`RtdeClient::text_messages`].
const KEPT_MESSAGES: usize = 64;
/// Highest output rate of any UR controller (e-Series).
pub const MAX_FREQUENCY: f64 = 500.0;

/// Client tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct ClientConfig {
    /// How long opening the TCP link may take.
    pub connect_timeout: Duration,
    /// How long a request (setup, start, pause) waits for its reply.
    pub request_timeout: Duration,
    /// While streaming, the link is lost after this many output periods without a data package.
    pub lost_after_periods: u32,
    /// The output rate assumed under protocol 1, which cannot request one (CB3: 125 Hz).
    pub protocol1_frequency: f64,
}

impl Default for ClientConfig {
    fn default() -> Self {
        ClientConfig {
            connect_timeout: Duration::from_secs(3),
            request_timeout: Duration::from_secs(2),
            lost_after_periods: 10,
            protocol1_frequency: 125.0,
        }
    }
}

/// State shared between the client and its receive task.
struct Link {
    protocol: AtomicU8,
    output: Mutex<Option<OutputRecipe>>,
    /// Why the receive task ended, once it has.
    lost: Mutex<Option<String>>,
    received: AtomicU64,
    messages: Mutex<VecDeque<TextMessage>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Link {
    fn protocol(&self) -> Protocol {
        if self.protocol.load(Ordering::SeqCst) == 2 { Protocol::V2 } else { Protocol::V1 }
    }

    fn lost_error(&self) -> RtdeError {
        let detail = lock(&self.lost).clone().unwrap_or_else(|| "the receive task ended".into());
        RtdeError::ConnectionLost { detail }
    }
}

/// A connection to a UR controller's RTDE interface.
pub struct RtdeClient {
    addr: SocketAddr,
    config: ClientConfig,
    writer: OwnedWriteHalf,
    replies: mpsc::Receiver<ServerPacket>,
    link: Arc<Link>,
    states: watch::Receiver<Option<RobotState>>,
    reader: JoinHandle<()>,
    version: ControllerVersion,
    output: Option<OutputRecipe>,
    inputs: Vec<InputRecipe>,
    streaming: bool,
}

impl RtdeClient {
    /// Connects, negotiates the protocol version (2, else 1) and reads the controller version.
    pub async fn connect(addr: SocketAddr, config: ClientConfig) -> Result<RtdeClient, RtdeError> {
        let stream = tokio::time::timeout(config.connect_timeout, TcpStream::connect(addr)).await.map_err(|_| {
            RtdeError::ConnectionLost { detail: format!("no connection to {addr} within {:?}", config.connect_timeout) }
        })??;
        // Small packets at a fixed rate: Nagle's delay would add latency to every input package.
        stream.set_nodelay(true)?;
        let (rd, writer) = stream.into_split();
        let link = Arc::new(Link {
            protocol: AtomicU8::new(1),
            output: Mutex::new(None),
            lost: Mutex::new(None),
            received: AtomicU64::new(0),
            messages: Mutex::new(VecDeque::new()),
        });
        let (reply_tx, replies) = mpsc::channel(16);
        let (state_tx, states) = watch::channel(None);
        let reader = tokio::spawn(receive_loop(rd, link.clone(), reply_tx, state_tx, config.lost_after_periods));
        let mut client = RtdeClient {
            addr,
            config,
            writer,
            replies,
            link,
            states,
            reader,
            version: ControllerVersion { major: 0, minor: 0, bugfix: 0, build: 0 },
            output: None,
            inputs: Vec::new(),
            streaming: false,
        };
        client.negotiate().await?;
        Ok(client)
    }

    async fn negotiate(&mut self) -> Result<(), RtdeError> {
        let mut accepted = None;
        for version in [2u16, 1] {
            match self.request(ClientPacket::RequestProtocolVersion(version), "protocol version").await? {
                ServerPacket::ProtocolVersionAccepted(true) => {
                    accepted = Some(version);
                    break;
                }
                ServerPacket::ProtocolVersionAccepted(false) => {
                    tracing::debug!(version, "RTDE protocol version rejected");
                }
                other => return Err(unexpected("protocol version", &other)),
            }
        }
        let version = accepted.ok_or(RtdeError::ProtocolRejected)?;
        self.link.protocol.store(version as u8, Ordering::SeqCst);
        match self.request(ClientPacket::GetUrControlVersion, "controller version").await? {
            ServerPacket::UrControlVersion(v) => self.version = v,
            other => return Err(unexpected("controller version", &other)),
        }
        tracing::info!(addr = %self.addr, protocol = version, controller = %self.version, "RTDE connected");
        Ok(())
    }

    /// The protocol version the controller accepted.
    pub fn protocol(&self) -> Protocol {
        self.link.protocol()
    }

    /// The URControl version the controller reported at connection.
    pub fn controller_version(&self) -> ControllerVersion {
        self.version
    }

    /// The output recipe set up, if any.
    pub fn output_recipe(&self) -> Option<&OutputRecipe> {
        self.output.as_ref()
    }

    /// The input recipes set up, in setup order.
    pub fn input_recipes(&self) -> &[InputRecipe] {
        &self.inputs
    }

    /// Sets up the output recipe; `frequency` (Hz, at most 500) is sent under protocol 2 only. An unknown name is
    /// [`RtdeError::NotFound`] naming it.
    pub async fn setup_outputs(&mut self, names: &[&str], frequency: f64) -> Result<OutputRecipe, RtdeError> {
        if self.streaming {
            return Err(RtdeError::NotReady { what: "setup outputs", needs: "pause" });
        }
        if !(frequency > 0.0 && frequency <= MAX_FREQUENCY) {
            return Err(RtdeError::BadFrequency { frequency });
        }
        let v2 = self.protocol() == Protocol::V2;
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        let request = ClientPacket::SetupOutputs { frequency: v2.then_some(frequency), names: names.clone() };
        let (recipe_id, types) = match self.request(request, "setup outputs").await? {
            ServerPacket::SetupOutputsReply { recipe_id, types } => (recipe_id, types),
            other => return Err(unexpected("setup outputs", &other)),
        };
        let types = accept_types(&names, &types)?;
        let frequency = if v2 { frequency } else { self.config.protocol1_frequency };
        let recipe = OutputRecipe { id: recipe_id, names, types, frequency };
        *lock(&self.link.output) = Some(recipe.clone());
        self.output = Some(recipe.clone());
        Ok(recipe)
    }

    /// Sets up an input recipe. Unknown names are [`RtdeError::NotFound`], registers owned by another client
    /// [`RtdeError::InUse`].
    pub async fn setup_inputs(&mut self, names: &[&str]) -> Result<InputRecipe, RtdeError> {
        if self.streaming {
            return Err(RtdeError::NotReady { what: "setup inputs", needs: "pause" });
        }
        let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        let (recipe_id, types) =
            match self.request(ClientPacket::SetupInputs { names: names.clone() }, "setup inputs").await? {
                ServerPacket::SetupInputsReply { recipe_id, types } => (recipe_id, types),
                other => return Err(unexpected("setup inputs", &other)),
            };
        let types = accept_types(&names, &types)?;
        let recipe = InputRecipe { id: recipe_id, names, types };
        self.inputs.push(recipe.clone());
        Ok(recipe)
    }

    /// Starts the output stream.
    pub async fn start(&mut self) -> Result<(), RtdeError> {
        if self.output.is_none() {
            return Err(RtdeError::NotReady { what: "start", needs: "an output recipe" });
        }
        match self.request(ClientPacket::Start, "start").await? {
            ServerPacket::StartAccepted(true) => {
                self.streaming = true;
                Ok(())
            }
            ServerPacket::StartAccepted(false) => Err(RtdeError::Rejected { what: "start" }),
            other => Err(unexpected("start", &other)),
        }
    }

    /// Pauses the output stream (recipes can then be set up again).
    pub async fn pause(&mut self) -> Result<(), RtdeError> {
        match self.request(ClientPacket::Pause, "pause").await? {
            ServerPacket::PauseAccepted(true) => {
                self.streaming = false;
                Ok(())
            }
            ServerPacket::PauseAccepted(false) => Err(RtdeError::Rejected { what: "pause" }),
            other => Err(unexpected("pause", &other)),
        }
    }

    /// Sends one input data package; values are checked against the recipe's types first.
    pub async fn send_inputs(&mut self, recipe: &InputRecipe, values: &[Value]) -> Result<(), RtdeError> {
        let payload = recipe.encode(values)?;
        self.send(ClientPacket::Data { recipe_id: recipe.id, payload }).await
    }

    /// Whether output data packages are flowing (started, not paused).
    pub fn is_streaming(&self) -> bool {
        self.streaming
    }

    /// The latest decoded state, if any package has arrived.
    pub fn latest(&self) -> Option<RobotState> {
        self.states.borrow().clone()
    }

    /// A receiver of the latest state, for another task.
    pub fn subscribe(&self) -> watch::Receiver<Option<RobotState>> {
        self.states.clone()
    }

    /// Waits for the next data package; [`RtdeError::ConnectionLost`] once the link is gone.
    pub async fn next_state(&mut self) -> Result<RobotState, RtdeError> {
        if !self.streaming {
            return Err(RtdeError::NotReady { what: "next state", needs: "start" });
        }
        loop {
            if self.states.changed().await.is_err() {
                return Err(self.link.lost_error());
            }
            if let Some(s) = self.states.borrow_and_update().clone() {
                return Ok(s);
            }
        }
    }

    /// Marks the latest state as seen, so that the next [`RtdeClient::next_state`] waits for a
    /// package that arrives after this call (none is taken from before a silence).
    pub fn skip_pending(&mut self) {
        self.states.borrow_and_update();
    }

    /// Data packages decoded so far.
    pub fn packages_received(&self) -> u64 {
        self.link.received.load(Ordering::SeqCst)
    }

    /// The last text messages from the controller (also logged).
    pub fn text_messages(&self) -> Vec<TextMessage> {
        lock(&self.link.messages).iter().cloned().collect()
    }

    /// Why the link ended, once it has.
    pub fn lost(&self) -> Option<RtdeError> {
        self.reader.is_finished().then(|| self.link.lost_error())
    }

    async fn send(&mut self, packet: ClientPacket) -> Result<(), RtdeError> {
        if self.reader.is_finished() {
            return Err(self.link.lost_error());
        }
        let bytes = packet.encode(self.protocol())?;
        write_packet(&mut self.writer, &bytes).await
    }

    /// Sends a request and waits for the reply of the same packet type.
    async fn request(&mut self, packet: ClientPacket, expected: &'static str) -> Result<ServerPacket, RtdeError> {
        let kind = packet.kind();
        // A reply that came after an earlier request timed out must not answer this one.
        while self.replies.try_recv().is_ok() {}
        self.send(packet).await?;
        let timeout = self.config.request_timeout;
        match tokio::time::timeout(timeout, self.replies.recv()).await {
            Err(_) => Err(RtdeError::ReplyTimeout { expected, ms: timeout.as_millis() as u64 }),
            Ok(None) => Err(self.link.lost_error()),
            Ok(Some(reply)) if reply.kind() == kind => Ok(reply),
            Ok(Some(reply)) => Err(unexpected(expected, &reply)),
        }
    }
}

impl Drop for RtdeClient {
    fn drop(&mut self) {
        self.reader.abort();
    }
}

fn unexpected(expected: &'static str, got: &ServerPacket) -> RtdeError {
    RtdeError::UnexpectedReply { expected, got: got.kind() as char }
}

/// Reads packets until the link fails: data packages become states, text messages are logged, replies go to the
/// client. While streaming, a silence of `lost_after` periods ends the link.
async fn receive_loop(
    mut rd: OwnedReadHalf,
    link: Arc<Link>,
    replies: mpsc::Sender<ServerPacket>,
    states: watch::Sender<Option<RobotState>>,
    lost_after: u32,
) {
    let mut watchdog: Option<Duration> = None;
    let end: RtdeError = loop {
        let read = match watchdog {
            Some(limit) => match tokio::time::timeout(limit, read_packet(&mut rd)).await {
                Ok(r) => r,
                Err(_) => {
                    break RtdeError::ConnectionLost {
                        detail: format!("no data package for {} ms ({lost_after} periods)", limit.as_millis()),
                    };
                }
            },
            None => read_packet(&mut rd).await,
        };
        let packet = match read.and_then(|bytes| ServerPacket::decode(&bytes, link.protocol())) {
            Ok(p) => p,
            Err(e) => break e,
        };
        match packet {
            ServerPacket::Data { recipe_id, payload } => {
                let decoded = match lock(&link.output).as_ref() {
                    Some(recipe) => RobotState::decode(recipe, recipe_id, &payload),
                    None => Err(RtdeError::NotReady { what: "a data package", needs: "an output recipe" }),
                };
                // A package that does not fit the recipe means the two sides disagree: no later state can be
                // trusted either, so the link ends with that reason.
                match decoded {
                    Ok(state) => {
                        link.received.fetch_add(1, Ordering::SeqCst);
                        states.send_replace(Some(state));
                    }
                    Err(e) => break e,
                }
            }
            ServerPacket::TextMessage(m) => {
                log_message(&m);
                let mut kept = lock(&link.messages);
                if kept.len() == KEPT_MESSAGES {
                    kept.pop_front();
                }
                kept.push_back(m);
            }
            reply => {
                match reply {
                    ServerPacket::StartAccepted(true) => {
                        let frequency = lock(&link.output).as_ref().map_or(125.0, |r| r.frequency);
                        watchdog = Some(Duration::from_secs_f64(f64::from(lost_after.max(1)) / frequency));
                    }
                    ServerPacket::PauseAccepted(true) => watchdog = None,
                    _ => {}
                }
                if replies.send(reply).await.is_err() {
                    return;
                }
            }
        }
    };
    tracing::error!(error = %end, "RTDE link ended");
    let detail = match end {
        RtdeError::ConnectionLost { detail } => detail,
        other => other.to_string(),
    };
    *lock(&link.lost) = Some(detail);
}

fn log_message(m: &TextMessage) {
    match m.level {
        TextMessage::EXCEPTION | TextMessage::ERROR => {
            tracing::error!(source = %m.source, "RTDE controller: {}", m.message)
        }
        TextMessage::WARNING => tracing::warn!(source = %m.source, "RTDE controller: {}", m.message),
        _ => tracing::info!(source = %m.source, "RTDE controller: {}", m.message),
    }
}
