//! `binpick train` on a tiny dataset of synthetic scenes: the loss falls, the folder holds a
//! loadable model, its history and curves, an interrupted run resumes to the same weights as
//! an uninterrupted one, and bad options are clear errors.

use std::path::Path;
use std::sync::Mutex;

use binpick::app::train::run;
use binpick::granet::dataset::{Sample, write_sample};
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::train::{EpochRecord, TrainError, TrainOptions};
use binpick::granet::{GraNetConfig, Guide, SceneInput};
use nalgebra::Point3;

use crate::support::max_abs_diff;

/// burn's flex RNG is one global: training runs must not interleave.
static RNG: Mutex<()> = Mutex::new(());

fn lock() -> std::sync::MutexGuard<'static, ()> {
    RNG.lock().unwrap_or_else(|e| e.into_inner())
}

/// `scenes` synthetic scenes of one view each, and the tiny config as YAML.
fn tiny_dataset(dir: &Path, scenes: usize) -> std::path::PathBuf {
    let config = GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() };
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    for s in 0..scenes {
        let (points, targets) = synthetic_scene(&config, config.points + 200, 6, 100 + s as u64);
        let name = Sample::name_of(&format!("synthetic-{s:03}"), 0);
        let sample = Sample { name: name.clone(), points, viewpoint: Point3::new(0.0, 0.0, 1.0), targets };
        write_sample(&data.join(format!("{name}.bpds")), &sample).unwrap();
    }
    let yaml = dir.join("tiny.yaml");
    std::fs::write(&yaml, yaml_serde::to_string(&config).unwrap()).unwrap();
    yaml
}

fn options(dir: &Path, yaml: &Path, out: &str, epochs: usize) -> TrainOptions {
    TrainOptions {
        config: Some(yaml.to_path_buf()),
        data: dir.join("data"),
        more_data: Vec::new(),
        out: dir.join(out),
        epochs,
        batch: 1,
        lr: 3e-3,
        late_lr: 1e-3,
        late_from: 2,
        validation: 0.25,
        seed: 5,
        jitter: 0.001,
        no_rotate: false,
        limit: None,
        eval_scenes: None,
        eval_limit: 0,
        cell_config: None,
        device: "cpu".into(),
        init_from: None,
    }
}

#[test]
fn a_short_run_lowers_the_loss_and_leaves_a_loadable_model() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let yaml = tiny_dataset(dir.path(), 8);
    let history = run(&options(dir.path(), &yaml, "model", 4)).unwrap();
    assert_eq!(history.len(), 4);
    let (first, last) = (&history[0], &history[3]);
    assert!(last.train.total < 0.7 * first.train.total, "train loss {} -> {}", first.train.total, last.train.total);
    // Six training scenes generalise to little: the held-out loss is only reported.
    assert!(history.iter().all(|r| r.validation.is_some_and(|v| v.total.is_finite())));
    assert_eq!((first.lr, last.lr), (3e-3, 1e-3), "the late learning rate from epoch 2 on");
    assert_eq!(first.steps, 6, "6 of 8 scenes train, one per step");
    let out = dir.path().join("model");
    for file in [
        "config.json",
        "weights.bpk",
        "history.json",
        "curves.png",
        "train.json",
        "checkpoints/epoch-004/optimizer.bpk",
    ] {
        assert!(out.join(file).is_file(), "{file} is missing");
    }
    let kept: Vec<_> = std::fs::read_dir(out.join("checkpoints")).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(kept, ["epoch-004"], "only the latest checkpoint is kept");
    let model = GranetModel::load(&out, &cpu_device()).unwrap();
    assert_eq!(model.provenance["epochs"], 4);
}

