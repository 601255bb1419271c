//! graspnetAPI's AP evaluation: a hand-computed AP, the evaluation gripper's collision and
//! empty checks and friction scores on boxes, the top-10 / top-50 selection, good and
//! perturbed grasps on a real scene, and `eval`'s handling of failing predictors and bad files.

use std::sync::Arc;

use binpick::app::args::{PredictorArg, PredictorArgs};
use binpick::app::eval::{EvalOptions, run_with_predictor};
use binpick::assets::ObjectLibrary;
use binpick::config::{self, CellConfig, project_file};
use binpick::geometry::shapes::cuboid;
use binpick::grasp::Grasp;
use binpick::grasp::eval::metrics::{ApSummary, precision_table};
use binpick::grasp::eval::oracle::oracle_grasps;
use binpick::grasp::eval::{
    EvalConfig, EvalObject, ObjectEvalModel, SceneModel, bin_points, evaluate_scene, select_top,
};
use binpick::grasp::predictor::{PredictError, RecordingPredictor};
use binpick::scene::SceneSet;
use binpick::sim::settle::generate;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const LEVELS: [f64; 6] = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2];

#[test]
fn ap_matches_a_hand_computed_example() {
    // Four grasps in confidence order 0.9, 0.8, 0.7, 0.6 with friction scores
    // 0.2, -1 (failed), 0.6, 1.2. With H = sum_{k=1..50} 1/k = 4.499205338:
    //   mu 0.2, 0.4:      one success from k = 1:            sum_k P@k = H             -> AP = H / 50
    //   mu 0.6, 0.8, 1.0: successes 1, 1, 2, 2, ... :         1 + 1/2 + 2 (H - 3/2)    -> (2H - 1.5) / 50
    //   mu 1.2:           successes 1, 1, 2, 3, 3, ... :      1 + 1/2 + 2/3 + 3 (H - 11/6) = 3H - 10/3
    // AP = (2 H + 3 (2H - 1.5) + 3H - 10/3) / 300 = (11 H - 7.8333) / 300 = 0.1388598
    // AP_0.8 = (2H - 1.5) / 50 = 0.1499682, AP_0.4 = H / 50 = 0.0899841.
    let table = precision_table(&[0.2, -1.0, 0.6, 1.2], &LEVELS, 50);
    let s = ApSummary::from_table(&table, &LEVELS);
    assert!((s.ap - 0.1388598).abs() < 1e-6, "AP {}", s.ap);
    assert!((s.ap_08.unwrap() - 0.1499682).abs() < 1e-6, "AP_0.8 {:?}", s.ap_08);
    assert!((s.ap_04.unwrap() - 0.0899841).abs() < 1e-6, "AP_0.4 {:?}", s.ap_04);
    assert_eq!(table[49][5], 3.0 / 50.0, "P@50 divides by 50 though only 4 grasps remain");
}

/// A box of `half` extents standing on the bin floor at `xy` (base frame), as an evaluation object.
fn box_object(cell: &CellConfig, label: u32, half: [f32; 3], xy: [f64; 2]) -> EvalObject {
    let model = ObjectEvalModel::new(&format!("box{label}"), &cuboid(half, [0.0; 3]), 0.008).unwrap();
    let floor = cell.bin.isometry() * Point3::new(0.0, 0.0, cell.bin.floor_thickness);
    let pose = Isometry3::translation(xy[0], xy[1], floor.z + half[2] as f64);
    EvalObject { label, pose, model: Arc::new(model) }
}

/// A top-down grasp (approach -z) at `point`, closing along `closing` (horizontal).
fn top_grasp(point: Point3<f64>, closing: Vector3<f64>, width: f64, score: f64) -> Grasp {
    let x = -Vector3::z();
    let y = closing.normalize();
    let rotation = UnitQuaternion::from_matrix(&Matrix3::from_columns(&[x, y, x.cross(&y)]));
    Grasp {
        pose: Isometry3::from_parts(Translation3::from(point.coords), rotation),
        width,
        height: 0.02,
        depth: 0.02,
        score,
        object: None,
    }
}

