//! The workspace crop before prediction: the points of a capture inside the bin, sampled down
//! to the predictor's input size (GraNet: 12000), reproducibly.

use rand::SeedableRng;
use rand::seq::index::sample;
use rand_chacha::ChaCha8Rng;

use crate::config::{BinConfig, TrialsConfig};
use crate::geometry::PointCloud;

/// How much of the scene the predictor sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Grow the bin's cavity by this on every side but the top (m): keeps points on the walls' inner faces.
    pub margin: f64,
    /// Keep points up to this far above the rim (m): objects piled over it.
    pub above_rim: f64,
    /// Points kept at most (a random subset when more remain).
    pub points: usize,
}

impl Workspace {
    /// The crop `trials` configures.
    pub fn from_config(trials: &TrialsConfig) -> Self {
        Self { margin: trials.workspace_margin, above_rim: trials.above_rim, points: trials.points }
    }

    /// The finite points of `cloud` in the bin's workspace (with their normals and labels), at
    /// most `points` of them, chosen from `seed`; the kept points stay in cloud order.
    pub fn crop(&self, cloud: &PointCloud, bin: &BinConfig, seed: u64) -> PointCloud {
        let mut out = cloud.clone();
        out.retain_indices(|i| {
            let p = cloud.points[i];
            p.iter().all(|c| c.is_finite()) && bin.contains(&p.cast(), self.margin, self.above_rim)
        });
        if out.len() > self.points {
            let mut keep = vec![false; out.len()];
            for i in sample(&mut ChaCha8Rng::seed_from_u64(seed), out.len(), self.points) {
                keep[i] = true;
            }
            out.retain_indices(|i| keep[i]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;
    use crate::config::load_cell;

    #[test]
    fn the_crop_keeps_bin_points_only_and_at_most_the_sample_size() {
        let cell = load_cell(None).unwrap();
        let bin_centre = cell.bin.isometry() * Point3::new(0.0, 0.0, 0.05);
        let mut points: Vec<Point3<f32>> = (0..5000)
            .map(|i| {
                (bin_centre + nalgebra::Vector3::new((i % 50) as f64 * 0.004 - 0.1, (i / 50) as f64 * 0.002 - 0.1, 0.0))
                    .cast()
            })
            .collect();
        points.push(Point3::new(f32::NAN, 0.0, 0.0));
        points.push(Point3::new(2.0, 2.0, 0.0));
        let mut cloud = PointCloud::from_points(points);
        cloud.labels = Some((0..cloud.len() as u32).collect());
        let all = Workspace { points: 10_000, ..Workspace::from_config(&cell.trials) }.crop(&cloud, &cell.bin, 1);
        assert_eq!(all.len(), 5000, "the NaN point and the point off the bin are gone");
        let few = Workspace { points: 1000, ..Workspace::from_config(&cell.trials) }.crop(&cloud, &cell.bin, 1);
        assert_eq!(few.len(), 1000);
        assert!(few.channels_consistent());
        let labels = few.labels.as_ref().unwrap();
        assert!(labels.windows(2).all(|w| w[0] < w[1]), "cloud order kept, no repeats");
        assert_eq!(
            few,
            Workspace { points: 1000, ..Workspace::from_config(&cell.trials) }.crop(&cloud, &cell.bin, 1),
            "seeded"
        );
        assert_ne!(few, Workspace { points: 1000, ..Workspace::from_config(&cell.trials) }.crop(&cloud, &cell.bin, 2));
    }
}
