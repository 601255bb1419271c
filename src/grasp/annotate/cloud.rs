//! Labels per point of a captured cloud, the targets GraNet trains on (docs/grasps.md, "What the labels mean"):
//! objectness, the nearest visible annotated grasp point of the same object, GraNet's value
//! and its degree-of-value class, and per-view scores.
//!
//! - Value: the mean over the point's whole views x angles x depths grid of `ln(mu_max / mu)`
//!   for valid collision-free candidates and 0 for the rest; background points get 0.
//! - DoV: the value quantised per scene into [`DOV_CLASSES`] equal bins between the
//!   scene's smallest and largest value (class `floor(M (v - min) / (max - min))`, the
//!   largest value in the top class; all 0 when every value is the same).
//! - View scores: per view of the scene frame (the grasp views of `grasp::views` as seen in
//!   the cloud's frame), the best processed score over its angles x depths. The label grids
//!   are in object frames, so each object's views are carried into the scene by its pose
//!   (`views::view_sources`), as graspnet-baseline turns its view labels by the object pose.

use nalgebra::Point3;
use rayon::prelude::*;

use super::AnnotateError;
use super::scene::SceneLabels;
use super::scene_points::PointGrid;
use crate::geometry::{BACKGROUND, PointCloud};
use crate::grasp::views::view_sources;

/// GraNet's number of value classes (M).
pub const DOV_CLASSES: usize = 10;

/// A grasp point of a [`SceneLabels`]: object index and point index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GraspPointRef {
    /// Index of the object in the scene's labels.
    pub object: usize,
    /// Index of the grasp point in that object's labels.
    pub point: usize,
}

/// Per cloud point labels.
#[derive(Debug, Clone)]
pub struct CloudLabels {
    /// Whether the point lies on an object (not the background).
    pub objectness: Vec<bool>,
    /// The nearest visible annotated grasp point of the point's object (`None` for background
    /// and for objects none of whose grasp points is visible).
    pub grasp_point: Vec<Option<GraspPointRef>>,
    /// GraNet's value: the mean of `ln(mu_max / mu)` over the point's candidate grid, 0 for background.
    pub value: Vec<f32>,
    /// Degree of value, 0..DOV_CLASSES.
    pub dov: Vec<u8>,
    /// Views per row of `view_scores`.
    pub views: usize,
    /// Per cloud point its row of `view_scores` (`None`: all views score 0).
    pub view_row: Vec<Option<u32>>,
    /// One row of view scores per visible grasp point, row-major rows x views (per grasp
    /// point rather than per cloud point: a full scan has hundreds of thousands of points).
    pub view_scores: Vec<f32>,
    zeros: Vec<f32>,
    /// The scene's smallest and largest value (the DoV bins span them).
    pub value_range: (f32, f32),
}

