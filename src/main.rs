//! The `binpick` command line: parses arguments, loads config, calls the library.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use binpick::assets::ObjectLibrary;
use binpick::config::CellConfig;
use binpick::scene::{Scene, SceneSet};
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "binpick", version, about = "Closed-loop robot bin picking: simulated cell, grasps, UR5")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check or print cell configuration.
    #[command(subcommand)]
    Config(ConfigCommand),
    /// Generate a scene (drop objects into the bin, settle) and print or save its poses.
    Scene {
        #[command(flatten)]
        pick: ScenePick,
        /// Write the settled scene as YAML here instead of printing it (a folder with --all).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Generate every scene of the set, one YAML file each, into the --out folder.
        #[arg(long, requires = "out", conflicts_with = "name")]
        all: bool,
    },
}

/// Which cell and which scene of which scene set.
#[derive(clap::Args)]
struct ScenePick {
    /// Cell config (default: the embedded config/sim.yaml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Scene set YAML (default: scenes/paper-novel.yaml).
    #[arg(long)]
    scenes: Option<PathBuf>,
    /// Scene name within the set (default: its first scene).
    #[arg(long)]
    name: Option<String>,
}

impl ScenePick {
    fn load(&self) -> Result<(CellConfig, ObjectLibrary, PathBuf, SceneSet)> {
        let cell = binpick::config::load_cell(self.config.as_deref())?;
        let library = ObjectLibrary::load(&cell.objects)?;
        let set_path = self.scenes.clone().unwrap_or_else(|| binpick::config::project_file("scenes/paper-novel.yaml"));
        let set = SceneSet::load(&set_path)?;
        Ok((cell, library, set_path, set))
    }

    /// Every scene of the set into `dir/<name>.yaml`, with a progress bar.
    fn generate_all(&self, dir: &Path) -> Result<()> {
        let (cell, library, _, set) = self.load()?;
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let specs = set.expand(cell.seeds.scenes);
        let bar = indicatif::ProgressBar::new(specs.len() as u64).with_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}")?,
        );
        for spec in &specs {
            bar.set_message(spec.name.clone());
            let scene = binpick::scene::generate(&cell, &library, spec)?;
            let path = dir.join(format!("{}.yaml", spec.name));
            std::fs::write(&path, yaml_serde::to_string(&scene.state)?).with_context(|| format!("writing {}", path.display()))?;
            bar.inc(1);
        }
        bar.finish_with_message(format!("written to {}", dir.display()));
        Ok(())
    }

    fn generate(&self) -> Result<(CellConfig, Scene)> {
        let (cell, library, set_path, set) = self.load()?;
        let spec = set.find(self.name.as_deref(), cell.seeds.scenes).with_context(|| {
            format!("{}: no scene named `{}`", set_path.display(), self.name.as_deref().unwrap_or_default())
        })?;
        let scene = binpick::scene::generate(&cell, &library, &spec)?;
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

#[derive(Subcommand)]
enum ConfigCommand {
    /// Load and validate a cell config file; print what is wrong, if anything.
    Check { file: PathBuf },
    /// Print the effective config (the embedded default unless --config is given).
    Show {
        #[arg(long)]
        config: Option<PathBuf>,
    },
}

fn main() -> std::process::ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info".into()))
        .with_writer(std::io::stderr)
        .init();
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Config(ConfigCommand::Check { file }) => {
            binpick::config::load_cell(Some(&file))?;
            println!("{}: ok", file.display());
        }
        Command::Config(ConfigCommand::Show { config }) => {
            let cell = binpick::config::load_cell(config.as_deref())?;
            print!("{}", yaml_serde::to_string(&cell)?);
        }
        Command::Scene { pick, out: Some(dir), all: true } => pick.generate_all(&dir)?,
        Command::Scene { pick, out, .. } => {
            let (_, scene) = pick.generate()?;
            let yaml = yaml_serde::to_string(&scene.state)?;
            match out {
                Some(path) => std::fs::write(&path, yaml).with_context(|| format!("writing {}", path.display()))?,
                None => print!("{yaml}"),
            }
        }
    }
    Ok(())
}
