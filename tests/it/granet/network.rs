//! The whole GraNet network: output shapes at the tiny and CPU configs, independence from
//! the input order, determinism under a seed, gradients from the full loss reaching every
//! parameter, save -> load -> identical outputs, and a tiny model overfitting one scene.

use std::sync::Mutex;

use binpick::geometry::PointCloud;
use binpick::granet::model_folder::{GranetModel, ModelFolderError};
use binpick::granet::modules::{Formulation, dropout};
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::train::prepare;
use binpick::granet::{
    GraNetConfig, GraNetOutput, GranetError, GranetPredictor, Guide, SceneInput, SceneTargets, granet_loss,
};
use binpick::grasp::predictor::Observation;
use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;
use burn::tensor::Gradients;
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// burn's flex RNG (parameter init, dropout) is one global: tests that seed it must not interleave.
static RNG: Mutex<()> = Mutex::new(());

fn lock() -> std::sync::MutexGuard<'static, ()> {
    RNG.lock().unwrap_or_else(|e| e.into_inner())
}

fn tiny_without_dropout() -> GraNetConfig {
    GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() }
}

fn scene(config: &GraNetConfig, seed: u64) -> (Vec<Point3<f32>>, SceneTargets) {
    synthetic_scene(config, config.points, 6, seed)
}

/// Every output tensor's values, in a fixed order.
fn values(out: &GraNetOutput) -> Vec<Vec<f32>> {
    let op = &out.operation;
    vec![
        to_vec(out.objectness.clone()).unwrap(),
        to_vec(out.value_logits.clone()).unwrap(),
        to_vec(out.view_scores.clone()).unwrap(),
        to_vec(op.scores.clone()).unwrap(),
        to_vec(op.angle_logits.clone()).unwrap(),
        to_vec(op.widths.clone()).unwrap(),
    ]
}

fn distinct(rows: &[u32]) -> bool {
    let mut sorted = rows.to_vec();
    sorted.sort_unstable();
    sorted.windows(2).all(|w| w[0] != w[1])
}

#[test]
fn the_network_has_the_configured_shapes() {
    let _g = lock();
    for config in [GraNetConfig::tiny(), GraNetConfig::cpu().unwrap()] {
        let device = cpu_device();
        let model = GranetModel::new(config.clone(), &device, 1).unwrap();
        let (points, _) = scene(&config, 2);
        let input = SceneInput::new(&points, &config, 0).unwrap();
        let out = model.forward(&input, Guide::Predicted).unwrap();
        let (n1, n2, n3) = (config.gfe_nodes, config.object_nodes, config.grasp_nodes);
        let (d, a) = (config.crop.depths.len(), config.angles);
        assert_eq!(out.objectness.dims(), [n1, 2]);
        assert_eq!(out.value_logits.dims(), [n2, config.value_classes]);
        assert_eq!(out.view_scores.dims(), [n3, config.views]);
        for t in [&out.operation.scores, &out.operation.angle_logits, &out.operation.widths] {
            assert_eq!(t.dims(), [n3, d, a]);
        }
        assert_eq!((out.gfe_rows.len(), out.object_mask.len(), out.grasp_views.len()), (n1, n1, n3));
        assert!(distinct(&out.gfe_rows), "FPS picks distinct nodes");
        // Each stage keeps rows of the one before it.
        assert!(out.object_rows.iter().all(|r| out.gfe_rows.contains(r)));
        assert!(out.grasp_rows.iter().all(|r| out.object_rows.contains(r)));
        for (j, &g) in out.grasp_gfe_index.iter().enumerate() {
            assert_eq!(out.gfe_rows[g as usize], out.grasp_rows[j]);
        }
        assert!(out.grasp_views.iter().all(|&v| (v as usize) < config.views));
        assert!(values(&out).iter().flatten().all(|v| v.is_finite()));
    }
}

