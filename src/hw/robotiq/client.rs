//! An async client for the Robotiq URCap socket: `SET` / `GET` with checked replies, activation, and moves that
//! wait for the requested position to be taken and the fingers to stop, reporting what stopped them.

use std::net::SocketAddr;
use std::time::Duration;

use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::time::Instant;

use super::protocol::{GripperStatus, ObjectStatus, Var, parse_get_reply, set_line};

/// What can go wrong talking to the gripper.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotiqError {
    /// A socket read or write failed.
    #[error("gripper socket i/o: {0}")]
    Io(#[from] std::io::Error),
    /// No reply (or no connection) within the reply timeout.
    #[error("gripper gave no reply to `{command}` within {ms} ms")]
    Timeout {
        /// The line sent (or `connect ADDR`).
        command: String,
        /// The timeout, milliseconds.
        ms: u64,
    },
    /// The socket closed before the reply came.
    #[error("gripper closed the connection (waiting for the reply to `{command}`)")]
    Closed {
        /// The line sent.
        command: String,
    },
    /// A `SET` was answered with something other than `ack`.
    #[error("gripper answered `{command}` with {reply:?}, expected \"ack\"")]
    NoAck {
        /// The line sent.
        command: String,
        /// The reply received.
        reply: String,
    },
    /// A `GET` was answered with something other than `<VAR> <0..255>` for the variable asked.
    #[error("gripper answered `{command}` with {reply:?}, expected \"<VAR> <0..255>\"")]
    BadReply {
        /// The line sent.
        command: String,
        /// The reply received.
        reply: String,
    },
    /// The gripper reports a non-zero fault code.
    #[error("gripper reports fault {code} (FLT)")]
    Fault {
        /// The `FLT` code.
        code: u8,
    },
    /// Activation or a move did not finish within its timeout.
    #[error("gripper {what} did not finish within {ms} ms (STA {sta:?}, OBJ {obj:?})")]
    Unfinished {
        /// What was waited for (`activation`, `move`, ...).
        what: &'static str,
        /// The timeout, milliseconds.
        ms: u64,
        /// The last `STA` read, if any.
        sta: Option<u8>,
        /// The last `OBJ` read, if any.
        obj: Option<u8>,
    },
    /// `OBJ` reported a code outside 0..=3.
    #[error("gripper reported unknown object status {code} (OBJ)")]
    UnknownObjectStatus {
        /// The `OBJ` code.
        code: u8,
    },
}

/// Timing of the client.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotiqTiming {
    /// Per reply.
    pub reply_timeout: Duration,
    /// Between status polls.
    pub poll: Duration,
    /// Activation takes a few seconds on a real gripper.
    pub activation_timeout: Duration,
    /// A full stroke at the lowest speed takes a few seconds.
    pub move_timeout: Duration,
}

impl Default for RobotiqTiming {
    fn default() -> Self {
        RobotiqTiming {
            reply_timeout: Duration::from_secs(2),
            poll: Duration::from_millis(20),
            activation_timeout: Duration::from_secs(10),
            move_timeout: Duration::from_secs(10),
        }
    }
}

/// A connection to the gripper's URCap socket.
pub struct RobotiqClient {
    reader: BufReader<OwnedReadHalf>,
    writer: OwnedWriteHalf,
    timing: RobotiqTiming,
}

impl RobotiqClient {
    /// Connects to the URCap socket; the reply timeout bounds the connect.
    pub async fn connect(addr: SocketAddr, timing: RobotiqTiming) -> Result<RobotiqClient, RobotiqError> {
        let ms = timing.reply_timeout.as_millis() as u64;
        let stream = tokio::time::timeout(timing.reply_timeout, TcpStream::connect(addr))
            .await
            .map_err(|_| RobotiqError::Timeout { command: format!("connect {addr}"), ms })??;
        stream.set_nodelay(true)?;
        let (rd, writer) = stream.into_split();
        Ok(RobotiqClient { reader: BufReader::new(rd), writer, timing })
    }

    /// `SET ...`, expecting `ack`.
    pub async fn set(&mut self, assignments: &[(Var, u8)]) -> Result<(), RobotiqError> {
        let line = set_line(assignments);
        let reply = self.exchange(&line).await?;
        if reply == "ack" { Ok(()) } else { Err(RobotiqError::NoAck { command: line, reply }) }
    }

