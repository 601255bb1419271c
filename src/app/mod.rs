//! The command line: the one place that uses clap and wires adapters (simulator, real cell,
//! predictors) into the domain modules. One module per command; `main` parses, calls
//! [`run`] and prints the [`Error`].

pub mod annotate;
pub mod args;
pub mod calibrate;
pub mod cell;
pub mod dataset;
mod error;
pub mod eval;
pub mod ik;
pub mod import;
pub mod plan;
pub mod predict;
pub mod predictors;
pub mod recording;
pub mod scene;
pub mod train;
pub mod trials;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::render::render_cloud_png;
pub use error::Error;

/// The `binpick` command line.
#[derive(Parser)]
#[command(name = "binpick", version, about = "Closed-loop robot bin picking: simulated cell, grasps, UR5")]
pub struct Cli {
    /// binpick's shipped data (config/, robots/, scenes/, models/). Default: $BINPICK_DATA,
    /// else the checkout the binary was built from, else `<prefix>/share/binpick` beside an
    /// installed binary, else the working directory.
    #[arg(long, global = true, value_name = "DIR")]
    data: Option<PathBuf>,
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
        pick: scene::ScenePick,
        /// Write the settled scene as YAML here instead of printing it (a folder with --all).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Generate every scene of the set, one YAML file each, into the --out folder
        /// (scenes whose file exists are kept: an interrupted run resumes).
        #[arg(long, requires = "out", conflicts_with = "name")]
        all: bool,
    },
    /// Generate a scene and scan it with the simulated scanner: cloud.ply, cloud.scene.yaml, cloud.png.
    /// (The main job until `binpick trials` lands.)
    Scan {
        #[command(flatten)]
        pick: scene::ScenePick,
        /// Scan this settled scene (a YAML file from `binpick scene --out`) instead of
        /// generating one from the scene set.
        #[arg(long, conflicts_with_all = ["scenes", "name", "seed"])]
        scene: Option<PathBuf>,
        /// Output folder, or a `.ply` path (the scene YAML and PNG go beside it).
        #[arg(long, default_value = "runs/scan")]
        out: PathBuf,
    },
    /// Draw a PLY point cloud as a PNG: a top and an oblique view.
    Render {
        /// PLY file (binpick's, or a scanner's organised cloud).
        cloud: PathBuf,
        /// PNG to write (default: the cloud's path with .png).
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t)]
        colour: args::ColourArg,
        /// Length unit of the PLY coordinates.
        #[arg(long, value_enum, default_value_t)]
        unit: args::UnitArg,
        /// Picture width and height in pixels.
        #[arg(long, num_args = 2, default_values_t = [1600, 700])]
        size: Vec<u32>,
    },
    /// Predict grasps on a PLY cloud: crop to the bin, sample, collision-filter, NMS; grasps
    /// as JSON (or .npy) and a picture of the best.
    Predict(predict::PredictOptions),
    /// Pick trials in simulation (the main job): attempts per scene until the bin is empty or
    /// the protocol ends it; SR and CR per scene; `trials merge` combines shards.
    Trials(trials::TrialsArgs),
    /// Run the real UR5 cell (config/ur5_cell.yaml, with --host): one scene of the trial protocol,
    /// logged as `trials` logs; --dry-run plans one attempt and moves nothing; `cell calibrate`
    /// calibrates the scanner (and the bin) on it.
    Cell(cell::CellArgs),
    /// Calibrate the cell in simulation: `calibrate scanner` (scanner_to_base from a held
    /// sphere) and `calibrate bin` (the bin's pose from a scan of it empty).
    #[command(subcommand)]
    Calibrate(calibrate::CalibrateCommand),
    /// Build or maintain the object library.
    #[command(subcommand)]
    Assets(AssetsCommand),
    /// Ground-truth grasp labels: fill the per-object cache, or label a saved scene (--scene).
    Annotate(annotate::AnnotateOptions),
    /// GraNet training data: `dataset generate` builds labelled samples from a scene set.
    #[command(subcommand)]
    Dataset(dataset::DatasetCommand),
    /// Train GraNet on a dataset: checkpoints every epoch (an interrupted run resumes), loss and
    /// AP curves, the model folder `--predictor granet --model` reads.
    Train(train::TrainArgs),
    /// AP of a grasp predictor on scene sets, as graspnetAPI computes it (Table I rows: seen / similar / novel).
    Eval(eval::EvalOptions),
    /// Inverse kinematics of the UR5: every joint solution for a tool pose, and the one chosen.
    Ik {
        /// Target pose in the base frame: x y z (m) roll pitch yaw (degrees, URDF convention).
        #[arg(long, num_args = 6, allow_negative_numbers = true, value_names = ["X", "Y", "Z", "ROLL", "PITCH", "YAW"])]
        pose: Vec<f64>,
        /// Whether the pose is the tool centre point's or the flange's (`tool0`).
        #[arg(long, value_enum, default_value_t = ik::IkFrame::Tcp)]
        frame: ik::IkFrame,
        /// Joint configuration to stay near, degrees (default: the config's home).
        #[arg(long, num_args = 6, allow_negative_numbers = true)]
        near_deg: Option<Vec<f64>>,
        /// Cell config (default: the embedded config/sim.yaml).
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Plan a collision-checked, timed pick from home for one grasp: trajectory.csv (500 Hz) and
    /// trajectory.png; exits non-zero with the reason when the grasp is rejected.
    Plan {
        /// TCP pose at the grasp in the base frame (z = approach): x y z (m) roll pitch yaw (degrees).
        #[arg(long, num_args = 6, allow_negative_numbers = true, value_names = ["X", "Y", "Z", "ROLL", "PITCH", "YAW"])]
        grasp: Vec<f64>,
        /// Cell config (default: the embedded config/sim.yaml).
        #[arg(long)]
        config: Option<PathBuf>,
        /// A settled scene (YAML from `binpick scene --out`): the simulated arm then runs the
        /// plan in it and reports the objects it touches.
        #[arg(long)]
        scene: Option<PathBuf>,
        /// With --scene: write a physics trace of the pick into this folder (`trace.csv`, one row
        /// per simulation step, and `slip.png`).
        #[arg(long, requires = "scene")]
        trace: Option<PathBuf>,
        /// Also write a Rerun recording of the pick to this file (`plan.rrd` in --out when no
        /// file is given): the cell, the arm along the motion, with --scene the objects as the
        /// simulation moves them, on the `plan` timeline (docs/rerun.md). Needs a build with
        /// `--features rerun`.
        #[arg(long, value_name = "RRD")]
        #[allow(clippy::option_option)]
        rerun: Option<Option<PathBuf>>,
        #[arg(long, default_value = "runs/plan")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum AssetsCommand {
    /// Import YCB and pybullet meshes into an object library (see scripts/import-assets.sh).
    Import(import::ImportArgs),
    /// Convert a robot description package into robots/<robot>/ (see scripts/build-robot.sh).
    Robot(import::RobotArgs),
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

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), Error> {
    if let Some(dir) = cli.data {
        crate::config::set_data_root(dir);
    }
    crate::config::check_data_root()?;
    match cli.command {
        Command::Config(ConfigCommand::Check { file }) => {
            crate::config::load_cell(Some(&file))?;
            println!("{}: ok", file.display());
        }
        Command::Config(ConfigCommand::Show { config }) => {
            let cell = crate::config::load_cell(config.as_deref())?;
            print!("{}", yaml_serde::to_string(&cell)?);
        }
        Command::Scene { pick, out: Some(dir), all: true } => pick.generate_all(&dir)?,
        Command::Ik { pose, frame, near_deg, config } => ik::ik(&pose, frame, near_deg.as_deref(), config.as_deref())?,
        Command::Plan { grasp, config, scene, trace, rerun, out } => {
            let rerun = recording::rerun_path(&rerun, &out, "plan.rrd");
            plan::plan(&grasp, config.as_deref(), scene.as_deref(), trace.as_deref(), rerun.as_deref(), &out)?
        }
        Command::Scan { pick, scene, out } => scene::scan(&pick, scene.as_deref(), &out)?,
        Command::Render { cloud, out, colour, unit, size } => {
            let points = crate::geometry::ply::read_cloud(&cloud, unit.into())?;
            let out = out.unwrap_or_else(|| cloud.with_extension("png"));
            render_cloud_png(&out, &points, colour.into(), [size[0], size[1]])?;
            println!("{} points -> {}", points.len(), out.display());
        }
        Command::Scene { pick, out, .. } => {
            let (_, scene) = pick.generate()?;
            let yaml = yaml_serde::to_string(&scene.state)?;
            match out {
                Some(path) => std::fs::write(&path, yaml).map_err(|source| Error::Writing { path, source })?,
                None => print!("{yaml}"),
            }
        }
        Command::Trials(args) => print!("{}", trials::run_args(args)?),
        Command::Cell(options) => {
            let (stdin, mut stdout) = (std::io::stdin(), std::io::stdout());
            print!("{}", cell::command(options, &mut stdin.lock(), &mut stdout)?);
        }
        Command::Predict(options) => println!("{}", predict::run(&options)?),
        Command::Calibrate(command) => print!("{}", calibrate::run(&command)?),
        Command::Assets(AssetsCommand::Import(args)) => print!("{}", crate::assets::import::run(&args.into())?),
        Command::Assets(AssetsCommand::Robot(options)) => {
            print!("{}", crate::robot::description::run(&options.into())?)
        }
        Command::Annotate(options) => print!("{}", annotate::run(&options)?),
        Command::Dataset(command) => print!("{}", dataset::run(&command)?),
        Command::Train(options) => {
            let options = options.into();
            let history = train::run(&options)?;
            println!("trained {} epochs; model in {}", history.len(), options.out.display());
        }
        Command::Eval(options) => {
            let report = eval::run(&options)?;
            print!("{}", crate::grasp::eval::report::markdown(&report));
            println!("\nwrote {}/table.md, table.json, scenes.jsonl", options.out.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn the_command_line_definition_is_consistent() {
        // clap's own checks: conflicting names, bad defaults, requires/conflicts on missing args.
        super::Cli::command().debug_assert();
    }
}