#[test]
fn permuting_the_input_points_changes_no_output() {
    let _g = lock();
    let config = GraNetConfig::tiny();
    let device = cpu_device();
    let model = GranetModel::new(config.clone(), &device, 3).unwrap();
    let (points, _) = scene(&config, 4);
    let mut shuffled = points.clone();
    shuffled.shuffle(&mut ChaCha8Rng::seed_from_u64(5));
    assert_ne!(points, shuffled);
    let (a, b) = (SceneInput::new(&points, &config, 7).unwrap(), SceneInput::new(&shuffled, &config, 7).unwrap());
    assert_ne!(a.order, b.order, "the inputs' orders differ");
    let (out_a, out_b) = (model.forward(&a, Guide::Predicted).unwrap(), model.forward(&b, Guide::Predicted).unwrap());
    assert_eq!(values(&out_a), values(&out_b));
    // The same points were chosen, as input points.
    let chosen = |input: &SceneInput, pts: &[Point3<f32>], out: &GraNetOutput| -> Vec<Point3<f32>> {
        out.grasp_rows.iter().map(|&r| pts[input.input_index(r) as usize]).collect()
    };
    assert_eq!(chosen(&a, &points, &out_a), chosen(&b, &shuffled, &out_b));
    // Another sampling seed is another canonical order: FPS and the crops change.
    let c = SceneInput::new(&points, &config, 8).unwrap();
    assert_ne!(values(&model.forward(&c, Guide::Predicted).unwrap()), values(&out_a));
}

/// Outputs on the autodiff device (dropout and batch statistics live) after seeding.
fn training_outputs(seed: u64) -> Vec<Vec<f32>> {
    let config = GraNetConfig::tiny();
    let device = cpu_device().autodiff();
    let model = GranetModel::new(config.clone(), &device, seed).unwrap();
    dropout::seed_thread(seed);
    let (points, _) = scene(&config, 9);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    values(&model.forward(&input, Guide::Predicted).unwrap())
}

#[test]
fn a_fixed_seed_gives_identical_outputs() {
    let _g = lock();
    assert!(GraNetConfig::tiny().dropout > 0.0, "the test should exercise dropout");
    let a = training_outputs(21);
    for (i, (x, y)) in a.iter().zip(&training_outputs(21)).enumerate() {
        let diff = x.iter().zip(y).filter(|(p, q)| p != q).count();
        assert_eq!(diff, 0, "output {i}: {diff} of {} values differ", x.len());
    }
    assert_ne!(a, training_outputs(22), "the seed must reach the weights");
}

/// Sum of |grad| per trained parameter.
struct GradSums<'a> {
    grads: &'a Gradients,
    sums: Vec<Option<f32>>,
    names: Vec<String>,
    path: Vec<String>,
}

impl ModuleVisitor for GradSums<'_> {
    fn enter_module(&mut self, name: &str, _container: &str) {
        self.path.push(name.to_string());
    }

    fn exit_module(&mut self, _name: &str, _container: &str) {
        self.path.pop();
    }

    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        // Batch norm's running statistics are visited too: state, not trained.
        if !param.val().is_require_grad() {
            return;
        }
        let sum = param.val().grad(self.grads).map(|g| to_vec(g).unwrap().iter().map(|v| v.abs()).sum());
        self.sums.push(sum);
        self.names.push(format!("{} {:?}", self.path.join("."), param.val().dims()));
    }
}

#[test]
fn every_parameter_gets_a_gradient_from_the_full_loss() {
    let _g = lock();
    let config = tiny_without_dropout();
    let device = cpu_device().autodiff();
    let model = GranetModel::new(config.clone(), &device, 31).unwrap();
    let (points, targets) = scene(&config, 32);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.forward(&input, Guide::Labels(&targets)).unwrap();
    let loss = granet_loss(&out, &input, &targets, &config).unwrap();
    let terms = loss.values().unwrap();
    for (name, v) in [
        ("objectness", terms.objectness),
        ("value", terms.value),
        ("view", terms.view),
        ("score", terms.score),
        ("angle", terms.angle),
        ("width", terms.width),
    ] {
        assert!(v.is_finite() && v > 0.0, "the {name} term is {v}: every head should be trained");
    }
    let grads = loss.total.backward();
    let mut v = GradSums { grads: &grads, sums: vec![], names: vec![], path: vec![] };
    model.network.visit(&mut v);
    assert!(v.sums.len() > 40, "{} parameters", v.sums.len());
    for (i, s) in v.sums.iter().enumerate() {
        // 1e-6 sits above float noise; a parameter cut off from the loss gets none at all.
        assert!(s.is_some_and(|s| s > 1e-6), "parameter {i} ({}) has gradient {s:?}", v.names[i]);
    }
}

