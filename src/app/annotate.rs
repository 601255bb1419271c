//! `binpick annotate`: fills the label cache for the object library (or some of it), or
//! labels one saved scene and writes its cloud, per-point labels, ground-truth grasps and a
//! picture of the cloud coloured by DoV class.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use crate::assets::{ObjectLibrary, Split};
use crate::atomic_file::write_atomically;
use crate::config::CellConfig;
use crate::geometry::{BACKGROUND, PointCloud};
use crate::grasp::annotate::AnnotateError;
use crate::grasp::annotate::cache::{LoadedFrom, load_or_annotate};
use crate::grasp::annotate::cloud::{CloudLabels, DOV_CLASSES};
use crate::grasp::annotate::grasps::scene_grasps;
use crate::grasp::annotate::grid::LabelParams;
use crate::grasp::annotate::scene::{SceneLabelOptions, SceneLabels, SceneObject};
use crate::render::{ColourBy, label_colour, ramp_colour, render_cloud_png};
use crate::scene::SceneState;
use crate::sim::{Scene, SimScanner};

/// Command-line options of `binpick annotate`.
#[derive(Debug, Clone, clap::Args)]
pub struct AnnotateOptions {
    /// Cell config (default: the embedded config/sim.yaml); its `grasping.annotation` is the grid.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Annotate only these library objects (default: the whole library).
    #[arg(long, num_args = 1.., conflicts_with = "split")]
    pub objects: Vec<String>,
    /// Annotate only the objects of this split.
    #[arg(long, value_enum)]
    pub split: Option<super::args::SplitArg>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Label this saved scene (YAML from `binpick scene --out`) instead of filling the cache.
    #[arg(long, conflicts_with_all = ["objects", "split"])]
    pub scene: Option<PathBuf>,
    /// Output folder of a scene's labels.
    #[arg(long, default_value = "runs/annotate")]
    pub out: PathBuf,
    /// Ground-truth grasps per grasp point written to grasps.json (scene mode).
    #[arg(long, default_value_t = 1)]
    pub grasps_per_point: usize,
}

/// Runs `binpick annotate`; returns the report to print.
pub fn run(options: &AnnotateOptions) -> Result<String, super::Error> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(jobs) = options.jobs {
        if jobs == 0 {
            return Err(AnnotateError::Option { option: "--jobs", reason: "must be 1 or more".into() }.into());
        }
        pool = pool.num_threads(jobs);
    }
    let pool = pool.build().map_err(|e| AnnotateError::Option { option: "--jobs", reason: e.to_string() })?;
    let cell = crate::config::load_cell(options.config.as_deref())?;
    let library = ObjectLibrary::load(&cell.objects)?;
    pool.install(|| match &options.scene {
        Some(scene) => label_scene(&cell, &library, scene, options),
        None => fill_cache(&cell, &library, options),
    })
}

fn bar(len: u64, what: &str) -> ProgressBar {
    let style =
        ProgressStyle::with_template(&format!("{{bar:40}} {{pos}}/{{len}} {what} {{elapsed}} (eta {{eta}}) {{msg}}"))
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    ProgressBar::new(len).with_style(style)
}

