//! A Rerun recording (`.rrd`) of the pick loop: the [`CellObserver`] behind `binpick trials
//! --rerun` and `binpick plan --rerun`. What is logged where (docs/rerun.md):
//!
//! | entity path | what | when |
//! |---|---|---|
//! | `world` | the base frame, z up | static |
//! | `world/cell/<part>` | table, bin floor and walls, scanner housing (boxes) | static |
//! | `world/ur5/<link>` | each UR5 link's collision hulls (mesh), and its pose | mesh static, pose per step |
//! | `world/gripper` | the 2F-85's palm and fingers (boxes) at the step's TCP and opening | per step |
//! | `world/objects/<label>-<id>` | each object's surface mesh, and its pose as the simulation moves it | mesh at 0, pose per step |
//! | `world/capture` | the capture around the bin, coloured by object | at 0 |
//! | `world/grasps/candidates` | the predictor's grasps as approach arrows, coloured by score (red low, green high) | at 0 |
//! | `world/grasps/chosen` | the gripper's boxes at the chosen grasp; its approach in `.../approach` | at 0 |
//! | `world/plan/tcp` | the planned motion's TCP path | at 0 |
//! | `plan/joints/<joint>` | the planned joint angles (deg) at the trajectory's times | planned |
//! | `arm/joints/<joint>` | the simulated arm's joint angles (deg) | per step |
//! | `gripper/opening_mm` | the pads' inner distance | per step |
//! | `attempt/summary` | what the attempt achieved and how it ended | at 0 |
//!
//! Each attempt has its own timeline, `<scene>-r<round>-a<attempt>` (`plan` for `binpick
//! plan`): simulated seconds since the attempt's capture. Every row also carries the `attempt`
//! sequence (0, 1, ... over the whole run), to step through the attempts.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ::rerun::blueprint::components::PanelState;
use ::rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, TextDocumentView, TimePanel, TimeSeriesView,
    Vertical,
};
use ::rerun::{
    Arrows3D, Boxes3D, LineStrips3D, Mesh3D, Points3D, Quaternion, RecordingStream, RecordingStreamBuilder, Scalars,
    TextDocument, TimelineName, Transform3D, ViewCoordinates,
};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use crate::cell::observer::{CellObserver, CellStep, ObservedAttempt, ObservedObject};
use crate::cell::pictures::{PictureSetup, PlacedBox};
use crate::config::CellConfig;
use crate::geometry::convert::point_to_rapier;
use crate::geometry::{BACKGROUND, PointCloud, TriMesh};
use crate::grasp::Grasp;
use crate::robot::model::RobotModel;

/// Cell steps recorded per simulated second: smooth enough to watch, small enough to keep.
pub const STEP_RATE: f64 = 25.0;
/// Points of a capture recorded at most (every n-th point of the region around the bin).
pub const MAX_CAPTURE_POINTS: usize = 150_000;
/// Length of a grasp's approach arrow (m).
const ARROW: f64 = 0.05;
/// Planned joint angles and the TCP path are sampled at this rate (Hz).
const PLAN_RATE: f64 = 50.0;

