//! The learning-signal options (docs/granet.md, 'Learning signal'): normalised view targets,
//! DoV classes from object quantiles, the score trained over the whole grid, approach views
//! restricted to a tilt from straight down.
//! Each changes what it says and nothing else; the paper's defaults leave the loss and the
//! forward pass as they were; old model folders load as the paper's. The figures of the docs
//! come from the ignored `dataset_signal_statistics`.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;

use binpick::config::{ConfigError, parse};
use binpick::geometry::PointCloud;
use binpick::granet::config::DEFAULT_GRANET_YAML;
use binpick::granet::decode::decode_grasps;
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::target_stats::TargetStats;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::train::prepare;
use binpick::granet::value_classes::{class_histogram, object_quantile_classes};
use binpick::granet::{
    AllowedViews, ApproachConfig, Dataset, GraNetConfig, GraNetOutput, GranetPredictor, Guide, LossValues, SceneInput,
    SceneTargets, ScoreTargets, TrainingConfig, ValueClassesFrom, ViewTargets, granet_loss,
};
use binpick::grasp::predictor::Observation;
use binpick::grasp::views::grasp_views;
use nalgebra::{Point3, Vector3};

/// burn's flex RNG (parameter init) is one global: tests that seed it must not interleave.
static RNG: Mutex<()> = Mutex::new(());

fn lock() -> std::sync::MutexGuard<'static, ()> {
    RNG.lock().unwrap_or_else(|e| e.into_inner())
}

fn tiny() -> GraNetConfig {
    GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() }
}

fn tilted(config: &GraNetConfig, degrees: f64) -> GraNetConfig {
    GraNetConfig { approach: ApproachConfig { max_tilt_deg: Some(degrees) }, ..config.clone() }
}

fn with_training(config: &GraNetConfig, view_targets: ViewTargets, value: ValueClassesFrom) -> GraNetConfig {
    let training = TrainingConfig { view_targets, value_classes_from: value, ..TrainingConfig::default() };
    GraNetConfig { training, ..config.clone() }
}

fn outputs(out: &GraNetOutput) -> Vec<Vec<f32>> {
    let op = &out.operation;
    let mut v = vec![
        to_vec(out.objectness.clone()).unwrap(),
        to_vec(out.value_logits.clone()).unwrap(),
        to_vec(out.view_scores.clone()).unwrap(),
    ];
    v.extend([&op.scores, &op.angle_logits, &op.widths].map(|t| to_vec(t.clone()).unwrap()));
    v
}

/// The z of each decoded grasp's approach (grasp x): positive approaches from below.
fn approach_heights(out: &GraNetOutput, input: &SceneInput, config: &GraNetConfig) -> Vec<f64> {
    let grasps = decode_grasps(out, input, config).unwrap();
    assert!(!grasps.is_empty(), "no grasp to check");
    grasps.iter().map(|g| (g.pose.rotation * Vector3::x()).z).collect()
}

/// The keys of a model folder's `config.json`'s network config.
fn config_keys(path: &Path) -> Vec<String> {
    let manifest: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    manifest["config"].as_object().unwrap().keys().cloned().collect()
}

