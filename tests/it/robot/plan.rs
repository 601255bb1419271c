//! Pick planning against the shipped cell: a bin-centre grasp plans and its 500 Hz trajectory
//! is clear and within limits and passes the pre-grasp, grasp and lift poses; configurations in
//! a wall collide and beside it do not; unreachable and wall-hitting grasps are rejected with
//! the reason; `plan_first` skips rejected grasps.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use binpick::config::{CellConfig, load_cell};
use binpick::robot::collision::Obstacle;
use binpick::robot::plan::{LIFT_HEIGHT, PRE_GRASP_BACKOFF, PickPlanner, PlanRejection, WaypointKind};

fn cell() -> CellConfig {
    load_cell(None).expect("embedded cell config")
}

fn home(cell: &CellConfig) -> [f64; 6] {
    cell.robot.home_deg.map(f64::to_radians)
}

/// TCP pointing straight down (approach -z) at a base-frame point.
fn top_down(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.3))
}

/// The bin centre, 5 cm above the inner floor.
fn bin_centre_grasp(cell: &CellConfig) -> Isometry3<f64> {
    let floor = cell.bin.isometry() * nalgebra::Point3::new(0.0, 0.0, cell.bin.floor_thickness);
    top_down(floor.x, floor.y, floor.z + 0.05)
}

/// TCP over the middle of the bin's +x wall, fingers reaching into it.
fn wall_grasp(cell: &CellConfig) -> Isometry3<f64> {
    let wall = cell.bin.isometry()
        * nalgebra::Point3::new(cell.bin.inner_size[0] / 2.0 + cell.bin.wall_thickness / 2.0, 0.0, 0.10);
    top_down(wall.x, wall.y, wall.z)
}

#[test]
fn bin_centre_grasp_plans_a_clear_trajectory_through_its_poses() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let grasp = bin_centre_grasp(&cell);
    let plan = planner.plan(&grasp, &home(&cell)).unwrap_or_else(|r| panic!("rejected: {r}"));
    assert_eq!(plan.stops.len(), 2);
    assert_eq!(plan.kinds[plan.stops[0]], WaypointKind::Grasp);
    assert_eq!(plan.kinds[plan.stops[1]], WaypointKind::Drop);

    let samples = plan.trajectory.sample(500.0).unwrap();
    assert!(samples.len() > 500, "{} samples", samples.len());
    for s in &samples {
        planner.model().check_limits(&s.q).unwrap_or_else(|e| panic!("t = {:.3}: {e}", s.t));
        if let Some(contact) = planner.collision().collides(&s.q) {
            panic!("t = {:.3}: {contact}", s.t);
        }
    }
    let approach = grasp.rotation * Vector3::z();
    let expected = [
        (WaypointKind::PreGrasp, grasp.translation.vector - PRE_GRASP_BACKOFF * approach),
        (WaypointKind::Grasp, grasp.translation.vector),
        (WaypointKind::Lifted, grasp.translation.vector + LIFT_HEIGHT * Vector3::z()),
    ];
    for (kind, position) in expected {
        let t = plan.time_of(kind).unwrap();
        let tcp = planner.model().tcp(&plan.trajectory.state_at(t).0);
        let error = (tcp.translation.vector - position).norm();
        assert!(error < 1e-3, "{kind} at t = {t:.3}: TCP {error:.4} m off");
        assert!(tcp.rotation.angle_to(&grasp.rotation) < 1e-3, "{kind}: orientation differs");
    }
    // The straight approach: halfway in time between pre-grasp and grasp the TCP is on the line.
    let (t0, t1) = (plan.time_of(WaypointKind::PreGrasp).unwrap(), plan.time_of(WaypointKind::Grasp).unwrap());
    let mid = planner.model().tcp(&plan.trajectory.state_at((t0 + t1) / 2.0).0).translation.vector;
    let off_line = (mid - grasp.translation.vector).cross(&approach).norm();
    assert!(off_line < 1e-3, "approach leaves the line by {off_line:.4} m");
}

#[test]
fn gripper_in_a_bin_wall_collides_and_beside_it_does_not() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    // Arm poses like a real pick's: the IK solutions nearest the bin-centre grasp's.
    let plan = planner.plan(&bin_centre_grasp(&cell), &home(&cell)).unwrap();
    let near = plan.waypoints[plan.stops[0]];
    let ur5 = binpick::robot::ik::Ur5::new(planner.model().joint_range());
    let solve = |tcp: &Isometry3<f64>| {
        let solutions = ur5.inverse(&(tcp * planner.model().flange_to_tcp().inverse()), &near);
        let travel = |q: &[f64; 6]| q.iter().zip(&near).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        *solutions.as_slice().iter().min_by(|a, b| travel(a).total_cmp(&travel(b))).expect("reachable")
    };
    let in_wall = solve(&wall_grasp(&cell));
    let contact = planner.collision().collides(&in_wall).expect("fingers in the wall collide");
    assert_eq!(contact.obstacle, Obstacle::BinWall("+x"), "{contact}");
    assert!(contact.link.starts_with("gripper"), "{contact}");
    let beside = solve(&(Isometry3::translation(-0.07, 0.0, 0.0) * wall_grasp(&cell)));
    assert_eq!(planner.collision().collides(&beside), None);
}

