//! Ground-truth annotation: collision labels, cache files and value labels.

use std::sync::Arc;

use binpick::config::EvaluationGripper;
use binpick::geometry::sampling::sample_surface;
use binpick::geometry::shapes::cuboid;
use binpick::geometry::shapes::ellipsoid;
use binpick::geometry::{PointCloud, TriMesh};
use binpick::grasp::annotate::{
    CacheError, CloudLabels, CollisionSearch, LabelParams, LoadedFrom, ObjectLabels, SceneLabelOptions, SceneLabels,
    SceneObject, SceneObjectLabels, annotate_object, cache_path, load_or_annotate, read_labels, scene_grasps,
    write_labels,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const GRIPPER: EvaluationGripper = EvaluationGripper { finger_width: 0.01, height: 0.02, base_depth: 0.02 };

fn params() -> LabelParams {
    LabelParams {
        point_spacing: 0.01,
        max_points: 30,
        views: 60,
        angles: 6,
        depths: vec![0.01, 0.02, 0.03],
        max_width: 0.1,
        friction: (1..=12).map(|i| f64::from(i) / 10.0).collect(),
        seed: 1,
    }
}

fn options() -> SceneLabelOptions {
    SceneLabelOptions::new(GRIPPER)
}

fn object<'a>(label: u32, mesh: &'a TriMesh, pose: Isometry3<f64>, labels: &Arc<ObjectLabels>) -> SceneObject<'a> {
    SceneObject { label, id: format!("object {label}"), mesh, pose, labels: labels.clone() }
}

/// Hand-made labels: one grid per point in `points`, `valid` listing (point, view, angle,
/// depth, level) candidates at `width`; every other candidate invalid.
fn hand_labels(points: &[Point3<f32>], valid: &[(usize, usize, usize, usize, u8)], width: f64) -> Arc<ObjectLabels> {
    let params = LabelParams { views: 300, angles: 12, depths: vec![0.01, 0.02, 0.03, 0.04], ..params() };
    let n = params.per_point();
    let mut labels = ObjectLabels {
        levels: vec![0; points.len() * n],
        widths: vec![0; points.len() * n],
        points: points.to_vec(),
        params,
    };
    for &(p, v, a, d, level) in valid {
        let i = p * n + labels.params.cell(v, a, d);
        labels.levels[i] = level;
        labels.widths[i] = (width / binpick::grasp::annotate::WIDTH_STEP).round() as u8;
    }
    Arc::new(labels)
}

#[test]
fn a_finger_inside_a_neighbour_collides_and_one_beside_it_does_not() {
    // One grasp point, approached top-down by view 299 (nearest +z), closing 4 cm at angles
    // 0 and 6 (90 degrees apart). The object itself is a 4 mm cube under the point.
    let point = Point3::new(0.0f32, 0.0, 0.0);
    let labels = hand_labels(&[point], &[(0, 299, 0, 0, 1), (0, 299, 6, 0, 1)], 0.04);
    let tiny = cuboid([0.002; 3], [0.0, 0.0, -0.002]);
    let [_, y0, _] = binpick::grasp::views::approach_frame(&-binpick::grasp::views::grasp_views(300)[299]);
    // Tested opening 1.2 x 4 cm: the +y finger of angle 0 spans 2.4..3.4 cm along y0.
    let neighbour = cuboid([0.004; 3], [0.0; 3]);
    let none = hand_labels(&[], &[], 0.0);
    let label = |offset: f64| {
        let at = Isometry3::translation(y0.x * offset, y0.y * offset, y0.z * offset);
        let objects = vec![object(1, &tiny, Isometry3::identity(), &labels), object(2, &neighbour, at, &none)];
        let scene = SceneLabels::new(objects, None, options()).unwrap();
        let (c0, c6) = (labels.params.cell(299, 0, 0), labels.params.cell(299, 6, 0));
        (scene.objects[0].collides(0, c0), scene.objects[0].collides(0, c6), scene)
    };
    let (angle0, angle6, scene) = label(0.029);
    assert!(angle0, "the neighbour fills the +y finger of angle 0");
    assert!(!angle6, "angle 6's fingers are 90 degrees round, beside the neighbour");
    assert_eq!(scene.objects[0].processed_level(0, labels.params.cell(299, 6, 0)), 1);
    let grasps = scene_grasps(&scene, usize::MAX);
    assert_eq!(grasps.len(), 1, "only the free candidate is a grasp");
    assert!((grasps[0].width - 0.048).abs() < 1e-9 && (grasps[0].score - 1.0).abs() < 1e-9);
    let (angle0, angle6, _) = label(0.05);
    assert!(!angle0 && !angle6, "a neighbour beyond the finger touches nothing");
}

