//! `TrialsConfig`: the pick-trial protocol (when a scene ends) and what the loop feeds the
//! predictor.

use serde::{Deserialize, Serialize};

use super::{Invalid, in_range};

/// The pick-trial protocol: when a scene ends, and how the loop crops and feeds the cloud.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialsConfig {
    /// A scene ends after this many attempts (GraNet's real-robot protocol: 7 for 3-5 objects).
    pub max_attempts: u32,
    /// A scene also ends after this many failures in a row (VGN and GIGA: 2); 0 turns the rule off.
    pub max_consecutive_failures: u32,
    /// Grow the bin's cavity by this (m) when cropping the cloud to the workspace.
    pub workspace_margin: f64,
    /// Keep points up to this far above the rim (m).
    pub above_rim: f64,
    /// Points the predictor gets at most (GraNet: 12000).
    pub points: usize,
    /// Grasps the planner tries, best first, before an attempt gives up.
    pub plan_tries: usize,
    /// Within a scene run, grasps within the NMS distance of an earlier failed grasp (closed on
    /// nothing, or dropped on the way) go to the back of the queue while no object has left the
    /// bin since that failure (default true).
    #[serde(default = "on")]
    pub avoid_repeated_failures: bool,
}

fn on() -> bool {
    true
}

impl TrialsConfig {
    /// Checks the protocol's values, naming the first that is wrong.
    pub fn validate(&self) -> Result<(), Invalid> {
        if !(1..=1000).contains(&self.max_attempts) {
            return Err(Invalid::new("trials.max_attempts", self.max_attempts, "must be 1..=1000"));
        }
        in_range("trials.workspace_margin", self.workspace_margin, 0.0, 0.05)?;
        in_range("trials.above_rim", self.above_rim, 0.0, 0.5)?;
        if !(100..=1_000_000).contains(&self.points) {
            return Err(Invalid::new("trials.points", self.points, "must be 100..=1000000"));
        }
        if !(1..=1000).contains(&self.plan_tries) {
            return Err(Invalid::new("trials.plan_tries", self.plan_tries, "must be 1..=1000"));
        }
        Ok(())
    }
}