#[test]
fn an_old_config_json_loads_as_the_papers_and_a_new_one_records_its_options() {
    let _g = lock();
    // The shipped model folder predates the options.
    let shipped = config_keys(&binpick::config::project_file("models/granet-cpu/config.json"));
    assert!(!shipped.contains(&"training".into()) && !shipped.contains(&"approach".into()), "{shipped:?}");
    let model = GranetModel::load(&binpick::config::project_file("models/granet-cpu"), &cpu_device()).unwrap();
    assert!(model.config.training.is_paper() && model.config.approach.is_unrestricted());
    // config/granet.yaml has the old model's sizes; its value classes are now the quantiles,
    // its score targets the whole grid, and it decodes more than one grasp per point.
    let cpu = GraNetConfig::cpu().unwrap();
    assert_eq!(cpu.training.value_classes_from, ValueClassesFrom::ObjectQuantiles);
    assert_eq!(cpu.training.score_targets, ScoreTargets::WholeGrid);
    assert!(model.config.decode.is_paper() && !cpu.decode.is_paper());
    assert_eq!(
        model.config,
        GraNetConfig { training: model.config.training, decode: model.config.decode.clone(), ..cpu }
    );

    // A paper config writes no option, so its config.json is as before; others are recorded.
    let dir = tempfile::tempdir().unwrap();
    GranetModel::new(tiny(), &cpu_device(), 1).unwrap().save(dir.path()).unwrap();
    let keys = config_keys(&dir.path().join("config.json"));
    assert!(!keys.contains(&"training".into()) && !keys.contains(&"approach".into()), "{keys:?}");
    let config = tilted(&with_training(&tiny(), ViewTargets::Normalised, ValueClassesFrom::ObjectQuantiles), 90.0);
    GranetModel::new(config.clone(), &cpu_device(), 1).unwrap().save(dir.path()).unwrap();
    let text = std::fs::read_to_string(dir.path().join("config.json")).unwrap();
    for key in ["\"normalised\"", "\"object_quantiles\"", "\"max_tilt_deg\": 90.0"] {
        assert!(text.contains(key), "{key} missing from {text}");
    }
    assert_eq!(GranetModel::load(dir.path(), &cpu_device()).unwrap().config, config);
    // The score option is written only when not the paper's: a run begun before it existed
    // (its train.json without the key) still resumes.
    assert!(!text.contains("score_targets"), "{text}");
    let whole = GraNetConfig {
        training: TrainingConfig { score_targets: ScoreTargets::WholeGrid, ..config.training },
        ..config.clone()
    };
    GranetModel::new(whole.clone(), &cpu_device(), 1).unwrap().save(dir.path()).unwrap();
    assert!(std::fs::read_to_string(dir.path().join("config.json")).unwrap().contains("\"whole_grid\""));
    assert_eq!(GranetModel::load(dir.path(), &cpu_device()).unwrap().config, whole);
}

#[test]
fn the_yaml_keys_select_the_options_and_bad_values_are_clear_errors() {
    let yaml = |replace: &[(&str, &str)]| {
        let text = replace.iter().fold(DEFAULT_GRANET_YAML.to_string(), |t, (a, b)| t.replace(a, b));
        assert_ne!(text, DEFAULT_GRANET_YAML);
        parse::<GraNetConfig>(&text, Path::new("test.yaml"), Path::new("."))
    };
    let config = yaml(&[
        ("view_targets: paper", "view_targets: normalised"),
        ("value_classes_from: object_quantiles", "value_classes_from: paper"),
        ("max_tilt_deg: null", "max_tilt_deg: 90.0"),
        ("score_targets: whole_grid", "score_targets: paper"),
    ])
    .unwrap();
    assert_eq!(config.training.view_targets, ViewTargets::Normalised);
    assert_eq!(config.training.score_targets, ScoreTargets::Paper);
    assert_eq!(config.training.value_classes_from, ValueClassesFrom::Paper);
    // The shipped file keeps the two options the ablations kept.
    let shipped = parse::<GraNetConfig>(DEFAULT_GRANET_YAML, Path::new("granet.yaml"), Path::new(".")).unwrap();
    assert_eq!(shipped.training.value_classes_from, ValueClassesFrom::ObjectQuantiles);
    assert_eq!(shipped.training.score_targets, ScoreTargets::WholeGrid);
    assert_eq!(config.approach.max_tilt_deg, Some(90.0));
    for tilt in ["0.0", "200.0", ".nan", "0.5"] {
        let e = yaml(&[("max_tilt_deg: null", &format!("max_tilt_deg: {tilt}"))]).unwrap_err();
        assert!(matches!(&e, ConfigError::Invalid { field, .. } if field == "approach.max_tilt_deg"), "{tilt}: {e}");
    }
    let e = yaml(&[("view_targets: paper", "view_targets: squared")]).unwrap_err();
    assert!(matches!(e, ConfigError::Parse { .. }) && e.to_string().contains("squared"), "{e}");
    // An old file without the sections reads as the paper's.
    let old = DEFAULT_GRANET_YAML.split("\ntraining:").next().unwrap();
    let config = parse::<GraNetConfig>(old, Path::new("old.yaml"), Path::new(".")).unwrap();
    assert!(config.training.is_paper() && config.approach.is_unrestricted());
}

