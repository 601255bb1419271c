//! The baseline grasp predictor: an antipodal sampler on the cloud in the spirit of GPD
//! (ten Pas et al. 2017). Voxel-downsample, kNN-PCA normals facing the sensor, then two kinds
//! of candidates:
//! - observed pairs: two points whose normals oppose within the friction cone at a distance
//!   the jaw spans; each gives a few grasps closing along the pair, approaching at a few
//!   rotations about the closing axis from the sensor's side;
//! - edge grasps: from one view the sides of an object are mostly unseen (a scanner 1 m above
//!   a bin sees vertical faces at over 80 degrees, past its grazing limit), so a surface seen
//!   from above is followed along a closing line to where it drops away, and the two drops
//!   are taken as contacts when the silhouette there is within the friction cone of the line
//!   (the 2D antipodal test of depth-image grasp planners). Seeds lie where a deeper surface
//!   is in the jaw's reach (not on the bin floor); the fingertips stop short of the surface
//!   beyond the edges (the floor under a low object), and the approach also leans about the
//!   closing line through the fingertips, so the palm clears a bin wall beside the object.
//!
//! Scores combine antipodality, support (points between the fingers), how well the approach
//! follows the view ray into the bin, and the opening left to the jaw. Deterministic for a
//! given seed; the sampling runs in parallel over rayon.
//!
//! `config` holds the parameters, `downsample` the voxel means, `pairs` the observed pairs' grasps,
//! `edges` the edge grasps and their seeds, `profile` the height profiles they follow, `score`
//! the score; this file runs the stages.

use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::Grasp;
use super::predictor::{GraspPredictor, Observation, PredictError, check_observation};
use crate::geometry::knn::KnnIndex;
use crate::geometry::normals::estimate_normals;

mod config;
mod downsample;
mod edges;
mod pairs;
mod profile;
mod score;

pub use config::{BadBaselineConfig, BaselineConfig, NormalSource};

use downsample::downsample;
use edges::{LOOK_PAST_EDGE, deeper_within};

/// One sampled grasp with what it was made from: the two contacts and the score's parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The grasp, in the cloud's frame.
    pub grasp: Grasp,
    /// The contact pair, in the cloud's frame (downsampled points).
    pub contacts: [Point3<f64>; 2],
    /// 1 when both normals lie on the closing line, 0 at the friction cone's edge;
    /// `edge_antipodal` for an edge grasp.
    pub antipodal: f64,
    /// Whether the contacts are inferred edges rather than an observed antipodal pair.
    pub edge: bool,
    /// Points between the fingers over `support_points`, at most 1.
    pub support: f64,
    /// Cosine between the approach and the view ray through the grasp, at least 0.
    pub alignment: f64,
}

/// How many points each stage kept, for the CLI's summary.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SamplingStats {
    /// Points in the observation's cloud.
    pub input_points: usize,
    /// Voxel means after downsampling.
    pub downsampled: usize,
    /// Seed points drawn for observed pairs.
    pub seeds: usize,
    /// Contact pairs found from those seeds.
    pub pairs: usize,
    /// Seed points drawn for edge grasps.
    pub edge_seeds: usize,
    /// Edge grasps sampled.
    pub edge_grasps: usize,
    /// Candidates of both kinds, before truncation to `max_grasps`.
    pub candidates: usize,
}

/// The antipodal baseline predictor: contact pairs and edge grasps sampled from the cloud.
#[derive(Debug, Clone)]
pub struct BaselinePredictor {
    /// Its parameters.
    pub config: BaselineConfig,
}

impl BaselinePredictor {
    /// A predictor with `config`, validated.
    pub fn new(config: BaselineConfig) -> Result<Self, BadBaselineConfig> {
        config.validate()?;
        Ok(Self { config })
    }