/// Annotates the chosen objects into the cache and reports the time, extrapolated to the library.
fn fill_cache(cell: &CellConfig, library: &ObjectLibrary, options: &AnnotateOptions) -> Result<String, super::Error> {
    let params = LabelParams::from_config(&cell.grasping.annotation)?;
    let ids: Vec<String> = match (&options.split, options.objects.is_empty()) {
        (Some(split), _) => library.ids_in(Split::from(*split)).into_iter().map(String::from).collect(),
        (None, false) => options.objects.clone(),
        (None, true) => library.objects.iter().map(|o| o.id.clone()).collect(),
    };
    for id in &ids {
        library.get(id)?;
    }
    let dir = &cell.grasping.annotation.cache;
    let progress = bar(ids.len() as u64, "objects");
    let mut report = String::new();
    let (mut computed_points, mut computed_time, mut cached) = (0usize, 0.0f64, 0usize);
    for id in &ids {
        progress.set_message(id.clone());
        let model = library.model(id)?;
        let started = Instant::now();
        let (labels, from) = load_or_annotate(dir, id, &model.mesh, &params, None)?;
        let seconds = started.elapsed().as_secs_f64();
        match from {
            LoadedFrom::Cache => cached += 1,
            LoadedFrom::Computed => {
                computed_points += labels.len();
                computed_time += seconds;
                let _ = writeln!(
                    report,
                    "{id}: {} points, {:.1} % valid, {seconds:.2} s",
                    labels.len(),
                    100.0 * labels.valid_fraction()
                );
            }
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    let _ = writeln!(
        report,
        "{} objects: {} annotated, {cached} from the cache in {}",
        ids.len(),
        ids.len() - cached,
        dir.display()
    );
    if computed_points > 0 {
        let per_point = computed_time / computed_points as f64;
        let mut library_points = 0usize;
        for info in &library.objects {
            library_points += params.point_count(library.model(&info.id)?.mesh.surface_area());
        }
        let _ = writeln!(
            report,
            "{:.2} ms per grasp point on {} threads; the library's {} objects have {library_points} points: about {:.1} min for all",
            per_point * 1e3,
            rayon::current_num_threads(),
            library.objects.len(),
            per_point * library_points as f64 / 60.0
        );
    }
    Ok(report)
}

/// Labels a saved scene: scans it, labels the cloud and writes the files into `options.out`.
fn label_scene(
    cell: &CellConfig,
    library: &ObjectLibrary,
    path: &Path,
    options: &AnnotateOptions,
) -> Result<String, super::Error> {
    let params = LabelParams::from_config(&cell.grasping.annotation)?;
    let state: SceneState = crate::config::load(path)?;
    let scene = Scene::restore(cell, library, state)?;
    let cloud = SimScanner::new(cell).capture(&scene.scan_objects()?, scene.capture_seed(cell, 0))?;
    let started = Instant::now();
    let progress = bar(scene.state.objects.len() as u64, "objects");
    let objects = scene_objects(cell, &scene, &params, Some(&progress))?;
    progress.finish_and_clear();
    let object_time = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let labels = SceneLabels::new(objects, Some(&cell.bin), SceneLabelOptions::new(cell.grasping.evaluation_gripper))?;
    let collision_time = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let cloud_labels = CloudLabels::new(&labels, &cloud)?;
    let cloud_time = started.elapsed().as_secs_f64();
    let grasps = scene_grasps(&labels, options.grasps_per_point);

    let out = &options.out;
    std::fs::create_dir_all(out).map_err(|error| AnnotateError::Io { path: out.clone(), error })?;
    crate::render::write_cloud(&out.join("cloud.ply"), &cloud)?;
    write_point_labels(&out.join("labels.csv"), &cloud, &cloud_labels)?;
    let rows = cloud_labels.view_scores.len() / cloud_labels.views.max(1);
    write_npy_f32(&out.join("view_scores.npy"), &cloud_labels.view_scores, [rows, cloud_labels.views])?;
    crate::grasp::write_json(&out.join("grasps.json"), &grasps)?;
    render_cloud_png(&out.join("dov.png"), &dov_picture_cloud(&cloud, &cloud_labels), ColourBy::Label, [1600, 700])?;

    let mut report = String::new();
    let _ =
        writeln!(report, "scene {} ({} objects), {} cloud points", scene.state.name, labels.objects.len(), cloud.len());
    for o in &labels.objects {
        let (colliding, valid) = o.collision_counts();
        let _ = writeln!(
            report,
            "  label {:>2} {:<28} {:>5} grasp points, {valid:>9} valid candidates, {:>5.1} % colliding",
            o.label,
            o.id,
            o.points.len(),
            100.0 * colliding as f64 / valid.max(1) as f64
        );
    }
    let _ = writeln!(
        report,
        "mu_max {:?}; value range {:.3}..{:.3}; DoV histogram {:?}",
        labels.mu_max,
        cloud_labels.value_range.0,
        cloud_labels.value_range.1,
        cloud_labels.dov_histogram()
    );
    let _ = writeln!(
        report,
        "object labels {object_time:.2} s, collision labels {collision_time:.2} s ({} model points), cloud labels {cloud_time:.2} s",
        labels.model.points.len()
    );
    let _ = writeln!(
        report,
        "{} ground-truth grasps; wrote cloud.ply, labels.csv, view_scores.npy, grasps.json, dov.png in {}",
        grasps.len(),
        out.display()
    );
    Ok(report)
}

/// The objects of a settled scene with their label grids, from the cache of `cell` (annotated
/// and cached where missing); `progress` advances once per object.
pub fn scene_objects<'a>(
    cell: &CellConfig,
    scene: &'a Scene,
    params: &LabelParams,
    progress: Option<&ProgressBar>,
) -> Result<Vec<SceneObject<'a>>, AnnotateError> {
    let mut objects = Vec::new();
    for o in &scene.state.objects {
        if let Some(progress) = progress {
            progress.set_message(o.id.clone());
        }
        let model = &scene.models[&o.label];
        let (labels, _) = load_or_annotate(&cell.grasping.annotation.cache, &o.id, &model.mesh, params, None)?;
        objects.push(SceneObject {
            label: o.label,
            id: o.id.clone(),
            mesh: &model.mesh,
            pose: o.pose.isometry(),
            labels: Arc::new(labels),
        });
        if let Some(progress) = progress {
            progress.inc(1);
        }
    }
    Ok(objects)
}

