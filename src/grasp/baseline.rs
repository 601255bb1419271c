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

use std::collections::HashMap;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::Grasp;
use super::predictor::{GraspPredictor, Observation, PredictError, check_observation};
use crate::geometry::knn::KnnIndex;
use crate::geometry::normals::estimate_normals;
use crate::geometry::sampling::voxel_key;

/// How far past the widest opening an edge grasp looks for the surface beyond an edge, m.
const LOOK_PAST_EDGE: f64 = 0.03;
/// A drop this deep past an edge is a clear edge (full quality; half at half of it), m.
const CLEAR_DROP: f64 = 0.04;
/// Cell of the grid that tells edge seeds with a deeper surface in reach from the rest, m.
const DROP_GRID_CELL: f32 = 0.01;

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

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("baseline config: {field} = {value}: {reason}")]
pub struct BadBaselineConfig {
    pub field: &'static str,
    pub value: String,
    pub reason: &'static str,
}

impl BaselineConfig {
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

/// One sampled grasp with what it was made from: the two contacts and the score's parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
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
    pub input_points: usize,
    pub downsampled: usize,
    pub seeds: usize,
    pub pairs: usize,
    pub edge_seeds: usize,
    pub edge_grasps: usize,
    pub candidates: usize,
}

#[derive(Debug, Clone)]
pub struct BaselinePredictor {
    pub config: BaselineConfig,
}

impl BaselinePredictor {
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
        let index = KnnIndex::new(&points)
            .map_err(|e| PredictError::Failed { predictor: self.name().into(), message: e.to_string() })?;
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

    /// The grasps of one contact pair: one per approach angle about the closing axis.
    fn grasps_for_pair(
        &self,
        points: &[Point3<f32>],
        index: &KnnIndex,
        viewpoint: &Point3<f64>,
        [i, j]: [usize; 2],
        quality: f32,
        cos_cone: f32,
    ) -> Vec<Candidate> {
        let c = &self.config;
        let (p1, p2) = (points[i].cast::<f64>(), points[j].cast::<f64>());
        let centre = nalgebra::center(&p1, &p2);
        let span = (p2 - p1).norm();
        let closing = (p2 - p1) / span;
        let width = span + c.width_margin;
        let Some(view) = (centre - viewpoint).try_normalize(1e-9) else { return Vec::new() };
        // The approach nearest the view ray that is perpendicular to the closing axis.
        let base = (view - closing * view.dot(&closing)).try_normalize(0.1).unwrap_or_else(|| {
            closing.cross(&Vector3::x()).try_normalize(1e-6).unwrap_or_else(|| closing.cross(&Vector3::y()))
        });
        let antipodal = ((quality - cos_cone) / (1.0 - cos_cone)).clamp(0.0, 1.0) as f64;
        let [min_depth, max_depth] = c.depth_range;
        let (half_w, half_h) = (width / 2.0, c.height / 2.0);
        // Everything the fingers could enclose at any depth, gathered once for all angles.
        let back = (max_depth - c.reach).max(c.finger_length - c.reach);
        let radius = (half_w * half_w + half_h * half_h + back.max(c.reach).powi(2)).sqrt();
        let near: Vec<Vector3<f64>> =
            index.within(&centre.cast(), radius as f32).into_iter().map(|k| points[k].cast::<f64>() - centre).collect();
        let axis = Unit::new_unchecked(closing);
        c.approach_angles_deg
            .iter()
            .map(|angle| {
                let approach = Rotation3::from_axis_angle(&axis, angle.to_radians()) * base;
                let binormal = approach.cross(&closing);
                // Grasp-frame coordinates about the contacts' centre (x approach, y closing).
                let local = |v: &Vector3<f64>| (v.dot(&approach), v.dot(&closing), v.dot(&binormal));
                let mut entry = 0.0_f64;
                let mut support = 0usize;
                for v in &near {
                    let (x, y, z) = local(v);
                    if z.abs() >= half_h || y.abs() >= span / 2.0 {
                        continue;
                    }
                    // The first surface the fingers meet along the approach, within reach.
                    if x < entry && x >= c.reach - max_depth {
                        entry = x;
                    }
                    if x <= c.reach && x >= c.reach - c.finger_length {
                        support += 1;
                    }
                }
                let depth = (c.reach - entry).clamp(min_depth, max_depth);
                let point = centre + approach * (c.reach - depth);
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[approach, closing, binormal]));
                let support = (support as f64 / c.support_points as f64).min(1.0);
                let alignment = approach.dot(&view).max(0.0);
                let grasp = scored_grasp(c, &point, &rotation, width, depth, [antipodal, support, alignment]);
                Candidate { grasp, contacts: [p1, p2], antipodal, support, alignment, edge: false }
            })
            .collect()
    }
}

