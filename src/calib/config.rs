//! `CalibrationConfig`: the calibration target and the search and pose parameters
//! (`config/calibration.yaml`; every field has the default below).

use serde::{Deserialize, Serialize};

use crate::config::{ConfigFile, Invalid, in_range, positive};

/// The calibration's physical parameters and search settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationConfig {
    /// Diameter of the matte sphere the gripper holds, metres (measure it: the fit assumes it).
    pub sphere_diameter: f64,
    /// Where the sphere's centre is expected in the TCP frame, metres: only a starting guess
    /// (the solve finds the real offset), used to know where to look for the sphere.
    pub sphere_offset_guess: [f64; 3],
    /// How far from its expected place (m) the sphere is looked for; covers the error of the
    /// configured scanner pose and of the offset guess.
    pub search_radius: f64,
    /// A point is on the sphere when its distance to the surface is below this (m).
    pub inlier_threshold: f64,
    /// RANSAC samples per sphere search.
    pub ransac_iterations: usize,
    /// Fewest points on the sphere for its centre to count.
    pub min_inliers: usize,
    /// Seed of the RANSAC sampling and of the pose generation.
    pub seed: u64,
    /// The generated poses.
    pub poses: PoseGenerationConfig,
}

/// How [`super::poses::generate`] chooses poses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PoseGenerationConfig {
    /// Number of poses.
    pub count: usize,
    /// Tilt of the tool's approach axis away from the line to the scanner, degrees (min, max).
    pub tilt_deg: [f64; 2],
    /// The sphere stays this far inside the image border, as a fraction of the half image.
    pub image_margin: f64,
    /// The sphere's distance from the scanner stays this far inside the scanner's range, m.
    pub range_margin: f64,
    /// Lowest sphere centre above the table top, m (room for the arm under the tool).
    pub min_height: f64,
    /// Least distance between two poses' sphere centres, m.
    pub min_spacing: f64,
    /// Fraction of the cell's joint speed and acceleration limits the moves are timed with.
    pub speed_scale: f64,
    /// Random candidates tried before giving up.
    pub max_tries: usize,
}

impl Default for CalibrationConfig {
    fn default() -> Self {
        Self {
            sphere_diameter: 0.04,
            sphere_offset_guess: [0.0, 0.0, 0.02],
            search_radius: 0.08,
            inlier_threshold: 0.0015,
            ransac_iterations: 1000,
            min_inliers: 200,
            seed: 15,
            poses: PoseGenerationConfig::default(),
        }
    }
}

impl Default for PoseGenerationConfig {
    fn default() -> Self {
        Self {
            count: 12,
            tilt_deg: [15.0, 35.0],
            image_margin: 0.3,
            range_margin: 0.1,
            min_height: 0.25,
            min_spacing: 0.05,
            speed_scale: 0.25,
            max_tries: 4000,
        }
    }
}

impl CalibrationConfig {
    /// The sphere's radius, metres.
    pub fn sphere_radius(&self) -> f64 {
        self.sphere_diameter / 2.0
    }
}

impl ConfigFile for CalibrationConfig {
    fn validate(&self) -> Result<(), Invalid> {
        positive("sphere_diameter", &[self.sphere_diameter])?;
        if !self.sphere_offset_guess.iter().all(|v| v.is_finite()) {
            return Err(Invalid::new("sphere_offset_guess", self.sphere_offset_guess, "must be finite"));
        }
        positive("search_radius", &[self.search_radius])?;
        positive("inlier_threshold", &[self.inlier_threshold])?;
        if self.inlier_threshold >= self.sphere_radius() {
            return Err(Invalid::new("inlier_threshold", self.inlier_threshold, "must be below the sphere's radius"));
        }
        positive("ransac_iterations", &[self.ransac_iterations as f64])?;
        positive("min_inliers", &[self.min_inliers as f64])?;
        let p = &self.poses;
        in_range("poses.count", p.count as f64, 1.0, 1000.0)?;
        in_range("poses.tilt_deg[0]", p.tilt_deg[0], 0.0, 80.0)?;
        in_range("poses.tilt_deg[1]", p.tilt_deg[1], p.tilt_deg[0], 80.0)?;
        in_range("poses.image_margin", p.image_margin, 0.0, 0.95)?;
        in_range("poses.range_margin", p.range_margin, 0.0, 10.0)?;
        in_range("poses.min_height", p.min_height, 0.0, 10.0)?;
        in_range("poses.min_spacing", p.min_spacing, 0.0, 10.0)?;
        in_range("poses.speed_scale", p.speed_scale, 1e-3, 1.0)?;
        positive("poses.max_tries", &[p.max_tries as f64])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{self, project_file};

    #[test]
    fn the_shipped_file_is_the_default() {
        let shipped: CalibrationConfig = config::load(&project_file("config/calibration.yaml")).unwrap();
        assert_eq!(shipped, CalibrationConfig::default());
    }

    #[test]
    fn a_threshold_larger_than_the_sphere_is_refused() {
        let bad = CalibrationConfig { inlier_threshold: 0.03, ..Default::default() };
        assert!(bad.validate().unwrap_err().field == "inlier_threshold");
    }
}
