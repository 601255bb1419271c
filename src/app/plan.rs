//! `binpick plan`: a collision-checked, timed pick from home for one grasp, its trajectory
//! and plot, optionally the simulated arm running it in a saved scene, and optionally a Rerun
//! recording of it.

use std::path::Path;

use super::Error;
use super::recording::Recording;
use crate::assets::ObjectLibrary;
use crate::cell::observer::{CellStep, ObservedAttempt, ObservedObject};
use crate::plot::TrajectoryPlot;
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;
use crate::sim::Scene;

/// Plans a pick from home for one grasp, writes its trajectory and prints the outcome; with
/// `rerun`, records it there.
pub fn plan(
    grasp: &[f64],
    config: Option<&Path>,
    scene: Option<&Path>,
    trace: Option<&Path>,
    rerun: Option<&Path>,
    out: &Path,
) -> Result<(), Error> {
    use crate::robot::plan::PickPlanner;
    // Opened first: a build without Rerun, or a file that cannot be made, stops before planning.
    let recording = Recording::open(rerun, "binpick plan")?;
    let observer = recording.observer();
    let cell = crate::config::load_cell(config)?;
    let planner = PickPlanner::new(&cell)?;
    observer.cell(&cell, planner.model());
    let home = cell.robot.home_deg.map(f64::to_radians);
    let plan = planner.plan(&super::ik::pose_arg(grasp), &home).map_err(Error::Rejected)?;
    std::fs::create_dir_all(out).map_err(|source| Error::Create { path: out.into(), source })?;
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
    let mut steps = Vec::new();
    let mut summary = format!("planned: {:.3} s from home to the grasp, the drop and back", plan.trajectory.duration());
    if let Some(path) = scene {
        let library = ObjectLibrary::load(&cell.objects)?;
        let scene = Scene::restore(&cell, &library, crate::config::load(path)?)?;
        let objects: Vec<ObservedObject> = (scene.state.objects.iter())
            .filter_map(|o| Some(ObservedObject { label: o.label, id: &o.id, mesh: &scene.models.get(&o.label)?.mesh }))
            .collect();
        observer.scene(&objects);
        let model = crate::robot::model::RobotModel::from_cell(&cell)?;
        let spec = crate::sim::gripper::GripperSpec::from_cell(&cell)?;
        let mut rig = crate::sim::rig::SimRig::new(scene.world, model, &home, spec)?;
        if trace.is_some() {
            rig = rig.with_trace();
        }
        if let Some(rate) = observer.step_rate() {
            rig = rig.with_steps(rate);
        }
        let (rig, mut arm, mut gripper) = rig.into_ports();
        // The cell as the pick starts: the first step of the recording.
        rig.borrow_mut().record_step_now();
        let run = crate::cell::execute_pick(&mut arm, &mut gripper, &plan)?;
        steps = rig.borrow_mut().take_steps();
        let carried = if run.carried() { "carried to the drop" } else { "not carried to the drop" };
        summary = format!("simulated in {}: {carried}", path.display());
        let name = |label: u32| scene.state.objects.iter().find(|o| o.label == label).map_or("?", |o| o.id.as_str());
        println!("simulated in {}:", path.display());
        println!("  gripper at the grasp: {:?}, opening {:.1} mm", run.at_grasp.object, run.at_grasp.opening * 1e3);
        println!("  carried to the drop: {}", if run.carried() { "yes" } else { "no" });
        if let (Some(dir), Some(recorded)) = (trace, rig.borrow().trace.as_ref()) {
            recorded.write_csv(dir, "trace.csv")?;
            crate::plot::write_trace_png(&dir.join("slip.png"), recorded)?;
            println!("  physics trace: {} steps -> {}", recorded.rows.len(), dir.display());
        }
        let mut contacts = rig.borrow().contacts.clone();
        contacts.sort();
        contacts.dedup();
        for contact in contacts {
            println!("  {} touched object {} ({})", contact.link, contact.label, name(contact.label));
        }
    } else if let Some(rate) = observer.step_rate() {
        // Nothing simulated: the arm along the plan, gripper open, for the recording.
        steps = planned_steps(planner.model(), &plan.trajectory, rate, cell.gripper.stroke);
    }
    observer.attempt(&ObservedAttempt {
        timeline: "plan",
        summary: &summary,
        capture: None,
        candidates: &[],
        chosen: None,
        trajectory: Some(&plan.trajectory),
        steps: &steps,
    });
    if let Some(path) = recording.finish()? {
        println!("Rerun recording: {} (open it with `rerun {}`)", path.display(), path.display());
    }
    Ok(())
}

/// The arm at `rate` samples per second along `trajectory`, the gripper `opening` apart.
fn planned_steps(model: &RobotModel, trajectory: &TimedTrajectory, rate: f64, opening: f64) -> Vec<CellStep> {
    let duration = trajectory.duration();
    let samples = (duration * rate).ceil().max(1.0) as usize;
    (0..=samples)
        .map(|k| {
            let t = (k as f64 / rate).min(duration);
            let (q, _, _) = trajectory.state_at(t);
            CellStep { t, q, tcp: model.tcp(&q), opening, objects: Vec::new() }
        })
        .collect()
}