impl BaselinePredictor {
    /// Edge grasps at seed `i`: for each closing direction perpendicular to the view ray, the
    /// profile of the cloud along the closing line (a strip as tall as the fingers) is
    /// followed from the seed both ways while it stays one surface (no gap over `edge_gap`,
    /// no depth step over `edge_step`). Where it ends by dropping away or going unseen, a
    /// finger can pass; where it ends by rising, the finger would hit it and the direction
    /// is dropped. The ends are the inferred contacts; the jaw comes down the view ray.
    fn edge_grasps_at(
        &self,
        points: &[Point3<f32>],
        index: &KnnIndex,
        viewpoint: &Point3<f64>,
        i: usize,
    ) -> Vec<Candidate> {
        let c = &self.config;
        let seed = points[i].cast::<f64>();
        let Some(approach) = (seed - viewpoint).try_normalize(1e-9) else { return Vec::new() };
        let e1 = approach
            .cross(&Vector3::x())
            .try_normalize(1e-3)
            .unwrap_or_else(|| approach.cross(&Vector3::y()).normalize());
        let e2 = approach.cross(&e1);
        let max_width = c.max_opening - c.width_margin;
        // (depth along the approach, e1, e2) of every point the jaw could span from the seed,
        // and a margin beyond, where the surface past an edge (across a shadow) is seen.
        let radius = max_width + LOOK_PAST_EDGE;
        let near: Vec<[f64; 3]> = index
            .within(&points[i], radius as f32)
            .into_iter()
            .map(|k| {
                let d = points[k].cast::<f64>() - seed;
                [d.dot(&approach), d.dot(&e1), d.dot(&e2)]
            })
            .collect();
        // A narrow profile (a few voxels) so a surface tilted across it reads as one depth.
        let half_h = (1.5 * c.voxel).min(c.height / 2.0);
        // Profiles this far to either side give the silhouette's direction at each end.
        let offset = 2.0 * half_h;
        let cos_cone = 1.0 / (1.0 + c.friction * c.friction).sqrt();
        let mut out = Vec::new();
        for a in 0..c.edge_angles {
            let angle = std::f64::consts::PI * a as f64 / c.edge_angles as f64;
            let (sin, cos) = angle.sin_cos();
            let strip = profile(&near, cos, sin, 0.0, half_h, c.voxel, radius);
            // Follow the surface both ways from the seed's bin (the seed sits at 0).
            let Some(start) = strip.iter().position(|&(y, _)| (y / c.voxel).round() == 0.0) else { continue };
            let Some([(lo, lo_drop), (hi, hi_drop)]) = self.follow(&strip, start) else { continue };
            let span = strip[hi].0 - strip[lo].0;
            if span < c.edge_min_width || span > max_width {
                continue;
            }
            // The same surface on the parallel profiles, from beside the run's middle.
            let middle = (strip[lo].0 + strip[hi].0) / 2.0;
            let depth_at_middle = strip[lo..=hi]
                .iter()
                .min_by(|p, q| (p.0 - middle).abs().total_cmp(&(q.0 - middle).abs()))
                .map_or(0.0, |p| p.1);
            let ends_beside = |side: f64| -> Option<[f64; 2]> {
                let beside = profile(&near, cos, sin, side * offset, half_h, c.voxel, radius);
                let start = beside
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| (p.1 - depth_at_middle).abs() <= c.edge_step && (p.0 - middle).abs() <= c.edge_gap)
                    .min_by(|(_, p), (_, q)| (p.0 - middle).abs().total_cmp(&(q.0 - middle).abs()))?
                    .0;
                let [(l, _), (h, _)] = self.follow(&beside, start)?;
                Some([beside[l].0, beside[h].0])
            };
            let (Some(left), Some(right)) = (ends_beside(-1.0), ends_beside(1.0)) else { continue };
            // Cosine between each end's silhouette normal (in the plane across the approach)
            // and the closing line: the 2D friction-cone test on the unseen sides.
            let end_cos = |d: f64| 1.0 / (1.0 + (d / (2.0 * offset)).powi(2)).sqrt();
            let q = end_cos(right[0] - left[0]).min(end_cos(right[1] - left[1]));
            if q < cos_cone {
                continue;
            }
            let fit = (q - cos_cone) / (1.0 - cos_cone);
            let quality = |drop: f64| (drop / CLEAR_DROP).min(1.0);
            let antipodal = c.edge_antipodal * fit * (quality(lo_drop) + quality(hi_drop)) / 2.0;
            let run = &strip[lo..=hi];
            let top = run.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let bottom = run.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            // The fingertips reach `edge_min_depth` past the lower of the two edges at least, and
            // `edge_depth` below the top and `reach` past the run's lowest point where there is
            // room: they stay `edge_clearance` above the surface beyond either edge (the floor
            // under a low object, a lower neighbour). Depths below the top, along the view ray.
            let needed = strip[lo].1.max(strip[hi].1) - top + c.edge_min_depth;
            let room = (strip[lo].1 + lo_drop).min(strip[hi].1 + hi_drop) - top - c.edge_clearance;
            let wanted = (bottom - top + c.reach).max(c.edge_depth).max(needed);
            let closing = e1 * cos + e2 * sin;
            let point = seed + approach * top + closing * middle;
            let [min_depth, max_depth] = c.depth_range;
            let contact = |(y, x): (f64, f64)| seed + approach * x + closing * y;
            let support = (run.len() as f64 / c.support_points as f64).min(1.0);
            let depth = wanted.min(room).clamp(min_depth, max_depth);
            if depth < needed - 1e-9 || depth > room + 1e-9 {
                continue;
            }
            // Tilted approaches turn about the closing line through the fingertips: the tips
            // stay where the view-ray grasp puts them while fingers and palm lean away (from a
            // bin wall beside the object, say); the fingers' lower edges, half the grasp height
            // off the tip line, dip by that much times the tilt's sine.
            let tips = point + approach * depth;
            let axis = Unit::new_unchecked(closing);
            for tilt in &c.approach_angles_deg {
                let (sin_t, cos_t) = tilt.to_radians().sin_cos();
                if depth + c.height / 2.0 * sin_t.abs() > room + 1e-9 {
                    continue;
                }
                let tilted = Rotation3::from_axis_angle(&axis, tilt.to_radians()) * approach;
                let point = tips - tilted * depth;
                let binormal = tilted.cross(&closing);
                let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[tilted, closing, binormal]));
                // The approach's cosine with the view ray through the seed.
                let alignment = cos_t.max(0.0);
                let grasp =
                    scored_grasp(c, &point, &rotation, span + c.width_margin, depth, [antipodal, support, alignment]);
                out.push(Candidate {
                    grasp,
                    contacts: [contact(strip[lo]), contact(strip[hi])],
                    antipodal,
                    support,
                    alignment,
                    edge: true,
                });
            }
        }
        out
    }
}

