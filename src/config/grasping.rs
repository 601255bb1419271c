//! `GraspingConfig`: the collision filter before planning, graspnetAPI's evaluation gripper
//! and the ground-truth annotation grid.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{Invalid, in_range, positive, resolve};

/// How grasps are filtered, evaluated and labelled: the `grasping` section of the cell config.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspingConfig {
    /// The model-free collision filter run before planning.
    pub filter: FilterConfig,
    /// graspnetAPI's gripper model used to evaluate grasps and make labels.
    pub evaluation_gripper: EvaluationGripper,
    /// The candidate grid and friction levels of the ground-truth labels.
    pub annotation: AnnotationConfig,
}

/// Which gripper's volumes the collision filter tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FilterGripper {
    /// The cell's 2F-85 boxes (`gripper.geometry`): what the robot will actually bring.
    #[default]
    Cell,
    /// graspnet-baseline's inference gripper: 0.01 m fingers, 0.06 m long, as tall as the grasp.
    Graspnet,
}

/// The model-free collision filter (graspnet-baseline's detector): the cloud is voxelised,
/// and a grasp collides when the points inside its gripper volumes exceed `threshold` of
/// those volumes counted in voxels; the gripper's boxes are also tested against the bin and table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterConfig {
    /// Whose gripper volumes the filter tests.
    pub gripper: FilterGripper,
    /// Voxel edge the cloud is reduced to, metres.
    pub voxel: f64,
    /// Length of the approach corridor behind the palm, metres.
    pub approach_corridor: f64,
    /// Fraction of the gripper volume (in voxels) that may hold cloud points.
    pub threshold: f64,
    /// Grasps with fewer points between the fingers than this fraction of the volume between
    /// them (in voxels) are empty; 0 keeps them all (graspnet-baseline's default at inference).
    pub empty_threshold: f64,
}

/// graspnetAPI's evaluation gripper. Fingers span x in (-base_depth, depth), |y| in
/// (w/2, w/2 + finger_width), |z| < height/2; the bottom x in (-base_depth - finger_width, -base_depth).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationGripper {
    /// Thickness of each finger, metres (graspnetAPI: 0.01).
    pub finger_width: f64,
    /// Height of the gripper along the grasp's z axis, metres (graspnetAPI: 0.02).
    pub height: f64,
    /// Depth of the gripper's base behind the fingers, metres (graspnetAPI: 0.02).
    pub base_depth: f64,
}

/// The ground-truth grid: per sampled object point, views x angles x depths candidates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnnotationConfig {
    /// Spacing of the grasp points sampled on each object (farthest-point sampling), metres.
    pub point_spacing: f64,
    /// Upper bound on grasp points per object.
    pub max_points: usize,
    /// Approach views on a Fibonacci sphere.
    pub views: usize,
    /// In-plane angles i * pi / angles.
    pub angles: usize,
    /// Finger depths beyond the grasp point, metres.
    pub depths: Vec<f64>,
    /// Widest opening a candidate may need, metres.
    pub max_width: f64,
    /// Friction levels, ascending: a candidate's label is the first at which it is force-closure.
    pub friction: Vec<f64>,
    /// Folder of the per-object label cache, relative to this file.
    pub cache: PathBuf,
}

impl GraspingConfig {
    /// Makes the label cache folder absolute against `base` (the config file's folder).
    pub(crate) fn resolve_paths(&mut self, base: &Path) {
        resolve(base, &mut self.annotation.cache);
    }

    /// Checks the filter, gripper and annotation values, naming the first that is wrong.
    pub fn validate(&self) -> Result<(), Invalid> {
        let f = &self.filter;
        in_range("grasping.filter.voxel", f.voxel, 0.001, 0.05)?;
        in_range("grasping.filter.approach_corridor", f.approach_corridor, 0.0, 0.3)?;
        in_range("grasping.filter.threshold", f.threshold, 0.0, 1.0)?;
        in_range("grasping.filter.empty_threshold", f.empty_threshold, 0.0, 1.0)?;
        let g = &self.evaluation_gripper;
        positive("grasping.evaluation_gripper", &[g.finger_width, g.height, g.base_depth])?;
        let a = &self.annotation;
        in_range("grasping.annotation.point_spacing", a.point_spacing, 0.001, 0.1)?;
        let counts = [("max_points", a.max_points, 100_000), ("views", a.views, 10_000), ("angles", a.angles, 360)];
        for (name, value, most) in counts {
            if value == 0 || value > most {
                return Err(Invalid::new(format!("grasping.annotation.{name}"), value, format!("must be 1..={most}")));
            }
        }
        if a.depths.is_empty() || a.depths.len() > 16 {
            return Err(Invalid::new("grasping.annotation.depths", &a.depths, "give 1 to 16 depths"));
        }
        positive("grasping.annotation.depths", &a.depths)?;
        in_range("grasping.annotation.max_width", a.max_width, 0.01, 0.5)?;
        let ascending = a.friction.windows(2).all(|w| w[0] < w[1]);
        if a.friction.is_empty() || a.friction.len() > 15 || !ascending {
            return Err(Invalid::new("grasping.annotation.friction", &a.friction, "give 1 to 15 ascending levels"));
        }
        positive("grasping.annotation.friction", &a.friction)
    }
}
