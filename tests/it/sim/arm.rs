//! The simulated arm: its links are kinematic bodies that push what they touch, and the
//! contacts are reported; an arm that stays clear touches nothing.

use binpick::assets::{ObjectLibrary, ObjectModel};
use binpick::config::{CellConfig, load_cell};
use binpick::geometry::PoseSpec;
use binpick::robot::ik::Ur5;
use binpick::robot::model::RobotModel;
use binpick::sim::CellWorld;
use binpick::sim::arm::SimArm;
use nalgebra::{Isometry3, Point3};

/// The default cell with a soup can standing at `xy` on the bin floor, settled.
struct CanInBin {
    cell: CellConfig,
    model: RobotModel,
    world: CellWorld,
    can: ObjectModel,
    label: u32,
    start: Point3<f64>,
    home: [f64; 6],
}

impl CanInBin {
    fn new(xy: [f64; 2]) -> Self {
        let cell = load_cell(None).unwrap();
        let library = ObjectLibrary::load(&cell.objects).unwrap();
        let model = RobotModel::from_cell(&cell).unwrap();
        let mut world = CellWorld::new(&cell);
        let can = library.model("ycb-005_tomato_soup_can").unwrap();
        let floor = cell.bin.inner_box().0.z;
        let label = world.add_object(&can, &Isometry3::translation(xy[0], xy[1], floor + 0.06)).unwrap();
        world.settle();
        let start = world.object_position(label).unwrap();
        let home = cell.robot.home_deg.map(f64::to_radians);
        Self { cell, model, world, can, label, start, home }
    }

    fn moved(&self) -> f64 {
        (self.world.object_position(self.label).unwrap() - self.start).norm()
    }
}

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

/// Lowers `tool0` straight down over the can from 35 cm to `lowest` in 1 mm steps (IK at each,
/// so only the wrist comes near the can) and returns every contact seen.
fn descend_over_can(f: &mut CanInBin, lowest: f64) -> Vec<binpick::sim::arm::ArmContact> {
    let ur5 = Ur5::new(f.model.joint_range());
    let [x, y] = [f.start.x, f.start.y];
    let mut q = elbow_up(&f.model, &ur5, &down([x, y, 0.35]), &f.home);
    let mut arm = SimArm::attach(&mut f.world, &f.model, &q).unwrap();
    let mut contacts = Vec::new();
    let mut z = 0.35;
    while z > lowest {
        z = (z - 0.001).max(lowest);
        q = ur5.best(&down([x, y, z]), &q).unwrap();
        arm.move_to(&mut f.world, &f.model, &q);
        f.world.step();
        contacts.extend(arm.contacts(&f.world));
    }
    contacts
}

#[test]
fn a_link_moving_into_an_object_pushes_it_and_reports_the_contact() {
    let mut clear = CanInBin::new([0.5, 0.0]);
    let top = clear.start.z + clear.can.info.size[2] / 2.0;
    let contacts = descend_over_can(&mut clear, top + 0.03);
    assert!(contacts.is_empty() && clear.moved() < 1e-3, "3 cm above the can: {contacts:?}");
    // tool0 2 cm below the top of the can: the wrist must hit it and push it.
    let mut hit = CanInBin::new([0.5, 0.0]);
    let contacts = descend_over_can(&mut hit, top - 0.02);
    assert!(contacts.iter().any(|c| c.label == hit.label && c.link.starts_with("wrist")), "{contacts:?}");
    assert!(hit.moved() > 0.005, "the can moved only {} m", hit.moved());
}

#[test]
fn an_arm_clear_of_the_objects_touches_nothing() {
    let mut f = CanInBin::new([0.5, 0.0]);
    let mut arm = SimArm::attach(&mut f.world, &f.model, &f.home).unwrap();
    for k in 0..200 {
        let mut q = f.home;
        q[0] += 0.3 * (k as f64 / 200.0); // pan a little, far above the bin
        arm.move_to(&mut f.world, &f.model, &q);
        f.world.step();
        assert!(arm.contacts(&f.world).is_empty(), "{:?}", arm.contacts(&f.world));
    }
    assert!(f.moved() < 1e-3);
}

#[test]
fn following_a_planned_pick_clear_of_the_objects_touches_none_and_ends_home() {
    // A top-down grasp at the bin centre, with the only object in a far corner of the bin.
    let mut f = CanInBin::new([0.65, 0.11]);
    let planner = binpick::robot::plan::PickPlanner::new(&f.cell).unwrap();
    let floor = f.cell.bin.inner_box().0.z;
    let grasp = PoseSpec { xyz: [0.5, 0.0, floor + 0.05], rpy_deg: [180.0, 0.0, 0.0] }.isometry();
    let plan = planner.plan(&grasp, &f.home).unwrap();
    let mut arm = SimArm::attach(&mut f.world, &f.model, &f.home).unwrap();
    let contacts =
        arm.follow(&mut f.world, &f.model, &plan.trajectory, [0.0, plan.trajectory.duration()], None, None, None);
    assert!(contacts.is_empty() && f.moved() < 2e-3, "{contacts:?}");
    let end = arm.configuration();
    assert!(end.iter().zip(&f.home).all(|(a, b)| (a - b).abs() < 1e-9), "ended at {end:?}");
}

#[test]
fn a_planned_pick_carries_a_can_from_the_bin_to_the_drop_zone() {
    use binpick::cell::{ObjectStatus, execute_pick};
    use binpick::robot::plan::PickPlanner;
    use binpick::sim::gripper::GripperSpec;
    use binpick::sim::rig::SimRig;
    let f = CanInBin::new([0.5, 0.0]);
    let top = f.start.z + f.can.info.size[2] / 2.0;
    // Top-down, the pads' centre 2.5 cm below the rim of the can.
    let grasp = PoseSpec { xyz: [f.start.x, f.start.y, top - 0.025], rpy_deg: [180.0, 0.0, 0.0] }.isometry();
    let plan = PickPlanner::new(&f.cell).unwrap().plan(&grasp, &f.home).unwrap();
    let spec = GripperSpec::from_cell(&f.cell).unwrap();
    let (rig, mut arm, mut gripper) = SimRig::new(f.world, f.model, &f.home, spec).unwrap().into_ports();
    let run = execute_pick(&mut arm, &mut gripper, &plan).unwrap();
    let diameter = f.can.info.size[0].min(f.can.info.size[1]);
    let closed = run.at_grasp;
    assert!(closed.object == ObjectStatus::Holding && (closed.opening - diameter).abs() < 0.005, "{closed:?}");
    assert!(run.carried(), "the can was lost on the way: {run:?}");
    let mut rig = rig.borrow_mut();
    for _ in 0..200 {
        rig.world.step();
    }
    let end = rig.world.object_position(f.label).unwrap();
    let zone = &f.cell.drop_zone;
    for axis in 0..2 {
        assert!((end[axis] - zone.centre[axis]).abs() < zone.size[axis] / 2.0, "the can came down at {end}");
    }
    assert!(end.z < f.cell.table.top_z + 0.1, "the can did not fall: {end}");
}
