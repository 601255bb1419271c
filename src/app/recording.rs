//! `--rerun`: the observer a command hands the pick loop. With the `rerun` feature it is a
//! Rerun recording (`viz::rerun`); without it, `--rerun` stops the command before anything
//! runs and says how to build with it.

use std::path::{Path, PathBuf};

use super::Error;
use crate::cell::{CellObserver, NoObserver};

/// How to build a binpick that records (the error without the feature says it).
pub const BUILD_HINT: &str = "cargo build --release --features rerun";

/// The recording a command writes, or none.
pub struct Recording {
    #[cfg(feature = "rerun")]
    recorder: Option<crate::viz::rerun::RerunRecorder>,
}

impl Recording {
    /// A recording into `path`, or none for `None`; without the `rerun` feature a path is
    /// [`Error::NoRerun`].
    pub fn open(path: Option<&Path>, application: &'static str) -> Result<Self, Error> {
        #[cfg(feature = "rerun")]
        {
            let recorder = path.map(|p| crate::viz::rerun::RerunRecorder::create(p, application)).transpose();
            let recorder = recorder.map_err(|e| Error::Recording { path: e.path, message: e.message })?;
            Ok(Self { recorder })
        }
        #[cfg(not(feature = "rerun"))]
        {
            let _ = application;
            match path {
                Some(path) => Err(Error::NoRerun { path: path.into() }),
                None => Ok(Self {}),
            }
        }
    }

    /// What the pick loop reports to: the recorder, or [`NoObserver`].
    pub fn observer(&self) -> &dyn CellObserver {
        #[cfg(feature = "rerun")]
        if let Some(recorder) = &self.recorder {
            return recorder;
        }
        &NoObserver
    }

    /// Closes the recording; the file written, if any.
    pub fn finish(self) -> Result<Option<PathBuf>, Error> {
        #[cfg(feature = "rerun")]
        if let Some(recorder) = self.recorder {
            return recorder.finish().map(Some).map_err(|e| Error::Recording { path: e.path, message: e.message });
        }
        Ok(None)
    }
}

/// The file `--rerun` names: the path given, or `default` in `out` for a bare `--rerun`.
pub fn rerun_path(arg: &Option<Option<PathBuf>>, out: &Path, default: &str) -> Option<PathBuf> {
    arg.as_ref().map(|p| p.clone().unwrap_or_else(|| out.join(default)))
}
