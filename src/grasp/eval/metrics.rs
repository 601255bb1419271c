//! graspnetAPI's metrics: Precision@k per friction level (true positives among the first k
//! grasps, divided by k even when fewer grasps remain), AP per level = mean over k, AP = mean
//! over levels; and their averages over views, scenes and splits (as `eval_seen` & co. take
//! `np.mean` over all scenes' tables).

use serde::{Deserialize, Serialize};

/// `table[k - 1][f]`: among the first `min(k, n)` of `scores` (friction scores in
/// confidence order, -1 for failures), the fraction of `k` with `0 < score <= levels[f]`.
pub fn precision_table(scores: &[f64], levels: &[f64], top_k: usize) -> Vec<Vec<f64>> {
    (1..=top_k)
        .map(|k| {
            let first = &scores[..k.min(scores.len())];
            levels.iter().map(|&f| first.iter().filter(|&&s| s > 0.0 && s <= f).count() as f64 / k as f64).collect()
        })
        .collect()
}

/// AP figures of one precision table (fractions, not percent).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ApSummary {
    /// The friction levels evaluated, ascending.
    pub levels: Vec<f64>,
    /// AP at each friction level: the mean of its column.
    pub ap_per_level: Vec<f64>,
    /// Mean over levels.
    pub ap: f64,
    /// AP at mu = 0.8 and 0.4 (the paper's AP_0.8, AP_0.4), when those levels are evaluated.
    pub ap_08: Option<f64>,
    /// AP at mu = 0.4, when that level is evaluated.
    pub ap_04: Option<f64>,
}

impl ApSummary {
    /// AP figures of a precision table: row k - 1 is Precision@k, one column per friction level in `levels`.
    pub fn from_table(table: &[Vec<f64>], levels: &[f64]) -> Self {
        let rows = table.len().max(1) as f64;
        let ap_per_level: Vec<f64> =
            (0..levels.len()).map(|f| table.iter().map(|row| row[f]).sum::<f64>() / rows).collect();
        let ap = ap_per_level.iter().sum::<f64>() / ap_per_level.len().max(1) as f64;
        let at = |mu: f64| levels.iter().position(|&l| (l - mu).abs() < 1e-9).map(|f| ap_per_level[f]);
        Self { levels: levels.to_vec(), ap, ap_08: at(0.8), ap_04: at(0.4), ap_per_level }
    }
}

/// A running sum of precision tables (one per evaluated view) for their mean.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TableSum {
    sum: Vec<Vec<f64>>,
    /// Tables added so far.
    pub count: usize,
}

impl TableSum {
    /// Adds one table; every table must have the first one's shape.
    pub fn add(&mut self, table: &[Vec<f64>]) {
        if self.count == 0 {
            self.sum = table.to_vec();
        } else {
            for (row, add) in self.sum.iter_mut().zip(table) {
                for (v, a) in row.iter_mut().zip(add) {
                    *v += a;
                }
            }
        }
        self.count += 1;
    }

    /// The mean table; `None` before any was added.
    pub fn mean(&self) -> Option<Vec<Vec<f64>>> {
        (self.count > 0)
            .then(|| self.sum.iter().map(|row| row.iter().map(|v| v / self.count as f64).collect()).collect())
    }

    /// AP figures of the mean table, `None` before any was added.
    pub fn summary(&self, levels: &[f64]) -> Option<ApSummary> {
        self.mean().map(|t| ApSummary::from_table(&t, levels))
    }
}

/// One row of the Table I style report: a split, how many scenes and views it averages, and
/// the AP figures (`None` for a split with no scenes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitRow {
    /// The split: `seen`, `similar`, `novel` or `mixed`.
    pub split: String,
    /// Scenes the row averages.
    pub scenes: usize,
    /// Views (captures) the row averages.
    pub views: usize,
    /// AP figures of the mean precision table; `None` when the split has no scenes.
    pub summary: Option<ApSummary>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precision_divides_by_k_past_the_last_grasp() {
        // Confidence order: a success at 0.2, a failure, a success needing 0.6.
        let table = precision_table(&[0.2, -1.0, 0.6], &[0.2, 0.6], 4);
        assert_eq!(table, vec![vec![1.0, 1.0], vec![0.5, 0.5], vec![1.0 / 3.0, 2.0 / 3.0], vec![0.25, 0.5]]);
        let s = ApSummary::from_table(&table, &[0.2, 0.6]);
        let ap02 = (1.0 + 0.5 + 1.0 / 3.0 + 0.25) / 4.0;
        assert!((s.ap_per_level[0] - ap02).abs() < 1e-12);
        assert_eq!(s.ap_08, None);
        let mut sum = TableSum::default();
        sum.add(&table);
        sum.add(&precision_table(&[], &[0.2, 0.6], 4));
        assert!((sum.summary(&[0.2, 0.6]).unwrap().ap - s.ap / 2.0).abs() < 1e-12, "an empty view counts as 0");
    }
}