/// Two dataset folders train as one: half the scenes moved to a second folder give the run of
/// the whole folder, step for step.
#[test]
fn a_second_dataset_folder_trains_as_part_of_one_dataset() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let yaml = tiny_dataset(dir.path(), 6);
    let whole = run(&options(dir.path(), &yaml, "whole", 1)).unwrap();
    let more = dir.path().join("more");
    std::fs::create_dir_all(&more).unwrap();
    for s in 3..6 {
        let file = format!("{}.bpds", Sample::name_of(&format!("synthetic-{s:03}"), 0));
        std::fs::rename(dir.path().join("data").join(&file), more.join(&file)).unwrap();
    }
    let split = TrainOptions { more_data: vec![more.clone()], ..options(dir.path(), &yaml, "split", 1) };
    let parts = run(&split).unwrap();
    let steps = whole[0].steps;
    assert_eq!(without_times(parts), without_times(whole), "the same samples, order and losses");
    let model = GranetModel::load(&dir.path().join("split"), &cpu_device()).unwrap();
    assert_eq!(model.provenance["samples"], steps, "one sample per step");
    assert_eq!(model.provenance["more_datasets"][0], more.display().to_string());
    let train_json = std::fs::read_to_string(dir.path().join("split/train.json")).unwrap();
    assert!(train_json.contains("more_data"), "{train_json}");
    let alone = run(&options(dir.path(), &yaml, "half", 1)).unwrap();
    assert!(alone[0].steps < steps, "without the second folder, fewer samples");
}

fn final_outputs(dir: &Path, out: &str) -> Vec<f32> {
    let model = GranetModel::load(&dir.join(out), &cpu_device()).unwrap();
    let (points, _) = synthetic_scene(&model.config, model.config.points, 6, 999);
    let input = SceneInput::new(&points, &model.config, 0).unwrap();
    let out = model.forward(&input, Guide::Predicted).unwrap();
    [out.objectness, out.value_logits, out.view_scores].into_iter().flat_map(|t| to_vec(t).unwrap()).collect()
}

fn without_times(history: Vec<EpochRecord>) -> Vec<EpochRecord> {
    history.into_iter().map(|r| EpochRecord { seconds: 0.0, ..r }).collect()
}

#[test]
fn an_interrupted_run_resumes_to_the_same_weights() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let yaml = tiny_dataset(dir.path(), 6);
    // As `binpick train` runs: batches of two samples on two threads, the paper's dropout.
    std::fs::write(&yaml, yaml_serde::to_string(&GraNetConfig { dropout: 0.2, ..GraNetConfig::tiny() }).unwrap())
        .unwrap();
    let options = |out: &str, epochs| TrainOptions { batch: 2, ..options(dir.path(), &yaml, out, epochs) };
    let whole = without_times(run(&options("whole", 3)).unwrap());
    // Stopped after one epoch, then run again with the full count: it resumes after epoch 1.
    run(&options("parts", 1)).unwrap();
    let resumed = without_times(run(&options("parts", 3)).unwrap());
    assert_eq!(resumed, whole);
    assert_eq!(final_outputs(dir.path(), "parts"), final_outputs(dir.path(), "whole"));
    // A finished run asked for no more epochs does nothing more.
    assert_eq!(without_times(run(&options("parts", 3)).unwrap()), whole);
}

#[test]
fn bad_options_and_other_runs_are_clear_errors() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let yaml = tiny_dataset(dir.path(), 3);
    let e = run(&TrainOptions { epochs: 0, ..options(dir.path(), &yaml, "m", 1) }).unwrap_err();
    assert!(matches!(e, TrainError::BadOption { option: "epochs", .. }), "{e}");
    let e = run(&TrainOptions { data: dir.path().join("none"), ..options(dir.path(), &yaml, "m", 1) }).unwrap_err();
    assert!(e.to_string().contains("none"), "{e}");
    run(&options(dir.path(), &yaml, "m", 1)).unwrap();
    let e = run(&TrainOptions { lr: 1e-2, ..options(dir.path(), &yaml, "m", 2) }).unwrap_err();
    assert!(matches!(e, TrainError::OtherRun { .. }) && e.to_string().contains("train.json"), "{e}");
    // Decoding is not training: the run resumes with the file's decoding changed, and its
    // folder records the new one.
    let config = binpick::config::load::<GraNetConfig>(&yaml).unwrap();
    let decoded =
        GraNetConfig { decode: binpick::granet::DecodeConfig { grasps_per_point: 3, ..Default::default() }, ..config };
    std::fs::write(&yaml, yaml_serde::to_string(&decoded).unwrap()).unwrap();
    assert_eq!(run(&options(dir.path(), &yaml, "m", 2)).unwrap().len(), 2);
    assert_eq!(GranetModel::load(&dir.path().join("m"), &cpu_device()).unwrap().config, decoded);
}

