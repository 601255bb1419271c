//! `AllowedViews`: the approach views within a tilt of straight down (`approach.max_tilt_deg`).
//!
//! The cloud is in the cell's base frame, +z up, and augmentation turns it about the vertical
//! only, so "down" is -z in every sample and at inference. A view points from the grasp point
//! to the gripper and the approach (grasp x, the gripper's motion) is its opposite
//! (`grasp::views`), so the approach of view `d` is within `t` of straight down when
//! `(-d) . (-z) = d.z >= cos t`. Views outside that cone approach through the support (the bin
//! floor, the table) or from beside it; restricting the network's choice to the cone keeps
//! its grasps above the pile.

use crate::grasp::views::grasp_views;

use super::GraNetConfig;
use super::targets::argmax;

/// Which of a config's grasp views an approach may take.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AllowedViews {
    allowed: Vec<bool>,
}

impl AllowedViews {
    /// The views of `views` whose approach is within `max_tilt_deg` of straight down.
    pub fn within_tilt(views: usize, max_tilt_deg: f64) -> Self {
        let cos = max_tilt_deg.to_radians().cos();
        Self { allowed: grasp_views(views).iter().map(|d| d.z >= cos).collect() }
    }

    /// The restriction of `config` (`None`: every view, the paper).
    pub fn of(config: &GraNetConfig) -> Option<Self> {
        config.approach.max_tilt_deg.map(|tilt| Self::within_tilt(config.views, tilt))
    }

    /// Whether view `v` is allowed (a view beyond the grid is not).
    pub fn contains(&self, v: usize) -> bool {
        self.allowed.get(v).copied().unwrap_or(false)
    }

    /// How many views are allowed.
    pub fn count(&self) -> usize {
        self.allowed.iter().filter(|&&a| a).count()
    }

    /// Per view, whether it is allowed.
    pub fn mask(&self) -> &[bool] {
        &self.allowed
    }

    /// The allowed view of largest score (ties to the smaller index; the first allowed view
    /// when every score is NaN, 0 when none is allowed).
    pub fn best(&self, scores: &[f32]) -> usize {
        let mut allowed = scores.iter().enumerate().filter(|&(v, _)| self.contains(v));
        let Some(first) = allowed.next() else { return 0 };
        allowed.fold(first, |best, c| if c.1 > best.1 { c } else { best }).0
    }
}

/// The view of largest score among those `allowed` (all of them when `None`: the plain
/// argmax, as the paper).
pub fn best_view(scores: &[f32], allowed: Option<&AllowedViews>) -> usize {
    match allowed {
        None => argmax(scores),
        Some(a) => a.best(scores),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_right_angle_allows_the_upper_half_of_the_views() {
        let allowed = AllowedViews::within_tilt(300, 90.0);
        let views = grasp_views(300);
        // z = (2i + 1) / 300 - 1: views 150.. point up, their approaches down.
        assert_eq!(allowed.count(), 150);
        for (v, d) in views.iter().enumerate() {
            assert_eq!(allowed.contains(v), d.z > 0.0, "view {v}");
        }
        assert!(!allowed.contains(300), "beyond the grid");
        // Half the cone: only views within 30 degrees of +z.
        let narrow = AllowedViews::within_tilt(300, 30.0);
        assert!(narrow.count() > 0 && narrow.count() < 50, "{}", narrow.count());
        assert!(views.iter().enumerate().all(|(v, d)| narrow.contains(v) == (d.z >= 30f64.to_radians().cos())));
        assert_eq!(AllowedViews::within_tilt(300, 180.0).count(), 300);
    }

    #[test]
    fn the_best_view_skips_disallowed_views() {
        let allowed = AllowedViews::within_tilt(300, 90.0);
        let mut scores = vec![0.0f32; 300];
        scores[3] = 5.0; // points down: the approach comes from below
        scores[200] = 1.0;
        scores[250] = 1.0;
        assert_eq!(best_view(&scores, None), 3);
        assert_eq!(best_view(&scores, Some(&allowed)), 200, "ties to the smaller allowed index");
        // All-zero scores: the first allowed view, where the plain argmax takes view 0.
        assert_eq!(best_view(&[0.0; 300], Some(&allowed)), 150);
        assert_eq!(best_view(&[0.0; 300], None), 0);
    }
}