#[test]
fn head_on_grasps_of_a_box_alone_survive_more_often_than_tilted_ones() {
    let mesh = cuboid([0.02, 0.015, 0.03], [0.0; 3]);
    let labels = Arc::new(annotate_object("box", &mesh, &params(), None).unwrap());
    let scene = SceneLabels::new(vec![object(1, &mesh, Isometry3::identity(), &labels)], None, options()).unwrap();
    let o = &scene.objects[0];
    let n = labels.params.per_point();
    let (mut head_on, mut tilted) = ((0, 0), (0, 0));
    for p in 0..o.points.len() {
        let q = o.points[p];
        let normal = [(q.x, 0.02, Vector3::x()), (q.y, 0.015, Vector3::y()), (q.z, 0.03, Vector3::z())]
            .into_iter()
            .find(|(c, h, _)| (c.abs() - h).abs() < 1e-4)
            .map(|(c, _, axis)| axis * c.signum())
            .unwrap();
        for c in (0..n).filter(|&c| labels.levels[p * n + c] > 0) {
            let (v, _, _) = labels.params.uncell(c);
            let counts = if scene.views[v].dot(&normal) > 0.97 { &mut head_on } else { &mut tilted };
            counts.0 += usize::from(!o.collides(p, c));
            counts.1 += 1;
        }
    }
    let share = |(free, all): (usize, usize)| free as f64 / all.max(1) as f64;
    assert!(head_on.1 > 50 && tilted.1 > 1000, "{head_on:?} {tilted:?}");
    assert!(share(head_on) > 2.0 * share(tilted), "free head-on {head_on:?}, tilted {tilted:?}");
    assert!(head_on.0 > 10);
}

#[test]
fn cache_files_round_trip_and_corrupt_ones_are_errors_or_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = cuboid([0.02, 0.015, 0.03], [0.0; 3]);
    let p = LabelParams { max_points: 5, views: 20, ..params() };
    let (labels, from) = load_or_annotate(dir.path(), "box", &mesh, &p, None).unwrap();
    assert_eq!(from, LoadedFrom::Computed);
    let path = cache_path(dir.path(), "box", &mesh, &p);
    assert_eq!(read_labels(&path).unwrap(), labels);
    assert_eq!(load_or_annotate(dir.path(), "box", &mesh, &p, None).unwrap().1, LoadedFrom::Cache);
    // Other parameters or another mesh: another file.
    assert_ne!(cache_path(dir.path(), "box", &mesh, &LabelParams { angles: 4, ..p.clone() }), path);
    assert_ne!(cache_path(dir.path(), "box", &cuboid([0.02, 0.015, 0.031], [0.0; 3]), &p), path);

    let bytes = std::fs::read(&path).unwrap();
    let broken = dir.path().join("broken.bin");
    std::fs::write(&broken, &bytes[..bytes.len() / 2]).unwrap();
    assert!(matches!(read_labels(&broken), Err(CacheError::Corrupt { .. })), "{:?}", read_labels(&broken));
    std::fs::write(&broken, &bytes[..20]).unwrap();
    assert!(matches!(read_labels(&broken), Err(CacheError::Corrupt { .. })));
    let mut flipped = bytes.clone();
    let last = flipped.len() - 3;
    flipped[last] ^= 0x5a;
    std::fs::write(&broken, &flipped).unwrap();
    let err = read_labels(&broken).unwrap_err();
    assert!(matches!(err, CacheError::Corrupt { .. }), "{err:?}");
    assert!(err.to_string().contains("broken.bin"), "{err}");
    std::fs::write(&broken, b"not a label file at all").unwrap();
    assert!(matches!(read_labels(&broken), Err(CacheError::Magic { .. })));

    // A damaged cache file is annotated again and replaced.
    std::fs::write(&path, &flipped).unwrap();
    let (again, from) = load_or_annotate(dir.path(), "box", &mesh, &p, None).unwrap();
    assert_eq!((from, &again), (LoadedFrom::Computed, &labels));
    assert_eq!(read_labels(&path).unwrap(), labels);
    write_labels(&broken, &labels).unwrap();
    assert_eq!(read_labels(&broken).unwrap(), labels);
}

