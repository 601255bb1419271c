//! The label grid of one object: its grasp points (object frame) and, per point, the
//! views x angles x depths candidates, each a friction level and a width.
//!
//! # Storage
//! Candidate `(point, view, angle, depth)` sits at index
//! `((point * V + view) * A + angle) * D + depth`. `levels[i]` is 0 when the candidate is invalid (no contacts, wider than
//! `max_width`, or not force-closure even at the highest friction level) and `k + 1` when
//! `friction[k]` is the smallest level at which it is force-closure. `widths[i]` is the
//! contact width in steps of [`WIDTH_STEP`] (0.5 mm), rounded up so the stored opening
//! never falls short of the contacts; 0 for invalid candidates. A u8 so holds up to 127.5 mm.

use nalgebra::Point3;

use super::AnnotateError;
use crate::config::AnnotationConfig;

/// Width quantum of the stored labels, metres.
pub const WIDTH_STEP: f64 = 0.0005;
/// Seed of the dense surface sample the grasp points are chosen from (part of the cache key).
pub const SAMPLE_SEED: u64 = 0x0067_7261_7370;

/// What determines an object's labels besides its mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelParams {
    /// Spacing of the grasp points sampled on the surface, metres.
    pub point_spacing: f64,
    /// Upper bound on grasp points per object.
    pub max_points: usize,
    /// Approach views per grasp point (Fibonacci sphere).
    pub views: usize,
    /// In-plane angles per view, `i * pi / angles`.
    pub angles: usize,
    /// Finger depths beyond the grasp point, metres.
    pub depths: Vec<f64>,
    /// Widest opening a candidate may need, metres.
    pub max_width: f64,
    /// Friction levels, ascending; a candidate's level is the first at which it is force-closure.
    pub friction: Vec<f64>,
    /// Seed of the grasp-point sampling.
    pub seed: u64,
}

impl LabelParams {
    /// The grid of `config` (validated by the config loader), checked against what the label
    /// format can store.
    pub fn from_config(config: &AnnotationConfig) -> Result<Self, AnnotateError> {
        let params = Self {
            point_spacing: config.point_spacing,
            max_points: config.max_points,
            views: config.views,
            angles: config.angles,
            depths: config.depths.clone(),
            max_width: config.max_width,
            friction: config.friction.clone(),
            seed: SAMPLE_SEED,
        };
        params.check()?;
        Ok(params)
    }

    /// Limits of the storage format (the config's own validation covers the rest).
    pub fn check(&self) -> Result<(), AnnotateError> {
        let bad =
            |field, value: String, reason: &str| Err(AnnotateError::Params { field, value, reason: reason.into() });
        if !(0.0..=255.0 * WIDTH_STEP).contains(&self.max_width) || self.max_width == 0.0 {
            return bad("max_width", self.max_width.to_string(), "labels store widths up to 0.1275 m (u8 of 0.5 mm)");
        }
        if self.friction.is_empty() || self.friction.len() > 254 || self.friction.windows(2).any(|w| w[0] >= w[1]) {
            return bad("friction", format!("{:?}", self.friction), "give 1 to 254 ascending levels");
        }
        if self.views == 0 || self.angles == 0 || self.depths.is_empty() || self.max_points == 0 {
            return bad("views/angles/depths/max_points", format!("{self:?}"), "must all be non-empty");
        }
        let positive = |x: f64| x > 0.0; // false for NaN too
        if !positive(self.point_spacing) || !self.depths.iter().all(|&d| positive(d)) {
            return bad("point_spacing/depths", format!("{self:?}"), "must be positive");
        }
        Ok(())
    }

    /// Candidates per grasp point: views x angles x depths.
    pub fn per_point(&self) -> usize {
        self.views * self.angles * self.depths.len()
    }

    /// Index of `(view, angle, depth)` within one point's candidates.
    pub fn cell(&self, view: usize, angle: usize, depth: usize) -> usize {
        (view * self.angles + angle) * self.depths.len() + depth
    }

    /// `(view, angle, depth)` of a candidate index within one point.
    pub fn uncell(&self, cell: usize) -> (usize, usize, usize) {
        let d = self.depths.len();
        (cell / (self.angles * d), (cell / d) % self.angles, cell % d)
    }