#[test]
fn unreachable_grasp_has_no_ik() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let rejection = planner.plan(&top_down(2.0, 0.0, 0.3), &home(&cell)).unwrap_err();
    assert!(matches!(rejection, PlanRejection::NoIk { waypoint: WaypointKind::PreGrasp }), "{rejection}");
    assert_eq!(rejection.to_string(), "no joint solution within the limits reaches the pre-grasp pose");
}

#[test]
fn grasp_with_fingers_in_a_wall_is_rejected_naming_the_wall() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let rejection = planner.plan(&wall_grasp(&cell), &home(&cell)).unwrap_err();
    match &rejection {
        PlanRejection::Collision { link, obstacle, .. } => {
            assert_eq!(*obstacle, Obstacle::BinWall("+x"), "{rejection}");
            assert!(link.starts_with("gripper"), "{rejection}");
        }
        other => panic!("expected a collision, got: {other}"),
    }
    assert!(rejection.to_string().contains("collides with the bin wall +x"), "{rejection}");
}

#[test]
fn plan_first_skips_rejected_grasps_and_keeps_their_reasons() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let grasps = [top_down(2.0, 0.0, 0.3), wall_grasp(&cell), bin_centre_grasp(&cell)];
    let picked = planner.plan_first(&grasps, &home(&cell)).unwrap();
    assert_eq!(picked.index, 2);
    let reasons: Vec<usize> = picked.rejected.iter().map(|(i, _)| *i).collect();
    assert_eq!(reasons, [0, 1]);
    assert!(matches!(picked.rejected[0].1, PlanRejection::NoIk { .. }));
    assert!(matches!(picked.rejected[1].1, PlanRejection::Collision { .. }));
    let none = planner.plan_first(&grasps[..2], &home(&cell)).unwrap_err();
    assert_eq!(none.len(), 2);
}

/// A box of half extents `half` held between the fingers, centred on the TCP: 8 corners in the
/// TCP frame (z along the approach, so +z reaches past the fingertips into the bin).
fn held_box(half: [f64; 3], centre_z: f64) -> Vec<Vec<nalgebra::Point3<f64>>> {
    let centre = Isometry3::translation(0.0, 0.0, centre_z);
    vec![binpick::geometry::shapes::box_corners(&Vector3::from(half), &centre).to_vec()]
}

#[test]
fn a_held_object_is_checked_from_the_grasp_to_the_release() {
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let grasp = bin_centre_grasp(&cell);
    // A 5 cm cube between the fingers rides along and clears the cell.
    let small = planner.collision().hold(&held_box([0.025; 3], 0.0)).unwrap();
    planner.plan_holding(&grasp, &home(&cell), Some(&small)).unwrap();
    // A 30 cm pole reaching from the TCP down past the fingertips would stand in the bin
    // floor as soon as it is held: rejected, blaming the held object.
    let pole = planner.collision().hold(&held_box([0.02, 0.02, 0.15], 0.15)).unwrap();
    match planner.plan_holding(&grasp, &home(&cell), Some(&pole)) {
        Err(PlanRejection::Collision { link, .. }) => assert_eq!(link, "held object"),
        other => panic!("expected the held pole to collide, got {other:?}"),
    }
    // Without it the same grasp plans: the pole is what was checked.
    planner.plan(&grasp, &home(&cell)).unwrap();
}

#[test]
fn planned_picks_in_a_generated_scene_keep_every_link_out_of_the_bin_walls() {
    use binpick::assets::ObjectLibrary;
    use binpick::robot::model::RobotModel;
    use binpick::scene::SceneSet;
    use binpick::sim::settle::generate;
    let cell = cell();
    let planner = PickPlanner::new(&cell).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let set = SceneSet::load(&binpick::config::project_file("scenes/seen.yaml")).unwrap();
    let scene = generate(&cell, &library, &set.find(None, 0).unwrap()).unwrap();
    // Independently of the planner's checker: no vertex of any link piece inside a wall slab.
    let bin = cell.bin.isometry();
    let slabs = cell.bin.slabs();
    let inside_wall = |p: &nalgebra::Point3<f64>| {
        let local = bin.inverse_transform_point(p);
        slabs.iter().skip(1).any(|(half, centre)| (local - centre).iter().zip(half.iter()).all(|(d, h)| d.abs() < *h))
    };
    let mut planned = 0;
    for object in &scene.state.objects {
        // Top-down over each object, 3 cm below its highest point.
        let top = object.pose.xyz[2] + library.get(&object.id).unwrap().size.iter().cloned().fold(0.0, f64::max) / 2.0;
        let grasp = top_down(object.pose.xyz[0], object.pose.xyz[1], top - 0.03);
        let Ok(plan) = planner.plan(&grasp, &home(&cell)) else { continue };
        planned += 1;
        for sample in plan.trajectory.sample(500.0).unwrap() {
            let poses = model.link_poses(&sample.q);
            for link in model.collisions() {
                for point in link.pieces.iter().flatten() {
                    let p = poses[link.index] * point.cast::<f64>();
                    assert!(!inside_wall(&p), "{} at t {:.3} s: {p} inside a bin wall", link.link, sample.t);
                }
            }
        }
    }
    assert!(planned >= 2, "only {planned} of {} objects got a plan", scene.state.objects.len());
}
