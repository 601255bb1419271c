//! `SceneTargets`: what the loss compares GraNet's outputs with, per input point — the
//! annotation's objectness, value and DoV class, and per labelled grasp point its 300 view
//! scores and, at its best view, the angles x depths grid of processed scores and widths.
//!
//! Views and angles are the scene frame's (the cloud's): the annotation's grids are per
//! object frame, so the grid of a row is read at the object view carried onto the scene's
//! best view and, per scene angle, at the nearest object angle.
//!
//! Only the best view's grid is kept because training feeds the crop the labelled best view
//! (docs/granet.md, "Training": teacher forcing): the operation head is never asked about another view
//! during training, so its targets are `depths x angles` per grasp point, not the whole
//! `views x angles x depths` grid.

use crate::grasp::annotate::{CloudLabels, SceneLabels};
use crate::grasp::views::{angle_index_in_view, grasp_angle, grasp_rotation, view_sources};

use super::GranetError;

/// Targets of one scene, indexed by input point (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneTargets {
    /// Whether the point lies on an object (not the bin or the table).
    pub objectness: Vec<bool>,
    /// GraNet's value (teacher-forced grasp points are the top nodes by it).
    pub value: Vec<f32>,
    /// Degree-of-value class, `0..value_classes`.
    pub dov: Vec<u8>,
    /// Per point its row of the tables below (`None`: no labelled grasp point).
    pub row: Vec<Option<u32>>,
    /// Approach views per row of `view_scores`.
    pub views: usize,
    /// In-plane angles per depth of `scores` and `widths`.
    pub angles: usize,
    /// Gripper depths per row of `scores` and `widths`.
    pub depths: usize,
    /// rows x views.
    pub view_scores: Vec<f32>,
    /// rows x depths x angles, processed scores `ln(mu_max / mu)` at the row's best view.
    pub scores: Vec<f32>,
    /// rows x depths x angles, metres.
    pub widths: Vec<f32>,
}

impl SceneTargets {
    /// From the annotation of a cloud (`CloudLabels`) and its scene's label grids.
    pub fn from_labels(cloud: &CloudLabels, scene: &SceneLabels) -> Result<Self, GranetError> {
        let params = scene.params();
        let (views, angles, depths) = (params.views, params.angles, params.depths.len());
        let rows = cloud.view_scores.len() / views.max(1);
        let mut scores = vec![0.0; rows * depths * angles];
        let mut widths = vec![0.0; rows * depths * angles];
        let mut filled = vec![false; rows];
        let sources_of: Vec<Vec<Vec<usize>>> =
            scene.objects.iter().map(|o| view_sources(views, &o.pose.rotation.to_rotation_matrix())).collect();
        for (row, point) in cloud.view_row.iter().zip(&cloud.grasp_point) {
            let (Some(row), Some(point)) = (row, point) else { continue };
            let row = *row as usize;
            if std::mem::replace(&mut filled[row], true) {
                continue;
            }
            // The best view is the scene's; the grid is in the object's frame: its view is the
            // best of the object views carried onto it, and each scene angle is looked up at
            // the object angle nearest to it.
            let view = argmax(&cloud.view_scores[row * views..(row + 1) * views]);
            let rotation = scene.objects[point.object].pose.rotation.to_rotation_matrix();
            let best_cell = |v: usize| {
                (0..angles * depths)
                    .map(|c| scene.score(point.object, point.point, v * angles * depths + c))
                    .fold(0.0, f32::max)
            };
            let sources = &sources_of[point.object][view];
            let source = sources.iter().copied().max_by(|&a, &b| best_cell(a).total_cmp(&best_cell(b))).unwrap_or(view);
            for a in 0..angles {
                let in_object = rotation.inverse() * grasp_rotation(&scene.views[view], grasp_angle(a, angles));
                let object_angle = angle_index_in_view(&in_object, &scene.views[source], angles);
                for d in 0..depths {
                    let cell = params.cell(source, object_angle, d);
                    let slot = (row * depths + d) * angles + a;
                    scores[slot] = scene.score(point.object, point.point, cell);
                    widths[slot] = scene.width(point.object, point.point, cell) as f32;
                }
            }
        }
        let targets = Self {
            objectness: cloud.objectness.clone(),
            value: cloud.value.clone(),
            dov: cloud.dov.clone(),
            row: cloud.view_row.clone(),
            views,
            angles,
            depths,
            view_scores: cloud.view_scores.clone(),
            scores,
            widths,
        };
        targets.check(cloud.len())?;
        Ok(targets)
    }

