//! `TargetStats`: what a set of samples' targets can teach — how many labelled grasp points
//! have an all-zero view row, the DoV classes the paper's bins and the object quantiles give,
//! and how many best views an approach restriction rules out. docs/granet.md ('Learning
//! signal') reports them on the training set (`tests/it/granet/signal.rs` prints them).

use std::fmt;

use super::GranetError;
use super::approach::AllowedViews;
use super::targets::{SceneTargets, argmax};
use super::value_classes::{class_histogram, object_quantile_classes};

/// Counts over the samples added so far.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetStats {
    /// The tilt the restriction counts are for, degrees.
    pub max_tilt_deg: f64,
    /// Samples (scenes) added.
    pub samples: usize,
    /// Rows of the view tables (visible annotated grasp points).
    pub rows: usize,
    /// Rows whose view scores are all zero.
    pub zero_rows: usize,
    /// Object points with a row.
    pub labelled_points: usize,
    /// Object points whose row is all zero.
    pub zero_labelled_points: usize,
    /// Rows with a positive score whose best view the tilt rules out.
    pub rows_best_disallowed: usize,
    /// Rows without a positive score at any allowed view.
    pub rows_without_allowed: usize,
    /// Points per DoV class as stored (the paper's per-scene bins), all points.
    pub paper_classes: Vec<usize>,
    /// Points per DoV class as object quantiles, all points.
    pub quantile_classes: Vec<usize>,
    /// Points per DoV class as stored, object points only (the DoV loss runs over object nodes).
    pub paper_object_classes: Vec<usize>,
    /// Points per DoV class as object quantiles, object points only.
    pub quantile_object_classes: Vec<usize>,
    /// Teacher-forced grasp points on objects (see [`TargetStats::add_grasp_points`]).
    pub grasp_points: usize,
    /// Those of `grasp_points` whose row is all zero or missing.
    pub zero_grasp_points: usize,
}

impl TargetStats {
    /// Empty counts for `classes` DoV classes and a restriction to `max_tilt_deg`.
    pub fn new(classes: usize, max_tilt_deg: f64) -> Self {
        Self {
            max_tilt_deg,
            samples: 0,
            rows: 0,
            zero_rows: 0,
            labelled_points: 0,
            zero_labelled_points: 0,
            rows_best_disallowed: 0,
            rows_without_allowed: 0,
            paper_classes: vec![0; classes],
            quantile_classes: vec![0; classes],
            paper_object_classes: vec![0; classes],
            quantile_object_classes: vec![0; classes],
            grasp_points: 0,
            zero_grasp_points: 0,
        }
    }

    /// Counts one sample's targets.
    pub fn add(&mut self, targets: &SceneTargets) -> Result<(), GranetError> {
        targets.check(targets.len())?;
        let allowed = AllowedViews::within_tilt(targets.views, self.max_tilt_deg);
        let zero: Vec<bool> = targets.view_scores.chunks_exact(targets.views).map(all_zero).collect();
        for (row, &empty) in targets.view_scores.chunks_exact(targets.views).zip(&zero) {
            self.rows += 1;
            if empty {
                self.zero_rows += 1;
                continue;
            }
            self.rows_best_disallowed += usize::from(!allowed.contains(argmax(row)));
            let allowed_max =
                row.iter().enumerate().filter(|&(v, _)| allowed.contains(v)).fold(0.0, |m, (_, &s)| s.max(m));
            self.rows_without_allowed += usize::from(allowed_max <= 0.0);
        }
        for (&object, row) in targets.objectness.iter().zip(&targets.row) {
            if let (true, Some(r)) = (object, row) {
                self.labelled_points += 1;
                self.zero_labelled_points += usize::from(zero[*r as usize]);
            }
        }
        let classes = self.paper_classes.len();
        let quantiles = object_quantile_classes(&targets.value, &targets.objectness, classes)?;
        let on_objects = |dov: &[u8]| -> Vec<u8> {
            dov.iter().zip(&targets.objectness).filter(|&(_, &o)| o).map(|(&c, _)| c).collect()
        };
        add_counts(&mut self.paper_classes, &class_histogram(&targets.dov, classes));
        add_counts(&mut self.quantile_classes, &class_histogram(&quantiles, classes));
        add_counts(&mut self.paper_object_classes, &class_histogram(&on_objects(&targets.dov), classes));
        add_counts(&mut self.quantile_object_classes, &class_histogram(&on_objects(&quantiles), classes));
        self.samples += 1;
        Ok(())
    }

