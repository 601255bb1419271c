//! The simulated gripper pinned against closed-form physics, on both sides of each threshold,
//! so that no later change can make the simulation easier (or harder) than physics.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use super::*;
use crate::assets::ObjectModel;
use crate::config::load_cell;
use crate::sim::settle::tests::box_library;

const G: f64 = 9.81;

fn spec() -> GripperSpec {
    GripperSpec::from_cell(&load_cell(None).unwrap()).unwrap()
}

/// A top-down TCP (approach -z, fingers closing along base y) at `p`.
fn down_at(p: Point3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(p.coords.into(), UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0))
}

/// Steps the world `steps` times with the TCP held at `tcp`.
fn step_still(world: &mut CellWorld, gripper: &mut SimGripper, tcp: &Isometry3<f64>, steps: usize) {
    for _ in 0..steps {
        gripper.move_tcp(world, tcp);
        world.step();
        gripper.update(world);
    }
}

/// A solid box of half extents `half` (x, y, z) and `mass`.
fn cuboid(half: [f32; 3], mass: f64) -> ObjectModel {
    let (_dir, library) = box_library(1);
    let mut model = library.model("box-0").unwrap();
    let [x, y, z] = half;
    model.convex_pieces = vec![
        [-1.0f32, 1.0]
            .iter()
            .flat_map(|&i| {
                [-1.0f32, 1.0].iter().flat_map(move |&j| [-1.0f32, 1.0].map(move |k| Point3::new(i * x, j * y, k * z)))
            })
            .collect(),
    ];
    model.info.mass = mass;
    model
}

/// A box settled on the bin floor, and the gripper closed on it with the TCP `above` its centre
/// (m) and `along` it in base x (m): the world, the gripper, the box's label.
struct Held {
    world: CellWorld,
    gripper: SimGripper,
    label: u32,
    tcp: Isometry3<f64>,
}

fn hold(model: &ObjectModel, spec: GripperSpec, above: f64, along: f64) -> Held {
    let cell = load_cell(None).unwrap();
    let mut world = CellWorld::new(&cell);
    let floor = cell.bin.inner_box().0.z;
    let half_z = model.convex_pieces[0].iter().map(|p| p.z as f64).fold(0.0, f64::max);
    let label = world.add_object(model, &Isometry3::translation(0.5, 0.0, floor + half_z + 1e-3)).unwrap();
    world.settle();
    let centre = world.object_position(label).unwrap();
    let tcp = down_at(centre + Vector3::new(along, 0.0, above));
    let mut gripper = SimGripper::attach(&mut world, &tcp, spec).unwrap();
    gripper.close(&mut world);
    for step in 0..400 {
        gripper.move_tcp(&mut world, &tcp);
        world.step();
        if gripper.update(&mut world) != ObjectStatus::Moving && step > 10 {
            break;
        }
    }
    assert_eq!(gripper.status(), ObjectStatus::Holding, "the fingers stop on the box");
    assert!(gripper.grip.is_some(), "both pads' faces meet the box");
    Held { world, gripper, label, tcp }
}

impl Held {
    /// The box in the TCP frame.
    fn in_tcp(&self) -> Isometry3<f64> {
        self.gripper.tcp().inverse() * self.world.object_pose(self.label).unwrap()
    }

    /// Lifts at constant upward acceleration `a` for `seconds`, slows down at `a` as long,
    /// then holds still for 0.2 s; returns how far the box moved (m) and turned (rad) in the TCP
    /// frame. (Slowing down asks less of the grip than speeding up: `m (g - a)`.)
    fn lift(&mut self, a: f64, seconds: f64) -> (f64, f64) {
        let before = self.in_tcp();
        let dt = self.world.time_step();
        let start = self.tcp;
        let (steps, hold) = ((seconds / dt).round() as usize, (0.2 / dt).round() as usize);
        let height = |t: f64| {
            let t = t.min(2.0 * seconds);
            if t <= seconds { 0.5 * a * t * t } else { a * seconds * seconds - 0.5 * a * (2.0 * seconds - t).powi(2) }
        };
        for k in 1..=2 * steps + hold {
            let mut tcp = start;
            tcp.translation.vector.z += height(k as f64 * dt);
            self.tcp = tcp;
            self.gripper.move_tcp(&mut self.world, &tcp);
            self.world.step();
            self.gripper.update(&mut self.world);
        }
        let d = before.inverse() * self.in_tcp();
        (d.translation.vector.norm(), d.rotation.angle())
    }
}