#[test]
fn a_point_near_many_good_grasps_gets_a_higher_value_class_than_one_near_few() {
    // Point 0: every angle and depth of 20 views at mu 0.1; point 1: two candidates at mu 0.1
    // and one at 1.2 (which sets mu_max); both far from anything that could collide.
    let mut valid: Vec<_> =
        (0..20).flat_map(|v| (0..12).flat_map(move |a| (0..4).map(move |d| (0, v * 15, a, d, 1)))).collect();
    valid.extend([(1, 3, 0, 0, 1), (1, 3, 1, 0, 1), (1, 4, 0, 0, 12)]);
    let points = [Point3::new(0.0f32, 0.0, 0.0), Point3::new(0.3, 0.0, 0.0)];
    let labels = hand_labels(&points, &valid, 0.03);
    let tiny = cuboid([0.001; 3], [0.0; 3]);
    let scene = SceneLabels::new(vec![object(5, &tiny, Isometry3::identity(), &labels)], None, options()).unwrap();
    assert_eq!(scene.mu_max, Some(1.2));
    let mut cloud = PointCloud::from_points(vec![
        Point3::new(0.001, 0.0, 0.0),
        Point3::new(0.301, 0.0, 0.0),
        Point3::new(0.299, 0.001, 0.0),
        Point3::new(0.6, 0.0, 0.0),
    ]);
    cloud.labels = Some(vec![5, 5, 5, 0]);
    let cloud_labels = CloudLabels::new(&scene, &cloud).unwrap();
    assert_eq!(cloud_labels.objectness, [true, true, true, false]);
    let ln12 = 12f32.ln();
    let expected = [20.0 * 48.0 * ln12 / 14400.0, 2.0 * ln12 / 14400.0];
    assert!((cloud_labels.value[0] - expected[0]).abs() < 1e-6, "{:?}", cloud_labels.value);
    assert!((cloud_labels.value[1] - expected[1]).abs() < 1e-6 && cloud_labels.value[3] == 0.0);
    assert!(cloud_labels.dov[0] > cloud_labels.dov[1], "{:?}", cloud_labels.dov);
    assert_eq!((cloud_labels.dov[0], cloud_labels.dov[3]), (9, 0));
    assert_eq!(cloud_labels.dov[1], cloud_labels.dov[2], "same nearest grasp point");
    let views = cloud_labels.point_view_scores(1);
    assert!((views[3] - ln12).abs() < 1e-6 && views[4] == 0.0 && views[5] == 0.0, "mu_max scores 0");
    assert!(cloud_labels.point_view_scores(3).iter().all(|&s| s == 0.0));
    // A cloud without labels is an error, not a panic.
    assert!(CloudLabels::new(&scene, &PointCloud::from_points(vec![Point3::origin()])).is_err());
}