fn evaluate_one(cell: &CellConfig, objects: &[EvalObject], grasp: Grasp) -> binpick::grasp::eval::GraspOutcome {
    let config = EvalConfig::from_cell(cell);
    let model = SceneModel::new(objects, bin_points(&cell.bin, config.environment_spacing));
    let result = evaluate_scene(&model, objects, &[grasp], &config).unwrap();
    assert_eq!(result.outcomes.len(), 1, "the grasp is selected");
    result.outcomes[0]
}

#[test]
fn box_grasps_collide_are_empty_or_score_their_friction() {
    let cell = config::load_cell(None).unwrap();
    // A 4 x 6 x 10 cm box on the bin floor at (0.5, 0); its top at floor + 0.10.
    let target = box_object(&cell, 1, [0.02, 0.03, 0.05], [0.5, 0.0]);
    let top = target.pose.translation.z + 0.05;
    let at = Point3::new(0.5, 0.0, top - 0.005);
    let square = top_grasp(at, Vector3::x(), 0.06, 0.9);

    let alone = evaluate_one(&cell, std::slice::from_ref(&target), square);
    assert!(!alone.collided && !alone.empty, "{alone:?}");
    assert!(alone.min_friction.unwrap() < 1e-6 && alone.score == 0.2, "{alone:?}");

    // Closing 20 degrees off the face normal needs mu = tan 20 = 0.364: level 0.4.
    let tilt = 20f64.to_radians();
    let tilted = evaluate_one(
        &cell,
        std::slice::from_ref(&target),
        top_grasp(at, Vector3::new(tilt.cos(), tilt.sin(), 0.0), 0.06, 0.9),
    );
    assert!(!tilted.collided && !tilted.empty, "{tilted:?}");
    assert!((tilted.min_friction.unwrap() - tilt.tan()).abs() < 1e-3 && tilted.score == 0.4, "{tilted:?}");

    // The +x finger spans x in (0.53, 0.54): a neighbour whose face is at 0.535 holds it;
    // one whose face is at 0.55 stands beside it.
    let touching = box_object(&cell, 2, [0.02, 0.03, 0.05], [0.555, 0.0]);
    let beside = box_object(&cell, 2, [0.02, 0.03, 0.05], [0.57, 0.0]);
    let hit = evaluate_one(&cell, &[target.clone(), touching], square);
    assert!(hit.collided && hit.score == -1.0, "{hit:?}");
    let clear = evaluate_one(&cell, &[target.clone(), beside], square);
    assert!(!clear.collided && clear.score == 0.2, "{clear:?}");

    // The same grasp 6 cm above the box closes on air: empty, a failure.
    let air = evaluate_one(
        &cell,
        std::slice::from_ref(&target),
        top_grasp(at + Vector3::z() * 0.06, Vector3::x(), 0.06, 0.9),
    );
    assert!(air.empty && !air.collided && air.inner_points < 10 && air.score == -1.0, "{air:?}");

    // Pushed 3 cm into the box from above, the bottom plate meets its top face.
    let deep = evaluate_one(
        &cell,
        std::slice::from_ref(&target),
        top_grasp(at - Vector3::z() * 0.03, Vector3::x(), 0.06, 0.9),
    );
    assert!(deep.collided, "{deep:?}");
}

#[test]
fn selection_keeps_ten_per_object_then_those_above_the_kth_best() {
    let grasp = |score| top_grasp(Point3::origin(), Vector3::x(), 0.05, score);
    // Object 0: 15 grasps scoring 1.00, 0.99, .., 0.86; object 1: 5 scoring 0.50 .. 0.46 (interleaved).
    let mut grasps = Vec::new();
    let mut owner = Vec::new();
    for i in 0..15 {
        grasps.push(grasp(1.0 - 0.01 * i as f64));
        owner.push(0);
        if i < 5 {
            grasps.push(grasp(0.5 - 0.01 * i as f64));
            owner.push(1);
        }
    }
    let scores = |kept: &[usize]| kept.iter().map(|&i| (grasps[i].score * 100.0).round() as i32).collect::<Vec<_>>();
    let all = select_top(&grasps, &owner, 2, 10, 50);
    assert_eq!(scores(&all[0]), (91..=100).rev().collect::<Vec<_>>(), "the best ten of object 0");
    assert_eq!(scores(&all[1]), vec![50, 49, 48, 47, 46], "fewer than 50 kept: the lowest is the cut-off");
    // With k = 12 the cut-off is the 12th best of the 15 kept: 0.49.
    let twelve = select_top(&grasps, &owner, 2, 10, 12);
    assert_eq!(scores(&twelve[0]).len(), 10);
    assert_eq!(scores(&twelve[1]), vec![50, 49]);
}