    /// The friction coefficient of a stored level (`None` for 0, invalid).
    pub fn mu(&self, level: u8) -> Option<f64> {
        (level > 0).then(|| self.friction.get(level as usize - 1).copied()).flatten()
    }

    /// How many grasp points a surface of `area` square metres gets.
    pub fn point_count(&self, area: f64) -> usize {
        let n = area / (self.point_spacing * self.point_spacing);
        if n.is_finite() { (n.round() as usize).clamp(1, self.max_points) } else { 1 }
    }
}

/// Stored width of a contact width `w` (metres): rounded up to [`WIDTH_STEP`], at least one step.
pub fn quantise_width(w: f64) -> u8 {
    // The tolerance keeps an exact multiple (0.06 / 0.0005 = 120.00000000000001) on its step.
    ((w / WIDTH_STEP - 1e-6).ceil()).clamp(1.0, 255.0) as u8
}

/// One object's labels.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectLabels {
    /// The grid the labels were made on.
    pub params: LabelParams,
    /// Grasp points in the object frame.
    pub points: Vec<Point3<f32>>,
    /// Per candidate: 0 invalid, `k + 1` for `params.friction[k]` (see the module docs).
    pub levels: Vec<u8>,
    /// Per candidate: width in [`WIDTH_STEP`]s, 0 when invalid.
    pub widths: Vec<u8>,
}

impl ObjectLabels {
    /// Number of grasp points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when the object has no grasp points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The candidates of grasp point `point`: its levels and widths.
    pub fn point(&self, point: usize) -> (&[u8], &[u8]) {
        let n = self.params.per_point();
        let range = point * n..(point + 1) * n;
        (&self.levels[range.clone()], &self.widths[range])
    }

    /// Friction level of one candidate: 0 invalid, else 1 + index into `params.friction`.
    pub fn level(&self, point: usize, view: usize, angle: usize, depth: usize) -> u8 {
        self.levels[point * self.params.per_point() + self.params.cell(view, angle, depth)]
    }

    /// Stored width of one candidate, metres (0 when invalid).
    pub fn width(&self, point: usize, view: usize, angle: usize, depth: usize) -> f64 {
        f64::from(self.widths[point * self.params.per_point() + self.params.cell(view, angle, depth)]) * WIDTH_STEP
    }

    /// Share of candidates that are valid (force-closure at some level).
    pub fn valid_fraction(&self) -> f64 {
        self.levels.iter().filter(|&&l| l > 0).count() as f64 / self.levels.len().max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> LabelParams {
        LabelParams {
            point_spacing: 0.01,
            max_points: 10,
            views: 300,
            angles: 12,
            depths: vec![0.01, 0.02, 0.03, 0.04],
            max_width: 0.1,
            friction: vec![0.1, 0.2, 0.4],
            seed: 0,
        }
    }

    #[test]
    fn cells_round_trip_and_levels_map_to_friction() {
        let p = params();
        assert_eq!(p.per_point(), 14400);
        for (v, a, d) in [(0, 0, 0), (299, 11, 3), (17, 5, 2)] {
            assert_eq!(p.uncell(p.cell(v, a, d)), (v, a, d));
        }
        assert_eq!(p.cell(1, 0, 0), 48);
        assert_eq!((p.mu(0), p.mu(1), p.mu(3), p.mu(4)), (None, Some(0.1), Some(0.4), None));
        assert_eq!(p.point_count(0.5), 10, "capped at max_points");
        assert_eq!(p.point_count(0.0), 1);
        assert_eq!(p.point_count(0.00031), 3);
    }

    #[test]
    fn widths_round_up_and_unstorable_grids_are_refused() {
        assert_eq!(quantise_width(0.06), 120);
        assert_eq!(quantise_width(0.06001), 121);
        assert_eq!(quantise_width(0.0), 1);
        let mut p = params();
        p.max_width = 0.2;
        assert!(matches!(p.check(), Err(AnnotateError::Params { field: "max_width", .. })));
        let mut p = params();
        p.friction = vec![0.3, 0.2];
        assert!(p.check().is_err());
    }
}
