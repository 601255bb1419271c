//! Records the joints an emulated controller reports, for tests of motion on the real-cell adapters.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

/// Records joint configurations (read by `joints`) every 5 ms until stopped.
pub struct Recorder {
    run: Arc<AtomicBool>,
    seen: Arc<Mutex<Vec<[f64; 6]>>>,
    thread: Option<JoinHandle<()>>,
}

impl Recorder {
    pub fn start(joints: impl Fn() -> [f64; 6] + Send + 'static) -> Recorder {
        let (run, seen) = (Arc::new(AtomicBool::new(true)), Arc::new(Mutex::new(Vec::new())));
        let (r, s) = (run.clone(), seen.clone());
        let thread = std::thread::spawn(move || {
            while r.load(Ordering::SeqCst) {
                s.lock().unwrap().push(joints());
                std::thread::sleep(Duration::from_millis(5));
            }
        });
        Recorder { run, seen, thread: Some(thread) }
    }

    pub fn stop(mut self) -> Vec<[f64; 6]> {
        self.run.store(false, Ordering::SeqCst);
        let _ = self.thread.take().map(JoinHandle::join);
        std::mem::take(&mut *self.seen.lock().unwrap())
    }
}