impl BaselinePredictor {
    /// Follows one surface along a height profile from `start` both ways; returns each end
    /// (index, drop past it) or `None` when an end is blocked. An end is passable when the next
    /// point seen (past any unseen stretch: shadows, steep sides) is deeper by at least
    /// `edge_min_depth + edge_clearance` (room for a fingertip); it is blocked when the surface
    /// rises, drops too little for a fingertip, or is never seen again within the jaw's reach
    /// (a cloud border is no edge).
    fn follow(&self, strip: &[(f64, f64)], start: usize) -> Option<[(usize, f64); 2]> {
        let c = &self.config;
        let max_width = c.max_opening - c.width_margin;
        let min_drop = c.edge_min_depth + c.edge_clearance;
        let walk = |step: isize| -> Option<(usize, f64)> {
            let mut at = start;
            loop {
                let next = at as isize + step;
                if next < 0 || next as usize >= strip.len() {
                    // Nothing seen up to the jaw's reach: a cloud border, not an edge.
                    return None;
                }
                let (prev, cand) = (strip[at], strip[next as usize]);
                let rise = prev.1 - cand.1;
                let continues = rise.abs() <= c.edge_step;
                // A gap with the surface going on at the same depth is a hole in it, not an end.
                if !continues {
                    return (-rise >= min_drop).then_some((at, -rise));
                }
                if (cand.0 - strip[start].0).abs() > max_width {
                    return None;
                }
                at = next as usize;
            }
        };
        Some([walk(-1)?, walk(1)?])
    }
}

