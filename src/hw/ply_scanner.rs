//! `ScannerAdapter`: the `Scanner` port on a real structured-light scanner (a Photoneo PhoXi) that saves its frames
//! as PLY files. A capture either runs a command that writes the PLY (`sh -c`, `{out}` replaced by the path) or waits
//! for a new `.ply` in a folder the scanner software saves into. The organised cloud is read with
//! `geometry::ply` (invalid pixels, (0, 0, 0) or NaN, are dropped), scaled to metres and moved into the robot base
//! frame with the calibrated extrinsics; the viewpoint is the scanner origin in the base frame.
//!
//! Every failure (the command fails, times out or writes nothing, no file appears, the PLY is malformed, no point is
//! valid) is `ScannerError::Fault` with a message that names the command or the file.

use std::collections::HashMap;
use std::io::Read;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant, SystemTime};

use nalgebra::{Isometry3, Point3};
use serde::{Deserialize, Serialize};

use crate::cell::ports::{Capture, Scanner, ScannerError};
use crate::config::{ConfigFile, Invalid};
use crate::geometry::PoseSpec;
use crate::geometry::ply::{self, Unit};

/// Most of a command's stderr kept for an error message (its tail).
const STDERR_TAIL_BYTES: usize = 2000;
/// How often a running command or a watched folder is looked at.
const POLL: Duration = Duration::from_millis(10);

fn default_timeout_s() -> f64 {
    10.0
}

fn default_settle_ms() -> u64 {
    200
}

fn millimetres() -> Unit {
    Unit::Millimetres
}

/// Where a capture's PLY comes from; in YAML a map whose `kind` is `command` or `watch`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CaptureSource {
    /// Runs `sh -c <run>` with every `{out}` replaced by the path of the PLY it must write (shell-quoted when the
    /// path needs it, so do not quote `{out}` yourself); a non-zero exit, no file, or still running after
    /// `timeout_s` fails. Its stdout is discarded, the tail of its stderr goes into the error.
    Command {
        /// The shell command, with `{out}` placeholders.
        run: String,
        /// Longest the command may run (s).
        #[serde(default = "default_timeout_s")]
        timeout_s: f64,
    },
    /// Waits for a `.ply` in `folder` that is new, or changed, since the capture was requested (compared with a
    /// listing taken then, so the scanner PC's clock does not matter), then until its size has not changed for
    /// `settle_ms`. The newest such file is taken; the scanner software is expected to save into the folder.
    Watch {
        /// The folder the scanner software saves into.
        folder: PathBuf,
        /// Longest wait for a new file (s).
        #[serde(default = "default_timeout_s")]
        timeout_s: f64,
        /// How long a file's size must stay unchanged before it is read (ms).
        #[serde(default = "default_settle_ms")]
        settle_ms: u64,
    },
}

/// The scanner adapter's configuration.
///
/// ```yaml
/// source: { kind: command, run: "phoxi-capture --output {out}", timeout_s: 10 }   # or
/// # source: { kind: watch, folder: /srv/scans, timeout_s: 10, settle_ms: 200 }
/// unit: millimetres             # PhoXi default; or metres (aliases mm, m)
/// scanner_to_base: { xyz: [0.55, 0.0, 1.2], rpy_deg: [180, 0, 90] }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScannerAdapterConfig {
    /// How a capture's PLY is obtained.
    pub source: CaptureSource,
    /// Unit of the PLY coordinates.
    #[serde(default = "millimetres")]
    pub unit: Unit,
    /// The scanner frame in the robot base frame (the hand-eye calibration): `xyz` in metres and fixed-axis
    /// roll, pitch, yaw in degrees, rotation = Rz(yaw) Ry(pitch) Rx(roll) (`geometry::PoseSpec`, as everywhere in
    /// binpick's config). A point p in the scanner frame is `scanner_to_base * p` in the base frame.
    pub scanner_to_base: PoseSpec,
}

