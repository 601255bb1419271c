//! The run directory of a trial campaign: `attempts.jsonl` (one line per attempt, flushed as
//! it happens) and `scenes.jsonl` (one line per finished scene run). Resuming keeps the
//! finished scenes, drops the attempts of a scene that was cut short (it runs again, and
//! gives the same lines), and appends. The appends go through a [`LogDisk`]: the files
//! themselves ([`FileDisk`]), or in the fault matrix a disk that fills up.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use super::trials::{RunKey, SceneResult};
use crate::atomic_file::{WriteError, write_bytes};

/// The attempt log: one JSON line per attempt.
pub const ATTEMPTS_FILE: &str = "attempts.jsonl";
/// The scene log: one JSON line per finished scene run.
pub const SCENES_FILE: &str = "scenes.jsonl";

/// Why a run directory's log could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrialLogError {
    /// Reading, writing or flushing a log file failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// A line of a log file is not the JSON record it should be.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// The JSON error.
        message: String,
    },
}

/// Where a run directory's lines are appended.
pub trait LogDisk {
    /// Appends `bytes` to the file at `path` (created if missing) and flushes them to the device. A full disk
    /// may leave a prefix of `bytes` written (a short write) before the error.
    fn append(&self, path: &Path, bytes: &[u8]) -> std::io::Result<()>;
}

/// The files themselves.
pub struct FileDisk;

impl LogDisk for FileDisk {
    fn append(&self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        let mut file = OpenOptions::new().create(true).append(true).open(path)?;
        file.write_all(bytes)?;
        file.sync_data()
    }
}

/// An open run directory.
pub struct TrialLog {
    dir: PathBuf,
    disk: Arc<dyn LogDisk>,
    /// Scene runs finished before (on resume) or in this process, by campaign index.
    pub finished: BTreeMap<usize, SceneResult>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TrialLogError + '_ {
    move |error| TrialLogError::Io { path: path.into(), error }
}

impl TrialLog {
    /// Opens `dir` (creating it), reading what an earlier run there finished.
    pub fn open(dir: &Path) -> Result<Self, TrialLogError> {
        TrialLog::open_on(dir, Arc::new(FileDisk))
    }

    /// As [`TrialLog::open`], appending through `disk`.
    pub fn open_on(dir: &Path, disk: Arc<dyn LogDisk>) -> Result<Self, TrialLogError> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let scenes_path = dir.join(SCENES_FILE);
        let finished: BTreeMap<usize, SceneResult> =
            read_lines::<SceneResult>(&scenes_path)?.into_iter().map(|r| (r.run.index, r)).collect();
        // Keep the attempts of finished scenes only; a cut-off last line is dropped too.
        let attempts_path = dir.join(ATTEMPTS_FILE);
        let kept: Vec<String> = read_raw_lines(&attempts_path)?
            .into_iter()
            .filter(|line| {
                serde_json::from_str::<RunKey>(line)
                    .is_ok_and(|key| finished.get(&key.index).is_some_and(|r| r.run == key))
            })
            .collect();
        let mut text = kept.join("\n");
        if !text.is_empty() {
            text.push('\n');
        }
        rewrite(&attempts_path, &text)?;
        rewrite(&scenes_path, &finished.values().map(json_line).collect::<String>())?;
        Ok(Self { dir: dir.into(), disk, finished })
    }

    /// The run directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Appends one attempt and flushes it to disk.
    pub fn attempt(&mut self, record: &impl Serialize) -> Result<(), TrialLogError> {
        self.append(ATTEMPTS_FILE, &json_line(record))
    }

    /// Appends a finished scene run.
    pub fn scene(&mut self, result: SceneResult) -> Result<(), TrialLogError> {
        self.append(SCENES_FILE, &json_line(&result))?;
        self.finished.insert(result.run.index, result);
        Ok(())
    }

    /// Appends `text` to the run directory's file `name` through the log's disk.
    pub fn append(&self, name: &str, text: &str) -> Result<(), TrialLogError> {
        let path = self.dir.join(name);
        self.disk.append(&path, text.as_bytes()).map_err(io(&path))
    }
}

fn rewrite(path: &Path, text: &str) -> Result<(), TrialLogError> {
    write_bytes(path, text.as_bytes()).map_err(|WriteError { path, error }| TrialLogError::Io { path, error })
}

fn json_line(value: &impl Serialize) -> String {
    // Serialising plain data structs cannot fail.
    let mut line = serde_json::to_string(value).unwrap_or_default();
    line.push('\n');
    line
}

/// The complete lines of a file (none when it does not exist); a last line without its
/// newline was cut off mid-write and is left out.
pub fn read_raw_lines(path: &Path) -> Result<Vec<String>, TrialLogError> {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(error) => return Err(TrialLogError::Io { path: path.into(), error }),
    };
    let mut lines = Vec::new();
    let mut reader = BufReader::new(file);
    loop {
        let mut line = String::new();
        let n = reader.read_line(&mut line).map_err(io(path))?;
        if n == 0 || !line.ends_with('\n') {
            return Ok(lines);
        }
        let line = line.trim_end();
        if !line.is_empty() {
            lines.push(line.to_string());
        }
    }
}

/// Every complete line of a JSONL file, parsed.
pub fn read_lines<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, TrialLogError> {
    read_raw_lines(path)?
        .iter()
        .enumerate()
        .map(|(i, line)| {
            serde_json::from_str(line).map_err(|e| TrialLogError::Parse {
                path: path.into(),
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::trials::TrialEnd;

    fn result(index: usize) -> SceneResult {
        SceneResult {
            run: RunKey { index, set: "s".into(), scene: format!("scene-{index}"), round: 0, seed: 7 },
            predictor: "p".into(),
            objects: 3,
            attempts: 4,
            successes: 3,
            removed: 3,
            knocked_out: 0,
            ended_by: TrialEnd::BinEmpty,
        }
    }

    #[test]
    fn resuming_keeps_finished_scenes_and_drops_a_cut_short_one() {
        let dir = tempfile::tempdir().unwrap();
        {
            let mut log = TrialLog::open(dir.path()).unwrap();
            log.attempt(
                &serde_json::json!({"index": 0, "set": "s", "scene": "scene-0", "round": 0, "seed": 7, "a": 1}),
            )
            .unwrap();
            log.scene(result(0)).unwrap();
            log.attempt(
                &serde_json::json!({"index": 1, "set": "s", "scene": "scene-1", "round": 0, "seed": 7, "a": 1}),
            )
            .unwrap();
        }
        // A line cut off mid-write.
        let mut f = OpenOptions::new().append(true).open(dir.path().join(ATTEMPTS_FILE)).unwrap();
        f.write_all(b"{\"index\": 1, \"se").unwrap();
        drop(f);
        let log = TrialLog::open(dir.path()).unwrap();
        assert_eq!(log.finished.keys().copied().collect::<Vec<_>>(), [0]);
        let attempts: Vec<serde_json::Value> = read_lines(&dir.path().join(ATTEMPTS_FILE)).unwrap();
        assert_eq!(attempts.len(), 1, "only the finished scene's attempt is kept");
        assert_eq!(attempts[0]["scene"], "scene-0");
    }

    #[test]
    fn a_garbled_scene_line_is_an_error_naming_the_line() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(SCENES_FILE), "not json\n").unwrap();
        let err = TrialLog::open(dir.path()).err().unwrap().to_string();
        assert!(err.contains("scenes.jsonl:1"), "{err}");
    }
}
