//! The baseline's parameters, their defaults and their validation.

/// Where the sampler's normals come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalSource {
    /// kNN PCA on the downsampled cloud, flipped toward the viewpoint (what a real scan needs).
    #[default]
    Estimate,
    /// The cloud's own normals (averaged per voxel) when it has them, else estimated.
    Cloud,
}

/// The sampler's parameters. Lengths in metres; the defaults suit the 2F-85 and a PhoXi-like
/// scan of a bin 1 m below the sensor.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BaselineConfig {
    /// Voxel edge of the downsampled cloud (0.004: about 6 points across a 2 cm finger pad).
    pub voxel: f64,
    /// Neighbours per PCA normal (16).
    pub normal_k: usize,
    /// Where the normals come from.
    pub normals: NormalSource,
    /// Points drawn (seeded shuffle) as first contacts, among those that can pair (1500).
    pub max_seeds: usize,
    /// Best partners kept per seed (3).
    pub partners_per_seed: usize,
    /// Friction coefficient of the contact cone, half-angle atan(mu) (0.5: 26.6 degrees).
    pub friction: f64,
    /// Widest jaw opening (the 2F-85 stroke, 0.085).
    pub max_opening: f64,
    /// Opening beyond the contact distance, so the fingers clear the surface (0.01).
    pub width_margin: f64,
    /// Closest contact pair accepted (0.004: below that, pairs are scan noise).
    pub min_contact_distance: f64,
    /// How far the fingertips reach past the contacts along the approach (0.01).
    pub reach: f64,
    /// Range of the grasp depth beyond the grasp point (GraspNet's 0.01..0.04).
    pub depth_range: [f64; 2],
    /// Finger height of the emitted grasps and of the support region (0.02).
    pub height: f64,
    /// Length of the finger pads along the approach, for the support region (0.04).
    pub finger_length: f64,
    /// Approach rotations about the closing axis, degrees from the view-aligned approach, for
    /// both kinds of candidates (0, +-20, +-40): tilted approaches reach objects lying against
    /// a bin wall with the closing axis along it, where the palm above a vertical approach
    /// would meet the wall.
    pub approach_angles_deg: Vec<f64>,
    /// Points between the fingers at which support counts as full (20).
    pub support_points: usize,
    /// Weights of antipodality, support, approach alignment and clearance (the opening the
    /// jaw has left: 1 - width / max_opening) in the score (sum 1; 0.4, 0.2, 0.2, 0.2).
    pub weights: [f64; 4],
    /// Seeds whose neighbourhood is rougher than this surface variation are skipped (0.15).
    pub max_variation: f32,
    /// Also sample edge grasps: grasps down the view ray across a surface seen from above,
    /// whose contacts are inferred at its silhouette edges (the sides a single view misses),
    /// kept when the silhouette there lies within the friction cone of the closing line.
    pub edge_grasps: bool,
    /// Points drawn as edge-grasp seeds among those facing the sensor (2000).
    pub edge_seeds: usize,
    /// Closing directions tried per edge seed, evenly over 180 degrees (6).
    pub edge_angles: usize,
    /// How far from the run's middle the parallel profiles (which measure the silhouette's
    /// direction at each end) may start (0.01).
    pub edge_gap: f64,
    /// Largest depth step between neighbouring points of one surface (0.006): a deeper step
    /// is an edge the finger can pass, a higher one blocks the finger.
    pub edge_step: f64,
    /// Narrowest surface an edge grasp closes across (0.012: thinner is a wall or noise).
    pub edge_min_width: f64,
    /// Depth of an edge grasp's fingertips below the surface's top where there is room (0.02).
    pub edge_depth: f64,
    /// Shallowest reach of an edge grasp's fingertips below each edge it closes on (0.01): an
    /// edge is passable where the surface beyond it lies at least this plus `edge_clearance`
    /// deeper, so objects down to about 15 mm tall on the floor get edge grasps.
    pub edge_min_depth: f64,
    /// How far the fingertips of an edge grasp stay above the surface beyond either edge (the
    /// floor, a lower neighbour), along the view ray (0.004): the grasp's depth is cut to it.
    pub edge_clearance: f64,
    /// Antipodality credited to inferred contacts, whose normals are unseen (0.5).
    pub edge_antipodal: f64,
    /// Most grasps returned, best first (3000).
    pub max_grasps: usize,
    /// Seed of the seed-point shuffles.
    pub seed: u64,
}

