//! Degree-of-value classes recomputed at training time from the per-point value a sample
//! stores (`training.value_classes_from`), so that no dataset has to be generated again.
//!
//! The paper's classes (`Paper`, the dataset's) split each scene's value range evenly between
//! its smallest and largest value. Background points and object points without a
//! collision-free candidate have value 0 and a few points near the maximum stretch the range,
//! so nearly every point lands in class 0 (docs/granet.md, 'Learning signal').
//! `ObjectQuantiles` keeps class 0 for those (background, value 0) and splits the object
//! points of positive value into classes 1..M-1 at the scene's quantiles of their values, so
//! each of those classes holds about the same number of points; the order of the values, which
//! is what the grasp point selection ranks by, is kept.

use serde::{Deserialize, Serialize};

use super::GranetError;

/// Where the DoV class of each point comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ValueClassesFrom {
    /// As stored in the sample: the paper's per-scene even bins.
    #[default]
    Paper,
    /// Class 0 for background and value 0, quantiles of the positive values above it.
    ObjectQuantiles,
}

/// Per point its quantile class (see the module doc) among `classes` classes: class 0 unless
/// the point is on an object with a positive value, else `1 + floor((classes - 1) r / n)` where
/// `n` is the number of such points and `r` how many of them have a smaller value (equal values
/// share a class).
pub fn object_quantile_classes(value: &[f32], objectness: &[bool], classes: usize) -> Result<Vec<u8>, GranetError> {
    if !(2..=256).contains(&classes) {
        return Err(GranetError::Invalid {
            what: "value classes",
            reason: format!("{classes} classes; quantile classes need 2..=256"),
        });
    }
    if value.len() != objectness.len() {
        return Err(GranetError::Shape { what: "values", rows: objectness.len(), width: 1, got: value.len() });
    }
    let graded = |i: usize| objectness[i] && value[i] > 0.0;
    let mut positive: Vec<f32> = (0..value.len()).filter(|&i| graded(i)).map(|i| value[i]).collect();
    positive.sort_by(f32::total_cmp);
    let n = positive.len();
    Ok((0..value.len())
        .map(|i| {
            if !graded(i) {
                return 0;
            }
            let below = positive.partition_point(|&p| p < value[i]);
            (1 + (classes - 1) * below / n) as u8
        })
        .collect())
}

/// How many points fall in each of `classes` classes (labels beyond them are not counted).
pub fn class_histogram(dov: &[u8], classes: usize) -> Vec<usize> {
    let mut h = vec![0; classes];
    for &c in dov {
        if let Some(slot) = h.get_mut(c as usize) {
            *slot += 1;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile_classes_are_balanced_above_class_zero() {
        // 900 object points of distinct positive values in a shuffled order, 100 of value 0
        // and 500 background points.
        let mut value: Vec<f32> = (0..900).map(|i| ((i * 7919) % 900 + 1) as f32 * 1e-5).collect();
        value.extend([0.0; 100]);
        value.extend([0.0; 500]);
        let objectness: Vec<bool> = (0..1500).map(|i| i < 1000).collect();
        let classes = object_quantile_classes(&value, &objectness, 10).unwrap();
        let h = class_histogram(&classes, 10);
        assert_eq!(h[0], 600, "background and value 0");
        assert!(h[1..].iter().all(|&c| c == 100), "{h:?}");
        // The order of the values is kept.
        for i in 0..900 {
            for j in 0..900 {
                if value[i] < value[j] {
                    assert!(classes[i] <= classes[j]);
                }
            }
        }
    }

    #[test]
    fn equal_values_share_a_class_and_background_stays_zero() {
        let value = [0.3, 0.3, 0.3, 0.1, 0.2, 0.9];
        let objectness = [true, true, true, true, true, false];
        let classes = object_quantile_classes(&value, &objectness, 4).unwrap();
        // Positive object values 0.1 0.2 0.3 0.3 0.3: ranks 0, 1, 2 of 5 -> 1 + 3r/5.
        assert_eq!(classes, vec![2, 2, 2, 1, 1, 0]);
        assert!(object_quantile_classes(&value, &objectness, 300).is_err());
        assert!(object_quantile_classes(&value[..2], &objectness, 4).is_err());
        // A scene without a positive value is all class 0.
        assert_eq!(object_quantile_classes(&[0.0; 3], &[true; 3], 10).unwrap(), vec![0; 3]);
    }
}