#[test]
fn fingertips_in_the_bin_floor_collide_and_above_it_do_not() {
    let cell = binpick::config::load_cell(None).unwrap();
    let floor_top = cell.bin.isometry() * Point3::new(0.0, 0.0, cell.bin.floor_thickness);
    let labels = hand_labels(&[Point3::origin()], &[(0, 299, 0, 0, 1), (0, 299, 3, 0, 1)], 0.03);
    let tiny = cuboid([0.002; 3], [0.0; 3]);
    let collides = |height: f64| {
        let pose = Isometry3::translation(floor_top.x, floor_top.y, floor_top.z + height);
        let scene = SceneLabels::new(vec![object(1, &tiny, pose, &labels)], Some(&cell.bin), options()).unwrap();
        let o = &scene.objects[0];
        [0, 3].map(|a| o.collides(0, labels.params.cell(299, a, 0)))
    };
    // Top-down (view 299 is 4.7 degrees off vertical), fingertips 1 cm past the grasp point.
    assert_eq!(collides(0.005), [true, true], "fingertips 5 mm into the floor");
    assert_eq!(collides(0.03), [false, false], "2 cm clear of the floor");
}

#[test]
fn view_scores_and_grasp_targets_are_in_the_scene_frame_of_a_turned_object() {
    use binpick::granet::SceneTargets;
    use binpick::grasp::views::{grasp_angle, grasp_rotation, grasp_views};
    // One candidate that scores: object view 40, angle 3, depth 1 at mu 0.1 (another at mu 1.2
    // sets mu_max and scores 0); the object turned well away from identity.
    let (v, a, d) = (40, 3, 1);
    let labels = hand_labels(&[Point3::new(0.0f32, 0.0, 0.0)], &[(0, v, a, d, 1), (0, 200, 0, 0, 12)], 0.03);
    let tiny = cuboid([0.001; 3], [0.0; 3]);
    let turn = Isometry3::rotation(Vector3::new(0.4, -1.1, 0.7));
    let scene = SceneLabels::new(vec![object(3, &tiny, turn, &labels)], None, options()).unwrap();
    let mut cloud = PointCloud::from_points(vec![Point3::new(0.001, 0.0, 0.0)]);
    cloud.labels = Some(vec![3]);
    let cloud_labels = CloudLabels::new(&scene, &cloud).unwrap();
    let views = grasp_views(300);
    // The row's best view is the one nearest the turned object view.
    let scores = cloud_labels.point_view_scores(0);
    let best = scores.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1)).unwrap().0;
    let turned = turn.rotation * views[v];
    assert!(views[best].dot(&turned) > 12f64.to_radians().cos(), "best view {best} is far from the turned view");
    assert!(scores[best] > 0.0 && scores.iter().filter(|&&s| s > 0.0).count() <= 3);
    // The target grid at that view scores the scene angle whose grasp frame is the turned candidate's.
    let targets = SceneTargets::from_labels(&cloud_labels, &scene).unwrap();
    assert_eq!(targets.best_view(0), Some(best));
    let (grid, widths) = targets.grid(0).unwrap();
    let slot = grid.iter().position(|&s| s > 0.0).expect("the candidate is in the grid");
    assert_eq!(grid.iter().filter(|&&s| s > 0.0).count(), 1);
    let (depth, angle) = (slot / 12, slot % 12);
    assert_eq!(depth, d);
    assert!((widths[slot] - 0.03).abs() < 1e-3);
    let truth = turn.rotation.to_rotation_matrix() * grasp_rotation(&views[v], grasp_angle(a, 12));
    let target = grasp_rotation(&views[best], grasp_angle(angle, 12));
    // Closing axes agree up to the jaws' symmetry and the view and angle grids' spacing.
    let closing = |r: &nalgebra::Rotation3<f64>| r * Vector3::y();
    assert!(closing(&truth).dot(&closing(&target)).abs() > 20f64.to_radians().cos(), "scene angle {angle}");
}

/// Labels of random candidates at `points`: about a third valid, at random levels and at
/// random widths up to past `max_width` (so some tested openings are clipped).
fn random_labels(params: &LabelParams, points: Vec<Point3<f32>>, seed: u64) -> Arc<ObjectLabels> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = points.len() * params.per_point();
    let levels: Vec<u8> = (0..n)
        .map(|_| if rng.random_bool(0.35) { rng.random_range(1..=params.friction.len() as u8) } else { 0 })
        .collect();
    let widths = levels.iter().map(|&l| if l > 0 { rng.random_range(1..=210) } else { 0 }).collect();
    Arc::new(ObjectLabels { params: params.clone(), points, levels, widths })
}