#[test]
fn non_finite_grasps_are_counted_not_evaluated() {
    let cell = config::load_cell(None).unwrap();
    let target = box_object(&cell, 1, [0.02, 0.03, 0.05], [0.5, 0.0]);
    let config = EvalConfig::from_cell(&cell);
    let model = SceneModel::new(std::slice::from_ref(&target), Vec::new());
    let good = top_grasp(Point3::new(0.5, 0.0, target.pose.translation.z + 0.045), Vector3::x(), 0.06, 0.5);
    let nan = Grasp { score: f64::NAN, ..good };
    let nan_width = Grasp { width: f64::NAN, score: 0.9, ..good };
    let result = evaluate_scene(&model, std::slice::from_ref(&target), &[nan, good, nan_width], &config).unwrap();
    assert_eq!((result.input, result.non_finite, result.outcomes.len()), (3, 2, 1));
    assert!(evaluate_scene(&model, &[], &[good], &config).is_err(), "objects must match the model");
}

struct RealScene {
    cell: CellConfig,
    objects: Vec<EvalObject>,
    model: SceneModel,
}

fn real_scene(set: &str) -> RealScene {
    let cell = config::load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let spec = SceneSet::load(&project_file(set)).unwrap().find(None, cell.seeds.scenes).unwrap();
    let scene = generate(&cell, &library, &spec).unwrap();
    let objects: Vec<EvalObject> = scene
        .scan_objects()
        .unwrap()
        .iter()
        .map(|o| {
            let id = &scene.models[&o.label].info.id;
            EvalObject {
                label: o.label,
                pose: o.pose,
                model: Arc::new(ObjectEvalModel::new(id, o.mesh, 0.008).unwrap()),
            }
        })
        .collect();
    let model = SceneModel::new(&objects, bin_points(&cell.bin, 0.008));
    RealScene { cell, objects, model }
}

#[test]
fn good_grasps_on_a_real_scene_score_high_and_perturbed_ones_low() {
    let s = real_scene("scenes/novel.yaml");
    assert!(s.objects.len() >= 5, "{} objects", s.objects.len());
    let config = EvalConfig::from_cell(&s.cell);
    let good = oracle_grasps(&s.model, &s.objects, &config, 20, &Vector3::z(), 7);
    let result = evaluate_scene(&s.model, &s.objects, &good, &config).unwrap();
    let per_object = |label| result.outcomes.iter().filter(|o| o.object == label).count();
    assert!(s.objects.iter().all(|o| per_object(o.label) <= 10), "at most 10 per object");
    assert!(result.outcomes.len() <= 50 && result.outcomes.len() >= 30, "{} selected", result.outcomes.len());
    assert!(result.outcomes.iter().all(|o| Some(o.object) == o.grasp.object), "each assigned to its own object");
    assert!(result.summary.ap > 0.8, "good grasps: AP {:.3}", result.summary.ap);

    // Each good grasp turned 30-90 degrees about a random axis through its jaws' centre and
    // shifted 1-3 cm in a random direction.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let unit = |rng: &mut ChaCha8Rng| {
        Unit::new_normalize(Vector3::from_fn(|_, _| rng.random::<f64>() - 0.5) + Vector3::repeat(1e-9))
    };
    let perturbed: Vec<Grasp> = good
        .iter()
        .map(|g| {
            let centre = g.pose.translation.vector + g.approach() * g.depth;
            let turn = Rotation3::from_axis_angle(&unit(&mut rng), rng.random_range(30f64..90.0).to_radians());
            let shift = unit(&mut rng).into_inner() * rng.random_range(0.01..0.03);
            let rotation = UnitQuaternion::from_rotation_matrix(&turn) * g.pose.rotation;
            let point = centre + shift - rotation * Vector3::x() * g.depth;
            Grasp { pose: Isometry3::from_parts(Translation3::from(point), rotation), ..*g }
        })
        .collect();
    let bad = evaluate_scene(&s.model, &s.objects, &perturbed, &config).unwrap();
    eprintln!("good AP {:.3} ({} grasps), perturbed AP {:.3}", result.summary.ap, good.len(), bad.summary.ap);
    assert!(bad.summary.ap < 0.5 * result.summary.ap && bad.summary.ap < 0.3, "perturbed: AP {:.3}", bad.summary.ap);
}

