//! An async dashboard client: one command line out, one reply line back, each reply checked against the text that
//! means success.

use std::net::SocketAddr;
use std::time::Duration;

use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::net::TcpStream;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};

use super::GREETING;
use super::command::{Command, robot_mode_from_name, safety_mode_from_name};
use crate::hw::rtde::{RobotMode, SafetyMode};

/// What can go wrong talking to the dashboard server.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DashboardError {
    /// A socket read or write failed.
    #[error("dashboard i/o: {0}")]
    Io(#[from] std::io::Error),
    /// The server's first line is not the dashboard greeting: something else listens on the port.
    #[error("dashboard at {addr} greeted with {got:?}, expected {GREETING:?}")]
    Greeting {
        /// The address connected to.
        addr: SocketAddr,
        /// The line received.
        got: String,
    },
    /// The reply does not start with the command's success text.
    #[error("dashboard refused `{command}`: {reply:?}")]
    Refused {
        /// The command line sent.
        command: String,
        /// The reply line received.
        reply: String,
    },
    /// No reply (or no connection) within the client's timeout.
    #[error("dashboard gave no reply to `{command}` within {ms} ms")]
    Timeout {
        /// The command line sent (or `connect ADDR`).
        command: String,
        /// The timeout, milliseconds.
        ms: u64,
    },
    /// The server closed the connection before replying.
    #[error("dashboard closed the connection (waiting for the reply to `{command}`)")]
    Closed {
        /// The command line sent.
        command: String,
    },
    /// A program name that is not one line ending in `.urp`; refused before sending.
    #[error("dashboard program {name:?} is not a one-line .urp file name")]
    BadProgram {
        /// The name given.
        name: String,
    },
    /// A mode query's reply names a mode this client does not know.
    #[error("dashboard reply {reply:?} to `{command}` names no known mode")]
    UnknownMode {
        /// The command line sent.
        command: String,
        /// The reply line received.
        reply: String,
    },
}

/// A connection to a UR dashboard server.
pub struct DashboardClient {
    reader: BufReader<OwnedReadHalf>,
    writer: OwnedWriteHalf,
    timeout: Duration,
}

impl DashboardClient {
    /// Connects and checks the greeting; `timeout` bounds the connect and every reply.
    pub async fn connect(addr: SocketAddr, timeout: Duration) -> Result<DashboardClient, DashboardError> {
        let stream = tokio::time::timeout(timeout, TcpStream::connect(addr)).await.map_err(|_| {
            DashboardError::Timeout { command: format!("connect {addr}"), ms: timeout.as_millis() as u64 }
        })??;
        stream.set_nodelay(true)?;
        let (rd, writer) = stream.into_split();
        let mut client = DashboardClient { reader: BufReader::new(rd), writer, timeout };
        let got = client.read_reply("(greeting)").await?;
        if got != GREETING {
            return Err(DashboardError::Greeting { addr, got });
        }
        Ok(client)
    }

    /// Sends a command and returns its reply line, whatever it says.
    pub async fn send(&mut self, command: &Command) -> Result<String, DashboardError> {
        let line = command.line();
        self.writer.write_all(format!("{line}\n").as_bytes()).await?;
        self.read_reply(&line).await
    }

    /// Sends a command and checks that the reply means success.
    pub async fn execute(&mut self, command: &Command) -> Result<String, DashboardError> {
        let reply = self.send(command).await?;
        if reply.starts_with(command.success_prefix()) {
            Ok(reply)
        } else {
            Err(DashboardError::Refused { command: command.line(), reply })
        }
    }

    /// Powers the arm on.
    pub async fn power_on(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::PowerOn).await.map(drop)
    }

    /// Powers the arm off.
    pub async fn power_off(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::PowerOff).await.map(drop)
    }

    /// Releases the brakes of a powered arm.
    pub async fn brake_release(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::BrakeRelease).await.map(drop)
    }

    /// Loads a `.urp` program; a name with a line break or without the extension is refused before sending.
    pub async fn load(&mut self, program: &str) -> Result<(), DashboardError> {
        if !program.ends_with(".urp") || program.contains(['\n', '\r']) || program.trim() != program {
            return Err(DashboardError::BadProgram { name: program.to_owned() });
        }
        self.execute(&Command::Load(program.to_owned())).await.map(drop)
    }

    /// Starts the loaded program.
    pub async fn play(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::Play).await.map(drop)
    }

    /// Stops the running program.
    pub async fn stop(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::Stop).await.map(drop)
    }

    /// Pauses the running program.
    pub async fn pause(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::Pause).await.map(drop)
    }

    /// Leaves a protective stop. Call it only on an explicit operator command, after the cause was inspected.
    pub async fn unlock_protective_stop(&mut self) -> Result<(), DashboardError> {
        self.execute(&Command::UnlockProtectiveStop).await.map(drop)
    }

    /// Asks for the arm's mode.
    pub async fn robot_mode(&mut self) -> Result<RobotMode, DashboardError> {
        let reply = self.execute(&Command::RobotMode).await?;
        let name = &reply[Command::RobotMode.success_prefix().len()..];
        robot_mode_from_name(name.trim())
            .ok_or(DashboardError::UnknownMode { command: Command::RobotMode.line(), reply })
    }

    /// Asks for the safety mode.
    pub async fn safety_status(&mut self) -> Result<SafetyMode, DashboardError> {
        let reply = self.execute(&Command::SafetyStatus).await?;
        let name = &reply[Command::SafetyStatus.success_prefix().len()..];
        safety_mode_from_name(name.trim())
            .ok_or(DashboardError::UnknownMode { command: Command::SafetyStatus.line(), reply })
    }

    /// Says goodbye; the server closes the connection.
    pub async fn quit(mut self) -> Result<(), DashboardError> {
        self.execute(&Command::Quit).await.map(drop)
    }

    async fn read_reply(&mut self, command: &str) -> Result<String, DashboardError> {
        let mut line = String::new();
        let read = tokio::time::timeout(self.timeout, self.reader.read_line(&mut line)).await.map_err(|_| {
            DashboardError::Timeout { command: command.to_owned(), ms: self.timeout.as_millis() as u64 }
        })??;
        if read == 0 {
            return Err(DashboardError::Closed { command: command.to_owned() });
        }
        Ok(line.trim_end_matches(['\r', '\n']).to_owned())
    }
}