/// Why a recording could not be written: the file, and what went wrong.
#[derive(Debug, thiserror::Error)]
#[error("Rerun recording {path}: {message}")]
pub struct RecordingError {
    /// The `.rrd` file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// What the recorder learnt from the cell, for every attempt after.
struct CellParts {
    model: RobotModel,
    setup: PictureSetup,
    joints: Vec<String>,
}

#[derive(Default)]
struct State {
    cell: Option<CellParts>,
    /// The scene run's objects by label: library id and mesh.
    objects: HashMap<u32, (String, TriMesh)>,
    /// Attempts recorded so far.
    attempts: i64,
}

/// Writes the pick loop's observations to a `.rrd` file (see the module's table).
pub struct RerunRecorder {
    rec: RecordingStream,
    path: PathBuf,
    state: RefCell<State>,
    /// The first thing that went wrong; later ones are dropped. Apart from `state`, which is
    /// borrowed while an attempt is logged.
    error: RefCell<Option<String>>,
}

impl RerunRecorder {
    /// A recording into `path` (its folder is made; an existing file is replaced).
    pub fn create(path: &Path, application: &'static str) -> Result<Self, RecordingError> {
        let fail = |message: String| RecordingError { path: path.into(), message };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| fail(format!("creating {}: {e}", dir.display())))?;
        }
        let rec = RecordingStreamBuilder::new(application)
            .with_blueprint(layout())
            .save(path)
            .map_err(|e| fail(e.to_string()))?;
        let recorder = Self { rec, path: path.into(), state: RefCell::default(), error: RefCell::default() };
        recorder.check(recorder.rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP()));
        Ok(recorder)
    }

    /// The file written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes everything logged to the file and closes it; the first error met, if any.
    pub fn finish(self) -> Result<PathBuf, RecordingError> {
        let flushed = self.rec.flush_blocking();
        let error = self.error.borrow_mut().take();
        let fail = |message: String| RecordingError { path: self.path.clone(), message };
        if let Some(message) = error {
            return Err(fail(message));
        }
        flushed.map_err(|e| fail(e.to_string()))?;
        let path = self.path.clone();
        drop(self.rec);
        Ok(path)
    }

    /// Keeps the first error of a log call.
    fn check<E: std::fmt::Display>(&self, result: Result<(), E>) {
        if let Err(e) = result {
            let mut error = self.error.borrow_mut();
            if error.is_none() {
                tracing::warn!(path = %self.path.display(), error = %e, "the Rerun recording failed");
                *error = Some(e.to_string());
            }
        }
    }

    fn log(&self, path: &str, what: &impl ::rerun::AsComponents) {
        self.check(self.rec.log(path, what));
    }

    fn log_cell(&self, cell: &CellConfig, model: &RobotModel) {
        for (obstacle, half, pose) in cell.obstacles(true) {
            // Entity path parts keep to letters, digits, `_` and `-`: `bin wall +x` is `bin_wall_pos_x`.
            let name = obstacle.to_string().replace(' ', "_").replace('+', "pos_").replace('-', "neg_");
            let part = PlacedBox { name: "", pose, half };
            let boxes = boxes(&[part], [150, 150, 150, 255]).with_labels([obstacle.to_string()]);
            self.check(self.rec.log_static(format!("world/cell/{name}"), &boxes));
        }
        for link in model.collisions() {
            let mesh = hulls(&link.pieces);
            let mesh = mesh3d(&mesh).with_albedo_factor([110, 140, 190, 255]);
            self.check(self.rec.log_static(format!("world/ur5/{}", link.link), &mesh));
        }
    }

    fn log_step(&self, parts: &CellParts, step: &CellStep, objects: &HashMap<u32, (String, TriMesh)>) {
        let links = parts.model.link_poses(&step.q);
        for link in parts.model.collisions() {
            if let Some(pose) = links.get(link.index) {
                self.log(&format!("world/ur5/{}", link.link), &transform(pose));
            }
        }
        let gripper = parts.setup.boxes_at(&step.tcp, step.opening);
        self.log("world/gripper", &boxes(&gripper, [60, 60, 60, 255]));
        for (label, pose) in &step.objects {
            if let Some((id, _)) = objects.get(label) {
                self.log(&format!("world/objects/{label}-{id}"), &transform(pose));
            }
        }
        for (name, q) in parts.joints.iter().zip(step.q) {
            self.log(&format!("arm/joints/{name}"), &Scalars::new([q.to_degrees()]));
        }
        self.log("gripper/opening_mm", &Scalars::new([step.opening * 1e3]));
    }

    fn log_plan(&self, parts: &CellParts, attempt: &ObservedAttempt, timeline: TimelineName) {
        let Some(trajectory) = attempt.trajectory else { return };
        let duration = trajectory.duration();
        let samples = (duration * PLAN_RATE).ceil().max(1.0) as usize;
        let mut tcp_path = Vec::with_capacity(samples + 1);
        for k in 0..=samples {
            let t = (k as f64 / PLAN_RATE).min(duration);
            let (q, _, _) = trajectory.state_at(t);
            tcp_path.push(point(&parts.model.tcp(&q).translation.vector.into()));
            self.rec.set_duration_secs(timeline, t);
            for (name, q) in parts.joints.iter().zip(q) {
                self.log(&format!("plan/joints/{name}"), &Scalars::new([q.to_degrees()]));
            }
        }
        self.rec.set_duration_secs(timeline, 0.0);
        self.log("world/plan/tcp", &LineStrips3D::new([tcp_path]).with_colors([[255, 160, 0, 255]]));
    }
}