#[test]
fn a_restricted_forward_never_approaches_from_below_and_off_it_changes_nothing() {
    let _g = lock();
    let config = tiny();
    let model = GranetModel::new(config.clone(), &cpu_device(), 3).unwrap();
    let (points, _) = synthetic_scene(&config, config.points, 6, 4);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let free = model.network.forward(&config, &input, Guide::Predicted).unwrap();
    let above = AllowedViews::within_tilt(config.views, 90.0);
    assert!(
        free.grasp_views.iter().any(|&v| !above.contains(v as usize)),
        "the untrained head must pick some from below"
    );
    assert!(approach_heights(&free, &input, &config).iter().any(|&z| z > 0.0));
    // Every view allowed is the unrestricted network, bit for bit.
    let all = model.network.forward(&tilted(&config, 180.0), &input, Guide::Predicted).unwrap();
    assert_eq!((outputs(&all), &all.grasp_views), (outputs(&free), &free.grasp_views));

    for degrees in [90.0, 45.0] {
        let restricted = tilted(&config, degrees);
        let allowed = AllowedViews::of(&restricted).unwrap();
        let out = model.network.forward(&restricted, &input, Guide::Predicted).unwrap();
        // The view head runs before the choice: its scores are the same; the choice is the
        // best allowed view of each grasp point's scores.
        let scores = to_vec(out.view_scores.clone()).unwrap();
        assert_eq!(scores, to_vec(free.view_scores.clone()).unwrap());
        for (j, &v) in out.grasp_views.iter().enumerate() {
            let row = &scores[j * config.views..(j + 1) * config.views];
            assert!(allowed.contains(v as usize), "{degrees} deg: view {v}");
            assert!(row.iter().enumerate().all(|(u, &s)| !allowed.contains(u) || s <= row[v as usize]));
        }
        let cos = degrees.to_radians().cos();
        for z in approach_heights(&out, &input, &restricted) {
            // z = approach . (+z); within the tilt of straight down means -z >= cos(tilt).
            assert!(-z >= cos - 1e-9, "{degrees} deg: an approach with z {z}");
        }
    }
}

#[test]
fn the_predictor_of_a_restricted_model_keeps_its_grasps_above() {
    let _g = lock();
    let config = tilted(&tiny(), 90.0);
    let dir = tempfile::tempdir().unwrap();
    GranetModel::new(config.clone(), &cpu_device(), 5).unwrap().save(dir.path()).unwrap();
    let predictor = GranetPredictor::load(dir.path(), 0).unwrap();
    assert_eq!(predictor.model().config.approach.max_tilt_deg, Some(90.0));
    let (points, _) = synthetic_scene(&config, 2 * config.points, 6, 6);
    let cloud = PointCloud::from_points(points);
    let grasps = predictor.run(&Observation::new(&cloud, Point3::new(0.0, 0.0, 1.0))).unwrap().grasps;
    assert!(!grasps.is_empty());
    assert!(grasps.iter().all(|g| (g.pose.rotation * Vector3::x()).z <= 1e-9));
}

/// `targets` with every row's score at view 3 (approaching from straight below) raised to
/// `spike`, so that it is the best view of every row when `spike` is large.
fn with_spike_below(targets: &SceneTargets, spike: f32) -> SceneTargets {
    let mut t = targets.clone();
    assert!(grasp_views(t.views)[3].z < -0.9);
    t.view_scores.chunks_exact_mut(t.views).for_each(|row| row[3] = spike);
    t
}

