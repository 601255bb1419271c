//! A grasp predictor that runs an external program per call, so published models in other
//! languages (Contact-GraspNet, AnyGrasp, GPD) run under the same scenes, seeds and rules:
//! the cloud goes out as a binary PLY, the grasps come back as JSON or a graspnetAPI `.npy`.
//! The PLY holds what a scanner gives: `x y z`, and `nx ny nz` where the scanner gave normals;
//! no labels, no colours.
//!
//! The command line is run by `sh -c` after replacing `{cloud}` with the PLY's path,
//! `{grasps}` with the path the program must write (`.npy` unless the template names
//! `{grasps.json}`, then JSON), and `{viewpoint}` with the sensor origin as `x,y,z`.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::predictor::{GraspPredictor, Observation, PredictError, check_observation};
use super::{Grasp, read_json, read_npy};
use crate::geometry::ply::write_scan;

/// How long one call may run before it is killed.
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(300);

/// A grasp predictor that runs an external program per call (see the module doc).
pub struct CommandPredictor {
    template: String,
    timeout: Duration,
}

impl CommandPredictor {
    /// A predictor running the command line `template`, killed after [`DEFAULT_TIMEOUT`].
    pub fn new(template: &str) -> Self {
        Self { template: template.into(), timeout: DEFAULT_TIMEOUT }
    }

    /// The predictor with another time limit per call.
    pub fn with_timeout(mut self, timeout: Duration) -> Self {
        self.timeout = timeout;
        self
    }

    /// `PredictError` is `Clone` and `PartialEq` (the recording double replays it), which the
    /// I/O and PLY errors met here are not: their messages stand in for them.
    fn failed(&self, message: String) -> PredictError {
        PredictError::Failed { predictor: self.template.clone(), message }
    }

    fn run(&self, dir: &Path, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        let cloud = dir.join("cloud.ply");
        write_scan(&cloud, observation.cloud()).map_err(|e| self.failed(e.to_string()))?;
        let json = self.template.contains("{grasps.json}");
        let grasps = dir.join(if json { "grasps.json" } else { "grasps.npy" });
        let v = observation.viewpoint();
        let line = self
            .template
            .replace("{cloud}", &cloud.to_string_lossy())
            .replace(if json { "{grasps.json}" } else { "{grasps}" }, &grasps.to_string_lossy())
            .replace("{viewpoint}", &format!("{},{},{}", v.x, v.y, v.z));
        // stderr to a file: a chatty program cannot fill a pipe and stall.
        let stderr_path = dir.join("stderr.txt");
        let stderr = std::fs::File::create(&stderr_path).map_err(|e| self.failed(e.to_string()))?;
        let mut child = Command::new("sh")
            .args(["-c", &line])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(stderr)
            .spawn()
            .map_err(|e| self.failed(format!("cannot start `sh -c {line}`: {e}")))?;
        let started = Instant::now();
        let status = loop {
            match child.try_wait() {
                Ok(Some(status)) => break status,
                Ok(None) if started.elapsed() > self.timeout => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(self.failed(format!("killed after {:.0} s", self.timeout.as_secs_f64())));
                }
                Ok(None) => std::thread::sleep(Duration::from_millis(5)),
                Err(e) => return Err(self.failed(e.to_string())),
            }
        };
        if !status.success() {
            let stderr = std::fs::read_to_string(&stderr_path).unwrap_or_default();
            let lines: Vec<&str> = stderr.lines().collect();
            let tail = lines[lines.len().saturating_sub(5)..].join("\n");
            return Err(self.failed(format!("{status}: {tail}")));
        }
        let read = if json { read_json(&grasps) } else { read_npy(&grasps) };
        let grasps = read.map_err(|e| self.failed(format!("its output: {e}")))?;
        if let Some(i) = grasps.iter().position(|g| ![g.score, g.width, g.depth].iter().all(|v| v.is_finite())) {
            return Err(self.failed(format!("its output: grasp {i} has a non-finite score, width or depth")));
        }
        Ok(grasps)
    }
}