fn options(out: &std::path::Path, scenes: std::path::PathBuf) -> EvalOptions {
    EvalOptions {
        scenes: vec![scenes],
        predictor: PredictorArgs::default(),
        grasps: None,
        config: None,
        out: out.into(),
        limit: Some(1),
        saved: None,
        captures: 1,
        model_voxel: 0.008,
        no_collision_filter: false,
    }
}

#[test]
fn a_failing_predictor_counts_as_zero_and_a_bad_scene_file_is_named() {
    let cell = config::load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut failing = RecordingPredictor::answering(Vec::new());
    failing.fail_with = Some(PredictError::EmptyCloud);
    let report =
        run_with_predictor(&options(dir.path(), project_file("scenes/novel.yaml")), &cell, &library, Box::new(failing))
            .unwrap();
    assert_eq!(report.predict_errors, 1);
    let novel = report.rows.iter().find(|r| r.split == "novel").unwrap();
    assert_eq!((novel.scenes, novel.summary.as_ref().unwrap().ap), (1, 0.0));
    for file in ["table.md", "table.json", "scenes.jsonl"] {
        assert!(dir.path().join(file).exists(), "{file}");
    }
    let jsonl = std::fs::read_to_string(dir.path().join("scenes.jsonl")).unwrap();
    assert!(jsonl.contains("the cloud has no points"), "the error is in the scene record");

    let bad = dir.path().join("broken.yaml");
    std::fs::write(&bad, "name: broken\ngenerate: [ {prefix: x").unwrap();
    let none = RecordingPredictor::answering(Vec::new());
    let err = run_with_predictor(&options(dir.path(), bad), &cell, &library, Box::new(none)).unwrap_err();
    assert!(err.to_string().contains("broken.yaml"), "{err}");
}

#[test]
fn dumped_grasps_evaluate_as_they_did_when_predicted() {
    let dir = tempfile::tempdir().unwrap();
    let first = EvalOptions {
        predictor: PredictorArgs { predictor: PredictorArg::Oracle, ..Default::default() },
        captures: 2,
        ..options(&dir.path().join("a"), project_file("scenes/paper-novel.yaml"))
    };
    let predicted = binpick::app::eval::run(&first).unwrap();
    let dumped = dir.path().join("a").join("grasps");
    assert!(dumped.join("paper-novel").is_dir(), "grasps are dumped per set and scene");
    // Oracle grasps are dumped unfiltered: replayed unfiltered they score as they did.
    let again =
        EvalOptions { grasps: Some(dumped), out: dir.path().join("b"), no_collision_filter: true, ..first.clone() };
    let replayed = binpick::app::eval::run(&again).unwrap();
    assert_eq!(replayed.predict_errors, 0);
    assert_eq!(predicted.rows, replayed.rows);
    let novel = predicted.rows.iter().find(|r| r.split == "novel").unwrap();
    assert_eq!((novel.scenes, novel.views), (1, 2));
    assert!(novel.summary.as_ref().unwrap().ap > 0.5);
}

