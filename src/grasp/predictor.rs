//! The `GraspPredictor` port: a point cloud and its sensor origin in, scored 6-DoF grasps out.
//! The baseline antipodal sampler and GraNet implement it; a recording double serves tests.
//!
//! A predictor sees what a real scanner gives and nothing more: points, and normals where the
//! scanner measured them. The simulator's object labels never reach it: an [`Observation`] can
//! only be made by [`Observation::new`], which leaves them out.

use std::borrow::Cow;
use std::sync::Mutex;

use nalgebra::Point3;

use super::Grasp;
use crate::geometry::PointCloud;

/// What a predictor looks at: the cloud's points and normals (any frame; grasps come back in
/// it) and the sensor origin in that frame, which tells the visible side of every surface.
/// Never labels: its cloud has `labels: None` whatever it was made from.
#[derive(Debug, Clone)]
pub struct Observation<'a> {
    cloud: Cow<'a, PointCloud>,
    viewpoint: Point3<f64>,
}

impl<'a> Observation<'a> {
    /// What a scanner gives of `cloud`, seen from `viewpoint`: its points and normals. Its
    /// labels (a simulated scan's ground truth) are left out; a labelled cloud is copied
    /// without them.
    pub fn new(cloud: &'a PointCloud, viewpoint: Point3<f64>) -> Self {
        let cloud = match cloud.labels {
            None => Cow::Borrowed(cloud),
            Some(_) => {
                Cow::Owned(PointCloud { points: cloud.points.clone(), normals: cloud.normals.clone(), labels: None })
            }
        };
        Self { cloud, viewpoint }
    }

    /// The points (and normals, where the scanner gave them); never labels.
    pub fn cloud(&self) -> &PointCloud {
        &self.cloud
    }

    /// The sensor origin in the cloud's frame.
    pub fn viewpoint(&self) -> Point3<f64> {
        self.viewpoint
    }
}

/// Why a predictor gave no grasps.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PredictError {
    /// The cloud has no points.
    #[error("the cloud has no points")]
    EmptyCloud,
    /// Every point of the cloud is NaN or infinite.
    #[error("none of the cloud's {points} points is finite")]
    NoFinitePoints {
        /// Points in the cloud.
        points: usize,
    },
    /// Too few points remain for the predictor to work with.
    #[error("only {finite} finite points after sampling; the predictor needs at least {needed}")]
    TooFewPoints {
        /// Finite points left after sampling.
        finite: usize,
        /// Points the predictor needs.
        needed: usize,
    },
    /// The cloud's normals or labels are not one per point.
    #[error("the cloud's normals or labels do not match its {points} points")]
    InconsistentCloud {
        /// Points in the cloud.
        points: usize,
    },
    /// The viewpoint has a NaN or infinite coordinate.
    #[error("the viewpoint ({x}, {y}, {z}) is not finite")]
    BadViewpoint {
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// Its z coordinate.
        z: f64,
    },
    /// The predictor could not index the cloud's points for neighbour queries.
    #[error("predictor `{predictor}` failed: {error}")]
    Index {
        /// The predictor's name.
        predictor: String,
        /// Why the index could not be built.
        error: crate::geometry::knn::KnnError,
    },
    /// The predictor itself failed (an external program, a network, a bad model).
    #[error("predictor `{predictor}` failed: {message}")]
    Failed {
        /// The predictor's name.
        predictor: String,
        /// What went wrong.
        message: String,
    },
}

/// Cloud in, scored grasps out. Predictors are shared across threads (one per scene in a
/// rayon pool), so `predict` takes `&self`.
pub trait GraspPredictor: Send + Sync {
    /// The predictor's name in logs and reports.
    fn name(&self) -> &str;
    /// Grasps in the cloud's frame, any order; scores comparable within one call.
    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError>;
    /// What decides this predictor's grasps besides the options and cell config that set it up
    /// (GraNet: its model folder's config and provenance). A trial campaign records it and
    /// refuses to resume with other settings. `None`: nothing beyond those.
    fn settings(&self) -> Option<serde_json::Value> {
        None
    }
}

/// The checks every predictor starts with: points, channels, a finite viewpoint. Returns the
/// number of finite points.
pub fn check_observation(observation: &Observation) -> Result<usize, PredictError> {
    let cloud = observation.cloud();
    if cloud.is_empty() {
        return Err(PredictError::EmptyCloud);
    }
    if !cloud.channels_consistent() {
        return Err(PredictError::InconsistentCloud { points: cloud.len() });
    }
    let v = observation.viewpoint();
    if !v.coords.iter().all(|c| c.is_finite()) {
        return Err(PredictError::BadViewpoint { x: v.x, y: v.y, z: v.z });
    }
    let finite = cloud.points.iter().filter(|p| p.coords.iter().all(|c| c.is_finite())).count();
    if finite == 0 {
        return Err(PredictError::NoFinitePoints { points: cloud.len() });
    }
    Ok(finite)
}

