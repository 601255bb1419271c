//! The baseline predictor on clouds whose antipodal grasps are known (a box, a lying
//! cylinder), on simulated scans of shipped scenes checked against their labels, and the
//! `binpick predict` command end to end.

use nalgebra::{Point3, Vector3};

use crate::support::binpick;
use binpick::assets::ObjectLibrary;
use binpick::config::{CellConfig, load_cell, project_file};
use binpick::geometry::knn::KnnIndex;
use binpick::geometry::sampling::sample_surface;
use binpick::geometry::shapes::cuboid;
use binpick::geometry::{BACKGROUND, PointCloud};
use binpick::grasp::baseline::{BaselineConfig, BaselinePredictor, Candidate, NormalSource};
use binpick::grasp::collision::CollisionFilter;
use binpick::grasp::predictor::{GraspPredictor, Observation};
use binpick::grasp::{NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
use binpick::scene::SceneSet;
use binpick::sim::SimScanner;

const VIEWPOINT: Point3<f64> = Point3::new(0.5, 0.0, 1.0);

/// Points on the faces of a 0.12 x 0.04 x 0.06 box centred at (0.5, 0, 0.05), with outward
/// normals: the only antipodal pairs a 0.085 m jaw spans close across the 0.04 m side (y) or
/// the 0.06 m height (z).
fn box_cloud() -> PointCloud {
    let half = [0.06_f32, 0.02, 0.03];
    let mut mesh = cuboid(half, [0.0; 3]);
    mesh.translate(Vector3::new(0.5, 0.0, 0.05));
    let points = sample_surface(&mesh, 12000, 5);
    let normals = points
        .iter()
        .map(|p| {
            let local = p - Point3::new(0.5, 0.0, 0.05);
            let axis =
                (0..3).max_by(|&a, &b| (local[a] / half[a]).abs().total_cmp(&(local[b] / half[b]).abs())).unwrap();
            let mut n = Vector3::zeros();
            n[axis] = local[axis].signum();
            n
        })
        .collect();
    PointCloud { points, normals: Some(normals), labels: None }
}

#[test]
fn the_box_is_grasped_across_its_short_side() {
    let cloud = box_cloud();
    let config = BaselineConfig { normals: NormalSource::Cloud, ..Default::default() };
    let predictor = BaselinePredictor::new(config.clone()).unwrap();
    let grasps = predictor.predict(&Observation::new(&cloud, VIEWPOINT)).unwrap();
    assert!(!grasps.is_empty());
    let best = &grasps[0];
    assert!(best.closing().y.abs() > 0.97, "closing axis {:?}", best.closing());
    assert!((best.width - (0.04 + config.width_margin)).abs() < 0.004, "width {}", best.width);
    assert!(best.approach().z < -0.9, "approach {:?} should come down from the sensor", best.approach());
    let t = best.pose.translation.vector;
    assert!((t.x - 0.5).abs() < 0.06 && t.y.abs() < 0.01 && t.z > 0.02 && t.z < 0.09, "grasp point {t:?}");
    assert!((config.depth_range[0]..=config.depth_range[1]).contains(&best.depth));
    // The fingertips reach past the contacts: the tip line lies below the contacts' centre.
    assert!(t.z - best.depth < 0.08 - config.reach + 1e-3, "tips at {}", t.z - best.depth);
    let again = predictor.predict(&Observation::new(&cloud, VIEWPOINT)).unwrap();
    assert_eq!(grasps, again, "same seed, same grasps");
    // Fewer seeds than the box offers: another seed draws other pairs.
    let few = |seed| BaselinePredictor::new(BaselineConfig { seed, max_seeds: 100, ..config.clone() }).unwrap();
    let observation = Observation::new(&cloud, VIEWPOINT);
    assert!(few(1).predict(&observation).unwrap() != few(2).predict(&observation).unwrap());
}

#[test]
fn a_lying_cylinder_seen_from_above_is_grasped_across_with_estimated_normals() {
    // The upper half a scanner 1 m above sees of a 0.03 m radius can lying along x.
    let (radius, centre) = (0.03_f32, Vector3::new(0.5_f32, 0.0, 0.04));
    let mut points = Vec::new();
    for i in 0..120 {
        for j in 0..=60 {
            let x = -0.06 + 0.12 * i as f32 / 119.0;
            let angle = std::f32::consts::PI * j as f32 / 60.0; // 0..pi over the top
            let p = Point3::from(centre + Vector3::new(x, radius * angle.cos(), radius * angle.sin()));
            let normal = Vector3::new(0.0, angle.cos(), angle.sin());
            // Grazing-angle dropout as the scanner's: faces more than 80 degrees off the ray.
            if normal.dot(&(VIEWPOINT.cast::<f32>() - p).normalize()) > 10_f32.to_radians().sin() {
                points.push(p);
            }
        }
    }
    let cloud = PointCloud::from_points(points);
    let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
    let (candidates, stats) = predictor.sample(&Observation::new(&cloud, VIEWPOINT)).unwrap();
    assert!(stats.pairs > 0, "{stats:?}");
    let best = &candidates[0].grasp;
    assert!(best.closing().y.abs() > 0.95, "closing axis {:?}", best.closing());
    assert!(best.approach().z < -0.9, "approach {:?}", best.approach());
    let span = (candidates[0].contacts[1] - candidates[0].contacts[0]).norm();
    assert!((span - 0.06).abs() < 0.006, "contacts {span} m apart across a 0.06 m can");
}

/// What a scanner straight above sees of an object on the floor: the floor (z = 0.01) on a
/// 2 mm grid where the object does not hide it, and the object's top face at `top`.
fn top_view(top: f32, on_top: impl Fn(f32, f32) -> bool) -> PointCloud {
    let mut points = Vec::new();
    for i in 0..=150 {
        for j in 0..=150 {
            let (x, y) = (0.35 + 0.002 * i as f32, -0.15 + 0.002 * j as f32);
            points.push(Point3::new(x, y, if on_top(x, y) { top } else { 0.01 }));
        }
    }
    PointCloud::from_points(points)
}

#[test]
fn edge_grasps_close_across_what_a_top_view_shows() {
    let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
    let observe = |cloud: &PointCloud| predictor.sample(&Observation::new(cloud, VIEWPOINT)).unwrap().0;
    // A 0.12 x 0.05 box 4 cm tall: only its top is seen; the grasp closes across 0.05.
    let best = observe(&top_view(0.05, |x, y| (x - 0.5).abs() < 0.06 && y.abs() < 0.025))[0];
    assert!(best.edge, "{best:?}");
    assert!(best.grasp.closing().y.abs() > 0.97, "closing {:?}", best.grasp.closing());
    assert!((best.grasp.width - 0.06).abs() < 0.006, "width {}", best.grasp.width);
    assert!(best.grasp.approach().z < -0.99);
    assert!((best.grasp.pose.translation.z - 0.05).abs() < 0.003, "grasp point on the top face");
    // An upright can of radius 0.033: the silhouette test keeps only chords near the centre.
    let can = observe(&top_view(0.1, |x, y| (x - 0.5).hypot(y) < 0.033));
    // The chord's middle (its contacts'), wherever an approach tilted about it puts the grasp
    // point; the contacts are the last points seen before each drop, up to a 4 mm bin inside.
    let centred = |c: &Candidate| {
        let t = nalgebra::center(&c.contacts[0], &c.contacts[1]);
        (t.x - 0.5).hypot(t.y) < 0.008 && c.grasp.width > 0.066 + 0.004
    };
    assert!(centred(&can[0]), "best chord {:?}", can[0].grasp);
    assert!(can.iter().take(5).filter(|c| centred(c)).count() >= 4, "off-centre chords among the best five");
    // A plate too wide for the jaw in both directions gives no grasp on it.
    let wide = observe(&top_view(0.03, |x, y| (x - 0.5).abs() < 0.06 && y.abs() < 0.05));
    assert!(wide.iter().all(|c| c.grasp.pose.translation.z < 0.02), "a grasp on the 0.12 x 0.10 plate");
}

/// What the scanner above the cell's bin sees with one object in it: the floor on a 2 mm grid
/// where the object does not hide it, the walls' tops in the 5 mm the loop's crop keeps past
/// their inner faces, and the object's top face, `top(x, y)` metres above the bin's floor
/// (bin-frame x, y; `None` off the object).
fn bin_view(cell: &CellConfig, top: impl Fn(f64, f64) -> Option<f64>) -> PointCloud {
    let (lo, hi) = cell.bin.inner_box();
    let to_base = cell.bin.isometry();
    let mut points = Vec::new();
    let (nx, ny) = (((hi.x + 0.005) / 0.002) as i32, ((hi.y + 0.005) / 0.002) as i32);
    for i in -nx..=nx {
        for j in -ny..=ny {
            let (x, y) = (0.002 * f64::from(i), 0.002 * f64::from(j));
            let z = if x.abs() > hi.x || y.abs() > hi.y { hi.z } else { lo.z + top(x, y).unwrap_or(0.0) };
            points.push((to_base * Point3::new(x, y, z)).cast::<f32>());
        }
    }
    PointCloud::from_points(points)
}

/// The candidates of the default baseline on `cloud` that the loop's filter passes with the
/// gripper fully open, as `binpick trials` tests them.
fn collision_free(cell: &CellConfig, cloud: &PointCloud) -> Vec<Candidate> {
    let viewpoint = Point3::from(cell.scanner.isometry().translation.vector);
    let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
    let (candidates, _) = predictor.sample(&Observation::new(cloud, viewpoint)).unwrap();
    let filter = CollisionFilter::from_cell(cloud, cell).unwrap();
    let open = |g: &binpick::grasp::Grasp| binpick::grasp::Grasp { width: cell.gripper.stroke, ..*g };
    candidates
        .into_iter()
        .filter(|c| c.grasp.width <= cell.gripper.stroke && filter.check(&open(&c.grasp)).is_ok())
        .collect()
}

#[test]
fn an_object_against_a_bin_wall_is_grasped_along_the_wall_with_the_palm_tilted_away() {
    // A 30 mm cube on the floor against the +y wall: the only closing direction the jaw has is
    // along the wall (the other puts a finger into it), and a palm above a vertical approach
    // meets the wall, so the approach must lean away from it.
    let cell = load_cell(None).unwrap();
    let (_, hi) = cell.bin.inner_box();
    let cube = |x: f64, y: f64| (x.abs() < 0.015 && y > hi.y - 0.03).then_some(0.03);
    let cloud = bin_view(&cell, cube);
    let free = collision_free(&cell, &cloud);
    let to_bin = cell.bin.isometry().inverse();
    let on_cube = |c: &&Candidate| c.contacts.iter().all(|p| (to_bin * p).z > 0.03);
    let mut on_it = free.iter().filter(on_cube).peekable();
    assert!(on_it.peek().is_some(), "no collision-free grasp on the cube against the wall");
    for c in on_it {
        let (approach, closing) = (to_bin * c.grasp.approach(), to_bin * c.grasp.closing());
        assert!(closing.x.abs() > 0.95, "closing {closing:?} is not along the wall");
        // The palm leans away from the +y wall: the approach points toward it.
        assert!(approach.y > 0.2, "approach {approach:?} does not lean away from the wall");
        assert!(c.grasp.width <= cell.gripper.stroke && c.grasp.width > 0.03, "width {}", c.grasp.width);
    }
}

#[test]
fn a_low_flat_object_gets_an_edge_grasp_whose_fingertips_clear_the_floor() {
    // A 100 x 25 mm bar 15 mm tall in the open (too long for the jaw): the fingertips have 15 mm
    // of its sides to reach down before the floor, less than the 2 cm an edge grasp reaches where
    // there is room.
    let cell = load_cell(None).unwrap();
    let (lo, _) = cell.bin.inner_box();
    let floor = (cell.bin.isometry() * lo).z;
    let bar = |x: f64, y: f64| (x.abs() < 0.05 && y.abs() < 0.0125).then_some(0.015);
    let cloud = bin_view(&cell, bar);
    let config = BaselineConfig::default();
    let on_bar: Vec<Candidate> =
        collision_free(&cell, &cloud).into_iter().filter(|c| c.contacts.iter().all(|p| p.z > floor + 0.01)).collect();
    assert!(on_bar.iter().any(|c| c.edge && c.grasp.closing().y.abs() > 0.97), "none across the bar: {on_bar:?}");
    for c in &on_bar {
        let g = &c.grasp;
        let tips = g.pose.translation.vector + g.approach() * g.depth;
        assert!(tips.z >= floor + config.edge_clearance - 1e-3, "fingertips at {:.4} m, the floor at {floor}", tips.z);
        assert!(tips.z <= floor + 0.015 - config.edge_min_depth + 1e-3, "fingertips at {:.4} m: too shallow", tips.z);
    }
}

/// The label of the scanned points nearest a contact (majority of five).
fn label_at(index: &KnnIndex, labels: &[u32], p: &Point3<f64>) -> u32 {
    let mut votes: Vec<u32> = index.nearest(&p.cast(), 5).iter().map(|n| labels[n.index]).collect();
    votes.sort_unstable();
    let mut best = (0, BACKGROUND);
    for run in votes.chunk_by(|a, b| a == b) {
        if run.len() > best.0 {
            best = (run.len(), run[0]);
        }
    }
    best.1
}

#[test]
fn top_grasps_on_scanned_scenes_are_antipodal_on_one_object() {
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let scanner = SimScanner::new(&cell);
    let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
    let viewpoint = Point3::from(cell.scanner.isometry().translation.vector);
    let mut report = Vec::new();
    let (mut on_object, mut total) = (0, 0);
    for (set, name) in
        [("scenes/paper-novel.yaml", "novel-b"), ("scenes/paper-novel.yaml", "novel-d"), ("scenes/seen.yaml", "")]
    {
        let set = SceneSet::load(&project_file(set)).unwrap();
        let spec = set.find((!name.is_empty()).then_some(name), cell.seeds.scenes).unwrap();
        let scene = binpick::sim::settle::generate(&cell, &library, &spec).unwrap();
        let mut cloud = scanner.capture(&scene.scan_objects().unwrap(), scene.capture_seed(&cell, 0)).unwrap();
        // The workspace crop of the pick loop: the bin and what sticks out of it.
        let points = cloud.points.clone();
        cloud.retain_indices(|i| cell.bin.contains(&points[i].cast(), 0.0, 0.1));
        let labels = cloud.labels.clone().unwrap();
        let index = KnnIndex::new(&cloud.points).unwrap();
        let (candidates, stats) = predictor.sample(&Observation::new(&cloud, viewpoint)).unwrap();
        // As the pick loop sees them: collision-free with the gripper fully open, then NMS.
        let filter = CollisionFilter::from_cell(&cloud, &cell).unwrap();
        let open = |g: &binpick::grasp::Grasp| binpick::grasp::Grasp { width: cell.gripper.stroke, ..*g };
        let free: Vec<_> = candidates.iter().map(|c| c.grasp).filter(|g| filter.check(&open(g)).is_ok()).collect();
        let kept = nms(&free, NMS_TRANSLATION, NMS_ROTATION_DEG);
        let top: Vec<&Candidate> =
            kept.iter().take(10).map(|g| candidates.iter().find(|c| c.grasp == *g).unwrap()).collect();
        assert!(top.len() >= 5, "{}: only {} grasps after NMS ({stats:?})", spec.name, top.len());
        let mut good = 0;
        for c in &top {
            let [a, b] = c.contacts.map(|p| label_at(&index, &labels, &p));
            assert!(a != BACKGROUND || b != BACKGROUND, "{}: a top grasp on background only: {c:?}", spec.name);
            if a == b && a != BACKGROUND {
                good += 1;
            }
        }
        let edges = top.iter().filter(|c| c.edge).count();
        report.push(format!("{}: {good}/{} on one object, {edges} edge grasps ({stats:?})", spec.name, top.len()));
        assert!(2 * good > top.len(), "{}: {good} of the top {} on one object", spec.name, top.len());
        on_object += good;
        total += top.len();
    }
    eprintln!("{}\n{on_object}/{total} top-10 grasps antipodal on one object", report.join("\n"));
}

#[test]
fn predict_writes_grasps_and_a_picture_and_names_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let mut cloud = box_cloud();
    cloud.normals = None;
    binpick::render::write_cloud(dir.path().join("box.ply").as_path(), &cloud).unwrap();
    let (ok, out, err) = binpick(&["predict", &path("box.ply"), "--out", &path("out/g.json"), "--top", "5"]);
    assert!(ok, "{out}{err}");
    assert!(out.contains("kept") && out.contains("g.png"), "{out}");
    let grasps: Vec<binpick::grasp::Grasp> =
        serde_json::from_str(&std::fs::read_to_string(path("out/g.json")).unwrap()).unwrap();
    assert!((1..=5).contains(&grasps.len()), "{} grasps", grasps.len());
    assert!(grasps.windows(2).all(|w| w[0].score >= w[1].score), "best first");
    assert!(grasps.iter().all(|g| g.width <= 0.085 + 1e-9));
    assert!(std::fs::read(path("out/g.png")).unwrap().starts_with(b"\x89PNG"));
    let (ok, _, err) = binpick(&["predict", &path("box.ply"), "--out", &path("g.npy"), "--picture", &path("p.png")]);
    assert!(ok, "{err}");
    assert!(!binpick::grasp::read_npy(dir.path().join("g.npy").as_path()).unwrap().is_empty());
    assert!(dir.path().join("p.png").is_file());
    // Bad input: a missing file, a cloud outside the bin, --top 0.
    let (ok, _, err) = binpick(&["predict", &path("missing.ply")]);
    assert!(!ok && err.contains("missing.ply") && !err.contains("panicked"), "{err}");
    let far = PointCloud::from_points(vec![Point3::new(5.0, 5.0, 5.0); 10]);
    binpick::render::write_cloud(dir.path().join("far.ply").as_path(), &far).unwrap();
    let (ok, _, err) = binpick(&["predict", &path("far.ply")]);
    assert!(!ok && err.contains("far.ply") && err.contains("--no-crop"), "{err}");
    let (ok, _, err) = binpick(&["predict", &path("far.ply"), "--no-crop", "--no-filter"]);
    assert!(!ok && err.contains("far.ply") && err.contains("only 1 finite points"), "{err}");
    let (ok, _, err) = binpick(&["predict", &path("box.ply"), "--top", "0"]);
    assert!(!ok && err.contains("--top"), "{err}");
}