impl CellObserver for RerunRecorder {
    fn step_rate(&self) -> Option<f64> {
        Some(STEP_RATE)
    }

    fn cell(&self, cell: &CellConfig, model: &RobotModel) {
        // The recorder keeps its own copy of the arm (the model is not `Clone`).
        let copy = RobotModel::load(model.path()).map(|m| m.with_flange_to_tcp(*model.flange_to_tcp()));
        let setup = PictureSetup::from_cell(cell);
        match (copy, setup) {
            (Ok(copy), Ok(setup)) => {
                self.log_cell(cell, model);
                let joints = model.joints().iter().map(|j| j.name.clone()).collect();
                self.state.borrow_mut().cell = Some(CellParts { model: copy, setup, joints });
            }
            (Err(e), _) => self.check(Err(e)),
            (_, Err(e)) => self.check(Err(e)),
        }
    }

    fn scene(&self, objects: &[ObservedObject]) {
        let objects = objects.iter().map(|o| (o.label, (o.id.to_string(), o.mesh.clone()))).collect();
        self.state.borrow_mut().objects = objects;
    }

    fn attempt(&self, attempt: &ObservedAttempt) {
        let state = self.state.borrow();
        let Some(parts) = &state.cell else { return };
        // Timeline names are interned: only a literal converts without a check.
        let timeline = match TimelineName::try_new(attempt.timeline) {
            Ok(name) => name,
            Err(e) => return self.check(Err(e)),
        };
        let rec = &self.rec;
        rec.reset_time();
        rec.set_time_sequence("attempt", state.attempts);
        rec.set_duration_secs(timeline, 0.0);
        self.log("attempt/summary", &TextDocument::new(format!("{timeline}: {}", attempt.summary)));
        // The objects the attempt began with, where they then were.
        let present: Vec<u32> =
            attempt.steps.first().map(|s| s.objects.iter().map(|(l, _)| *l).collect()).unwrap_or_default();
        for label in &present {
            if let Some((id, mesh)) = state.objects.get(label) {
                let colour = label_colour(*label);
                self.log(&format!("world/objects/{label}-{id}"), &mesh3d(mesh).with_albedo_factor(colour));
            }
        }
        if let Some(capture) = attempt.capture {
            self.log("world/capture", &points(&parts.setup.region(capture)));
        }
        if !attempt.candidates.is_empty() {
            self.log("world/grasps/candidates", &arrows(attempt.candidates));
        }
        if let Some(chosen) = attempt.chosen {
            let gripper = parts.setup.gripper_boxes(chosen);
            self.log("world/grasps/chosen", &boxes(&gripper, [255, 160, 0, 255]));
            let approach = arrows(std::slice::from_ref(chosen)).with_colors([[255, 160, 0, 255]]);
            self.log("world/grasps/chosen/approach", &approach);
        }
        self.log_plan(parts, attempt, timeline);
        let t0 = attempt.steps.first().map_or(0.0, |s| s.t);
        for step in attempt.steps {
            rec.set_duration_secs(timeline, step.t - t0);
            self.log_step(parts, step, &state.objects);
        }
        rec.reset_time();
        drop(state);
        self.state.borrow_mut().attempts += 1;
    }
}

/// The viewer's layout: the cell in 3D beside the joint angles, the gripper's opening and the
/// attempt's summary (the viewer's own guess gives every joint a plot of its own).
fn layout() -> Blueprint {
    let cell = Spatial3DView::new("cell").with_origin("/world");
    let series = Vertical::new([
        TimeSeriesView::new("simulated joints (deg)").with_contents(["/arm/joints/**"]).into(),
        TimeSeriesView::new("planned joints (deg)").with_contents(["/plan/joints/**"]).into(),
        TimeSeriesView::new("gripper opening (mm)").with_contents(["/gripper/**"]).into(),
        TextDocumentView::new("attempt").with_contents(["/attempt/**"]).into(),
    ])
    .with_row_shares([0.3, 0.3, 0.2, 0.2]);
    let root = Horizontal::new([cell.into(), series.into()]).with_column_shares([0.65, 0.35]);
    // The side panels start folded, so the cell gets the room; the viewer's buttons unfold them.
    Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed))
}