    /// `GET <var>`: `None` when the gripper answers `?` (not readable now).
    pub async fn get(&mut self, var: Var) -> Result<Option<u8>, RobotiqError> {
        let line = format!("GET {}", var.name());
        let reply = self.exchange(&line).await?;
        parse_get_reply(var, &reply)
    }

    /// `GET STA`: `None` when not readable now.
    pub async fn status(&mut self) -> Result<Option<GripperStatus>, RobotiqError> {
        Ok(self.get(Var::Sta).await?.map(GripperStatus::from_code))
    }

    /// Fault code, `Err(Fault)` when non-zero.
    pub async fn check_fault(&mut self) -> Result<(), RobotiqError> {
        match self.get(Var::Flt).await? {
            Some(code) if code != 0 => Err(RobotiqError::Fault { code }),
            _ => Ok(()),
        }
    }

    /// Resets and activates: `SET ACT 0`, wait ACT 0 and STA 0; `SET ACT 1`, wait STA 3.
    pub async fn activate(&mut self) -> Result<(), RobotiqError> {
        self.set(&[(Var::Act, 0)]).await?;
        let deadline = Instant::now() + self.timing.activation_timeout;
        loop {
            let (act, sta) = (self.get(Var::Act).await?, self.get(Var::Sta).await?);
            if act == Some(0) && sta == Some(0) {
                break;
            }
            self.wait(deadline, self.timing.activation_timeout, "reset", sta, None).await?;
        }
        self.set(&[(Var::Act, 1)]).await?;
        loop {
            let sta = self.get(Var::Sta).await?;
            if sta == Some(GripperStatus::Active.code()) {
                return self.check_fault().await;
            }
            self.check_fault().await?;
            self.wait(deadline, self.timing.activation_timeout, "activation", sta, None).await?;
        }
    }

    /// Moves to `position` (0 open .. 255 closed) at `speed` and `force`, waits until the request is taken
    /// (PRE == position) and the fingers stop, and says why they stopped.
    pub async fn move_to(&mut self, position: u8, speed: u8, force: u8) -> Result<ObjectStatus, RobotiqError> {
        self.set(&[(Var::Pos, position), (Var::Spe, speed), (Var::For, force), (Var::Gto, 1)]).await?;
        let deadline = Instant::now() + self.timing.move_timeout;
        while self.get(Var::Pre).await? != Some(position) {
            self.check_fault().await?;
            self.wait(deadline, self.timing.move_timeout, "position request", None, None).await?;
        }
        loop {
            let obj = self.get(Var::Obj).await?;
            match obj.map(|c| ObjectStatus::from_code(c).ok_or(RobotiqError::UnknownObjectStatus { code: c })) {
                Some(Ok(ObjectStatus::Moving)) | None => {}
                Some(status) => {
                    self.check_fault().await?;
                    return status;
                }
            }
            self.check_fault().await?;
            self.wait(deadline, self.timing.move_timeout, "move", None, obj).await?;
        }
    }

    /// Opens fully (position 0); says why the fingers stopped.
    pub async fn open(&mut self, speed: u8, force: u8) -> Result<ObjectStatus, RobotiqError> {
        self.move_to(0, speed, force).await
    }

    /// Closes fully (position 255); says why the fingers stopped.
    pub async fn close(&mut self, speed: u8, force: u8) -> Result<ObjectStatus, RobotiqError> {
        self.move_to(255, speed, force).await
    }

    /// Sleeps one poll, or fails once `limit` (which set `deadline`) has passed.
    async fn wait(
        &self,
        deadline: Instant,
        limit: Duration,
        what: &'static str,
        sta: Option<u8>,
        obj: Option<u8>,
    ) -> Result<(), RobotiqError> {
        if Instant::now() >= deadline {
            return Err(RobotiqError::Unfinished { what, ms: limit.as_millis() as u64, sta, obj });
        }
        tokio::time::sleep(self.timing.poll).await;
        Ok(())
    }

    async fn exchange(&mut self, line: &str) -> Result<String, RobotiqError> {
        self.writer.write_all(format!("{line}\n").as_bytes()).await?;
        let mut reply = String::new();
        let ms = self.timing.reply_timeout.as_millis() as u64;
        let read = tokio::time::timeout(self.timing.reply_timeout, self.reader.read_line(&mut reply))
            .await
            .map_err(|_| RobotiqError::Timeout { command: line.to_owned(), ms })??;
        if read == 0 {
            return Err(RobotiqError::Closed { command: line.to_owned() });
        }
        Ok(reply.trim_end_matches(['\r', '\n']).to_owned())
    }
}