    /// Number of input points.
    pub fn len(&self) -> usize {
        self.objectness.len()
    }

    /// Whether there are no input points.
    pub fn is_empty(&self) -> bool {
        self.objectness.is_empty()
    }

    /// Rows of the tables: labelled grasp points.
    pub fn rows(&self) -> usize {
        self.view_scores.len() / self.views.max(1)
    }

    /// An error unless every table has the sizes its counts say, for `points` points.
    pub fn check(&self, points: usize) -> Result<(), GranetError> {
        let shape = |what, rows, width, got| Err(GranetError::Shape { what, rows, width, got });
        for (what, len) in
            [("objectness", self.objectness.len()), ("values", self.value.len()), ("dov", self.dov.len())]
        {
            if len != points {
                return shape(what, points, 1, len);
            }
        }
        if self.row.len() != points {
            return shape("target rows", points, 1, self.row.len());
        }
        if self.views == 0 || !self.view_scores.len().is_multiple_of(self.views) {
            return shape("view scores", self.rows(), self.views, self.view_scores.len());
        }
        let grid = self.rows() * self.depths * self.angles;
        if self.scores.len() != grid || self.widths.len() != grid {
            return shape(
                "grid targets",
                self.rows(),
                self.depths * self.angles,
                self.scores.len().min(self.widths.len()),
            );
        }
        if let Some(&r) = self.row.iter().flatten().find(|&&r| r as usize >= self.rows()) {
            return Err(GranetError::IndexOutOfRange { what: "target rows", index: r as usize, len: self.rows() });
        }
        let finite = |v: &[f32]| v.iter().position(|x| !x.is_finite());
        for (what, values) in [
            ("values", &self.value),
            ("view scores", &self.view_scores),
            ("scores", &self.scores),
            ("widths", &self.widths),
        ] {
            if let Some(index) = finite(values) {
                return Err(GranetError::NonFinite { what, index });
            }
        }
        Ok(())
    }

    /// The targets of points `indices` (in that order; the row tables are shared as they are).
    pub fn select(&self, indices: &[usize]) -> Result<Self, GranetError> {
        if let Some(&i) = indices.iter().find(|&&i| i >= self.len()) {
            return Err(GranetError::IndexOutOfRange { what: "target points", index: i, len: self.len() });
        }
        Ok(Self {
            objectness: indices.iter().map(|&i| self.objectness[i]).collect(),
            value: indices.iter().map(|&i| self.value[i]).collect(),
            dov: indices.iter().map(|&i| self.dov[i]).collect(),
            row: indices.iter().map(|&i| self.row[i]).collect(),
            ..self.clone()
        })
    }

    /// Point `i`'s view scores (`None` without a labelled grasp point).
    pub fn view_scores_of(&self, i: usize) -> Option<&[f32]> {
        let r = self.row[i]? as usize;
        Some(&self.view_scores[r * self.views..(r + 1) * self.views])
    }

    /// Point `i`'s best view by its labels (ties to the smaller view).
    pub fn best_view(&self, i: usize) -> Option<usize> {
        self.view_scores_of(i).map(argmax)
    }

    /// Point `i`'s `depths x angles` scores and widths at its best view.
    pub fn grid(&self, i: usize) -> Option<(&[f32], &[f32])> {
        let r = self.row[i]? as usize;
        let n = self.depths * self.angles;
        Some((&self.scores[r * n..(r + 1) * n], &self.widths[r * n..(r + 1) * n]))
    }
}

/// Index of the largest value, ties to the smaller index (0 for an empty slice).
pub fn argmax(values: &[f32]) -> usize {
    values.iter().enumerate().fold(0, |best, (i, &v)| if v > values[best] { i } else { best })
}