/// Seeded poses inside the bin's cavity, near its floor, turned at random.
fn poses_in_bin(bin: &binpick::config::BinConfig, count: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = bin.inner_box();
    (0..count)
        .map(|_| {
            let at = Point3::new(
                rng.random_range(lo.x + 0.03..hi.x - 0.03),
                rng.random_range(lo.y + 0.03..hi.y - 0.03),
                lo.z + rng.random_range(0.0..0.04),
            );
            let turn = UnitQuaternion::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-1.5..1.5)));
            bin.isometry() * Isometry3::from_parts(Translation3::from(at.coords), turn)
        })
        .collect()
}

/// Candidates (of every object) whose collision bit differs between `a` and `b`.
fn differing_bits(a: &SceneLabels, b: &SceneLabels) -> usize {
    let n = a.params().per_point();
    let differ = |(x, y): (&SceneObjectLabels, &SceneObjectLabels)| {
        (0..x.points.len() * n).filter(|&i| x.collides(i / n, i % n) != y.collides(i / n, i % n)).count()
    };
    a.objects.iter().zip(&b.objects).map(differ).sum()
}

#[test]
fn the_pruned_search_marks_exactly_the_reference_candidates_in_a_cluttered_bin() {
    let cell = binpick::config::load_cell(None).unwrap();
    let meshes = [
        cuboid([0.03, 0.02, 0.015], [0.0; 3]),
        ellipsoid([0.025, 0.018, 0.03], 16, 12),
        cuboid([0.01, 0.04, 0.01], [0.0; 3]),
        ellipsoid([0.012; 3], 12, 8),
    ];
    let poses = poses_in_bin(&cell.bin, meshes.len(), 7);
    // The coarse grid annotated on the meshes, and the graspnet grid (300 x 12 x 4) at random.
    let coarse = params();
    let fine = LabelParams { views: 300, angles: 12, depths: vec![0.01, 0.02, 0.03, 0.04], ..params() };
    for (grid, annotated) in [(&coarse, true), (&fine, false)] {
        let mut labels: Vec<Arc<ObjectLabels>> = if annotated {
            meshes.iter().map(|m| Arc::new(annotate_object("shape", m, grid, None).unwrap())).collect()
        } else {
            meshes.iter().map(|_| random_labels(grid, Vec::new(), 0)).collect()
        };
        // Random candidates on the shapes' surfaces (where they touch the others and the bin)
        // and in the open cavity above them.
        let mut points: Vec<Point3<f32>> = meshes
            .iter()
            .zip(&poses)
            .flat_map(|(m, pose)| sample_surface(m, 6, 11).into_iter().map(move |p| (pose * p.cast::<f64>()).cast()))
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (lo, hi) = cell.bin.inner_box();
        points.extend((0..6).map(|_| {
            let at = Point3::from(Vector3::from_fn(|i, _| rng.random_range(lo[i]..hi[i])));
            (cell.bin.isometry() * at).cast::<f32>()
        }));
        labels.push(random_labels(grid, points, 9));
        let mut objects: Vec<SceneObject> = meshes
            .iter()
            .zip(&poses)
            .zip(&labels)
            .enumerate()
            .map(|(i, ((m, p), l))| object(i as u32 + 1, m, *p, l))
            .collect();
        let tiny = cuboid([0.0005; 3], [0.0; 3]);
        objects.push(object(9, &tiny, Isometry3::identity(), &labels[meshes.len()]));
        let label = |search| SceneLabels::with_search(objects.clone(), Some(&cell.bin), options(), search).unwrap();
        let (pruned, reference) = (label(CollisionSearch::Pruned), label(CollisionSearch::Reference));
        assert_eq!(differing_bits(&pruned, &reference), 0, "annotated grid: {annotated}");
        let (colliding, valid) =
            pruned.objects.iter().map(|o| o.collision_counts()).fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        // Not a vacuous agreement: thousands of each outcome (about 90 % collide).
        assert!(colliding > valid / 10 && colliding < valid * 99 / 100, "{colliding} of {valid} valid collide");
    }
}
