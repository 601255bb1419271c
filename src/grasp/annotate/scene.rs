//! Collision labels of a scene: every object's label grid at its pose, with the valid
//! candidates whose evaluation gripper (fingers or bottom, graspnetAPI's masks via
//! [`EvaluationGripper::region`]) holds a point of the scene model marked as colliding.
//!
//! # Speed
//! [`search`](super::search) finds the colliding candidates: the pruned search by default,
//! bit for bit the reference's (`cargo bench --bench annotate` times both on one pile).
//!
//! # Width
//! The label width is the distance between the point contacts; the fingers are plates, so
//! at that opening a plate that is not exactly parallel to the contacted surface cuts into
//! it (a 5 degree tilt over the 3 cm finger is 2.6 mm). graspnet-baseline and GraNet
//! execute and evaluate `1.2 x` the width they predict (clipped to `max_width`), so the
//! labels are collision-tested at that opening, [`SceneLabelOptions::width_factor`] times
//! the label width, and [`SceneLabels::grasp`] gives grasps with it too.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};
use rayon::prelude::*;

use super::AnnotateError;
use super::grid::{ObjectLabels, WIDTH_STEP};
use super::object::GridFrames;
use super::scene_points::ScenePoints;
use super::search::pruned::{self, PrunedSearch};
use super::search::reference::{self, ReferenceSearch};
use super::search::{CollisionSearch, GraspPointJob, Opening, SearchScene};
use crate::config::{BinConfig, EvaluationGripper};
use crate::geometry::TriMesh;
use crate::grasp::Grasp;
use crate::grasp::views::{grasp_angle, grasp_rotation, grasp_views};

/// How a scene is labelled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneLabelOptions {
    /// graspnetAPI's evaluation gripper the candidates are tested with.
    pub gripper: EvaluationGripper,
    /// Spacing of the scene model's points, metres. Finer than the 0.01 m finger so a finger
    /// inside a surface always holds a point.
    pub model_spacing: f64,
    /// The opening the gripper is tested (and grasps are given) at, as a multiple of the label
    /// width (clipped to the grid's `max_width`, never below the label width).
    pub width_factor: f64,
    /// An annotated grasp point is visible when a cloud point of its object lies this close.
    pub visible_radius: f64,
    /// Seed of the scene model's surface samples.
    pub seed: u64,
}

impl SceneLabelOptions {
    /// Options with `gripper` and the defaults: 5 mm model spacing, width factor 1.2, 5 mm visibility radius, seed 0.
    pub fn new(gripper: EvaluationGripper) -> Self {
        Self { gripper, model_spacing: 0.005, width_factor: 1.2, visible_radius: 0.005, seed: 0 }
    }
}

/// One object of a scene as the labeller needs it.
#[derive(Debug, Clone)]
pub struct SceneObject<'a> {
    /// Scene label (as in the cloud's labels).
    pub label: u32,
    /// Library id of the object.
    pub id: String,
    /// Surface mesh in the object frame (for the scene model).
    pub mesh: &'a TriMesh,
    /// Object frame in the scene frame.
    pub pose: Isometry3<f64>,
    /// The object's labels in its own frame.
    pub labels: Arc<ObjectLabels>,
}

/// One object's labels in a scene.
#[derive(Debug, Clone)]
pub struct SceneObjectLabels {
    /// Scene label of the object (as in the cloud's labels).
    pub label: u32,
    /// Library id of the object.
    pub id: String,
    /// Object frame in the scene frame.
    pub pose: Isometry3<f64>,
    /// The object's labels in its own frame.
    pub labels: Arc<ObjectLabels>,
    /// Grasp points in the scene frame.
    pub points: Vec<Point3<f64>>,
    /// One bit per candidate (per point `words` u64s): the gripper collides.
    collision: Vec<u64>,
    words: usize,
}

impl SceneObjectLabels {
    fn bit(&self, point: usize, cell: usize) -> bool {
        self.collision[point * self.words + cell / 64] >> (cell % 64) & 1 == 1
    }