impl ConfigFile for ScannerAdapterConfig {
    fn resolve_paths(&mut self, base: &Path) {
        if let CaptureSource::Watch { folder, .. } = &mut self.source {
            crate::config::resolve(base, folder);
        }
    }

    fn validate(&self) -> Result<(), Invalid> {
        if !self.scanner_to_base.is_finite() {
            return Err(Invalid::new("scanner_to_base", self.scanner_to_base, "must be finite"));
        }
        let (field, timeout_s) = match &self.source {
            CaptureSource::Command { run, timeout_s } => {
                if !run.contains("{out}") {
                    return Err(Invalid::new("source.run", run, "must contain {out}, the PLY path to write"));
                }
                ("source.timeout_s", *timeout_s)
            }
            CaptureSource::Watch { timeout_s, settle_ms, .. } => {
                if *settle_ms > 10_000 {
                    return Err(Invalid::new("source.settle_ms", settle_ms, "must be at most 10000"));
                }
                ("source.timeout_s", *timeout_s)
            }
        };
        if !(timeout_s > 0.0 && timeout_s <= 600.0) {
            return Err(Invalid::new(field, timeout_s, "must be in (0, 600] s"));
        }
        Ok(())
    }
}

fn fault(message: impl Into<String>) -> ScannerError {
    ScannerError::Fault(message.into())
}

/// A scanner that saves PLY files, behind the `Scanner` port.
#[derive(Debug)]
pub struct ScannerAdapter {
    config: ScannerAdapterConfig,
    scanner_to_base: Isometry3<f64>,
    /// Where the capture command writes (command source only); removed with the adapter.
    workdir: Option<tempfile::TempDir>,
    captures: u64,
}

impl ScannerAdapter {
    /// Checks the config (and that a watched folder exists) and prepares a working folder for the command.
    pub fn new(config: &ScannerAdapterConfig) -> Result<Self, ScannerError> {
        config.validate().map_err(|i| fault(format!("scanner config: {} = {}: {}", i.field, i.value, i.reason)))?;
        let workdir = match &config.source {
            CaptureSource::Command { .. } => Some(
                tempfile::Builder::new()
                    .prefix("binpick-scan")
                    .tempdir()
                    .map_err(|e| fault(format!("creating a folder for the capture files: {e}")))?,
            ),
            CaptureSource::Watch { folder, .. } => {
                if !folder.is_dir() {
                    return Err(fault(format!("watched folder {} is not a folder", folder.display())));
                }
                None
            }
        };
        let scanner_to_base = config.scanner_to_base.isometry();
        Ok(ScannerAdapter { config: config.clone(), scanner_to_base, workdir, captures: 0 })
    }

    /// Reads a PLY the scanner wrote and moves it into the base frame.
    pub fn read(&self, path: &Path) -> Result<Capture, ScannerError> {
        let mut cloud = ply::read_cloud(path, self.config.unit).map_err(|e| fault(format!("reading the scan: {e}")))?;
        if cloud.is_empty() {
            return Err(fault(format!("{}: no valid point (every point is (0, 0, 0) or not finite)", path.display())));
        }
        let pose = self.scanner_to_base.cast::<f32>();
        cloud.points.iter_mut().for_each(|p| *p = pose * *p);
        if let Some(normals) = &mut cloud.normals {
            if normals.iter().all(|n| n.iter().all(|c| c.is_finite())) {
                normals.iter_mut().for_each(|n| *n = pose.rotation * *n);
            } else {
                // A scanner leaves some normals undefined (edges, single points); half a channel is none.
                tracing::warn!(file = %path.display(), "scan normals not all finite: dropped");
                cloud.normals = None;
            }
        }
        let viewpoint = Point3::from(self.scanner_to_base.translation.vector);
        Ok(Capture { cloud, viewpoint })
    }

