//! `binpick plan`: a collision-checked, timed pick from home for one grasp, its trajectory
//! and plot, and optionally the simulated arm running it in a saved scene.

use std::path::Path;

use super::Error;
use crate::assets::ObjectLibrary;
use crate::plot::TrajectoryPlot;
use crate::sim::Scene;

/// Plans a pick from home for one grasp, writes its trajectory and prints the outcome.
pub fn plan(
    grasp: &[f64],
    config: Option<&Path>,
    scene: Option<&Path>,
    trace: Option<&Path>,
    out: &Path,
) -> Result<(), Error> {
    use crate::robot::plan::PickPlanner;
    let cell = crate::config::load_cell(config)?;
    let planner = PickPlanner::new(&cell)?;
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
    if let Some(path) = scene {
        let library = ObjectLibrary::load(&cell.objects)?;
        let scene = Scene::restore(&cell, &library, crate::config::load(path)?)?;
        let model = crate::robot::model::RobotModel::from_cell(&cell)?;
        let spec = crate::sim::gripper::GripperSpec::from_cell(&cell)?;
        let mut rig = crate::sim::rig::SimRig::new(scene.world, model, &home, spec)?;
        if trace.is_some() {
            rig = rig.with_trace();
        }
        let (rig, mut arm, mut gripper) = rig.into_ports();
        let run = crate::cell::execute_pick(&mut arm, &mut gripper, &plan)?;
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
    }
    Ok(())
}