fn point(p: &Point3<f64>) -> [f32; 3] {
    [p.x as f32, p.y as f32, p.z as f32]
}

fn quaternion(r: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion::from_xyzw([r.i as f32, r.j as f32, r.k as f32, r.w as f32])
}

fn transform(pose: &Isometry3<f64>) -> Transform3D {
    let t = pose.translation.vector;
    Transform3D::from_translation_rotation([t.x as f32, t.y as f32, t.z as f32], quaternion(&pose.rotation))
}

fn boxes(parts: &[PlacedBox], colour: [u8; 4]) -> Boxes3D {
    let centres = parts.iter().map(|b| point(&b.pose.translation.vector.into()));
    let halves = parts.iter().map(|b| [b.half.x as f32, b.half.y as f32, b.half.z as f32]);
    Boxes3D::from_centers_and_half_sizes(centres, halves)
        .with_quaternions(parts.iter().map(|b| quaternion(&b.pose.rotation)))
        .with_colors(parts.iter().map(|_| colour))
}

fn mesh3d(mesh: &TriMesh) -> Mesh3D {
    Mesh3D::new(mesh.vertices.iter().map(|v| [v.x, v.y, v.z])).with_triangle_indices(mesh.triangles.iter().copied())
}

/// The convex hulls of a link's pieces, as one mesh.
fn hulls(pieces: &[Vec<Point3<f32>>]) -> TriMesh {
    let mut mesh = TriMesh::new(Vec::new(), Vec::new());
    for piece in pieces {
        let points: Vec<_> = piece.iter().map(point_to_rapier).collect();
        let (vertices, triangles) = rapier3d::parry::transformation::convex_hull(&points);
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(vertices.iter().map(|v| Point3::new(v.x, v.y, v.z)));
        mesh.triangles.extend(triangles.iter().map(|t| t.map(|i| i + base)));
    }
    mesh
}

/// A colour per object label (grey for the background), as the pictures tell objects apart.
fn label_colour(label: u32) -> [u8; 4] {
    const PALETTE: [[u8; 3]; 8] = [
        [230, 25, 75],
        [60, 180, 75],
        [0, 130, 200],
        [245, 130, 48],
        [145, 30, 180],
        [70, 240, 240],
        [240, 50, 230],
        [210, 245, 60],
    ];
    if label == BACKGROUND {
        return [170, 170, 170, 255];
    }
    let [r, g, b] = PALETTE[(label as usize - 1) % PALETTE.len()];
    [r, g, b, 255]
}

/// Every n-th point of `cloud`, at most [`MAX_CAPTURE_POINTS`], coloured by label.
fn points(cloud: &PointCloud) -> Points3D {
    let stride = cloud.len().div_ceil(MAX_CAPTURE_POINTS).max(1);
    let kept: Vec<usize> = (0..cloud.len()).step_by(stride).collect();
    let positions = kept.iter().map(|&i| cloud.points[i]).map(|p| [p.x, p.y, p.z]);
    let colours = kept.iter().map(|&i| cloud.labels.as_ref().map_or(BACKGROUND, |l| l[i])).map(label_colour);
    Points3D::new(positions).with_colors(colours).with_radii([0.0015_f32])
}

/// Grasps as arrows along their approach, ending at the grasp's centre, red (lowest score)
/// to green (highest).
fn arrows(grasps: &[Grasp]) -> Arrows3D {
    let (lo, hi) =
        grasps.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| (lo.min(g.score), hi.max(g.score)));
    let colour = |score: f64| {
        let s = if hi > lo { (score - lo) / (hi - lo) } else { 1.0 };
        [(255.0 * (1.0 - s)) as u8, (200.0 * s) as u8, 40, 255]
    };
    let vector = |g: &Grasp| -> Vector3<f64> { g.approach().normalize() * ARROW };
    let origins = grasps.iter().map(|g| point(&(g.pose.translation.vector - vector(g)).into()));
    let vectors = grasps.iter().map(|g| {
        let v = vector(g);
        [v.x as f32, v.y as f32, v.z as f32]
    });
    Arrows3D::from_vectors(vectors).with_origins(origins).with_colors(grasps.iter().map(|g| colour(g.score)))
}
