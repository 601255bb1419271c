//! `PointCloud`: points in metres with optional normals and per-point object labels.

use nalgebra::{Point3, Vector3};

/// Label of a point that lies on no object (table, bin, anything else).
pub const BACKGROUND: u32 = 0;

/// A point cloud. Labels are `BACKGROUND` or the scene's object instance index + 1.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions in metres, in the frame the producer names (scanner or base frame).
    pub points: Vec<Point3<f32>>,
    /// Unit normals, one per point, when they were estimated or captured.
    pub normals: Option<Vec<Vector3<f32>>>,
    /// Object labels, one per point: [`BACKGROUND`] or the object instance index + 1.
    pub labels: Option<Vec<u32>>,
}

impl PointCloud {
    /// A cloud of bare points: no normals, no labels.
    pub fn from_points(points: Vec<Point3<f32>>) -> Self {
        Self { points, normals: None, labels: None }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Keeps the points for which `keep(index)` is true, with their normals and labels.
    pub fn retain_indices(&mut self, mut keep: impl FnMut(usize) -> bool) {
        let mask: Vec<bool> = (0..self.len()).map(&mut keep).collect();
        retain_by_mask(&mut self.points, &mask);
        if let Some(n) = &mut self.normals {
            retain_by_mask(n, &mask);
        }
        if let Some(l) = &mut self.labels {
            retain_by_mask(l, &mask);
        }
    }

    /// Axis-aligned bounds `(min, max)`, or `None` for an empty cloud.
    pub fn bounds(&self) -> Option<(Point3<f32>, Point3<f32>)> {
        let first = *self.points.first()?;
        Some(self.points.iter().fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p))))
    }

    /// Checks that optional channels have one entry per point.
    pub fn channels_consistent(&self) -> bool {
        self.normals.as_ref().is_none_or(|n| n.len() == self.len())
            && self.labels.as_ref().is_none_or(|l| l.len() == self.len())
    }
}

fn retain_by_mask<T>(values: &mut Vec<T>, mask: &[bool]) {
    let mut i = 0;
    values.retain(|_| {
        i += 1;
        mask[i - 1]
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn retain_keeps_channels_aligned() {
        let mut cloud = PointCloud {
            points: (0..5).map(|i| Point3::new(i as f32, 0.0, 0.0)).collect(),
            normals: Some(vec![Vector3::z(); 5]),
            labels: Some(vec![0, 1, 2, 3, 4]),
        };
        cloud.retain_indices(|i| i % 2 == 0);
        assert_eq!(cloud.labels, Some(vec![0, 2, 4]));
        assert_eq!(cloud.points[2].x, 4.0);
        assert!(cloud.channels_consistent());
    }
}