/// Whether each point has a point at least `drop` deeper than itself within about `radius`
/// across the view (depths along the view ray through the cloud's centroid) and lies at least
/// `border` inside the cloud's extent across the view: the deepest point of each cell of a grid
/// across the view, spread over a square window of half-side `radius` (a superset of the disc:
/// a seed is kept rather than lost).
fn deeper_within(points: &[Point3<f32>], viewpoint: &Point3<f32>, radius: f32, drop: f32, border: f32) -> Vec<bool> {
    if points.is_empty() {
        return Vec::new();
    }
    let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / points.len() as f32;
    let down = (Point3::from(centroid) - viewpoint).try_normalize(1e-6).unwrap_or_else(|| -Vector3::z());
    let u = down.cross(&Vector3::x()).try_normalize(1e-3).unwrap_or_else(|| down.cross(&Vector3::y()).normalize());
    let w = down.cross(&u);
    let local: Vec<[f32; 3]> = points
        .iter()
        .map(|p| {
            let d = p - viewpoint;
            [d.dot(&u), d.dot(&w), d.dot(&down)]
        })
        .collect();
    let (lo, hi) = local.iter().fold(([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]), |(lo, hi), q| {
        ([lo[0].min(q[0]), lo[1].min(q[1])], [hi[0].max(q[0]), hi[1].max(q[1])])
    });
    // Coarser cells for clouds spread wider than a few metres: the grid stays small.
    let mut cell = DROP_GRID_CELL;
    let dims = loop {
        let dims = [0, 1].map(|k| ((hi[k] - lo[k]) / cell) as usize + 1);
        if dims[0] * dims[1] <= 1 << 20 {
            break dims;
        }
        cell *= 2.0;
    };
    let index = |q: &[f32; 3]| {
        let [a, b] = [0, 1].map(|k| (((q[k] - lo[k]) / cell) as usize).min(dims[k] - 1));
        a + dims[0] * b
    };
    let mut deepest = vec![f32::NEG_INFINITY; dims[0] * dims[1]];
    for q in &local {
        let slot = &mut deepest[index(q)];
        *slot = slot.max(q[2]);
    }
    // A separable running maximum: along a, then along b.
    let half = (radius / cell).ceil() as usize;
    let spread = |values: &[f32], stride: usize, len: usize, lines: usize, step: usize| {
        let mut out = values.to_vec();
        for line in 0..lines {
            let at = |k: usize| line * step + k * stride;
            for k in 0..len {
                let (from, to) = (k.saturating_sub(half), (k + half).min(len - 1));
                out[at(k)] = (from..=to).map(|j| values[at(j)]).fold(f32::NEG_INFINITY, f32::max);
            }
        }
        out
    };
    let along_a = spread(&deepest, 1, dims[0], dims[1], dims[0]);
    let around = spread(&along_a, dims[0], dims[1], dims[0], 1);
    let inside = |q: &[f32; 3]| (0..2).all(|k| q[k] - lo[k] >= border && hi[k] - q[k] >= border);
    local.iter().map(|q| inside(q) && around[index(q)] - q[2] >= drop).collect()
}

