//! The simulated arm: its links are kinematic bodies that push what they touch, and the
//! contacts are reported; an arm that stays clear touches nothing.

use binpick::assets::ObjectLibrary;
use binpick::config::load_cell;
use binpick::geometry::PoseSpec;
use binpick::robot::ik::Ur5;
use binpick::robot::model::RobotModel;
use binpick::sim::CellWorld;
use binpick::sim::arm::SimArm;
use nalgebra::Isometry3;

/// `tool0` pointing straight down at `xyz`.
fn down(xyz: [f64; 3]) -> Isometry3<f64> {
    PoseSpec { xyz, rpy_deg: [180.0, 0.0, 0.0] }.isometry()
}

/// The solution with the elbow highest: the arm reaches over the bin, not through it.
fn elbow_up(model: &RobotModel, ur5: &Ur5, tool0: &Isometry3<f64>, near: &[f64; 6]) -> [f64; 6] {
    let forearm = model.link_names().position(|n| n == "forearm_link").unwrap();
    let solutions = ur5.inverse(tool0, near);
    let height = |q: &[f64; 6]| model.link_poses(q)[forearm].translation.z;
    *solutions.as_slice().iter().max_by(|a, b| height(a).total_cmp(&height(b))).unwrap()
}

#[test]
fn a_link_moving_into_an_object_pushes_it_and_reports_the_contact() {
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    let ur5 = Ur5::new(model.joint_range());
    let mut world = CellWorld::new(&cell);
    let floor = cell.bin.inner_box().0.z;
    let can = library.model("ycb-005_tomato_soup_can").unwrap();
    let label = world.add_object(&can, &Isometry3::translation(0.5, 0.0, floor + 0.06)).unwrap();
    world.settle();
    let before = world.object_position(label).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let top = before.z + can.info.size[2] / 2.0;
    let contacts_descending_to = |world: &mut CellWorld, lowest: f64| {
        // Straight down from 35 cm in 1 mm steps, IK at each: only the wrist comes near the can.
        let mut q = elbow_up(&model, &ur5, &down([0.5, 0.0, 0.35]), &home);
        let mut arm = SimArm::attach(world, &model, &q).unwrap();
        let mut contacts = Vec::new();
        let mut z = 0.35;
        while z > lowest {
            z = (z - 0.001).max(lowest);
            q = ur5.best(&down([0.5, 0.0, z]), &q).unwrap();
            arm.move_to(world, &model, &q);
            world.step();
            contacts.extend(arm.contacts(world));
        }
        contacts
    };
    let mut clear_world = CellWorld::new(&cell);
    let clear_label = clear_world.add_object(&can, &Isometry3::translation(0.5, 0.0, floor + 0.06)).unwrap();
    clear_world.settle();
    let clear = contacts_descending_to(&mut clear_world, top + 0.03);
    assert!(clear.is_empty(), "3 cm above the can: {clear:?}");
    assert!((clear_world.object_position(clear_label).unwrap() - before).norm() < 1e-3);
    // tool0 2 cm below the top of the can: the wrist must hit it.
    let contacts = contacts_descending_to(&mut world, top - 0.02);
    assert!(contacts.iter().any(|c| c.label == label && c.link.starts_with("wrist")), "{contacts:?}");
    let after = world.object_position(label).unwrap();
    assert!((after - before).norm() > 0.005, "the can did not move: {before} -> {after}");
}

#[test]
fn an_arm_clear_of_the_objects_touches_nothing() {
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    let mut world = CellWorld::new(&cell);
    let floor = cell.bin.inner_box().0.z;
    let can = library.model("ycb-005_tomato_soup_can").unwrap();
    let label = world.add_object(&can, &Isometry3::translation(0.5, 0.0, floor + 0.06)).unwrap();
    world.settle();
    let before = world.object_position(label).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let mut arm = SimArm::attach(&mut world, &model, &home).unwrap();
    for k in 0..200 {
        let mut q = home;
        q[0] += 0.3 * (k as f64 / 200.0); // pan a little, far above the bin
        arm.move_to(&mut world, &model, &q);
        world.step();
        assert!(arm.contacts(&world).is_empty(), "{:?}", arm.contacts(&world));
    }
    assert!((world.object_position(label).unwrap() - before).norm() < 1e-3);
}

#[test]
fn following_a_planned_pick_clear_of_the_objects_touches_none_and_ends_home() {
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    let planner = binpick::robot::plan::PickPlanner::new(&cell).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    // A top-down grasp at the bin centre, with the only object in a far corner of the bin.
    let floor = cell.bin.inner_box().0.z;
    let plan = planner
        .plan(&PoseSpec { xyz: [0.5, 0.0, floor + 0.05], rpy_deg: [180.0, 0.0, 0.0] }.isometry(), &home)
        .unwrap();
    let mut world = CellWorld::new(&cell);
    let can = library.model("ycb-005_tomato_soup_can").unwrap();
    let label = world.add_object(&can, &Isometry3::translation(0.65, 0.11, floor + 0.06)).unwrap();
    world.settle();
    let before = world.object_position(label).unwrap();
    let mut arm = SimArm::attach(&mut world, &model, &home).unwrap();
    let duration = plan.trajectory.duration();
    let contacts = arm.follow(&mut world, &model, &plan.trajectory, 0.0, duration);
    assert!(contacts.is_empty(), "{contacts:?}");
    assert!((world.object_position(label).unwrap() - before).norm() < 2e-3);
    let end = arm.configuration();
    assert!(end.iter().zip(&home).all(|(a, b)| (a - b).abs() < 1e-9), "ended at {end:?}");
}