/// The loop the baseline is for: the best planned grasps of a scanned scene, executed by the
/// simulated arm and gripper, carry objects to the drop.
#[test]
fn baseline_grasps_carry_objects_in_the_simulated_cell() {
    use binpick::cell::execute_pick;
    use binpick::robot::gripper_model::GripperGeometry;
    use binpick::robot::model::RobotModel;
    use binpick::robot::plan::PickPlanner;
    use binpick::sim::Scene;
    use binpick::sim::gripper::GripperSpec;
    use binpick::sim::rig::SimRig;

    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let planner = PickPlanner::new(&cell).unwrap();
    let fingertip = GripperGeometry::load(&cell.gripper.geometry).unwrap().fingertip_past_tcp;
    let home = cell.robot.home_deg.map(f64::to_radians);
    let predictor = BaselinePredictor::new(BaselineConfig::default()).unwrap();
    let viewpoint = Point3::from(cell.scanner.isometry().translation.vector);
    let (mut tried, mut carried, mut log) = (0, 0, Vec::new());
    let scenes = [("seen", "seen-000"), ("seen", "seen-002"), ("paper-novel", "novel-a"), ("paper-novel", "novel-c")];
    for (set, name) in scenes {
        let set = SceneSet::load(&project_file(&format!("scenes/{set}.yaml"))).unwrap();
        let spec = set.find(Some(name), cell.seeds.scenes).unwrap();
        let scene = binpick::sim::settle::generate(&cell, &library, &spec).unwrap();
        let mut cloud =
            SimScanner::new(&cell).capture(&scene.scan_objects().unwrap(), scene.capture_seed(&cell, 0)).unwrap();
        let points = cloud.points.clone();
        cloud.retain_indices(|i| cell.bin.contains(&points[i].cast(), 0.0, 0.1));
        let grasps = predictor.predict(&Observation::new(&cloud, viewpoint)).unwrap();
        // The simulated 2F-85 comes down fully open: check the fingers at the stroke.
        let filter = CollisionFilter::from_cell(&cloud, &cell).unwrap();
        let free: Vec<_> = grasps
            .into_iter()
            .filter(|g| filter.check(&binpick::grasp::Grasp { width: cell.gripper.stroke, ..*g }).is_ok())
            .collect();
        let plans: Vec<_> = nms(&free, NMS_TRANSLATION, NMS_ROTATION_DEG)
            .into_iter()
            .filter_map(|g| Some((g, planner.plan(&g.tcp_pose(fingertip), &home).ok()?)))
            .take(3)
            .collect();
        for (g, plan) in &plans {
            // Each attempt on the scene as it was scanned.
            let restored = Scene::restore(&cell, &library, scene.state.clone()).unwrap();
            let model = RobotModel::from_cell(&cell).unwrap();
            let rig = SimRig::new(restored.world, model, &home, GripperSpec::from_cell(&cell).unwrap()).unwrap();
            let (rig, mut arm, mut gripper) = rig.into_ports();
            // A gripper that times out (jammed on something) is a failed attempt, as in the loop.
            // Success is an object delivered to the drop zone; the gripper's own "holding" flag
            // flickers during the carry (see the report), so it is not the measure.
            let outcome = execute_pick(&mut arm, &mut gripper, plan);
            let rig = rig.borrow();
            let zone = &cell.drop_zone;
            let held = rig.world.objects().iter().any(|o| {
                let p = rig.world.object_position(o.label).unwrap();
                (p.x - zone.centre[0]).abs() < zone.size[0] / 2.0 && (p.y - zone.centre[1]).abs() < zone.size[1] / 2.0
            });
            tried += 1;
            carried += usize::from(held);
            let t = g.pose.translation.vector;
            log.push(format!(
                "{name}: carried {held}: grasp at ({:.3}, {:.3}, {:.3}) width {:.3} depth {:.3} score {:.3}; {:?}",
                t.x,
                t.y,
                t.z,
                g.width,
                g.depth,
                g.score,
                outcome.map(|run| run.at_grasp)
            ));
        }
    }
    eprintln!("{}\n{carried}/{tried} carried", log.join("\n"));
    assert!(tried >= 4, "only {tried} of the top grasps could be planned");
    // A floor, not the figure: docs/baseline.md quotes the measured rate (11 of 11 with the friction
    // grip; 7 of 11 when rapier's point contacts held the objects).
    assert!(4 * carried >= 3 * tried, "{carried} of {tried} executed grasps delivered an object");
}