    /// Every candidate, best first (at most `max_grasps`), and the stage counts.
    pub fn sample(&self, observation: &Observation) -> Result<(Vec<Candidate>, SamplingStats), PredictError> {
        let c = &self.config;
        let input_points = check_observation(observation)?;
        let (points, given_normals) = downsample(observation, c.voxel as f32, c.normals == NormalSource::Cloud);
        if points.len() < 3 {
            return Err(PredictError::TooFewPoints { finite: points.len(), needed: 3 });
        }
        let viewpoint = observation.viewpoint().cast::<f32>();
        let index =
            KnnIndex::new(&points).map_err(|error| PredictError::Index { predictor: self.name().into(), error })?;
        let estimates = estimate_normals(&points, &index, c.normal_k, &viewpoint);
        let normals: Vec<Vector3<f32>> = given_normals.unwrap_or_else(|| estimates.iter().map(|e| e.normal).collect());
        let cos_cone = (1.0 / (1.0 + c.friction * c.friction).sqrt()) as f32; // cos(atan(mu))
        // From one viewpoint, a contact whose normal is within 90 - 2 * cone degrees of the
        // view ray can only pair with a surface facing away from the sensor, which the scan
        // cannot hold: table, bin floor and top faces are no seeds.
        let seed_limit = (std::f64::consts::FRAC_PI_2 - 2.0 * c.friction.atan()).max(0.0).cos() as f32;
        let mut seeds: Vec<usize> = (0..points.len())
            .filter(|&i| {
                let towards = (viewpoint - points[i]).normalize();
                estimates[i].variation <= c.max_variation && normals[i].dot(&towards) < seed_limit
            })
            .collect();
        seeds.shuffle(&mut ChaCha8Rng::seed_from_u64(c.seed));
        seeds.truncate(c.max_seeds);
        seeds.sort_unstable(); // deterministic and cache-friendly order of work
        let max_distance = (c.max_opening - c.width_margin) as f32;
        let min_distance = c.min_contact_distance as f32;
        let pairs: Vec<(usize, usize, f32)> = seeds
            .par_iter()
            .flat_map_iter(|&i| {
                let (p1, n1) = (points[i], normals[i]);
                let mut found: Vec<(usize, usize, f32)> = index
                    .within(&p1, max_distance)
                    .into_iter()
                    .filter_map(|j| {
                        let d = points[j] - p1;
                        let length = d.norm();
                        if length < min_distance || length > max_distance {
                            return None;
                        }
                        let d = d / length;
                        // Outward normals: the first contact faces away from the second.
                        let q = (-n1.dot(&d)).min(normals[j].dot(&d));
                        (q >= cos_cone).then_some((i, j, q))
                    })
                    .collect();
                found.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.1.cmp(&b.1)));
                found.truncate(c.partners_per_seed);
                found.into_iter()
            })
            .collect();
        let mut candidates: Vec<Candidate> = pairs
            .par_iter()
            .flat_map_iter(|&(i, j, q)| {
                self.grasps_for_pair(&points, &index, &observation.viewpoint(), [i, j], q, cos_cone)
            })
            .collect();
        let mut edge_seeds: Vec<usize> = Vec::new();
        if c.edge_grasps {
            // Surfaces facing the sensor within 60 degrees: tops the fingers can straddle, where a
            // surface deep enough for a fingertip lies within the jaw's reach, away from the
            // cloud's border. The bin floor (nothing lies deeper) and the walls' tops at the crop's
            // edge (too narrow, and nothing is seen beyond them) get no seed.
            let reach = (c.max_opening - c.width_margin + LOOK_PAST_EDGE) as f32;
            let drop = (0.5 * (c.edge_min_depth + c.edge_clearance)) as f32;
            let deeper = deeper_within(&points, &viewpoint, reach, drop, c.edge_min_width as f32);
            edge_seeds = (0..points.len())
                .filter(|&i| deeper[i] && normals[i].dot(&(viewpoint - points[i]).normalize()) >= 0.5)
                .collect();
            edge_seeds.shuffle(&mut ChaCha8Rng::seed_from_u64(c.seed ^ 0x9e37_79b9_7f4a_7c15));
            edge_seeds.truncate(c.edge_seeds);
            edge_seeds.sort_unstable();
        }
        let edges: Vec<Candidate> = edge_seeds
            .par_iter()
            .flat_map_iter(|&i| self.edge_grasps_at(&points, &index, &observation.viewpoint(), i))
            .collect();
        let edge_count = edges.len();
        candidates.extend(edges);
        // Stable sort: equal scores keep the deterministic sampling order.
        candidates.sort_by(|a, b| b.grasp.score.total_cmp(&a.grasp.score));
        let stats = SamplingStats {
            input_points,
            downsampled: points.len(),
            seeds: seeds.len(),
            pairs: pairs.len(),
            edge_seeds: edge_seeds.len(),
            edge_grasps: edge_count,
            candidates: candidates.len(),
        };
        candidates.truncate(c.max_grasps);
        Ok((candidates, stats))
    }
}

impl GraspPredictor for BaselinePredictor {
    fn name(&self) -> &str {
        "baseline"
    }

    fn predict(&self, observation: &Observation) -> Result<Vec<Grasp>, PredictError> {
        Ok(self.sample(observation)?.0.into_iter().map(|c| c.grasp).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PointCloud;

    #[test]
    fn empty_and_nan_clouds_are_clear_errors() {
        let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
        let viewpoint = Point3::new(0.0, 0.0, 1.0);
        let empty = PointCloud::default();
        assert_eq!(predictor.predict(&Observation::new(&empty, viewpoint)), Err(PredictError::EmptyCloud));
        let nan = PointCloud::from_points(vec![Point3::new(f32::NAN, 1.0, 0.0); 50]);
        assert_eq!(
            predictor.predict(&Observation::new(&nan, viewpoint)),
            Err(PredictError::NoFinitePoints { points: 50 })
        );
        let two = PointCloud::from_points(vec![Point3::origin(), Point3::new(0.1, 0.0, 0.0)]);
        assert!(matches!(
            predictor.predict(&Observation::new(&two, viewpoint)),
            Err(PredictError::TooFewPoints { finite: 2, .. })
        ));
    }
}