/// A training step's loss and gradients are the same in `Formulation::Fast` (what `binpick
/// train` runs) and `Formulation::Reference` (burn's batch norm, the crop MLP over every slot,
/// burn's max): CPU sizes, teacher forcing, dropout on (the same seed draws the same masks).
#[test]
fn the_fast_formulation_trains_on_the_loss_and_gradients_of_the_reference() {
    let _g = lock();
    let config = GraNetConfig::cpu().unwrap();
    let device = cpu_device().autodiff();
    let (points, targets) = synthetic_scene(&config, 6000, 8, 42);
    let (input, targets) = prepare(&points, &targets, &config, 43).unwrap();
    let run = |formulation: Formulation| {
        // A fresh model each time, and the same dropout masks (the thread's generator, seeded).
        let model = GranetModel::new(config.clone(), &device, 41).unwrap();
        dropout::seed_thread(41);
        let out = model.network.forward_as(&config, &input, Guide::Labels(&targets), formulation).unwrap();
        let loss = granet_loss(&out, &input, &targets, &config).unwrap();
        let terms = loss.values().unwrap();
        let grads = loss.total.backward();
        let mut v = GradSums { grads: &grads, sums: vec![], names: vec![], path: vec![] };
        model.network.visit(&mut v);
        (terms, v.sums.into_iter().map(|s| s.unwrap_or(0.0)).collect::<Vec<f32>>(), v.names)
    };
    let (fast, fast_grads, names) = run(Formulation::Fast);
    let (reference, reference_grads, _) = run(Formulation::Reference);
    let close = |a: f32, b: f32, tolerance: f32| (a - b).abs() <= tolerance * b.abs().max(1e-3);
    assert!(fast.score > 0.0 && fast.angle > 0.0, "the operation head is trained: {fast:?}");
    for (name, a, b) in [
        ("total", fast.total, reference.total),
        ("objectness", fast.objectness, reference.objectness),
        ("value", fast.value, reference.value),
        ("view", fast.view, reference.view),
        ("score", fast.score, reference.score),
        ("angle", fast.angle, reference.angle),
        ("width", fast.width, reference.width),
    ] {
        assert!(close(a, b, 1e-4), "{name}: {a} fast, {b} reference");
    }
    assert!(fast_grads.iter().filter(|&&g| g > 0.0).count() > 40);
    // Relative, with a floor for the float noise of parameters the loss barely sees.
    let floor = 1e-5 * reference_grads.iter().fold(0.0f32, |m, &g| m.max(g));
    for ((a, b), name) in fast_grads.iter().zip(&reference_grads).zip(&names) {
        assert!((a - b).abs() <= 1e-3 * b + floor, "{name}: sum |gradient| {a} fast, {b} reference");
    }
}

#[test]
fn teacher_forcing_takes_the_labelled_grasp_points_and_views() {
    let _g = lock();
    let config = GraNetConfig::tiny();
    let model = GranetModel::new(config.clone(), &cpu_device(), 41).unwrap();
    let (points, targets) = scene(&config, 42);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.forward(&input, Guide::Labels(&targets)).unwrap();
    let point = |r: u32| input.input_index(r) as usize;
    for (&r, &m) in out.gfe_rows.iter().zip(&out.object_mask) {
        assert_eq!(m, targets.objectness[point(r)]);
    }
    // The grasp points are the object nodes of highest labelled value.
    let lowest_kept = out.grasp_rows.iter().map(|&r| targets.value[point(r)]).fold(f32::INFINITY, f32::min);
    let highest_left = out
        .object_rows
        .iter()
        .filter(|r| !out.grasp_rows.contains(r))
        .map(|&r| targets.value[point(r)])
        .fold(f32::NEG_INFINITY, f32::max);
    assert!(lowest_kept >= highest_left, "{lowest_kept} < {highest_left}");
    for (&r, &v) in out.grasp_rows.iter().zip(&out.grasp_views) {
        assert_eq!(Some(v as usize), targets.best_view(point(r)));
    }
}

