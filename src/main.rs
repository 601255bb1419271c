//! The `binpick` command line: parses arguments, loads config, calls the library.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use binpick::assets::ObjectLibrary;
use binpick::config::CellConfig;
use binpick::geometry::ply::Unit;
use binpick::render::{ColourBy, render_cloud_png};
use binpick::scene::{SceneSet, SceneState};
use binpick::sim::Scene;
use binpick::sim::SimScanner;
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
        /// Generate every scene of the set, one YAML file each, into the --out folder
        /// (scenes whose file exists are kept: an interrupted run resumes).
        #[arg(long, requires = "out", conflicts_with = "name")]
        all: bool,
    },
    /// Generate a scene and scan it with the simulated scanner: cloud.ply, cloud.scene.yaml, cloud.png.
    /// (The main job until `binpick trials` lands.)
    Scan {
        #[command(flatten)]
        pick: ScenePick,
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
        colour: ColourBy,
        /// Length unit of the PLY coordinates.
        #[arg(long, value_enum, default_value_t)]
        unit: Unit,
        /// Picture width and height in pixels.
        #[arg(long, num_args = 2, default_values_t = [1600, 700])]
        size: Vec<u32>,
    },
    /// Predict grasps on a PLY cloud: crop to the bin, sample, collision-filter, NMS; grasps
    /// as JSON (or .npy) and a picture of the best.
    Predict(binpick::grasp::predict_cli::PredictOptions),
    /// Pick trials in simulation (the main job): attempts per scene until the bin is empty or
    /// the protocol ends it; SR and CR per scene; `trials merge` combines shards.
    Trials(binpick::sim::campaign::TrialsOptions),
    /// Run the real UR5 cell (config/ur5_cell.yaml): one scene of the trial protocol, logged as
    /// `trials` logs; --dry-run plans one attempt and moves nothing.
    Cell(binpick::hw::real_cell::CellOptions),
    /// Build or maintain the object library.
    #[command(subcommand)]
    Assets(AssetsCommand),
    /// Ground-truth grasp labels: fill the per-object cache, or label a saved scene (--scene).
    Annotate(binpick::grasp::annotate::AnnotateOptions),
    /// GraNet training data: `dataset generate` builds labelled samples from a scene set.
    #[command(subcommand)]
    Dataset(binpick::app::dataset::DatasetCommand),
    /// Train GraNet on a dataset: checkpoints every epoch (an interrupted run resumes), loss and
    /// AP curves, the model folder `--predictor granet --model` reads.
    Train(binpick::granet::train::TrainOptions),
    /// AP of a grasp predictor on scene sets, as graspnetAPI computes it (Table I rows: seen / similar / novel).
    Eval(binpick::grasp::eval::run::EvalOptions),
    /// Inverse kinematics of the UR5: every joint solution for a tool pose, and the one chosen.
    Ik {
        /// Target pose in the base frame: x y z (m) roll pitch yaw (degrees, URDF convention).
        #[arg(long, num_args = 6, allow_negative_numbers = true, value_names = ["X", "Y", "Z", "ROLL", "PITCH", "YAW"])]
        pose: Vec<f64>,
        /// Whether the pose is the tool centre point's or the flange's (`tool0`).
        #[arg(long, value_enum, default_value_t = IkFrame::Tcp)]
        frame: IkFrame,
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
        #[arg(long, default_value = "runs/plan")]
        out: PathBuf,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum IkFrame {
    Tcp,
    Flange,
}

#[derive(Subcommand)]
enum AssetsCommand {
    /// Import YCB and pybullet meshes into an object library (see scripts/import-assets.sh).
    Import(binpick::assets::import::ImportOptions),
    /// Convert a robot description package into robots/<robot>/ (see scripts/build-robot.sh).
    Robot(binpick::robot::description::RobotImportOptions),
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
    /// Use this seed instead of the scene's own.
    #[arg(long)]
    seed: Option<u64>,
}

impl ScenePick {
    fn load_cell_and_library(&self) -> Result<(CellConfig, ObjectLibrary)> {
        let cell = binpick::config::load_cell(self.config.as_deref())?;
        let library = ObjectLibrary::load(&cell.objects)?;
        Ok((cell, library))
    }

    fn load(&self) -> Result<(CellConfig, ObjectLibrary, PathBuf, SceneSet)> {
        let (cell, library) = self.load_cell_and_library()?;
        let set_path = self.scenes.clone().unwrap_or_else(|| binpick::config::project_file("scenes/paper-novel.yaml"));
        let set = SceneSet::load(&set_path)?;
        Ok((cell, library, set_path, set))
    }

    /// Every scene of the set into `dir/<name>.yaml`, with a progress bar, skipping done ones.
    fn generate_all(&self, dir: &Path) -> Result<()> {
        let (cell, library, _, set) = self.load()?;
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let specs = set.expand(cell.seeds.scenes);
        let bar = indicatif::ProgressBar::new(specs.len() as u64).with_style(indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} scenes {elapsed} (eta {eta}) {msg}",
        )?);
        for spec in &specs {
            bar.set_message(spec.name.clone());
            let path = dir.join(format!("{}.yaml", spec.name));
            if !path.exists() {
                let scene = binpick::sim::settle::generate(&cell, &library, spec)?;
                // Written whole: a killed run leaves no half file to skip later.
                let yaml = yaml_serde::to_string(&scene.state)?;
                binpick::files::write_bytes(&path, yaml.as_bytes())?;
            }
            bar.inc(1);
        }
        bar.finish_with_message(format!("written to {}", dir.display()));
        Ok(())
    }

    fn generate(&self) -> Result<(CellConfig, Scene)> {
        let (cell, library, set_path, set) = self.load()?;
        let mut spec = set.find(self.name.as_deref(), cell.seeds.scenes).with_context(|| {
            format!("{}: no scene named `{}`", set_path.display(), self.name.as_deref().unwrap_or_default())
        })?;
        spec.seed = self.seed.or(spec.seed);
        let scene = binpick::sim::settle::generate(&cell, &library, &spec)?;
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
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "info,k=warn".into()))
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