    /// Whether candidate `cell` of grasp point `point` collides with the scene.
    pub fn collides(&self, point: usize, cell: usize) -> bool {
        self.bit(point, cell)
    }

    /// The candidate's friction level after collision: 0 when invalid or colliding.
    pub fn processed_level(&self, point: usize, cell: usize) -> u8 {
        let level = self.labels.levels[point * self.labels.params.per_point() + cell];
        if level > 0 && !self.bit(point, cell) { level } else { 0 }
    }

    /// Valid candidates that collide, and valid ones in all.
    pub fn collision_counts(&self) -> (usize, usize) {
        let n = self.labels.params.per_point();
        let mut counts = (0, 0);
        for p in 0..self.points.len() {
            for c in 0..n {
                if self.labels.levels[p * n + c] > 0 {
                    counts.1 += 1;
                    counts.0 += usize::from(self.bit(p, c));
                }
            }
        }
        counts
    }
}

/// A scene's labels after collision.
pub struct SceneLabels {
    /// Every object's labels, in the order given.
    pub objects: Vec<SceneObjectLabels>,
    /// The scene model the collisions were tested against.
    pub model: ScenePoints,
    /// The options the scene was labelled with.
    pub options: SceneLabelOptions,
    /// The largest friction coefficient among the scene's valid, collision-free candidates.
    pub mu_max: Option<f64>,
    /// The views of the grid (unit, pointing from the grasp point to the gripper).
    pub views: Vec<Vector3<f64>>,
}

impl SceneLabels {
    /// Labels `objects` (each with its grid, all grids alike) in a scene that also holds
    /// `bin` (when given): builds the scene model and the collision bits.
    pub fn new(
        objects: Vec<SceneObject>,
        bin: Option<&BinConfig>,
        options: SceneLabelOptions,
    ) -> Result<Self, AnnotateError> {
        Self::with_search(objects, bin, options, CollisionSearch::default())
    }

    /// [`SceneLabels::new`] with the collision bits found by `search` (the same bits either way).
    pub fn with_search(
        objects: Vec<SceneObject>,
        bin: Option<&BinConfig>,
        options: SceneLabelOptions,
        search: CollisionSearch,
    ) -> Result<Self, AnnotateError> {
        let Some(first) = objects.first() else {
            return Err(AnnotateError::SceneInput("no objects to label".into()));
        };
        let params = first.labels.params.clone();
        params.check()?;
        for o in &objects {
            let (p, n) = (&o.labels.params, o.labels.points.len() * params.per_point());
            if o.labels.levels.len() != n || o.labels.widths.len() != n {
                return Err(AnnotateError::SceneInput(format!(
                    "object `{}`: label arrays do not match its grid",
                    o.id
                )));
            }
            if (p.views, p.angles, &p.depths, &p.friction)
                != (params.views, params.angles, &params.depths, &params.friction)
            {
                return Err(AnnotateError::SceneInput(format!(
                    "object `{}` has another label grid than `{}`",
                    o.id, first.id
                )));
            }
        }
        if !(options.model_spacing > 0.0 && options.width_factor >= 1.0) {
            return Err(AnnotateError::SceneInput(format!("bad options {options:?}")));
        }
        let mut model = ScenePoints::default();
        for (i, o) in objects.iter().enumerate() {
            model.add_mesh(o.mesh, &o.pose, o.label, options.model_spacing, options.seed.wrapping_add(i as u64 + 1));
        }
        if let Some(bin) = bin {
            model.add_bin(bin, options.model_spacing, options.seed);
        }
        let frames = GridFrames::new(&params);
        let opening = Opening { factor: options.width_factor, max: params.max_width };
        let scene = SearchScene::new(&model, &frames, options.gripper, &params.depths, opening);
        let searcher = match search {
            CollisionSearch::Reference => Searcher::Reference(ReferenceSearch::new(&scene)),
            CollisionSearch::Pruned => Searcher::Pruned(PrunedSearch::new(&scene)),
        };
        let per_point = params.per_point();
        let words = per_point.div_ceil(64);
        let mut labelled = Vec::with_capacity(objects.len());
        for o in objects {
            let points: Vec<Point3<f64>> = o.labels.points.iter().map(|p| o.pose * p.cast::<f64>()).collect();
            let mut collision = vec![0u64; points.len() * words];
            let job = |p: usize, bits| {
                let (levels, widths) = o.labels.point(p);
                GraspPointJob { pose: &o.pose, centre: points[p], levels, widths, bits }
            };
            let chunks = collision.par_chunks_mut(words).enumerate();
            match &searcher {
                Searcher::Reference(search) => chunks
                    .for_each_init(reference::Scratch::default, |scratch, (p, bits)| {
                        search.point(job(p, bits), scratch)
                    }),
                Searcher::Pruned(search) => chunks
                    .for_each_init(pruned::Scratch::default, |scratch, (p, bits)| search.point(job(p, bits), scratch)),
            }
            labelled.push(SceneObjectLabels {
                label: o.label,
                id: o.id,
                pose: o.pose,
                labels: o.labels,
                points,
                collision,
                words,
            });
        }
        let mu_max = labelled
            .iter()
            .flat_map(|o| {
                (0..o.points.len())
                    .flat_map(move |p| (0..per_point).map(move |c| o.processed_level(p, c)))
                    .max()
                    .filter(|&l| l > 0)
            })
            .max()
            .and_then(|l| params.mu(l));
        Ok(Self { objects: labelled, model, options, mu_max, views: grasp_views(params.views) })
    }