impl CloudLabels {
    /// Labels `cloud` (scene frame, with object labels as in `scene`) from `scene`.
    pub fn new(scene: &SceneLabels, cloud: &PointCloud) -> Result<Self, AnnotateError> {
        let labels = cloud.labels.as_deref().ok_or_else(|| AnnotateError::Cloud("the cloud has no labels".into()))?;
        if labels.len() != cloud.points.len() {
            return Err(AnnotateError::Cloud(format!("{} labels for {} points", labels.len(), cloud.points.len())));
        }
        let params = scene.params();
        let (views, per_view) = (params.views, params.angles * params.depths.len());
        let cloud_points: Vec<Point3<f64>> = cloud.points.iter().map(|p| p.cast()).collect();
        let cloud_grid = PointGrid::new(&cloud_points, scene.options.visible_radius.max(1e-4));
        let table = scene.score_table();
        // Per object its visible grasp points, with their value and view scores.
        let per_object: Vec<Vec<(usize, f32, Vec<f32>)>> = scene
            .objects
            .iter()
            .map(|o| {
                // The grid's views are the object's; the rows hold the scene's.
                let sources = view_sources(views, &o.pose.rotation.to_rotation_matrix());
                (0..o.points.len())
                    .into_par_iter()
                    .filter(|&p| {
                        let mut near = Vec::new();
                        cloud_grid.within(&cloud_points, &o.points[p], scene.options.visible_radius, &mut near);
                        near.iter().any(|&i| labels[i as usize] == o.label)
                    })
                    .map(|p| {
                        let mut sum = 0.0f64;
                        let scores: Vec<f32> = (0..views)
                            .map(|v| {
                                (0..per_view).fold(0.0f32, |best, c| {
                                    let s = table[o.processed_level(p, v * per_view + c) as usize];
                                    sum += f64::from(s);
                                    best.max(s)
                                })
                            })
                            .collect();
                        let scene_scores =
                            sources.iter().map(|from| from.iter().map(|&v| scores[v]).fold(0.0, f32::max)).collect();
                        (p, (sum / (views * per_view) as f64) as f32, scene_scores)
                    })
                    .collect()
            })
            .collect();
        let object_of = |label: u32| scene.objects.iter().position(|o| o.label == label);
        let nearest: Vec<Option<(usize, usize)>> = cloud_points
            .par_iter()
            .zip(labels)
            .map(|(q, &label)| {
                let oi = (label != BACKGROUND).then(|| object_of(label)).flatten()?;
                let o = &scene.objects[oi];
                let best = per_object[oi].iter().enumerate().min_by(|(_, a), (_, b)| {
                    (o.points[a.0] - q).norm_squared().total_cmp(&(o.points[b.0] - q).norm_squared())
                })?;
                Some((oi, best.0))
            })
            .collect();
        // Rows in object order, then visible point order.
        let first_row: Vec<usize> = per_object
            .iter()
            .scan(0, |next, o| {
                let first = *next;
                *next += o.len();
                Some(first)
            })
            .collect();
        let view_scores: Vec<f32> =
            per_object.iter().flatten().flat_map(|(_, _, scores)| scores.iter().copied()).collect();
        let mut value = vec![0.0f32; cloud.len()];
        let mut grasp_point = vec![None; cloud.len()];
        let mut view_row = vec![None; cloud.len()];
        for (i, n) in nearest.iter().enumerate() {
            if let Some((oi, k)) = *n {
                let (p, v, _) = &per_object[oi][k];
                value[i] = *v;
                view_row[i] = Some((first_row[oi] + k) as u32);
                grasp_point[i] = Some(GraspPointRef { object: oi, point: *p });
            }
        }
        let (lo, hi) = value.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let dov = value.iter().map(|&v| dov_class(v, lo, hi)).collect();
        Ok(Self {
            objectness: labels.iter().map(|&l| l != BACKGROUND).collect(),
            grasp_point,
            value,
            dov,
            views,
            view_row,
            view_scores,
            zeros: vec![0.0; views],
            value_range: if lo <= hi { (lo, hi) } else { (0.0, 0.0) },
        })
    }

    /// Number of cloud points labelled.
    pub fn len(&self) -> usize {
        self.objectness.len()
    }

    /// True when no point is labelled.
    pub fn is_empty(&self) -> bool {
        self.objectness.is_empty()
    }

    /// The view scores of cloud point `i`.
    pub fn point_view_scores(&self, i: usize) -> &[f32] {
        match self.view_row[i] {
            Some(r) => &self.view_scores[r as usize * self.views..(r as usize + 1) * self.views],
            None => &self.zeros,
        }
    }

    /// How many points fall in each DoV class.
    pub fn dov_histogram(&self) -> [usize; DOV_CLASSES] {
        let mut h = [0; DOV_CLASSES];
        for &c in &self.dov {
            h[c as usize] += 1;
        }
        h
    }
}

/// The DoV class of value `v` in a scene whose values span `lo..=hi`.
pub fn dov_class(v: f32, lo: f32, hi: f32) -> u8 {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        return 0;
    }
    let class = ((v - lo) / (hi - lo) * DOV_CLASSES as f32).floor();
    class.clamp(0.0, (DOV_CLASSES - 1) as f32) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dov_classes_split_the_scene_range_evenly() {
        assert_eq!(dov_class(0.0, 0.0, 1.0), 0);
        assert_eq!(dov_class(0.099, 0.0, 1.0), 0);
        assert_eq!(dov_class(0.1, 0.0, 1.0), 1);
        assert_eq!(dov_class(0.95, 0.0, 1.0), 9);
        assert_eq!(dov_class(1.0, 0.0, 1.0), 9, "the maximum is in the top class");
        assert_eq!(dov_class(0.5, 0.5, 0.5), 0, "a flat scene is all class 0");
        assert_eq!(dov_class(1.5, 1.0, 2.0), 5);
    }
}