/// Settles (or restores) a scene, scans it and writes the scene, the cloud and its picture.
fn scan(pick: &ScenePick, saved: Option<&Path>, out: &Path) -> Result<()> {
    let (cell, scene) = match saved {
        Some(path) => {
            let (cell, library, ..) = pick.load_cell_and_library()?;
            let state: SceneState = binpick::config::load(path)?;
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
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let scene_path = cloud_path.with_extension("scene.yaml");
    let picture_path = cloud_path.with_extension("png");
    std::fs::write(&scene_path, yaml_serde::to_string(&scene.state)?)
        .with_context(|| format!("writing {}", scene_path.display()))?;
    binpick::render::write_cloud(&cloud_path, &cloud)?;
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

/// A pose given on the command line as x y z (m) roll pitch yaw (degrees); clap ensures six.
fn pose_arg(v: &[f64]) -> nalgebra::Isometry3<f64> {
    binpick::geometry::PoseSpec { xyz: [v[0], v[1], v[2]], rpy_deg: [v[3], v[4], v[5]] }.isometry()
}

/// Prints every IK solution for a pose and the one the planner would choose.
fn ik(pose: &[f64], frame: IkFrame, near_deg: Option<&[f64]>, config: Option<&Path>) -> Result<()> {
    let cell = binpick::config::load_cell(config)?;
    let model = binpick::robot::model::RobotModel::from_cell(&cell)?;
    let ur5 = binpick::robot::ik::Ur5::new(model.joint_range());
    let target = pose_arg(pose);
    let tool0 = match frame {
        IkFrame::Tcp => target * model.flange_to_tcp().inverse(),
        IkFrame::Flange => target,
    };
    let near: [f64; 6] = match near_deg {
        Some(q) => std::array::from_fn(|i| q[i].to_radians()),
        None => cell.robot.home_deg.map(f64::to_radians),
    };
    let solutions = ur5.inverse(&tool0, &near);
    if solutions.is_empty() {
        let t = tool0.translation.vector;
        anyhow::bail!(
            "no joint solution within the limits reaches that pose (tool0 at {:.3}, {:.3}, {:.3} m)",
            t.x,
            t.y,
            t.z
        );
    }
    let best = ur5.best(&tool0, &near);
    println!("{} solutions (degrees, joints shoulder_pan .. wrist_3):", solutions.len());
    for q in solutions.as_slice() {
        let mark = if Some(*q) == best { "  <- chosen (nearest, away from singularities)" } else { "" };
        println!("  {}{mark}", q.map(|v| format!("{:8.2}", v.to_degrees())).join(" "));
    }
    Ok(())
}

/// Plans a pick from home for one grasp, writes its trajectory and prints the outcome.
fn plan(grasp: &[f64], config: Option<&Path>, scene: Option<&Path>, trace: Option<&Path>, out: &Path) -> Result<()> {
    use binpick::robot::plan::PickPlanner;
    let cell = binpick::config::load_cell(config)?;
    let planner = PickPlanner::new(&cell)?;
    let home = cell.robot.home_deg.map(f64::to_radians);
    let plan = planner.plan(&pose_arg(grasp), &home).map_err(|r| anyhow::anyhow!("grasp rejected: {r}"))?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let (csv, png) = (out.join("trajectory.csv"), out.join("trajectory.png"));
    plan.trajectory.write_csv(&csv, 500.0)?;
    plan.trajectory.write_plot_png(&png)?;
    println!("waypoints (degrees, joints shoulder_pan .. wrist_3; arrival time):");
    for (i, (q, kind)) in plan.waypoints.iter().zip(&plan.kinds).enumerate() {
        let stop = if plan.stops.contains(&i) { "  stop" } else { "" };
        let t = plan.trajectory.boundary_times()[i];
        let q = q.map(|v| format!("{:8.2}", v.to_degrees())).join(" ");
        println!("  {t:>7.3} s  {:<44} {q}{stop}", kind.to_string());
    }
    println!(
        "planned in {:.2} ms: {:.3} s total; wrote {} and {}",
        plan.plan_time.as_secs_f64() * 1e3,
        plan.trajectory.duration(),
        csv.display(),
        png.display()
    );
    if let Some(path) = scene {
        let library = ObjectLibrary::load(&cell.objects)?;
        let scene = Scene::restore(&cell, &library, binpick::config::load(path)?)?;
        let model = binpick::robot::model::RobotModel::from_cell(&cell)?;
        let spec = binpick::sim::gripper::GripperSpec::from_cell(&cell)?;
        let mut rig = binpick::sim::rig::SimRig::new(scene.world, model, &home, spec)?;
        if trace.is_some() {
            rig = rig.with_trace();
        }
        let (rig, mut arm, mut gripper) = rig.into_ports();
        let run = binpick::cell::execute_pick(&mut arm, &mut gripper, &plan)?;
        let name = |label: u32| scene.state.objects.iter().find(|o| o.label == label).map_or("?", |o| o.id.as_str());
        println!("simulated in {}:", path.display());
        println!("  gripper at the grasp: {:?}, opening {:.1} mm", run.at_grasp.object, run.at_grasp.opening * 1e3);
        println!("  carried to the drop: {}", if run.carried() { "yes" } else { "no" });
        if let (Some(dir), Some(recorded)) = (trace, rig.borrow().trace.as_ref()) {
            recorded.write_csv(dir, "trace.csv")?;
            binpick::plot::write_trace_png(&dir.join("slip.png"), recorded)?;
            println!("  physics trace: {} steps -> {}", recorded.rows.len(), dir.display());
        }
        let mut contacts = rig.borrow().contacts.clone();
        contacts.sort();
        contacts.dedup();
        for contact in contacts {
            println!("  {} touched object {} ({})", contact.link, contact.label, name(contact.label));
        }
    }
    Ok(())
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
        Command::Ik { pose, frame, near_deg, config } => ik(&pose, frame, near_deg.as_deref(), config.as_deref())?,
        Command::Plan { grasp, config, scene, trace, out } => {
            plan(&grasp, config.as_deref(), scene.as_deref(), trace.as_deref(), &out)?
        }
        Command::Scan { pick, scene, out } => scan(&pick, scene.as_deref(), &out)?,
        Command::Render { cloud, out, colour, unit, size } => {
            let points = binpick::geometry::ply::read_cloud(&cloud, unit)?;
            let out = out.unwrap_or_else(|| cloud.with_extension("png"));
            render_cloud_png(&out, &points, colour, [size[0], size[1]])?;
            println!("{} points -> {}", points.len(), out.display());
        }
        Command::Scene { pick, out, .. } => {
            let (_, scene) = pick.generate()?;
            let yaml = yaml_serde::to_string(&scene.state)?;
            match out {
                Some(path) => std::fs::write(&path, yaml).with_context(|| format!("writing {}", path.display()))?,
                None => print!("{yaml}"),
            }
        }
        Command::Trials(options) => print!("{}", binpick::sim::campaign::run(&options)?),
        Command::Cell(options) => {
            let (stdin, mut stdout) = (std::io::stdin(), std::io::stdout());
            print!("{}", binpick::hw::real_cell::run(&options, &mut stdin.lock(), &mut stdout)?);
        }
        Command::Predict(options) => println!("{}", binpick::grasp::predict_cli::run(&options)?),
        Command::Assets(AssetsCommand::Import(options)) => print!("{}", binpick::assets::import::run(&options)?),
        Command::Assets(AssetsCommand::Robot(options)) => print!("{}", binpick::robot::description::run(&options)?),
        Command::Annotate(options) => print!("{}", binpick::grasp::annotate::run(&options)?),
        Command::Dataset(command) => print!("{}", binpick::app::dataset::run(&command)?),
        Command::Train(options) => {
            let history = binpick::granet::train::run(&options)?;
            println!("trained {} epochs; model in {}", history.len(), options.out.display());
        }
        Command::Eval(options) => {
            let report = binpick::grasp::eval::run::run(&options)?;
            print!("{}", binpick::grasp::eval::report::markdown(&report));
            println!("\nwrote {}/table.md, table.json, scenes.jsonl", options.out.display());
        }
    }
    Ok(())
}