/// The height profile of `near` (depth, e1, e2 about the seed, all within `reach` of it) along
/// a closing line: the points in a strip `half_h` wide at `offset` across the line (direction
/// cos, sin in the e1-e2 plane), binned every `bin` along it, each bin keeping its point nearest
/// the sensor (the surface a finger meets first) as (position along the line, depth), in line
/// order.
fn profile(near: &[[f64; 3]], cos: f64, sin: f64, offset: f64, half_h: f64, bin: f64, reach: f64) -> Vec<(f64, f64)> {
    // The points in the strip, gathered without a branch per point: most lie outside it.
    let mut inside = vec![0_u32; near.len()];
    let mut count = 0;
    for (k, &[_, u, w]) in near.iter().enumerate() {
        inside[count] = k as u32;
        count += usize::from((cos * w - sin * u - offset).abs() < half_h);
    }
    // Bins indexed from the most negative position possible: a dense array, no hashing. Bin b
    // holds the positions that round to b + first bins; positions are at least first + 1 bins,
    // so the shifted value is positive and the cast floors it.
    let first = -(reach / bin).round() as i64 - 1;
    let len = (2 * (-first) + 1).max(1) as usize;
    let (inv, shift) = (1.0 / bin, 0.5 - first as f64);
    let mut bins = vec![(0.0, f64::INFINITY); len];
    for &k in &inside[..count] {
        let [x, u, w] = near[k as usize];
        let y = cos * u + sin * w;
        let b = ((y * inv + shift) as usize).min(len - 1);
        if x < bins[b].1 {
            bins[b] = (y, x);
        }
    }
    bins.into_iter().filter(|b| b.1.is_finite()).collect()
}