    /// Counts the grasp points a teacher-forced forward chose (`points`: their indices into
    /// `targets`), those on objects only, as the view loss counts them.
    pub fn add_grasp_points(&mut self, targets: &SceneTargets, points: &[usize]) {
        for &i in points.iter().filter(|&&i| targets.objectness.get(i).copied().unwrap_or(false)) {
            self.grasp_points += 1;
            self.zero_grasp_points += usize::from(targets.view_scores_of(i).is_none_or(all_zero));
        }
    }
}

fn all_zero(row: &[f32]) -> bool {
    row.iter().all(|&s| s <= 0.0)
}

fn add_counts(sum: &mut [usize], counts: &[usize]) {
    sum.iter_mut().zip(counts).for_each(|(s, c)| *s += c);
}

fn percent(part: usize, whole: usize) -> f64 {
    100.0 * part as f64 / whole.max(1) as f64
}

fn shares(counts: &[usize]) -> String {
    let total: usize = counts.iter().sum();
    let parts: Vec<String> = counts.iter().map(|&c| format!("{:.1}", percent(c, total))).collect();
    format!("{counts:?} (% {})", parts.join(" "))
}

impl fmt::Display for TargetStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} samples", self.samples)?;
        writeln!(
            f,
            "view rows all zero: {} of {} rows ({:.1} %); {} of {} labelled object points ({:.1} %); \
             {} of {} teacher-forced grasp points on objects ({:.1} %)",
            self.zero_rows,
            self.rows,
            percent(self.zero_rows, self.rows),
            self.zero_labelled_points,
            self.labelled_points,
            percent(self.zero_labelled_points, self.labelled_points),
            self.zero_grasp_points,
            self.grasp_points,
            percent(self.zero_grasp_points, self.grasp_points),
        )?;
        let positive = self.rows - self.zero_rows;
        writeln!(
            f,
            "of the {positive} rows with a positive score, best view beyond a {} deg tilt: {} ({:.1} %); \
             no positive score within it: {} ({:.1} %)",
            self.max_tilt_deg,
            self.rows_best_disallowed,
            percent(self.rows_best_disallowed, positive),
            self.rows_without_allowed,
            percent(self.rows_without_allowed, positive),
        )?;
        writeln!(f, "DoV classes, paper:                              {}", shares(&self.paper_classes))?;
        writeln!(f, "DoV classes, object quantiles:                   {}", shares(&self.quantile_classes))?;
        writeln!(f, "DoV classes of object points, paper:             {}", shares(&self.paper_object_classes))?;
        write!(f, "DoV classes of object points, object quantiles:  {}", shares(&self.quantile_object_classes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_zero_rows_disallowed_best_views_and_both_class_histograms() {
        let views = 300;
        let mut scores = vec![0.0f32; 3 * views];
        scores[3] = 1.0; // row 0: best from below, nothing allowed
        (scores[views + 3], scores[views + 200]) = (1.0, 0.5); // row 1: best from below, one allowed
        // row 2: all zero
        let targets = SceneTargets {
            objectness: vec![true, true, true, false],
            value: vec![0.2, 0.1, 0.0, 0.0],
            dov: vec![9, 4, 0, 0],
            row: vec![Some(0), Some(1), Some(2), None],
            views,
            angles: 1,
            depths: 1,
            view_scores: scores,
            scores: vec![0.0; 3],
            widths: vec![0.0; 3],
        };
        let mut stats = TargetStats::new(10, 90.0);
        stats.add(&targets).unwrap();
        stats.add_grasp_points(&targets, &[0, 2, 3]);
        assert_eq!((stats.rows, stats.zero_rows), (3, 1));
        assert_eq!((stats.labelled_points, stats.zero_labelled_points), (3, 1));
        assert_eq!((stats.rows_best_disallowed, stats.rows_without_allowed), (2, 1));
        assert_eq!((stats.grasp_points, stats.zero_grasp_points), (2, 1), "background point 3 is not counted");
        assert_eq!(stats.paper_classes, vec![2, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
        // Two positive values: ranks 0 and 1 of 2 -> classes 1 and 5.
        assert_eq!(stats.quantile_classes, vec![2, 1, 0, 0, 0, 1, 0, 0, 0, 0]);
        assert_eq!(stats.paper_object_classes, vec![1, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
        assert_eq!(stats.quantile_object_classes, vec![1, 1, 0, 0, 0, 1, 0, 0, 0, 0]);
        assert!(stats.to_string().contains("1 of 3 rows (33.3 %)"), "{stats}");
    }
}
