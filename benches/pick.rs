//! One simulated pick attempt: the arm follows a planned pick carrying the gripper, which
//! closes on a soup can in the bin and releases it over the drop zone (budget in
//! docs/performance.md: 2 s wall per attempt).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::Isometry3;

use binpick::assets::ObjectLibrary;
use binpick::cell::execute_pick;
use binpick::config::load_cell;
use binpick::geometry::PoseSpec;
use binpick::robot::model::RobotModel;
use binpick::robot::plan::PickPlanner;
use binpick::sim::CellWorld;
use binpick::sim::gripper::GripperSpec;
use binpick::sim::rig::SimRig;

fn pick(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let can = library.model("ycb-005_tomato_soup_can").expect("soup can");
    let home = cell.robot.home_deg.map(f64::to_radians);
    let floor = cell.bin.inner_box().0.z;
    let settled = || {
        let mut world = CellWorld::new(&cell);
        let label = world.add_object(&can, &Isometry3::translation(0.5, 0.0, floor + 0.06)).unwrap();
        world.settle();
        let centre = world.object_position(label).unwrap();
        (world, centre)
    };
    let (_, centre) = settled();
    let top = centre.z + can.info.size[2] / 2.0;
    let grasp = PoseSpec { xyz: [centre.x, centre.y, top - 0.025], rpy_deg: [180.0, 0.0, 0.0] }.isometry();
    let plan = PickPlanner::new(&cell).unwrap().plan(&grasp, &home).unwrap();
    let mut group = c.benchmark_group("pick");
    group.sample_size(10);
    group.bench_function("simulated_pick_of_a_can", |b| {
        b.iter_batched(
            || {
                let (world, _) = settled();
                let model = RobotModel::from_cell(&cell).unwrap();
                SimRig::new(world, model, &home, GripperSpec::from_cell(&cell).unwrap()).unwrap().into_ports()
            },
            |(_rig, mut arm, mut gripper)| {
                let run = execute_pick(&mut arm, &mut gripper, &plan).unwrap();
                assert!(run.carried());
                run
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, pick);
criterion_main!(benches);
