//! One scene's samples: its collision labels once, then per view the capture, the workspace
//! crop, the cloud labels and targets, and the sample file; every stage timed.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Instant;

use nalgebra::Point3;

use super::views::view_cell;
use crate::app::Error;
use crate::app::annotate::scene_objects;
use crate::config::CellConfig;
use crate::granet::dataset::{DatasetError, SAMPLE_EXTENSION, Sample, write_sample};
use crate::granet::targets::SceneTargets;
use crate::grasp::annotate::{CloudLabels, LabelParams, SceneLabelOptions, SceneLabels, cache_path, load_or_annotate};
use crate::grasp::workspace::Workspace;
use crate::sim::{Scene, SimScanner};

/// What one written sample holds and cost on disk.
pub struct Written {
    /// The sample file.
    pub path: PathBuf,
    /// Its size on disk.
    pub bytes: u64,
    /// Points of the cropped capture.
    pub points: usize,
    /// Of those, points on an object (not the background).
    pub object_points: usize,
}

/// Seconds spent per stage (thread seconds: scenes run in parallel, so they add up to more
/// than the wall time when more than one thread works).
#[derive(Debug, Default, Clone, Copy)]
pub struct Stages {
    /// Dropping and settling the scene.
    pub settle: f64,
    /// Reading the objects' label grids from the cache (annotating missing ones).
    pub label_grids: f64,
    /// The scene model and the collision labels.
    pub collision: f64,
    /// Per view: the scanner at the view's pose and its capture, cropped.
    pub capture: f64,
    /// Per view: cloud labels and GraNet targets.
    pub targets: f64,
    /// Per view: encoding and writing the sample.
    pub write: f64,
}

impl Stages {
    /// Runs `f`, adding its time to the stage `stage` picks.
    pub fn time<T>(&mut self, stage: impl FnOnce(&mut Self) -> &mut f64, f: impl FnOnce() -> T) -> T {
        let started = Instant::now();
        let out = f();
        *stage(self) += started.elapsed().as_secs_f64();
        out
    }

    /// Adds `other`'s time to each stage.
    pub fn add(&mut self, other: &Stages) {
        self.settle += other.settle;
        self.label_grids += other.label_grids;
        self.collision += other.collision;
        self.capture += other.capture;
        self.targets += other.targets;
        self.write += other.write;
    }

    /// One line: the stages per scene and per sample.
    pub fn report(&self, scenes: usize, samples: usize) -> String {
        let (scenes, samples) = (scenes.max(1) as f64, samples.max(1) as f64);
        format!(
            "thread seconds per scene: settle {:.2}, label grids {:.2}, collision labels {:.2}; per sample: capture {:.2}, cloud labels and targets {:.2}, write {:.3}",
            self.settle / scenes,
            self.label_grids / scenes,
            self.collision / scenes,
            self.capture / samples,
            self.targets / samples,
            self.write / samples
        )
    }
}

/// Annotates (and caches) the objects of `scene` that the label cache lacks.
pub fn fill_cache(cell: &CellConfig, params: &LabelParams, scene: &Scene) -> Result<(), Error> {
    let dir = &cell.grasping.annotation.cache;
    for o in &scene.state.objects {
        let mesh = &scene.models[&o.label].mesh;
        if !cache_path(dir, &o.id, mesh, params).exists() {
            tracing::info!(object = %o.id, "not in the label cache: annotating");
            load_or_annotate(dir, &o.id, mesh, params, None)?;
        }
    }
    Ok(())
}

/// What every scene's samples share.
pub struct Context<'a> {
    /// The cell config of the dataset.
    pub cell: &'a CellConfig,
    /// The grasp-label parameters (and the label cache's key).
    pub params: &'a LabelParams,
    /// Seed of the view poses.
    pub seed: u64,
    /// The dataset folder.
    pub out: &'a Path,
    /// The scanner of view 0, the configured pose, built once for every scene.
    pub base_scanner: OnceLock<SimScanner>,
}

impl Context<'_> {
    /// Labels `scene` and writes its samples of `views` (none when no object stayed in the
    /// bin), adding the time of each stage to `stages`.
    pub fn scene_samples(&self, scene: &Scene, views: &[usize], stages: &mut Stages) -> Result<Vec<Written>, Error> {
        let cell = self.cell;
        if scene.state.objects.is_empty() {
            tracing::warn!(scene = %scene.state.name, "no object stayed in the bin: no samples");
            return Ok(Vec::new());
        }
        let objects = stages.time(|s| &mut s.label_grids, || scene_objects(cell, scene, self.params, None))?;
        let options = SceneLabelOptions::new(cell.grasping.evaluation_gripper);
        let labels = stages.time(|s| &mut s.collision, || SceneLabels::new(objects, Some(&cell.bin), options))?;
        let scan_objects = scene.scan_objects()?;
        let workspace = Workspace::from_config(&cell.trials);
        let mut written = Vec::new();
        for &view in views {
            let name = Sample::name_of(&scene.state.name, view);
            let view_cell = view_cell(cell, self.seed, scene.state.seed, view)?;
            let capture = scene.capture_seed(cell, view as u64);
            let cloud = stages.time(
                |s| &mut s.capture,
                || -> Result<_, Error> {
                    let moved;
                    let scanner = if view == 0 {
                        self.base_scanner.get_or_init(|| SimScanner::new(cell))
                    } else {
                        moved = SimScanner::new(&view_cell);
                        &moved
                    };
                    let cloud = scanner.capture(&scan_objects, capture)?;
                    Ok(workspace.crop(&cloud, &cell.bin, capture))
                },
            )?;
            let targets = stages.time(
                |s| &mut s.targets,
                || -> Result<_, Error> {
                    let cloud_labels = CloudLabels::new(&labels, &cloud)?;
                    SceneTargets::from_labels(&cloud_labels, &labels).map_err(|error| {
                        Error::Dataset(DatasetError::Targets { scene: scene.state.name.clone(), view, error })
                    })
                },
            )?;
            let viewpoint = Point3::from(view_cell.scanner.isometry().translation.vector.cast::<f32>());
            let object_points = targets.objectness.iter().filter(|&&o| o).count();
            let sample = Sample { name, points: cloud.points, viewpoint, targets };
            let path = self.out.join(format!("{}.{SAMPLE_EXTENSION}", sample.name));
            stages.time(|s| &mut s.write, || write_sample(&path, &sample))?;
            let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or_default();
            written.push(Written { path, bytes, points: sample.points.len(), object_points });
        }
        tracing::info!(scene = %scene.state.name, objects = scene.state.objects.len(), samples = written.len(), "scene done");
        Ok(written)
    }
}