#[test]
fn a_fine_tune_starts_from_the_given_folders_weights() {
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let yaml = tiny_dataset(dir.path(), 4);
    run(&options(dir.path(), &yaml, "start", 2)).unwrap();
    run(&TrainOptions { seed: 9, ..options(dir.path(), &yaml, "fresh", 1) }).unwrap();
    // At a vanishing learning rate the fine-tuned weights stay those it started from.
    let tune = |out: &str, from: &str| TrainOptions {
        lr: 1e-9,
        late_lr: 1e-9,
        seed: 9,
        init_from: Some(dir.path().join(from)),
        ..options(dir.path(), &yaml, out, 1)
    };
    run(&tune("tuned", "start")).unwrap();
    let provenance = GranetModel::load(&dir.path().join("tuned"), &cpu_device()).unwrap().provenance;
    assert_eq!(provenance["init_from"], dir.path().join("start").display().to_string());
    let start = final_outputs(dir.path(), "start");
    let near = max_abs_diff(&final_outputs(dir.path(), "tuned"), &start);
    let far = max_abs_diff(&final_outputs(dir.path(), "fresh"), &start);
    assert!(near < 1e-3 && far > 100.0 * near, "from the folder {near}, from seeded weights {far}");
    // Another network, or no model there: clear errors before any training.
    let other = dir.path().join("other.yaml");
    let wider = GraNetConfig { dropout: 0.0, k: 4, ..GraNetConfig::tiny() };
    std::fs::write(&other, yaml_serde::to_string(&wider).unwrap()).unwrap();
    let e = run(&TrainOptions { config: Some(other), ..tune("mismatch", "start") }).unwrap_err();
    assert!(matches!(e, TrainError::BadOption { option: "init-from", .. }), "{e}");
    let e = run(&tune("nothing", "missing")).unwrap_err();
    assert!(e.to_string().contains("missing"), "{e}");
}

#[test]
fn a_run_with_every_learning_signal_option_trains_and_records_them() {
    use binpick::granet::{ApproachConfig, ScoreTargets, TrainingConfig, ValueClassesFrom, ViewTargets};
    let _g = lock();
    let dir = tempfile::tempdir().unwrap();
    let paper = tiny_dataset(dir.path(), 6);
    let config = GraNetConfig {
        training: TrainingConfig {
            view_targets: ViewTargets::Normalised,
            value_classes_from: ValueClassesFrom::ObjectQuantiles,
            score_targets: ScoreTargets::WholeGrid,
        },
        approach: ApproachConfig { max_tilt_deg: Some(90.0) },
        ..binpick::config::load(&paper).unwrap()
    };
    let yaml = dir.path().join("signal.yaml");
    std::fs::write(&yaml, yaml_serde::to_string(&config).unwrap()).unwrap();
    let history = run(&options(dir.path(), &yaml, "model", 3)).unwrap();
    let (first, last) = (&history[0].train, &history[2].train);
    assert!(last.total < first.total, "train loss {} -> {}", first.total, last.total);
    assert!(first.view > 0.0 && first.value > 0.0, "{first:?}");
    assert_eq!(GranetModel::load(&dir.path().join("model"), &cpu_device()).unwrap().config, config);
}