#[test]
fn teacher_forcing_and_the_view_loss_keep_to_the_allowed_views() {
    let _g = lock();
    let config = tiny();
    let model = GranetModel::new(config.clone(), &cpu_device(), 7).unwrap();
    let (points, targets) = synthetic_scene(&config, config.points, 6, 8);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let spiked = with_spike_below(&targets, 5.0);
    let restricted = tilted(&config, 90.0);
    let allowed = AllowedViews::of(&restricted).unwrap();
    let point = |r: u32| input.input_index(r) as usize;

    let free = model.network.forward(&config, &input, Guide::Labels(&spiked)).unwrap();
    let labelled = |out: &GraNetOutput| -> Vec<(u32, &[f32])> {
        let rows = out.grasp_rows.iter().zip(&out.grasp_views);
        rows.filter_map(|(&r, &v)| Some((v, spiked.view_scores_of(point(r))?))).collect()
    };
    assert!(labelled(&free).len() > config.grasp_nodes / 2);
    assert!(labelled(&free).iter().all(|&(v, _)| v == 3), "unrestricted, the crops take the spike");
    let out = model.network.forward(&restricted, &input, Guide::Labels(&spiked)).unwrap();
    for (v, scores) in labelled(&out) {
        assert_eq!(v as usize, allowed.best(scores), "the crop takes the best allowed labelled view");
        assert_ne!(v, 3);
    }
    // The grid is stored at the best view, here the disallowed spike: no operation target.
    let loss = granet_loss(&out, &input, &spiked, &restricted).unwrap().values().unwrap();
    assert_eq!((loss.score, loss.angle, loss.width), (0.0, 0.0, 0.0));

    // Restricted, the view loss does not see the disallowed views' labels; unrestricted it does.
    let view = |config: &GraNetConfig, t: &SceneTargets| {
        let out = model.network.forward(config, &input, Guide::Labels(&targets)).unwrap();
        granet_loss(&out, &input, t, config).unwrap().values().unwrap().view
    };
    for targets_kind in [ViewTargets::Paper, ViewTargets::Normalised] {
        let free = with_training(&config, targets_kind, ValueClassesFrom::Paper);
        let restricted = tilted(&free, 90.0);
        assert_ne!(view(&free, &targets), view(&free, &spiked), "{targets_kind:?}");
        assert_eq!(view(&restricted, &targets), view(&restricted, &spiked), "{targets_kind:?}");
    }
}

/// Every loss term of one teacher-forced forward, under `config`'s training options.
fn loss_terms(out: &GraNetOutput, input: &SceneInput, targets: &SceneTargets, config: &GraNetConfig) -> LossValues {
    granet_loss(out, input, targets, config).unwrap().values().unwrap()
}

#[test]
fn the_view_mse_is_over_the_rows_each_option_says() {
    let _g = lock();
    let config = tiny();
    let model = GranetModel::new(config.clone(), &cpu_device(), 9).unwrap();
    let (points, mut targets) = synthetic_scene(&config, config.points, 6, 10);
    // Half the rows lose every collision-free candidate, as most rows of a real scene have.
    let views = config.views;
    for (r, row) in targets.view_scores.chunks_exact_mut(views).enumerate() {
        if r % 2 == 0 {
            row.fill(0.0);
        }
    }
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.forward(&input, Guide::Labels(&targets)).unwrap();
    let predicted = to_vec(out.view_scores.clone()).unwrap();
    let (mut paper, mut normalised) = ((0.0f64, 0usize), (0.0f64, 0usize));
    for (j, &r) in out.grasp_rows.iter().enumerate() {
        let i = input.input_index(r) as usize;
        if !targets.objectness[i] {
            continue;
        }
        let zeros = vec![0.0; views];
        let label = targets.view_scores_of(i).unwrap_or(&zeros);
        let p = &predicted[j * views..(j + 1) * views];
        let mse = |scale: f32| {
            p.iter().zip(label).map(|(&p, &y)| f64::from(p - y / scale).powi(2)).sum::<f64>() / views as f64
        };
        paper = (paper.0 + mse(1.0), paper.1 + 1);
        let max = label.iter().fold(0.0f32, |m, &s| m.max(s));
        if max > 0.0 {
            normalised = (normalised.0 + mse(max), normalised.1 + 1);
        }
    }
    assert!(normalised.1 > 0 && normalised.1 < paper.1, "{normalised:?} of {paper:?}");
    let by_hand = |(sum, n): (f64, usize)| (sum / n as f64) as f32;
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs();
    let before = loss_terms(&out, &input, &targets, &config);
    let after =
        loss_terms(&out, &input, &targets, &with_training(&config, ViewTargets::Normalised, ValueClassesFrom::Paper));
    assert!(close(before.view, by_hand(paper)), "paper: {} against {}", before.view, by_hand(paper));
    assert!(close(after.view, by_hand(normalised)), "normalised: {} against {}", after.view, by_hand(normalised));
    // The other terms do not depend on the view targets.
    let others = |l: &LossValues| [l.objectness, l.value, l.score, l.angle, l.width];
    assert_eq!(others(&before), others(&after));
}