impl Default for BaselineConfig {
    fn default() -> Self {
        Self {
            voxel: 0.004,
            normal_k: 16,
            normals: NormalSource::Estimate,
            max_seeds: 1500,
            partners_per_seed: 3,
            friction: 0.5,
            max_opening: 0.085,
            width_margin: 0.01,
            min_contact_distance: 0.004,
            reach: 0.01,
            depth_range: [0.01, 0.04],
            height: 0.02,
            finger_length: 0.04,
            approach_angles_deg: vec![0.0, 20.0, -20.0, 40.0, -40.0],
            support_points: 20,
            weights: [0.4, 0.2, 0.2, 0.2],
            max_variation: 0.15,
            edge_grasps: true,
            edge_seeds: 2000,
            edge_angles: 6,
            edge_gap: 0.01,
            edge_step: 0.006,
            edge_min_width: 0.012,
            edge_depth: 0.02,
            edge_min_depth: 0.01,
            edge_clearance: 0.004,
            edge_antipodal: 0.5,
            max_grasps: 3000,
            seed: 0,
        }
    }
}

/// A baseline parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("baseline config: {field} = {value}: {reason}")]
pub struct BadBaselineConfig {
    /// The parameter's name.
    pub field: &'static str,
    /// The value given (Debug form).
    pub value: String,
    /// What it must be.
    pub reason: &'static str,
}

impl BaselineConfig {
    /// Checks every parameter, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), BadBaselineConfig> {
        let bad = |field, value: &dyn std::fmt::Debug, reason| {
            Err(BadBaselineConfig { field, value: format!("{value:?}"), reason })
        };
        let in_range = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !in_range(self.voxel, 0.0005, 0.05) {
            return bad("voxel", &self.voxel, "must be 0.0005..=0.05");
        }
        if !(3..=256).contains(&self.normal_k) {
            return bad("normal_k", &self.normal_k, "must be 3..=256");
        }
        if self.max_seeds == 0 || self.partners_per_seed == 0 || self.max_grasps == 0 || self.support_points == 0 {
            return bad("max_seeds/partners_per_seed/max_grasps/support_points", &self.max_seeds, "must be 1 or more");
        }
        if !in_range(self.friction, 0.01, 10.0) {
            return bad("friction", &self.friction, "must be 0.01..=10");
        }
        if !in_range(self.max_opening, 0.005, 0.5) || !in_range(self.width_margin, 0.0, self.max_opening) {
            return bad(
                "max_opening/width_margin",
                &[self.max_opening, self.width_margin],
                "need 0 <= margin < opening <= 0.5",
            );
        }
        if !in_range(self.min_contact_distance, 0.0, self.max_opening - self.width_margin) {
            return bad("min_contact_distance", &self.min_contact_distance, "must fit the opening less the margin");
        }
        let [lo, hi] = self.depth_range;
        if !(in_range(lo, 0.0, 0.2) && in_range(hi, lo, 0.2)) {
            return bad("depth_range", &self.depth_range, "need 0 <= min <= max <= 0.2");
        }
        if !in_range(self.reach, 0.0, hi)
            || !in_range(self.height, 0.001, 0.2)
            || !in_range(self.finger_length, 0.001, 0.3)
        {
            return bad("reach/height/finger_length", &[self.reach, self.height, self.finger_length], "out of range");
        }
        if self.approach_angles_deg.is_empty() || !self.approach_angles_deg.iter().all(|a| in_range(*a, -90.0, 90.0)) {
            return bad("approach_angles_deg", &self.approach_angles_deg, "give 1 or more angles in -90..=90");
        }
        let sum: f64 = self.weights.iter().sum();
        if !self.weights.iter().all(|w| in_range(*w, 0.0, 1.0)) || (sum - 1.0).abs() > 1e-6 {
            return bad("weights", &self.weights, "must be non-negative and sum to 1");
        }
        let edge = [
            self.edge_gap,
            self.edge_step,
            self.edge_min_width,
            self.edge_depth,
            self.edge_min_depth,
            self.edge_clearance,
        ];
        if self.edge_angles == 0 || !edge.iter().all(|v| in_range(*v, 0.0, 0.2)) {
            return bad(
                "edge_angles/edge_gap/edge_step/edge_min_width/edge_depth/edge_min_depth/edge_clearance",
                &edge,
                "out of range",
            );
        }
        if !in_range(self.edge_antipodal, 0.0, 1.0) {
            return bad("edge_antipodal", &self.edge_antipodal, "must be 0..=1");
        }
        if self.max_variation.is_nan() || self.max_variation <= 0.0 {
            return bad("max_variation", &self.max_variation, "must be positive");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::baseline::BaselinePredictor;

    #[test]
    fn bad_configs_are_named() {
        let mut c = BaselineConfig::default();
        assert!(c.validate().is_ok());
        c.weights = [0.5, 0.5, 0.5, 0.5];
        assert!(c.validate().unwrap_err().to_string().contains("weights"));
        let c = BaselineConfig { voxel: f64::NAN, ..Default::default() };
        assert!(BaselinePredictor::new(c).unwrap_err().to_string().contains("voxel"));
        let c = BaselineConfig { edge_clearance: -0.001, ..Default::default() };
        assert!(c.validate().unwrap_err().to_string().contains("edge_clearance"));
        let c = BaselineConfig { edge_depth: f64::INFINITY, ..Default::default() };
        assert!(c.validate().unwrap_err().to_string().contains("edge_depth"));
    }
}