#[test]
fn save_then_load_gives_identical_outputs() {
    let _g = lock();
    let config = tiny_without_dropout();
    let (points, targets) = scene(&config, 52);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    // One training step, so that weights and batch-norm statistics are not the initial ones.
    let mut model = GranetModel::new(config.clone(), &cpu_device().autodiff(), 51).unwrap();
    let loss =
        granet_loss(&model.forward(&input, Guide::Labels(&targets)).unwrap(), &input, &targets, &config).unwrap();
    let grads = GradientsParams::from_grads(loss.total.backward(), &model.network);
    model.network = AdamConfig::new().init().step(1e-2, model.network, grads);
    let trained = GranetModel { network: model.network.valid(), ..model };
    let dir = tempfile::tempdir().unwrap();
    trained.save(dir.path()).unwrap();
    let loaded = GranetModel::load(dir.path(), &cpu_device()).unwrap();
    assert_eq!(loaded.config, config);
    let before = values(&trained.forward(&input, Guide::Predicted).unwrap());
    assert_eq!(values(&loaded.forward(&input, Guide::Predicted).unwrap()), before);
    let fresh = GranetModel::new(config.clone(), &cpu_device(), 51).unwrap();
    assert_ne!(
        values(&fresh.forward(&input, Guide::Predicted).unwrap()),
        before,
        "the step must have changed something"
    );

    // A folder without weights, and weights that do not fit the config, are clear errors.
    let empty = tempfile::tempdir().unwrap();
    let e = GranetModel::load(empty.path(), &cpu_device()).unwrap_err();
    assert!(matches!(e, ModelFolderError::NotFound { .. }) && e.to_string().contains("binpick train"), "{e}");
    let manifest = dir.path().join("config.json");
    let text = std::fs::read_to_string(&manifest).unwrap().replace("\"features\": 32", "\"features\": 24");
    std::fs::write(&manifest, text).unwrap();
    let e = GranetModel::load(dir.path(), &cpu_device()).unwrap_err();
    assert!(matches!(e, ModelFolderError::Weights { .. }), "{e}");
}

/// Adam steps on one scene until `done(losses so far)` or `steps`; the losses before each step.
fn train(
    model: &mut GranetModel,
    input: &SceneInput,
    targets: &SceneTargets,
    steps: usize,
    done: impl Fn(&[f32]) -> bool,
) -> Vec<f32> {
    let mut optimizer = AdamConfig::new().init();
    let mut losses = Vec::new();
    for _ in 0..steps {
        let out = model.forward(input, Guide::Labels(targets)).unwrap();
        let loss = granet_loss(&out, input, targets, &model.config).unwrap();
        losses.push(loss.values().unwrap().total);
        if done(&losses) {
            break;
        }
        let grads = GradientsParams::from_grads(loss.total.backward(), &model.network);
        model.network = optimizer.step(3e-3, model.network.clone(), grads);
    }
    losses
}

#[test]
fn a_tiny_model_overfits_one_scene() {
    let _g = lock();
    let config = tiny_without_dropout();
    let (points, targets) = scene(&config, 62);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let mut model = GranetModel::new(config.clone(), &cpu_device().autodiff(), 61).unwrap();
    let losses = train(&mut model, &input, &targets, 300, |losses| losses[losses.len() - 1] < losses[0] / 10.0);
    let (first, last) = (losses[0], losses[losses.len() - 1]);
    eprintln!("overfit: loss {first} -> {last} in {} steps", losses.len() - 1);
    assert!(last < first / 10.0, "loss {first} -> {last} after {} steps", losses.len());
}