    /// The label grid's parameters (alike for every object).
    pub fn params(&self) -> &super::LabelParams {
        &self.objects[0].labels.params
    }

    /// The processed score of each friction level (index 0, invalid, scores 0).
    pub fn score_table(&self) -> Vec<f32> {
        let params = self.params();
        let mut table = vec![0.0f32; params.friction.len() + 1];
        if let Some(max) = self.mu_max {
            for (k, mu) in params.friction.iter().enumerate() {
                table[k + 1] = (max / mu).ln().max(0.0) as f32;
            }
        }
        table
    }

    /// The processed score of a candidate: `ln(mu_max / mu)` when valid and collision-free, else 0.
    pub fn score(&self, object: usize, point: usize, cell: usize) -> f32 {
        let o = &self.objects[object];
        match (o.labels.params.mu(o.processed_level(point, cell)), self.mu_max) {
            (Some(mu), Some(max)) => (max / mu).ln() as f32,
            _ => 0.0,
        }
    }

    /// The width label of a candidate, metres (0 when invalid).
    pub fn width(&self, object: usize, point: usize, cell: usize) -> f64 {
        let o = &self.objects[object];
        f64::from(o.labels.widths[point * o.labels.params.per_point() + cell]) * WIDTH_STEP
    }

    /// Candidate `cell` of grasp point `point` of `object` as a grasp in the scene frame,
    /// scored `1.1 - mu` (graspnetAPI's convention); `None` unless valid and collision-free.
    pub fn grasp(&self, object: usize, point: usize, cell: usize) -> Option<Grasp> {
        let o = &self.objects[object];
        let params = &o.labels.params;
        let mu = params.mu(o.processed_level(point, cell))?;
        let (view, angle, depth) = params.uncell(cell);
        let rotation = grasp_rotation(&self.views[view], grasp_angle(angle, params.angles));
        let local = Isometry3::from_parts(o.labels.points[point].cast::<f64>().coords.into(), rotation.into());
        Some(Grasp {
            pose: o.pose * local,
            width: Opening { factor: self.options.width_factor, max: params.max_width }
                .of(self.width(object, point, cell)),
            height: self.options.gripper.height,
            depth: params.depths[depth],
            score: 1.1 - mu,
            object: Some(o.label),
        })
    }
}

/// The search [`SceneLabels::with_search`] runs, with its per-scene structures.
enum Searcher<'a> {
    Reference(ReferenceSearch<'a>),
    Pruned(PrunedSearch<'a>),
}