#[test]
fn the_whole_grid_score_loss_counts_every_slot_of_the_labelled_view_and_the_paper_only_positive_best_angles() {
    let _g = lock();
    let config = tiny();
    let model = GranetModel::new(config.clone(), &cpu_device(), 15).unwrap();
    let (points, mut targets) = synthetic_scene(&config, config.points, 6, 16);
    // Half the depths of every grid fail (all angles 0), as deep grasps into a pile do.
    let (angles, depths) = (targets.angles, targets.depths);
    for grid in targets.scores.chunks_exact_mut(angles * depths) {
        grid[..angles * depths / 2].fill(0.0);
    }
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.forward(&input, Guide::Labels(&targets)).unwrap();
    let predicted = to_vec(out.operation.scores.clone()).unwrap();
    let huber = |x: f32| if x.abs() <= 1.0 { 0.5 * x * x } else { x.abs() - 0.5 };
    let (mut grid, mut paper) = ((0.0f64, 0usize), (0.0f64, 0usize));
    for (j, &r) in out.grasp_rows.iter().enumerate() {
        let i = input.input_index(r) as usize;
        let Some((scores, _)) = targets.grid(i) else { continue };
        if !targets.objectness[i] || targets.best_view(i) != Some(out.grasp_views[j] as usize) {
            continue;
        }
        let p = &predicted[j * depths * angles..(j + 1) * depths * angles];
        grid.0 += p.iter().zip(scores).map(|(&p, &y)| f64::from(huber(p - y))).sum::<f64>();
        grid.1 += depths * angles;
        for d in 0..depths {
            let row = &scores[d * angles..(d + 1) * angles];
            let a = binpick::granet::targets::argmax(row);
            if row[a] > 0.1 {
                paper = (paper.0 + f64::from(huber(p[d * angles + a] - row[a])), paper.1 + 1);
            }
        }
    }
    assert!(paper.1 > 0 && paper.1 * 2 < grid.1, "{paper:?} of {grid:?}");
    let by_hand = |(sum, n): (f64, usize)| (sum / n as f64) as f32;
    let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs();
    let whole = GraNetConfig {
        training: TrainingConfig { score_targets: ScoreTargets::WholeGrid, ..config.training },
        ..config.clone()
    };
    let (before, after) = (loss_terms(&out, &input, &targets, &config), loss_terms(&out, &input, &targets, &whole));
    assert!(close(before.score, by_hand(paper)), "paper: {} against {}", before.score, by_hand(paper));
    assert!(close(after.score, by_hand(grid)), "whole grid: {} against {}", after.score, by_hand(grid));
    // Only the score term changes.
    let others = |l: &LossValues| [l.objectness, l.value, l.view, l.angle, l.width];
    assert_eq!(others(&before), others(&after));
}