#[test]
fn dumped_grasps_pass_the_filter_a_live_predictors_grasps_pass() {
    let dir = tempfile::tempdir().unwrap();
    let oracle = EvalOptions {
        predictor: PredictorArgs { predictor: PredictorArg::Oracle, ..Default::default() },
        ..options(&dir.path().join("oracle"), project_file("scenes/paper-novel.yaml"))
    };
    binpick::app::eval::run(&oracle).unwrap();
    let npy = |root: &std::path::Path| root.join("grasps/paper-novel/novel-a/0000.npy");
    let mut grasps = binpick::grasp::read_npy(&npy(&dir.path().join("oracle"))).unwrap();
    // The best grasp turned to approach from below: its palm and fingers go through the
    // object it held, so the model-free filter must drop it.
    let mut flipped = grasps[0];
    flipped.pose.rotation *= UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
    grasps.push(flipped);
    let dumps = dir.path().join("dumps");
    std::fs::create_dir_all(npy(&dumps).parent().unwrap()).unwrap();
    binpick::grasp::write_npy(&npy(&dumps), &grasps).unwrap();

    // A live predictor answering the same grasps: an external command, as `trials` runs one.
    let command = format!("cp {} {{grasps}}", npy(&dumps).display());
    let live = EvalOptions {
        predictor: PredictorArgs { predictor: PredictorArg::Command, command: Some(command), model: None },
        ..options(&dir.path().join("live"), project_file("scenes/paper-novel.yaml"))
    };
    let live = binpick::app::eval::run(&live).unwrap();
    assert_eq!(live.predict_errors, 0);
    let replay = |filter: bool, out: &str| {
        let replay = EvalOptions {
            grasps: Some(dumps.join("grasps")),
            no_collision_filter: !filter,
            ..options(&dir.path().join(out), project_file("scenes/paper-novel.yaml"))
        };
        binpick::app::eval::run(&replay).unwrap()
    };
    let (filtered, unfiltered) = (replay(true, "filtered"), replay(false, "unfiltered"));
    assert_eq!(live.rows, filtered.rows, "a dump and a live predictor of the same grasps score alike");
    let input = |run: &str| {
        let jsonl = std::fs::read_to_string(dir.path().join(run).join("scenes.jsonl")).unwrap();
        let record: serde_json::Value = serde_json::from_str(jsonl.lines().next().unwrap()).unwrap();
        record["views"][0]["result"]["input"].as_u64().unwrap() as usize
    };
    assert_eq!(input("unfiltered"), grasps.len(), "unfiltered, every dumped grasp is evaluated");
    assert!(input("filtered") < grasps.len(), "the flipped grasp is filtered out: {}", input("filtered"));
    assert_eq!(input("filtered"), input("live"));
    assert_ne!(filtered.rows, unfiltered.rows);
}

#[test]
fn ground_truth_labels_of_a_real_scene_score_high_and_their_perturbations_low() {
    use binpick::grasp::annotate::{
        LabelParams, SceneLabelOptions, SceneLabels, SceneObject, load_or_annotate, scene_grasps,
    };
    let s = real_scene("scenes/paper-novel.yaml");
    let library = ObjectLibrary::load(&s.cell.objects).unwrap();
    let spec =
        SceneSet::load(&project_file("scenes/paper-novel.yaml")).unwrap().find(None, s.cell.seeds.scenes).unwrap();
    let scene = generate(&s.cell, &library, &spec).unwrap();
    let cache = tempfile::tempdir().unwrap();
    let params = LabelParams::from_config(&s.cell.grasping.annotation).unwrap();
    let scan_objects = scene.scan_objects().unwrap();
    let objects: Vec<SceneObject> = scan_objects
        .iter()
        .map(|o| {
            let id = scene.models[&o.label].info.id.clone();
            let (labels, _) = load_or_annotate(cache.path(), &id, o.mesh, &params, None).unwrap();
            SceneObject { label: o.label, id, mesh: o.mesh, pose: o.pose, labels: Arc::new(labels) }
        })
        .collect();
    let labels =
        SceneLabels::new(objects, Some(&s.cell.bin), SceneLabelOptions::new(s.cell.grasping.evaluation_gripper))
            .unwrap();
    let truth = scene_grasps(&labels, 1);
    let config = EvalConfig::from_cell(&s.cell);
    let good = evaluate_scene(&s.model, &s.objects, &truth, &config).unwrap();
    assert!(good.outcomes.len() >= 20, "{} label grasps selected", good.outcomes.len());
    assert!(good.summary.ap > 0.7, "labels: AP {:.3}", good.summary.ap);
    // Each label grasp shifted 1.5 cm along its approach into the object: the fingers' base hits it.
    let pushed: Vec<Grasp> =
        truth.iter().map(|g| Grasp { pose: Translation3::from(g.approach() * 0.015) * g.pose, ..*g }).collect();
    let bad = evaluate_scene(&s.model, &s.objects, &pushed, &config).unwrap();
    eprintln!("label AP {:.3}, pushed AP {:.3}", good.summary.ap, bad.summary.ap);
    assert!(bad.summary.ap < 0.5 * good.summary.ap, "pushed in: AP {:.3}", bad.summary.ap);
}
