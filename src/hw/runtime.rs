//! `RuntimeThread`: a current-thread tokio runtime driven by a dedicated thread, which the
//! synchronous adapters (`UrArm`, `RobotiqGripper`) block on, so their background tasks (the
//! RTDE receive task) and timers keep running between and during port calls.

use std::future::Future;
use std::thread::JoinHandle;

use tokio::runtime::Handle;
use tokio::sync::oneshot;

/// A current-thread tokio runtime on its own thread; dropping it ends the thread.
pub struct RuntimeThread {
    handle: Handle,
    shutdown: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl RuntimeThread {
    /// Builds the runtime and starts its thread, named `name`.
    pub fn start(name: &str) -> std::io::Result<Self> {
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
        let handle = runtime.handle().clone();
        let (shutdown, stop) = oneshot::channel::<()>();
        let thread = std::thread::Builder::new().name(name.into()).spawn(move || {
            runtime.block_on(async {
                let _ = stop.await;
            })
        })?;
        Ok(Self { handle, shutdown: Some(shutdown), thread: Some(thread) })
    }

    /// The runtime's handle, to spawn tasks on it.
    pub fn handle(&self) -> &Handle {
        &self.handle
    }

    /// Runs `future` to completion on the runtime, blocking the calling thread.
    pub fn block_on<F: Future>(&self, future: F) -> F::Output {
        self.handle.block_on(future)
    }
}

impl Drop for RuntimeThread {
    /// Ends the thread; whatever owns sockets on the runtime must be dropped before this.
    fn drop(&mut self) {
        if let Some(s) = self.shutdown.take() {
            let _ = s.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