/// What a [`RecordingPredictor`] was shown (the observation's cloud, so never labels).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedObservation {
    /// The cloud it was given (no labels).
    pub cloud: PointCloud,
    /// The sensor origin it was given, in the cloud's frame.
    pub viewpoint: Point3<f64>,
}

/// A test double: records every observation and answers with scripted grasps (or an error).
#[derive(Debug, Default)]
pub struct RecordingPredictor {
    /// The grasps every call returns.
    pub answer: Vec<Grasp>,
    /// Fail every call with this error instead.
    pub fail_with: Option<PredictError>,
    observations: Mutex<Vec<RecordedObservation>>,
}

impl RecordingPredictor {
    /// A double that answers every call with `answer`.
    pub fn answering(answer: Vec<Grasp>) -> Self {
        Self { answer, fail_with: None, observations: Mutex::new(Vec::new()) }
    }

    /// The observations received so far, in call order.
    pub fn observations(&self) -> Vec<RecordedObservation> {
        self.observations.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

impl GraspPredictor for RecordingPredictor {
    fn name(&self) -> &str {
        "recording"
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        let record = RecordedObservation { cloud: observation.cloud().clone(), viewpoint: observation.viewpoint() };
        self.observations.lock().unwrap_or_else(|e| e.into_inner()).push(record);
        match &self.fail_with {
            Some(e) => Err(e.clone()),
            None => Ok(self.answer.clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};

    fn grasp() -> Grasp {
        Grasp {
            pose: Isometry3::translation(0.5, 0.0, 0.05),
            width: 0.04,
            height: 0.02,
            depth: 0.02,
            score: 0.7,
            object: None,
        }
    }

    #[test]
    fn recording_predictor_records_and_answers_from_many_threads() {
        use rayon::prelude::*;
        let predictor = RecordingPredictor::answering(vec![grasp()]);
        let cloud = PointCloud::from_points(vec![Point3::new(0.0, 0.0, 0.0)]);
        let answers: Vec<_> = (0..8)
            .into_par_iter()
            .map(|i| predictor.predict(&Observation::new(&cloud, Point3::new(0.0, 0.0, i as f64))))
            .collect();
        assert!(answers.iter().all(|a| a.as_ref().unwrap() == &vec![grasp()]));
        let mut heights: Vec<f64> = predictor.observations().iter().map(|o| o.viewpoint.z).collect();
        heights.sort_by(f64::total_cmp);
        assert_eq!(heights, (0..8).map(f64::from).collect::<Vec<_>>());
        let failing = RecordingPredictor { fail_with: Some(PredictError::EmptyCloud), ..Default::default() };
        assert_eq!(failing.predict(&Observation::new(&cloud, Point3::origin())), Err(PredictError::EmptyCloud));
        assert_eq!(failing.observations().len(), 1);
    }

    #[test]
    fn an_observation_carries_points_and_normals_but_never_labels() {
        let labelled = PointCloud {
            points: vec![Point3::new(0.1, 0.0, 0.0), Point3::new(0.2, 0.0, 0.0)],
            normals: Some(vec![Vector3::z(); 2]),
            labels: Some(vec![0, 3]),
        };
        let predictor = RecordingPredictor::answering(vec![]);
        let observation = Observation::new(&labelled, Point3::new(0.0, 0.0, 1.0));
        assert_eq!(observation.cloud().labels, None);
        predictor.predict(&observation).unwrap();
        let seen = &predictor.observations()[0];
        assert_eq!(seen.cloud.labels, None, "the predictor was shown labels");
        assert_eq!((&seen.cloud.points, &seen.cloud.normals), (&labelled.points, &labelled.normals));
        assert_eq!(labelled.labels, Some(vec![0, 3]), "the caller keeps its labels");
    }

    #[test]
    fn bad_observations_are_named() {
        let empty = PointCloud::default();
        let nan = PointCloud::from_points(vec![Point3::new(f32::NAN, 0.0, 0.0); 3]);
        let fine = PointCloud::from_points(vec![Point3::origin()]);
        let mut broken = fine.clone();
        broken.normals = Some(vec![Vector3::z(); 2]);
        let check = |cloud: &PointCloud, v: Point3<f64>| check_observation(&Observation::new(cloud, v));
        assert_eq!(check(&empty, Point3::origin()), Err(PredictError::EmptyCloud));
        assert_eq!(check(&nan, Point3::origin()), Err(PredictError::NoFinitePoints { points: 3 }));
        assert_eq!(check(&broken, Point3::origin()), Err(PredictError::InconsistentCloud { points: 1 }));
        assert!(matches!(check(&fine, Point3::new(f64::NAN, 0.0, 0.0)), Err(PredictError::BadViewpoint { .. })));
        assert_eq!(check(&fine, Point3::origin()), Ok(1));
        let message = check(&nan, Point3::origin()).unwrap_err().to_string();
        assert!(message.contains("3 points") && message.contains("finite"), "{message}");
    }
}