#[test]
fn closing_on_nothing_meets_in_the_middle_and_opens_again() {
    let cell = load_cell(None).unwrap();
    let mut world = CellWorld::new(&cell);
    let tcp = down_at(Point3::new(0.5, 0.0, 0.4));
    let mut gripper = SimGripper::attach(&mut world, &tcp, spec()).unwrap();
    assert!((gripper.opening() - 0.085).abs() < 1e-9);
    let run = |world: &mut CellWorld, gripper: &mut SimGripper| {
        for step in 0..400 {
            gripper.move_tcp(world, &tcp);
            world.step();
            if gripper.update(world) != ObjectStatus::Moving && step > 10 {
                break;
            }
        }
    };
    gripper.close(&mut world);
    run(&mut world, &mut gripper);
    assert_eq!(gripper.status(), ObjectStatus::AtPosition);
    assert!(gripper.opening() < 1e-9);
    gripper.open(&mut world);
    run(&mut world, &mut gripper);
    assert_eq!(gripper.status(), ObjectStatus::AtPosition);
    assert!((gripper.opening() - 0.085).abs() < 1e-9);
}

#[test]
fn the_fingers_close_symmetrically_about_the_tcp_onto_an_off_centre_box() {
    // The box sits 15 mm to one side of the TCP: the first finger to arrive pushes it until the
    // other meets it, centred between them, as the 2F-85's coupled linkage does.
    let model = cuboid([0.02, 0.02, 0.015], 0.1);
    let cell = load_cell(None).unwrap();
    let mut world = CellWorld::new(&cell);
    let floor = cell.bin.inner_box().0.z;
    let label = world.add_object(&model, &Isometry3::translation(0.5, 0.015, floor + 0.016)).unwrap();
    world.settle();
    let centre = world.object_position(label).unwrap();
    let tcp = down_at(Point3::new(0.5, 0.0, centre.z + 0.005));
    let mut gripper = SimGripper::attach(&mut world, &tcp, spec()).unwrap();
    gripper.close(&mut world);
    step_still(&mut world, &mut gripper, &tcp, 300);
    assert_eq!(gripper.status(), ObjectStatus::Holding);
    assert!((gripper.opening() - 0.04).abs() < 2e-3, "closed on the 4 cm box at {}", gripper.opening());
    let moved = world.object_position(label).unwrap();
    assert!(moved.y.abs() < 2e-3, "the box was pushed to the middle: y = {}", moved.y);
}

/// Slip threshold of a box lifted at `a`: `m (g + a) = 2 mu F`.
#[test]
fn a_held_box_slips_exactly_when_its_weight_and_inertia_exceed_twice_mu_f() {
    let spec = spec();
    let mu = spec.geometry.pad_friction;
    for (mass, a) in [(4.0, 2.0), (1.5, 5.0)] {
        let threshold = mass * (G + a) / (2.0 * mu);
        let model = cuboid([0.02, 0.03, 0.015], mass);
        let mut strong = hold(&model, GripperSpec { force: 1.1 * threshold, ..spec }, 0.005, 0.0);
        let (slip, _) = strong.lift(a, 0.3);
        assert!(slip < 1e-3, "{mass} kg at {a} m/s^2 slipped {slip} m from {:.1} N", 1.1 * threshold);
        let mut weak = hold(&model, GripperSpec { force: 0.9 * threshold, ..spec }, 0.005, 0.0);
        let (slip, _) = weak.lift(a, 0.3);
        assert!(slip > 5e-3, "{mass} kg at {a} m/s^2 held (slip {slip} m) by {:.1} N", 0.9 * threshold);
    }
}

/// Mean distance from the centre of an `a` x `b` rectangle: the torsion arm of a flat pad
/// pressed evenly on it.
fn rectangle_mean_radius(a: f64, b: f64) -> f64 {
    let n = 400;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (((i as f64 + 0.5) / n as f64 - 0.5) * a, ((j as f64 + 0.5) / n as f64 - 0.5) * b);
            sum += (x * x + y * y).sqrt();
        }
    }
    sum / (n * n) as f64
}