#[test]
fn quantile_classes_balance_the_dov_targets_and_the_paper_keeps_the_stored_ones() {
    let _g = lock();
    let config = GraNetConfig::tiny();
    let (points, targets) = synthetic_scene(&config, 3 * config.points, 6, 12);
    let classes = object_quantile_classes(&targets.value, &targets.objectness, config.value_classes).unwrap();
    let h = class_histogram(&classes, config.value_classes);
    let background = targets.objectness.iter().filter(|&&o| !o).count();
    assert_eq!(h[0], background, "{h:?}: the synthetic objects all have a positive value");
    let per_class = (targets.len() - background) as f64 / 9.0;
    assert!(h[1..].iter().all(|&c| (c as f64 - per_class).abs() <= 1.0), "{h:?}");
    let stored = class_histogram(&targets.dov, config.value_classes);
    assert_ne!(stored, h, "the stored classes are another split");

    let paper = prepare(&points, &targets, &config, 13).unwrap().1;
    let quantiles = with_training(&config, ViewTargets::Paper, ValueClassesFrom::ObjectQuantiles);
    let (input, relabelled) = prepare(&points, &targets, &quantiles, 13).unwrap();
    // The same points; the classes are the whole sample's quantiles, not the chosen points'.
    assert_eq!((&paper.value, &paper.objectness), (&relabelled.value, &relabelled.objectness));
    let stored_of: HashMap<u32, u8> = targets.value.iter().zip(&targets.dov).map(|(v, &c)| (v.to_bits(), c)).collect();
    let class_of: HashMap<u32, u8> = targets.value.iter().zip(&classes).map(|(v, &c)| (v.to_bits(), c)).collect();
    for (k, v) in relabelled.value.iter().enumerate() {
        assert_eq!(relabelled.dov[k], class_of[&v.to_bits()]);
        assert_eq!(paper.dov[k], stored_of[&v.to_bits()]);
    }
    // And the value loss trains on them.
    let model = GranetModel::new(config.clone(), &cpu_device(), 14).unwrap();
    let out = model.forward(&input, Guide::Labels(&paper)).unwrap();
    let (a, b) = (loss_terms(&out, &input, &paper, &config), loss_terms(&out, &input, &relabelled, &quantiles));
    assert_ne!(a.value, b.value);
    assert_eq!((a.objectness, a.view, a.score), (b.objectness, b.view, b.score));
}

/// Prints the figures of docs/granet.md, 'Learning signal', for the first samples of a dataset:
/// `BINPICK_SIGNAL_DATA=DIR [BINPICK_SIGNAL_SAMPLES=60] cargo test --release --test it
/// granet::signal::dataset_signal_statistics -- --ignored --nocapture`.
#[test]
#[ignore = "reads a generated dataset; run by hand for the docs' figures"]
fn dataset_signal_statistics() {
    let _g = lock();
    let Ok(dir) = std::env::var("BINPICK_SIGNAL_DATA") else {
        eprintln!("set BINPICK_SIGNAL_DATA to a dataset folder");
        return;
    };
    let samples: usize = std::env::var("BINPICK_SIGNAL_SAMPLES").map_or(60, |s| s.parse().unwrap());
    let dataset = Dataset::open(Path::new(&dir)).unwrap();
    let config = GraNetConfig::cpu().unwrap();
    // The teacher-forced selections follow the labels and the geometry, not the weights.
    let model = GranetModel::new(config.clone(), &cpu_device(), 0).unwrap();
    let mut stats = TargetStats::new(config.value_classes, 90.0);
    for index in 0..samples.min(dataset.len()) {
        let sample = dataset.load(index).unwrap();
        stats.add(&sample.targets).unwrap();
        let (input, targets) = prepare(&sample.points, &sample.targets, &config, index as u64).unwrap();
        let out = model.forward(&input, Guide::Labels(&targets)).unwrap();
        let chosen: Vec<usize> = out.grasp_rows.iter().map(|&r| input.input_index(r) as usize).collect();
        stats.add_grasp_points(&targets, &chosen);
    }
    eprintln!("{dir}, the first {} samples, CPU-sized config:\n{stats}", stats.samples);
}
