//! The secondary port (TCP 30002): URScript text in, nothing out; the script is loaded into the controller.

use std::sync::Arc;
use std::time::{Duration, Instant};

use tokio::io::AsyncReadExt;
use tokio::net::TcpListener;

use super::{Shared, lock};

/// Largest script the emulated secondary interface reads (the control program is ~4 kB).
const MAX_SCRIPT_BYTES: u64 = 1 << 20;
/// How long the secondary interface waits for a client to finish sending its script.
const SCRIPT_READ_TIMEOUT: Duration = Duration::from_secs(10);

/// What the emulated secondary interface received.
#[derive(Debug, Default)]
pub(super) struct ScriptLog {
    pub(super) last: Option<String>,
    pub(super) error: Option<String>,
    /// When each script arrived.
    pub(super) arrived: Vec<Instant>,
}

/// The secondary interface: each connection sends script text and closes (or goes quiet); the script then runs.
pub(super) async fn secondary_loop(listener: TcpListener, shared: Arc<Shared>) {
    while let Ok((stream, _)) = listener.accept().await {
        let shared = shared.clone();
        tokio::spawn(async move {
            let mut bytes = Vec::new();
            let mut limited = stream.take(MAX_SCRIPT_BYTES);
            // A client that keeps the socket open is done when it goes quiet; the script so far counts.
            let _ = tokio::time::timeout(SCRIPT_READ_TIMEOUT, limited.read_to_end(&mut bytes)).await;
            if bytes.is_empty() {
                return;
            }
            let arrived = Instant::now();
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let result = shared.lock().load_script(&text);
            if let Err(e) = &result {
                tracing::warn!("emulated secondary interface: script not started: {e}");
            }
            let mut log = lock(&shared.scripts);
            log.last = Some(text);
            log.arrived.push(arrived);
            // A controller only logs why; `Emulator::script_error` reports that text.
            log.error = result.err().map(|e| e.to_string());
        });
    }
}
