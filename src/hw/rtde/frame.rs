//! Reading and writing whole RTDE packets on an async byte stream (the size field frames them).

use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt};

use super::error::RtdeError;
use super::packet::{HEADER_LEN, declared_size};

/// Reads one whole packet, header included. A closed stream is [`RtdeError::ConnectionLost`].
pub async fn read_packet<R: AsyncRead + Unpin>(r: &mut R) -> Result<Vec<u8>, RtdeError> {
    let mut header = [0u8; HEADER_LEN];
    r.read_exact(&mut header).await.map_err(lost)?;
    let size = declared_size(header)?;
    let mut packet = vec![0u8; size];
    packet[..HEADER_LEN].copy_from_slice(&header);
    r.read_exact(&mut packet[HEADER_LEN..]).await.map_err(lost)?;
    Ok(packet)
}

/// Writes one encoded packet.
pub async fn write_packet<W: AsyncWrite + Unpin>(w: &mut W, packet: &[u8]) -> Result<(), RtdeError> {
    w.write_all(packet).await.map_err(lost)
}

fn lost(e: std::io::Error) -> RtdeError {
    use std::io::ErrorKind::*;
    match e.kind() {
        UnexpectedEof | ConnectionReset | ConnectionAborted | BrokenPipe => {
            RtdeError::ConnectionLost { detail: format!("the peer closed the connection ({e})") }
        }
        _ => RtdeError::Io(e),
    }
}