    fn capture_with_command(&self, run: &str, timeout_s: f64, out: &Path) -> Result<Capture, ScannerError> {
        let command = run.replace("{out}", &shell_word(&out.to_string_lossy()));
        let stderr = run_command(&command, Duration::from_secs_f64(timeout_s))?;
        let with_stderr = |m: String| if stderr.is_empty() { m } else { format!("{m}; stderr: {stderr}") };
        match std::fs::metadata(out) {
            Err(_) => return Err(fault(with_stderr(format!("capture command `{command}` wrote no file")))),
            Ok(m) if m.len() == 0 => {
                return Err(fault(with_stderr(format!("capture command `{command}` wrote an empty file"))));
            }
            Ok(_) => {}
        }
        let capture = self.read(out).map_err(|ScannerError::Fault(m)| fault(with_stderr(m)));
        // Each capture has its own file name; the file is not needed once read.
        let _ = std::fs::remove_file(out);
        capture
    }
}

impl Scanner for ScannerAdapter {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        self.captures += 1;
        match &self.config.source {
            CaptureSource::Command { run, timeout_s } => {
                let dir = self.workdir.as_ref().ok_or_else(|| fault("no working folder for the capture"))?;
                let out = dir.path().join(format!("capture-{}.ply", self.captures));
                self.capture_with_command(run, *timeout_s, &out)
            }
            CaptureSource::Watch { folder, timeout_s, settle_ms } => {
                let before = listing(folder)?;
                let path = wait_for_new_file(
                    folder,
                    &before,
                    Duration::from_secs_f64(*timeout_s),
                    Duration::from_millis(*settle_ms),
                )?;
                tracing::debug!(file = %path.display(), "scan picked up");
                self.read(&path)
            }
        }
    }
}

/// `s` as one shell word: as is when it is plain, else single-quoted.
fn shell_word(s: &str) -> String {
    if !s.is_empty() && s.bytes().all(|b| b.is_ascii_alphanumeric() || b"/._-+:,@%".contains(&b)) {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Runs `sh -c command` to completion within `timeout` and returns the tail of its stderr; a non-zero exit or the
/// timeout (the command and whatever it started are killed) is an error carrying that tail.
fn run_command(command: &str, timeout: Duration) -> Result<String, ScannerError> {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(command)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        // Its own process group, so a timeout kills what the shell started too.
        .process_group(0)
        .spawn()
        .map_err(|e| fault(format!("cannot start capture command `{command}`: {e}")))?;
    let (tx, rx) = mpsc::channel();
    if let Some(mut pipe) = child.stderr.take() {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            let _ = tx.send(bytes);
        });
    }
    let begin = Instant::now();
    let status: Option<ExitStatus> = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if begin.elapsed() > timeout => {
                // The group's id is the shell's pid; `kill -PGID` is POSIX and dash's builtin takes no `--`.
                let _ = Command::new("sh").arg("-c").arg(format!("kill -KILL -{}", child.id())).status();
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(POLL),
            Err(e) => return Err(fault(format!("waiting for capture command `{command}`: {e}"))),
        }
    };
    // A process that left the group may hold stderr open: do not wait for it long.
    let stderr = rx.recv_timeout(Duration::from_secs(1)).map(|b| tail(&b)).unwrap_or_default();
    let with_stderr = |m: String| if stderr.is_empty() { m } else { format!("{m}; stderr: {stderr}") };
    match status {
        None => Err(fault(with_stderr(format!(
            "capture command `{command}` did not finish within {} s (killed)",
            timeout.as_secs_f64()
        )))),
        Some(s) if !s.success() => Err(fault(with_stderr(format!("capture command `{command}` failed ({s})")))),
        Some(_) => Ok(stderr),
    }
}

/// The last `STDERR_TAIL_BYTES` of `bytes` as trimmed text.
fn tail(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(&bytes[bytes.len().saturating_sub(STDERR_TAIL_BYTES)..]);
    text.trim().to_owned()
}