/// x, y, z, label, objectness, dov, value and the row of `view_scores.npy` (-1: none) per cloud point.
fn write_point_labels(path: &Path, cloud: &PointCloud, labels: &CloudLabels) -> Result<(), super::Error> {
    let object = cloud.labels.as_deref().unwrap_or_default();
    write_atomically(path, |out| {
        writeln!(out, "x,y,z,label,objectness,dov,value,view_row")?;
        for (i, p) in cloud.points.iter().enumerate() {
            let label = object.get(i).copied().unwrap_or(BACKGROUND);
            let o = u8::from(labels.objectness[i]);
            let row = labels.view_row[i].map_or(-1, i64::from);
            writeln!(out, "{},{},{},{label},{o},{},{},{row}", p.x, p.y, p.z, labels.dov[i], labels.value[i])?;
        }
        Ok(())
    })?;
    Ok(())
}

/// A little-endian f32 `.npy` of `shape` (NumPy format 1.0).
fn write_npy_f32(path: &Path, data: &[f32], shape: [usize; 2]) -> Result<(), super::Error> {
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}", shape[0], shape[1]);
    // Magic (6) + version (2) + length (2) + header + newline, padded to 64 bytes.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    write_atomically(path, |out| {
        out.write_all(b"\x93NUMPY\x01\x00")?;
        out.write_all(&(header.len() as u16).to_le_bytes())?;
        out.write_all(header.as_bytes())?;
        for v in data {
            out.write_all(&v.to_le_bytes())?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The cloud relabelled so that `render`'s label colours show the DoV class on a blue-to-red
/// ramp: per class the label whose hue comes nearest to the ramp's (label hues are dense in
/// [0, 1)); background stays grey.
fn dov_picture_cloud(cloud: &PointCloud, labels: &CloudLabels) -> PointCloud {
    let hue_distance = |a: [u8; 3], b: [u8; 3]| (0..3).map(|i| (i32::from(a[i]) - i32::from(b[i])).pow(2)).sum::<i32>();
    let class_label: Vec<u32> = (0..DOV_CLASSES)
        .map(|c| {
            let target = ramp_colour(c as f32 / (DOV_CLASSES - 1) as f32);
            (1..5000u32).min_by_key(|&l| hue_distance(label_colour(l), target)).unwrap_or(1)
        })
        .collect();
    let mut picture = cloud.clone();
    picture.labels = Some(
        (0..cloud.len())
            .map(|i| if labels.objectness[i] { class_label[labels.dov[i] as usize] } else { BACKGROUND })
            .collect(),
    );
    picture
}