#[test]
fn bad_scenes_are_errors() {
    let _g = lock();
    let config = GraNetConfig::tiny();
    let (mut points, targets) = scene(&config, 71);
    assert!(matches!(SceneInput::new(&points[..100], &config, 0), Err(GranetError::TooMany { len: 100, .. })));
    let model = GranetModel::new(config.clone(), &cpu_device(), 1).unwrap();
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let short = SceneTargets { dov: targets.dov[..10].to_vec(), ..targets.clone() };
    assert!(matches!(model.forward(&input, Guide::Labels(&short)), Err(GranetError::Shape { .. })));
    points[5].y = f32::NAN;
    assert!(matches!(SceneInput::new(&points, &config, 0), Err(GranetError::NonFinite { index: 5, .. })));
}

#[test]
fn the_predictor_decodes_grasps_on_the_cloud_and_predict_runs_it() {
    let _g = lock();
    let config = GraNetConfig::tiny();
    let dir = tempfile::tempdir().unwrap();
    let model_dir = dir.path().join("model");
    // Trained a little on a pile of its own, so that it tells objects from the floor.
    let (points, targets) = synthetic_scene(&config, config.points, 6, 80);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let mut model = GranetModel::new(config.clone(), &cpu_device().autodiff(), 81).unwrap();
    train(&mut model, &input, &targets, 40, |_| false);
    GranetModel { network: model.network.valid(), ..model }.save(&model_dir).unwrap();
    let predictor = GranetPredictor::load(&model_dir, 0).unwrap();
    // A pile in the bin, 0.5 m in front of the robot: more points than the network takes.
    let (points, _) = synthetic_scene(&config, 3 * config.points, 6, 82);
    let shift = Vector3::new(0.5, 0.0, 0.02);
    let cloud = PointCloud::from_points(points.iter().map(|p| p + shift).collect());
    let run = predictor.run(&Observation::new(&cloud, Point3::new(0.5, 0.0, 1.0))).unwrap();
    assert_eq!(run.input.len(), config.points);
    let objectness = to_vec(run.output.objectness.clone()).unwrap();
    let on_object = run
        .output
        .grasp_gfe_index
        .iter()
        .filter(|&&g| objectness[2 * g as usize + 1] > objectness[2 * g as usize])
        .count();
    assert_eq!(run.grasps.len(), on_object, "one grasp per grasp point predicted on an object");
    assert!(on_object > config.grasp_nodes / 2, "{on_object} of {} grasp points on objects", config.grasp_nodes);
    for g in &run.grasps {
        let t = g.pose.translation.vector.cast::<f32>();
        assert!(cloud.points.iter().any(|p| (p.coords - t).norm() < 1e-5), "grasp at {t:?} is not a cloud point");
        assert!((0.0..=0.1).contains(&g.width) && g.height == 0.02);
        assert!(config.crop.depths.contains(&g.depth));
        assert!((g.pose.rotation.to_rotation_matrix().matrix().determinant() - 1.0).abs() < 1e-9);
    }

    let binpick = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_binpick")).args(args).output().unwrap();
        (out.status.success(), String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr))
    };
    let ply = dir.path().join("pile.ply");
    binpick::render::write_cloud(&ply, &cloud).unwrap();
    let out = dir.path().join("g.json");
    let (ply, out, model) = (ply.to_str().unwrap(), out.to_str().unwrap(), model_dir.to_str().unwrap());
    let (ok, text) = binpick(&["predict", ply, "--predictor", "granet", "--model", model, "--out", out, "--no-filter"]);
    assert!(ok && text.contains("granet:"), "{text}");
    let grasps: Vec<binpick::grasp::Grasp> = serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap();
    assert!(!grasps.is_empty(), "{text}");
    for picture in ["g.png", "g.objects.png", "g.values.png"] {
        assert!(std::fs::read(dir.path().join(picture)).unwrap().starts_with(b"\x89PNG"), "{picture}");
    }
    let (ok, text) =
        binpick(&["predict", ply, "--predictor", "granet", "--model", dir.path().join("none").to_str().unwrap()]);
    assert!(!ok && text.contains("binpick train") && !text.contains("panicked"), "{text}");
}