/// A bar held off its centre of mass: it turns about the closing line exactly when
/// `m g d` exceeds the two pads' torsional friction `2 mu F r`, with `r` the mean radius of
/// the flat contact.
#[test]
fn a_bar_held_off_its_centre_turns_exactly_when_gravity_beats_torsional_friction() {
    let spec = GripperSpec { force: 20.0, ..spec() };
    let (mass, half) = (0.5, [0.1f32, 0.02, 0.01]);
    let model = cuboid(half, mass);
    // The TCP 3 mm above the bar's centre: the pads, from the fingertips 1 cm past the TCP,
    // cover the bar's side from 7 mm below its centre to its top edge.
    let above = 0.003;
    let pad = &spec.geometry.pad;
    let tip = spec.geometry.fingertip_past_tcp;
    let covered = (half[2] as f64).min(pad.length - tip - above) + (tip - above).min(half[2] as f64);
    let r = rectangle_mean_radius(spec.geometry.finger_size[0], covered);
    let mu = spec.geometry.pad_friction;
    let threshold = 2.0 * mu * spec.force * r / (mass * G);
    for (d, turns) in [(0.9 * threshold, false), (1.1 * threshold, true)] {
        let mut held = hold(&model, spec, above, d);
        let (_, turn) = held.lift(0.5, 0.4);
        if turns {
            assert!(
                turn > 0.17,
                "held {:.1} mm off centre (threshold {:.1} mm) it turned only {turn} rad",
                d * 1e3,
                threshold * 1e3
            );
        } else {
            assert!(
                turn < 0.035,
                "held {:.1} mm off centre (threshold {:.1} mm) it turned {turn} rad",
                d * 1e3,
                threshold * 1e3
            );
        }
    }
}

#[test]
fn a_four_kilogram_box_slips_from_20_n_and_stays_in_235_n() {
    let model = cuboid([0.02, 0.03, 0.015], 4.0);
    let (slip, _) = hold(&model, GripperSpec { force: 20.0, ..spec() }, 0.005, 0.0).lift(1.0, 0.3);
    assert!(slip > 0.01, "a 4 kg box held by 20 N moved only {slip} m");
    let (slip, _) = hold(&model, GripperSpec { force: 235.0, ..spec() }, 0.005, 0.0).lift(1.0, 0.3);
    assert!(slip < 1e-3, "a 4 kg box held by 235 N slipped {slip} m");
}

/// Holding is monotone: a grip that holds at some force holds at every larger one up to the
/// 2F-85's 235 N, and at every larger pad friction.
#[test]
fn holding_is_monotone_in_force_and_in_friction() {
    let base = spec();
    let model = cuboid([0.1, 0.02, 0.01], 0.5);
    let holds = |force: f64, friction: f64| {
        let mut geometry = base.geometry;
        geometry.pad_friction = friction;
        let mut held = hold(&model, GripperSpec { force, geometry, ..base }, 0.003, 0.06);
        let (slip, turn) = held.lift(2.0, 0.3);
        slip < 2e-3 && turn < 0.035
    };
    let forces = [20.0, 30.0, 45.0, 60.0, 90.0, 140.0, 235.0];
    let by_force: Vec<bool> = forces.iter().map(|&f| holds(f, base.geometry.pad_friction)).collect();
    assert!(by_force.contains(&true) && by_force.contains(&false), "the range straddles the threshold: {by_force:?}");
    let first = by_force.iter().position(|&h| h).unwrap();
    assert!(by_force[first..].iter().all(|&h| h), "holding at {} N but not above: {by_force:?}", forces[first]);
    let frictions = [0.3, 0.5, 0.7, 0.9, 1.2];
    let by_friction: Vec<bool> = frictions.iter().map(|&mu| holds(30.0, mu)).collect();
    assert!(by_friction.contains(&true) && by_friction.contains(&false), "{by_friction:?}");
    let first = by_friction.iter().position(|&h| h).unwrap();
    assert!(
        by_friction[first..].iter().all(|&h| h),
        "holding at mu {} but not above: {by_friction:?}",
        frictions[first]
    );
}

