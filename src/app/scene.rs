//! `binpick scene` and `binpick scan`: settle a scene of a set (or restore a saved one), print
//! or save it, scan it with the simulated scanner.

use std::path::{Path, PathBuf};

use super::Error;
use crate::assets::ObjectLibrary;
use crate::config::CellConfig;
use crate::render::{ColourBy, render_cloud_png};
use crate::scene::{SceneSet, SceneState};
use crate::sim::{Scene, SimScanner};

/// Which cell and which scene of which scene set.
#[derive(clap::Args)]
pub struct ScenePick {
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Scene set YAML (default: scenes/paper-novel.yaml).
    #[arg(long)]
    scenes: Option<PathBuf>,
    /// Scene name within the set (default: its first scene).
    #[arg(long)]
    name: Option<String>,
    /// Use this seed instead of the scene's own.
    #[arg(long)]
    seed: Option<u64>,
}

impl ScenePick {
    fn load_cell_and_library(&self) -> Result<(CellConfig, ObjectLibrary), Error> {
        let cell = crate::config::load_cell(self.config.as_deref())?;
        let library = ObjectLibrary::load(&cell.objects)?;
        Ok((cell, library))
    }

    fn load(&self) -> Result<(CellConfig, ObjectLibrary, PathBuf, SceneSet), Error> {
        let (cell, library) = self.load_cell_and_library()?;
        let set_path = self.scenes.clone().unwrap_or_else(|| crate::config::project_file("scenes/paper-novel.yaml"));
        let set = SceneSet::load(&set_path)?;
        Ok((cell, library, set_path, set))
    }

    /// Every scene of the set into `dir/<name>.yaml`, with a progress bar, skipping done ones.
    pub fn generate_all(&self, dir: &Path) -> Result<(), Error> {
        let (cell, library, _, set) = self.load()?;
        std::fs::create_dir_all(dir).map_err(|source| Error::Create { path: dir.into(), source })?;
        let specs = set.expand(cell.seeds.scenes);
        let bar = indicatif::ProgressBar::new(specs.len() as u64).with_style(indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}",
        )?);
        for spec in &specs {
            bar.set_message(spec.name.clone());
            let path = dir.join(format!("{}.yaml", spec.name));
            if !path.exists() {
                let scene = crate::sim::settle::generate(&cell, &library, spec)?;
                // Written whole: a killed run leaves no half file to skip later.
                let yaml = yaml_serde::to_string(&scene.state)?;
                crate::atomic_file::write_bytes(&path, yaml.as_bytes())?;
            }
            bar.inc(1);
        }
        bar.finish_with_message(format!("written to {}", dir.display()));
        Ok(())
    }

    /// Settles the chosen scene of the set.
    pub fn generate(&self) -> Result<(CellConfig, Scene), Error> {
        let (cell, library, set_path, set) = self.load()?;
        let mut spec = set
            .find(self.name.as_deref(), cell.seeds.scenes)
            .ok_or_else(|| Error::NoScene { path: set_path.clone(), name: self.name.clone().unwrap_or_default() })?;
        spec.seed = self.seed.or(spec.seed);
        let scene = crate::sim::settle::generate(&cell, &library, &spec)?;
        tracing::info!(
            scene = %spec.name,
            objects = scene.state.objects.len(),
            lost = scene.state.lost.len(),
            sim_time = scene.state.settle.sim_time,
            "scene settled"
        );
        Ok((cell, scene))
    }
}

/// Settles (or restores) a scene, scans it and writes the scene, the cloud and its picture.
pub fn scan(pick: &ScenePick, saved: Option<&Path>, out: &Path) -> Result<(), Error> {
    let (cell, scene) = match saved {
        Some(path) => {
            let (cell, library, ..) = pick.load_cell_and_library()?;
            let state: SceneState = crate::config::load(path)?;
            let scene = Scene::restore(&cell, &library, state)?;
            (cell, scene)
        }
        None => pick.generate()?,
    };
    let started = std::time::Instant::now();
    let scanner = SimScanner::new(&cell);
    let cloud = scanner.capture(&scene.scan_objects()?, scene.capture_seed(&cell, 0))?;
    tracing::info!(points = cloud.len(), ms = started.elapsed().as_millis() as u64, "scanned");
    let cloud_path =
        if out.extension().is_some_and(|e| e == "ply") { out.to_path_buf() } else { out.join("cloud.ply") };
    if let Some(dir) = cloud_path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| Error::Create { path: dir.into(), source })?;
    }
    let scene_path = cloud_path.with_extension("scene.yaml");
    let picture_path = cloud_path.with_extension("png");
    std::fs::write(&scene_path, yaml_serde::to_string(&scene.state)?)
        .map_err(|source| Error::Writing { path: scene_path.clone(), source })?;
    crate::render::write_cloud(&cloud_path, &cloud)?;
    render_cloud_png(&picture_path, &cloud, ColourBy::Auto, [1600, 700])?;
    let labels = cloud.labels.as_deref().unwrap_or_default();
    println!(
        "scene {} ({} objects, settled in {:.2} s simulated):",
        scene.state.name,
        scene.state.objects.len(),
        scene.state.settle.sim_time
    );
    for o in &scene.state.objects {
        println!("  label {:>2}  {:<28} {:>7} points", o.label, o.id, labels.iter().filter(|&&l| l == o.label).count());
    }
    for path in [&scene_path, &cloud_path, &picture_path] {
        println!("wrote {}", path.display());
    }
    println!("{} points", cloud.len());
    Ok(())
}