/// A grasp at `point` with frame `rotation`, scored by the weighted antipodality, support and
/// approach alignment (`parts`) plus the clearance the opening leaves the jaw.
fn scored_grasp(
    c: &BaselineConfig,
    point: &Point3<f64>,
    rotation: &Rotation3<f64>,
    width: f64,
    depth: f64,
    parts: [f64; 3],
) -> Grasp {
    let [wa, ws, wv, wc] = c.weights;
    let [antipodal, support, alignment] = parts;
    Grasp {
        pose: Isometry3::from_parts(Translation3::from(point.coords), UnitQuaternion::from_rotation_matrix(rotation)),
        width,
        height: c.height,
        depth,
        score: wa * antipodal + ws * support + wv * alignment + wc * (1.0 - width / c.max_opening),
        object: None,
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

/// Voxel means of the finite points (first-met voxel order), with the cloud's normals
/// averaged per voxel when asked for and present.
fn downsample(
    observation: &Observation,
    voxel: f32,
    keep_normals: bool,
) -> (Vec<Point3<f32>>, Option<Vec<Vector3<f32>>>) {
    let cloud = observation.cloud();
    let normals = cloud.normals.as_ref().filter(|_| keep_normals);
    let mut slots: HashMap<[i32; 3], usize> = HashMap::with_capacity(cloud.len() / 4);
    let mut sums: Vec<(Vector3<f64>, Vector3<f64>, u32)> = Vec::new();
    for (k, p) in cloud.points.iter().enumerate() {
        if !p.coords.iter().all(|c| c.is_finite()) {
            continue;
        }
        let slot = *slots.entry(voxel_key(p, voxel)).or_insert_with(|| {
            sums.push((Vector3::zeros(), Vector3::zeros(), 0));
            sums.len() - 1
        });
        let (sum, normal, n) = &mut sums[slot];
        *sum += p.coords.cast::<f64>();
        if let Some(normals) = normals {
            *normal += normals[k].cast::<f64>();
        }
        *n += 1;
    }
    let points = sums.iter().map(|(s, _, n)| Point3::from((s / f64::from(*n)).cast::<f32>())).collect();
    let normals = normals.map(|_| {
        let view = observation.viewpoint().cast::<f32>();
        sums.iter()
            .map(|(s, n, count)| {
                let p = Point3::from((s / f64::from(*count)).cast::<f32>());
                n.cast::<f32>().try_normalize(1e-6).unwrap_or_else(|| (view - p).normalize())
            })
            .collect()
    });
    (points, normals)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PointCloud;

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

    /// A floor at z = 0 seen from 1 m above on a 4 mm grid, with a 4 cm block's top at z = 0.04
    /// on x, y in 0..0.04.
    fn floor_and_block() -> Vec<Point3<f32>> {
        let mut points = Vec::new();
        for i in -50..50 {
            for j in -50..50 {
                let (x, y) = (0.004 * i as f32, 0.004 * j as f32);
                let on_block = (0.0..0.04).contains(&x) && (0.0..0.04).contains(&y);
                points.push(Point3::new(x, y, if on_block { 0.04 } else { 0.0 }));
            }
        }
        points
    }

    #[test]
    fn edge_seeds_need_a_deeper_surface_in_reach_and_lie_inside_the_cloud() {
        let points = floor_and_block();
        let viewpoint = Point3::new(0.0, 0.0, 1.0);
        let deeper = deeper_within(&points, &viewpoint, 0.1, 0.007, 0.012);
        let at = |x: f32, y: f32| {
            let k = points.iter().position(|p| (p.x - x).abs() < 1e-4 && (p.y - y).abs() < 1e-4).unwrap();
            deeper[k]
        };
        assert!(at(0.02, 0.02), "the block's top has the floor in reach");
        assert!(!at(-0.1, -0.1) && !at(0.12, 0.0), "the floor has nothing deeper");
        // The block itself is no deeper surface for the floor beside it.
        assert!(!at(-0.008, 0.02));
        // A block top at the cloud's border (within 12 mm of its extent) is no seed either.
        let mut border = points.clone();
        border.iter_mut().filter(|p| p.x > 0.19).for_each(|p| p.z = 0.04);
        let deeper = deeper_within(&border, &viewpoint, 0.1, 0.007, 0.012);
        assert!(border.iter().zip(&deeper).all(|(p, d)| !(*d && p.x > 0.18)));
        assert!(deeper_within(&[], &viewpoint, 0.1, 0.007, 0.012).is_empty());
        // One point: nothing deeper, and no panic on a degenerate grid.
        assert_eq!(deeper_within(&[Point3::origin()], &viewpoint, 0.1, 0.0, 0.0), vec![true]);
    }

    #[test]
    fn edge_grasps_leave_the_floor_out_and_lean_about_the_fingertips() {
        let cloud = PointCloud::from_points(floor_and_block());
        let viewpoint = Point3::new(0.02, 0.02, 1.0);
        let config = BaselineConfig::default();
        let predictor = BaselinePredictor::new(config.clone()).unwrap();
        let (candidates, stats) = predictor.sample(&Observation::new(&cloud, viewpoint)).unwrap();
        // Only the block's top (100 voxels) is seeded, not the 10 000 of the floor.
        assert!(stats.edge_seeds > 0 && stats.edge_seeds <= 100, "{stats:?}");
        assert!(!candidates.is_empty());
        let tips = |c: &Candidate| c.grasp.pose.translation.vector + c.grasp.approach() * c.grasp.depth;
        for c in candidates.iter().filter(|c| c.edge) {
            // The fingertips stop edge_clearance above the floor, or higher.
            assert!(tips(c).z >= config.edge_clearance - 1e-3, "tips at {:?}", tips(c));
            // The view-ray grasp's point is on the block's top.
            if c.alignment > 0.999 {
                assert!(c.grasp.pose.translation.z > 0.039, "grasp point {:?}", c.grasp.pose.translation);
            }
        }
        // Each tilt of one chord keeps the fingertips where the view-ray grasp puts them.
        let upright = candidates.iter().find(|c| c.edge && c.alignment > 0.999).unwrap();
        let tilted: Vec<&Candidate> =
            candidates.iter().filter(|c| c.edge && c.contacts == upright.contacts && c.alignment < 0.99).collect();
        assert!(!tilted.is_empty(), "no tilted variant of {upright:?}");
        for c in tilted {
            assert!((tips(c) - tips(upright)).norm() < 1e-9);
            assert!(c.grasp.closing().dot(&upright.grasp.closing()) > 1.0 - 1e-9);
            assert!(c.grasp.score < upright.grasp.score, "a tilt scores below the view-ray grasp");
        }
    }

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
