//! Emulators served from their own tokio runtime thread, so the blocking adapters under test
//! run on the test thread.

use std::future::Future;
use std::thread::JoinHandle;

use tokio::sync::oneshot;

/// What `start` built (one emulator or several), kept served by a runtime on its own thread
/// until this is dropped: `T` is dropped first (closing its sockets), then the runtime stops.
pub struct OnRuntimeThread<T> {
    served: Option<T>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl<T> OnRuntimeThread<T> {
    /// Builds `T` on a fresh current-thread runtime, then moves the runtime to a thread that
    /// keeps serving it.
    pub fn start(start: impl Future<Output = T>) -> OnRuntimeThread<T> {
        OnRuntimeThread::try_start(async { Ok::<T, std::io::Error>(start.await) }).unwrap()
    }

    /// As `start`, for a start that can fail (a port in use): its error, and nothing left running.
    pub fn try_start(start: impl Future<Output = std::io::Result<T>>) -> std::io::Result<OnRuntimeThread<T>> {
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
        let served = runtime.block_on(start)?;
        let (stop, stopped) = oneshot::channel::<()>();
        let thread = std::thread::spawn(move || {
            runtime.block_on(async {
                let _ = stopped.await;
            })
        });
        Ok(OnRuntimeThread { served: Some(served), stop: Some(stop), thread: Some(thread) })
    }

    /// What is served; panics after `go_away`.
    pub fn get(&self) -> &T {
        self.served.as_ref().expect("the emulator went away")
    }

    /// Drops what is served (its connections close) while the runtime keeps running.
    pub fn go_away(&mut self) {
        drop(self.served.take());
    }
}

impl<T> Drop for OnRuntimeThread<T> {
    fn drop(&mut self) {
        drop(self.served.take());
        let _ = self.stop.take().map(|s| s.send(()));
        let _ = self.thread.take().map(JoinHandle::join);
    }
}