/// The `.ply` files in `folder`, with modification time and size.
fn listing(folder: &Path) -> Result<HashMap<PathBuf, (SystemTime, u64)>, ScannerError> {
    let entries = std::fs::read_dir(folder).map_err(|e| fault(format!("listing {}: {e}", folder.display())))?;
    let mut out = HashMap::new();
    for entry in entries.flatten() {
        let path = entry.path();
        let is_ply = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply"));
        // A file removed between listing and metadata is skipped, as it is not there.
        if let (true, Ok(meta)) = (is_ply, entry.metadata())
            && meta.is_file()
        {
            out.insert(path, (meta.modified().unwrap_or(SystemTime::UNIX_EPOCH), meta.len()));
        }
    }
    Ok(out)
}

/// Waits until a `.ply` new or changed since `before` is there and its size has settled; the newest wins.
fn wait_for_new_file(
    folder: &Path,
    before: &HashMap<PathBuf, (SystemTime, u64)>,
    timeout: Duration,
    settle: Duration,
) -> Result<PathBuf, ScannerError> {
    let begin = Instant::now();
    // The candidate and its size when last seen, and since when it has had that size.
    let mut seen: Option<(PathBuf, u64, Instant)> = None;
    loop {
        let now = listing(folder)?;
        let newest = now
            .iter()
            .filter(|(path, stamp)| before.get(*path) != Some(stamp))
            .max_by(|a, b| (a.1.0, a.0).cmp(&(b.1.0, b.0)))
            .map(|(path, (_, size))| (path.clone(), *size));
        seen = match (newest, seen.take()) {
            (Some((path, size)), Some((p, s, since))) if path == p && size == s => {
                if size > 0 && since.elapsed() >= settle {
                    return Ok(path);
                }
                Some((p, s, since))
            }
            (Some((path, size)), _) => Some((path, size, Instant::now())),
            (None, _) => None,
        };
        if begin.elapsed() > timeout {
            return Err(match seen {
                Some((path, size, _)) => fault(format!(
                    "{}: still being written ({size} bytes) {} s after the capture request",
                    path.display(),
                    timeout.as_secs_f64()
                )),
                None => fault(format!(
                    "no new .ply file in {} within {} s of the capture request",
                    folder.display(),
                    timeout.as_secs_f64()
                )),
            });
        }
        std::thread::sleep(POLL.max(settle / 4));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_words_quote_only_what_needs_it() {
        assert_eq!(shell_word("/tmp/binpick-scan.x1/capture-1.ply"), "/tmp/binpick-scan.x1/capture-1.ply");
        assert_eq!(shell_word("/tmp/a b/it's.ply"), r"'/tmp/a b/it'\''s.ply'");
    }

    #[test]
    fn config_reads_yaml_and_names_bad_fields() {
        let yaml = "source: { kind: watch, folder: scans }\nscanner_to_base: { xyz: [0, 0, 1] }\n";
        let c: ScannerAdapterConfig =
            crate::config::parse(yaml, Path::new("scanner.yaml"), Path::new("/cell")).unwrap();
        assert_eq!(c.unit, Unit::Millimetres);
        assert_eq!(
            c.source,
            CaptureSource::Watch { folder: PathBuf::from("/cell/scans"), timeout_s: 10.0, settle_ms: 200 }
        );
        let no_out = "source: { kind: command, run: 'cp a.ply b.ply' }\nscanner_to_base: { xyz: [0, 0, 1] }\n";
        let e = crate::config::parse::<ScannerAdapterConfig>(no_out, Path::new("s.yaml"), Path::new("/")).unwrap_err();
        assert!(e.to_string().contains("source.run"), "{e}");
        let unknown = "source: { kind: command, run: 'x {out}', timout_s: 3 }\nscanner_to_base: { xyz: [0, 0, 1] }\n";
        let e = crate::config::parse::<ScannerAdapterConfig>(unknown, Path::new("s.yaml"), Path::new("/")).unwrap_err();
        assert!(e.to_string().contains("timout_s"), "{e}");
        let metres = "source: { kind: watch, folder: /x }\nunit: m\nscanner_to_base: { xyz: [0, 0, 1] }\n";
        let c: ScannerAdapterConfig = crate::config::parse(metres, Path::new("s.yaml"), Path::new("/")).unwrap();
        assert_eq!(c.unit, Unit::Metres);
    }
}