#[test]
fn holding_one_object_leaves_its_neighbours_at_rest() {
    let cell = load_cell(None).unwrap();
    let (_dir, library) = box_library(3);
    let mut world = CellWorld::new(&cell);
    let floor = cell.bin.inner_box().0.z;
    let held =
        world.add_object(&library.model("box-0").unwrap(), &Isometry3::translation(0.5, 0.0, floor + 0.015)).unwrap();
    let others = [(0.6, 0.08), (0.38, -0.08)].map(|(x, y)| {
        let model = library.model("box-1").unwrap();
        world.add_object(&model, &Isometry3::translation(x, y, floor + 0.03)).unwrap()
    });
    world.settle();
    let before = others.map(|l| world.object_position(l).unwrap());
    let centre = world.object_position(held).unwrap();
    let tcp = down_at(centre + Vector3::new(0.0, 0.0, 0.005));
    let mut gripper = SimGripper::attach(&mut world, &tcp, spec()).unwrap();
    gripper.close(&mut world);
    step_still(&mut world, &mut gripper, &tcp, 400);
    assert_eq!(gripper.status(), ObjectStatus::Holding);
    for (label, start) in others.iter().zip(before) {
        let moved = (world.object_position(*label).unwrap() - start).norm();
        assert!(moved < 2e-3, "object {label} moved {moved} m while its neighbour was held");
    }
}

/// Light objects (< 200 g) grasped top-down across their narrow side at the default force, then
/// carried by the planner's own pick motion: every one reaches the drop zone.
#[test]
fn a_force_closure_grasp_of_a_light_object_never_drops_in_the_default_carry() {
    use crate::assets::ObjectLibrary;
    use crate::cell::execute_pick;
    use crate::cell::trials::Referee;
    use crate::robot::model::RobotModel;
    use crate::robot::plan::PickPlanner;
    use crate::sim::referee::SimReferee;
    use crate::sim::rig::SimRig;

    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let planner = PickPlanner::new(&cell).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let floor = cell.bin.inner_box().0.z;
    for id in ["ycb-040_large_marker", "ycb-057_racquetball", "ycb-061_foam_brick", "ycb-026_sponge"] {
        let model = library.model(id).unwrap();
        assert!(model.info.mass < 0.2, "{id}: {} kg", model.info.mass);
        let mut world = CellWorld::new(&cell);
        let half_z = model.convex_pieces.iter().flatten().map(|p| -p.z as f64).fold(0.0, f64::max);
        let label = world.add_object(&model, &Isometry3::translation(0.5, 0.0, floor + half_z + 2e-3)).unwrap();
        world.settle();
        let pose = world.object_pose(label).unwrap();
        // Close across the narrower of the object's horizontal extents.
        let extent = |axis: Vector3<f64>| {
            let d: Vec<f64> = model
                .convex_pieces
                .iter()
                .flatten()
                .map(|p| (pose.rotation * p.coords.cast::<f64>()).dot(&axis))
                .collect();
            d.iter().cloned().fold(f64::MIN, f64::max) - d.iter().cloned().fold(f64::MAX, f64::min)
        };
        let yaw = if extent(Vector3::x()) < extent(Vector3::y()) { std::f64::consts::FRAC_PI_2 } else { 0.0 };
        let top = pose.translation.z + extent(Vector3::z()) / 2.0;
        // The fingertips 1 cm below the top, or at the centre for a tall object.
        let tcp_z = (top - 0.02).min(pose.translation.z + 0.005).max(floor + 0.012);
        let grasp = Isometry3::from_parts(
            Vector3::new(pose.translation.x, pose.translation.y, tcp_z).into(),
            UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, yaw),
        );
        let plan = planner.plan(&grasp, &home).unwrap_or_else(|r| panic!("{id}: {r}"));
        let model_robot = RobotModel::from_cell(&cell).unwrap();
        let rig = SimRig::new(world, model_robot, &home, spec()).unwrap();
        let (rig, mut arm, mut gripper) = rig.into_ports();
        let run = execute_pick(&mut arm, &mut gripper, &plan).unwrap();
        assert_eq!(run.at_grasp.object, ObjectStatus::Holding, "{id}: the fingers stop on it");
        let census = SimReferee::new(rig, &cell).census();
        assert_eq!(census.in_drop_zone, vec![label], "{id} did not reach the drop zone: {census:?}");
    }
}