impl GraspPredictor for CommandPredictor {
    fn name(&self) -> &str {
        "command"
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        check_observation(observation)?;
        let dir = tempfile::tempdir().map_err(|e| self.failed(format!("no temporary folder: {e}")))?;
        self.run(dir.path(), observation)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Point3};

    use super::*;
    use crate::geometry::PointCloud;
    use crate::grasp::write_npy;

    fn observe(predictor: &CommandPredictor) -> Result<Vec<Grasp>, PredictError> {
        let cloud = PointCloud::from_points(vec![Point3::new(0.1, 0.2, 0.3), Point3::new(0.0, 0.0, 0.1)]);
        predictor.predict(&Observation::new(&cloud, Point3::new(0.5, 0.0, 1.0)))
    }

    #[test]
    fn a_command_that_copies_a_grasp_file_gives_exactly_those_grasps() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("fixed.npy");
        let grasps = vec![Grasp {
            pose: Isometry3::translation(0.5, 0.01, 0.07),
            width: 0.05,
            height: 0.02,
            depth: 0.03,
            score: 0.6,
            object: None,
        }];
        write_npy(&file, &grasps).unwrap();
        let predictor = CommandPredictor::new(&format!("test -s {{cloud}} && cp {} {{grasps}}", file.display()));
        let got = observe(&predictor).unwrap();
        assert_eq!(got.len(), 1);
        assert!((got[0].matrix() - grasps[0].matrix()).abs().max() < 1e-12 && got[0].width == 0.05);
    }

    #[test]
    fn the_cloud_file_holds_points_and_normals_only() {
        let dir = tempfile::tempdir().unwrap();
        let copy = dir.path().join("seen.ply");
        let predictor =
            CommandPredictor::new(&format!("cp {{cloud}} {} && echo '[]' > {{grasps.json}}", copy.display()));
        let labelled = PointCloud {
            points: vec![Point3::new(0.1, 0.2, 0.3), Point3::new(0.0, 0.0, 0.1)],
            normals: Some(vec![nalgebra::Vector3::z(); 2]),
            labels: Some(vec![4, 0]),
        };
        assert!(predictor.predict(&Observation::new(&labelled, Point3::new(0.5, 0.0, 1.0))).unwrap().is_empty());
        let bytes = std::fs::read(&copy).unwrap();
        let end = bytes.windows(10).position(|w| w == b"end_header").unwrap();
        let header = String::from_utf8_lossy(&bytes[..end]);
        for banned in ["label", "red", "green", "blue"] {
            assert!(!header.contains(banned), "`{banned}` in the predictor's PLY:\n{header}");
        }
        let read = crate::geometry::ply::read_cloud(&copy, crate::geometry::ply::Unit::Metres).unwrap();
        assert_eq!((read.points, read.normals, read.labels), (labelled.points, labelled.normals, None));
    }

    #[test]
    fn failures_and_garbage_are_predictor_errors() {
        let failing = observe(&CommandPredictor::new("echo model crashed >&2; exit 3")).unwrap_err().to_string();
        assert!(failing.contains("model crashed") && failing.contains('3'), "{failing}");
        let garbage = observe(&CommandPredictor::new("echo nonsense > {grasps}")).unwrap_err().to_string();
        assert!(garbage.contains("not a .npy file"), "{garbage}");
        let json = observe(&CommandPredictor::new("echo '[{\"x\": 1}]' > {grasps.json}")).unwrap_err().to_string();
        assert!(json.contains("JSON array"), "{json}");
        let silent = observe(&CommandPredictor::new("true")).unwrap_err().to_string();
        assert!(silent.contains("grasps.npy"), "writes nothing: {silent}");
        let slow = CommandPredictor::new("sleep 5").with_timeout(Duration::from_millis(100));
        assert!(observe(&slow).unwrap_err().to_string().contains("killed"));
    }
}
