//! `binpick train`: GraNet trained on a dataset of `granet::dataset` samples with the paper's
//! recipe (docs/granet.md, 'Training recipe'): the full loss, Adam, batch 2, lr 1e-3 then
//! 5e-4 for the last epochs, teacher forcing; augmentation by rotation about the vertical and
//! jitter; the network's N points sampled afresh every epoch.
//!
//! The output folder holds:
//! - `train.json`: the options (but `--epochs`) and the network config (a resume with
//!   others is refused);
//! - `checkpoints/epoch-NNN/`: model, optimizer state and history after the latest epoch
//!   (older ones are removed once it is complete, so one checkpoint travels with the model);
//!   a run resumes from it and gives the same weights as one that was never interrupted
//!   (each epoch's randomness is seeded from the seed and the epoch);
//! - `config.json` + `weights.bpk`: the latest model, loadable with `--model`;
//! - `history.json` (per epoch: learning rate, mean train and validation loss terms, AP on
//!   held-out scenes when enabled) and `curves.png`.
//!
//! The loop evaluates and draws nothing itself: its caller's [`EpochHooks`] give the AP of
//! each epoch's model and draw the curves (`app::train` runs `binpick eval`'s evaluation and
//! writes `curves.png`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use burn::module::Module;
use burn::optim::AdamConfig;
use burn::prelude::Device;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::batch_step::{BatchThreads, batch_gradients};
use super::dataset::{Augmentation, Dataset, DatasetError, augment};
use super::input::mix64;
use super::loss::{LossValues, granet_loss};
use super::model_folder::{GranetModel, ModelFolderError};
use super::modules::Formulation;
use super::network::Guide;
use super::predictor::sample_indices;
use super::tensor::device_named;
use super::value_classes::{ValueClassesFrom, object_quantile_classes};
use super::{DecodeConfig, GraNetConfig, GranetError, SceneInput};
use crate::atomic_file;
use crate::config::{self, ConfigError};

/// A training run's options; `train.json` records them but `out`, `epochs` and `device`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainOptions {
    /// GraNet sizes (default: the embedded CPU-sized config/granet.yaml).
    pub config: Option<PathBuf>,
    /// Dataset folder (`binpick dataset generate`).
    pub data: PathBuf,
    /// More dataset folders trained on beside `data`, as one dataset. Written to `train.json`
    /// only when given, so older runs still resume.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub more_data: Vec<PathBuf>,
    /// Output model folder.
    #[serde(skip)]
    pub out: PathBuf,
    /// Epochs in all (a finished run resumes to train more when this grows).
    #[serde(skip)]
    pub epochs: usize,
    /// Scenes per optimiser step.
    pub batch: usize,
    /// Adam's learning rate before epoch `late_from`.
    pub lr: f64,
    /// Learning rate from epoch `--late-from` on (counting from 0; the paper: after 8 of 10).
    pub late_lr: f64,
    /// The first epoch (from 0) trained at `late_lr`.
    pub late_from: usize,
    /// Fraction of the dataset's scenes held out for the validation loss.
    pub validation: f64,
    /// Seeds the initial weights, the split, the epoch orders, augmentation and point sampling.
    pub seed: u64,
    /// Jitter added to every point, metres (standard deviation).
    pub jitter: f32,
    /// No random rotation about the vertical axis.
    pub no_rotate: bool,
    /// Train on the first N samples only.
    pub limit: Option<usize>,
    /// Scene set for the AP on held-out scenes after every epoch (default: scenes/seen.yaml).
    pub eval_scenes: Option<PathBuf>,
    /// Scenes of that set to evaluate per epoch (0: no AP).
    pub eval_limit: usize,
    /// Cell config for the AP evaluation (default: the embedded config/sim.yaml).
    pub cell_config: Option<PathBuf>,
    /// Where the network runs: cpu, or cuda / cuda:N in a build with `--features cuda`.
    #[serde(skip)]
    pub device: String,
    /// Start from this model folder's weights (fine-tuning) with a fresh optimiser instead of
    /// from seeded ones; its network config must be `config`'s (decoding aside). Written to
    /// `train.json` only when set, so older runs still resume.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init_from: Option<PathBuf>,
}

/// Why a training run could not start, go on or write its output.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrainError {
    /// The network config file could not be read or is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The dataset could not be opened or a sample read.
    #[error(transparent)]
    Dataset(#[from] DatasetError),
    /// A model or checkpoint folder could not be loaded or saved.
    #[error(transparent)]
    Model(#[from] ModelFolderError),
    /// A sample did not fit the network (sizes, counts, non-finite values).
    #[error(transparent)]
    Granet(#[from] GranetError),
    /// The per-epoch evaluation of the caller's [`EpochHooks`] failed.
    #[error(transparent)]
    Eval(Box<dyn std::error::Error + Send + Sync>),
    /// An asset the run needs (the cell config, a scene set) could not be loaded.
    #[error(transparent)]
    Asset(#[from] crate::assets::AssetError),
    /// An option is out of range or inconsistent with the others or the dataset.
    #[error("--{option} {value}: {reason}")]
    BadOption {
        /// The option's name, without `--`.
        option: &'static str,
        /// The value given.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A file of the output folder could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why it failed.
        reason: String,
    },
    /// The output folder belongs to a run with other options or another network config.
    #[error(
        "{path} was written by a run with other options or another network config; \
         use another --out, or the same options to resume\n  theirs: {theirs}\n  ours:   {ours}"
    )]
    OtherRun {
        /// Its `train.json`.
        path: PathBuf,
        /// That run's options and config, as JSON.
        theirs: String,
        /// This run's, as JSON.
        ours: String,
    },
}

/// What `train.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct RunSpec {
    options: TrainOptions,
    network: GraNetConfig,
}

/// AP on the held-out scenes, percent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ApFigures {
    /// Scenes evaluated.
    pub scenes: usize,
    /// AP averaged over the friction levels.
    pub ap: f64,
    /// AP at friction mu = 0.8 (the paper's AP_0.8), when that level is evaluated.
    pub ap_08: Option<f64>,
    /// AP at friction mu = 0.4 (the paper's AP_0.4), when that level is evaluated.
    pub ap_04: Option<f64>,
}

/// One epoch of `history.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// The epoch, counting from 0.
    pub epoch: usize,
    /// The learning rate it was trained at.
    pub lr: f64,
    /// Optimiser steps (batches) taken.
    pub steps: usize,
    /// Mean loss terms over the training samples.
    pub train: LossValues,
    /// Mean loss terms over the held-out samples, `None` without any.
    pub validation: Option<LossValues>,
    /// AP of the epoch's model on held-out scenes, when the hooks evaluate it.
    pub ap: Option<ApFigures>,
    /// Wall time of the epoch, seconds, evaluation included.
    pub seconds: f64,
}

/// What the caller adds to the training loop; every hook does nothing by default.
pub trait EpochHooks {
    /// Called once before the first epoch (after the options, the dataset, the output folder
    /// and the model are checked): e.g. load what the evaluation needs.
    fn start(&mut self, _options: &TrainOptions) -> Result<(), TrainError> {
        Ok(())
    }
    /// AP of the model after epoch `epoch` (0-based) on held-out scenes; `None`: no AP.
    fn evaluate(&mut self, _model: &GranetModel, _epoch: usize) -> Result<Option<ApFigures>, TrainError> {
        Ok(None)
    }
    /// Called with the history after each epoch's checkpoint, model and `history.json` are
    /// written: e.g. draw the curves.
    fn on_epoch(&mut self, _history: &[EpochRecord]) -> Result<(), TrainError> {
        Ok(())
    }
}

/// Hooks that do nothing: training without evaluation or pictures.
pub struct NoHooks;

impl EpochHooks for NoHooks {}

/// Trains (or resumes) and returns the history, calling `hooks` around every epoch.
pub fn train(options: &TrainOptions, hooks: &mut dyn EpochHooks) -> Result<Vec<EpochRecord>, TrainError> {
    check_options(options)?;
    let network: GraNetConfig = match &options.config {
        Some(path) => config::load(path)?,
        None => GraNetConfig::cpu()?,
    };
    let folders: Vec<PathBuf> = std::iter::once(&options.data).chain(&options.more_data).cloned().collect();
    let dataset = Dataset::open_all(&folders)?;
    let (mut train, held_out) = dataset.split(options.validation);
    if let Some(limit) = options.limit {
        train.truncate(limit);
    }
    if train.is_empty() {
        return Err(TrainError::BadOption {
            option: "data",
            value: options.data.display().to_string(),
            reason: format!("no training samples left of {} after holding out {}", dataset.len(), held_out.len()),
        });
    }
    // Decoding does not change what is trained: a run resumes whatever it is set to.
    let spec = RunSpec { options: options.clone(), network: trained_config(&network) };
    claim_out(&options.out, &spec)?;

    let device = device_named(&options.device)?.autodiff();
    let (mut model, mut optimizer, mut history) = match latest_checkpoint(&options.out) {
        Some((epoch, dir)) => {
            tracing::info!("resuming after epoch {epoch} from {}", dir.display());
            let model = GranetModel::load(&dir, &device)?;
            let optimizer = AdamConfig::new()
                .init()
                .load(dir.join(OPTIMIZER_FILE))
                .map_err(|e| TrainError::Io { path: dir.join(OPTIMIZER_FILE), reason: e.to_string() })?;
            let history: Vec<EpochRecord> = read_json(&dir.join(HISTORY_FILE))?;
            // The checkpoint's config is the run's but for decoding, which follows --config.
            (GranetModel { config: network.clone(), ..model }, optimizer, history)
        }
        None => (initial_model(options, &network, &device)?, AdamConfig::new().init(), Vec::new()),
    };
    hooks.start(options)?;
    let augmentation = Augmentation { rotate: !options.no_rotate, jitter: options.jitter };
    for epoch in history.len()..options.epochs {
        let started = Instant::now();
        let lr = if epoch >= options.late_from { options.late_lr } else { options.lr };
        device.seed(mix(options.seed, epoch as u64, 0));
        let order = Dataset::epoch_order(&train, options.seed, epoch as u64);
        let bar = progress(order.len(), epoch, options.epochs);
        let mut sums = LossSums::default();
        let mut steps = 0;
        for batch in order.chunks(options.batch) {
            let config = &model.config;
            let step = batch_gradients(
                &model.network,
                config,
                Formulation::Fast,
                BatchThreads::PerSample,
                &batch.iter().map(|&i| dropout_seed(options.seed, epoch, i)).collect::<Vec<_>>(),
                |k| -> Result<_, TrainError> {
                    let index = batch[k];
                    let sample = dataset.load(index)?;
                    let sample = augment(&sample, &augmentation, mix(options.seed, epoch as u64, index as u64 + 1));
                    Ok(prepare(
                        &sample.points,
                        &sample.targets,
                        config,
                        mix(options.seed, epoch as u64, !(index as u64)),
                    )?)
                },
            )?;
            for loss in &step.losses {
                sums.add(loss);
            }
            bar.inc(batch.len() as u64);
            model.network = optimizer.step(lr, model.network, step.grads);
            steps += 1;
            let message = format!("loss {:.4}", sums.mean().map_or(f32::NAN, |m| m.total));
            // Without a terminal the bar draws nothing: a line per tenth of the epoch for the log.
            let tenth = order.len().div_ceil(10).max(1) as u64;
            if bar.is_hidden() && bar.position() / tenth != (bar.position() - batch.len() as u64) / tenth {
                eprintln!("epoch {}: {}/{} samples, {message}", epoch + 1, bar.position(), order.len());
            }
            bar.set_message(message);
        }
        bar.finish_and_clear();
        let snapshot = GranetModel { network: model.network.valid(), ..model.clone() };
        let validation = validation_loss(&snapshot, &dataset, &held_out, options.seed)?;
        let ap = hooks.evaluate(&snapshot, epoch)?;
        let record = EpochRecord {
            epoch,
            lr,
            steps,
            train: sums.mean().ok_or(GranetError::Empty { what: "training losses" })?,
            validation,
            ap,
            seconds: started.elapsed().as_secs_f64(),
        };
        tracing::info!("epoch {epoch}: {}", describe(&record));
        eprintln!("epoch {}/{}: {}", epoch + 1, options.epochs, describe(&record));
        history.push(record);
        let mut finished = snapshot;
        finished.provenance = serde_json::json!({
            "dataset": options.data.display().to_string(),
            "more_datasets": options.more_data,
            "samples": train.len(),
            "validation_samples": held_out.len(),
            "seed": options.seed,
            "init_from": options.init_from,
            "epochs": history.len(),
            "last_epoch": history.last(),
        });
        save_checkpoint(&options.out, epoch, &finished, &optimizer, &history)?;
        finished.save(&options.out)?;
        write_json(&options.out.join(HISTORY_FILE), &history)?;
        hooks.on_epoch(&history)?;
        model.provenance = finished.provenance;
    }
    Ok(history)
}

/// What of a config training depends on: all of it but decoding.
fn trained_config(config: &GraNetConfig) -> GraNetConfig {
    GraNetConfig { decode: DecodeConfig::default(), ..config.clone() }
}

/// A run's first weights: seeded, or those of `--init-from` (its config checked against ours).
fn initial_model(options: &TrainOptions, network: &GraNetConfig, device: &Device) -> Result<GranetModel, TrainError> {
    let Some(dir) = &options.init_from else {
        return Ok(GranetModel::new(network.clone(), device, options.seed)?);
    };
    let start = GranetModel::load(dir, device)?;
    if trained_config(&start.config) != trained_config(network) {
        return Err(TrainError::BadOption {
            option: "init-from",
            value: dir.display().to_string(),
            reason: "its network config is not the one given by --config".into(),
        });
    }
    Ok(GranetModel { config: network.clone(), ..start })
}

const OPTIMIZER_FILE: &str = "optimizer.bpk";
const HISTORY_FILE: &str = "history.json";
const SPEC_FILE: &str = "train.json";

fn check_options(o: &TrainOptions) -> Result<(), TrainError> {
    let bad = |option, value: String, reason: &str| Err(TrainError::BadOption { option, value, reason: reason.into() });
    if o.epochs == 0 {
        return bad("epochs", "0".into(), "must be at least 1");
    }
    if o.batch == 0 {
        return bad("batch", "0".into(), "must be at least 1");
    }
    for (option, lr) in [("lr", o.lr), ("late-lr", o.late_lr)] {
        if !(lr.is_finite() && lr > 0.0 && lr < 1.0) {
            return bad(option, lr.to_string(), "must be in (0, 1)");
        }
    }
    if !(0.0..1.0).contains(&o.validation) {
        return bad("validation", o.validation.to_string(), "must be in [0, 1)");
    }
    if !(o.jitter.is_finite() && (0.0..0.05).contains(&o.jitter)) {
        return bad("jitter", o.jitter.to_string(), "must be in [0, 0.05) m");
    }
    Ok(())
}

/// Samples the network's N points of a sample (seeded) and the targets that go with them,
/// with the DoV classes of `training.value_classes_from` (computed over the whole sample).
pub fn prepare(
    points: &[Point3<f32>],
    targets: &super::SceneTargets,
    config: &GraNetConfig,
    seed: u64,
) -> Result<(SceneInput, super::SceneTargets), GranetError> {
    if points.is_empty() {
        return Err(GranetError::Empty { what: "sample points" });
    }
    let indices = sample_indices(points.len(), config.points, seed);
    let chosen: Vec<Point3<f32>> = indices.iter().map(|&i| points[i]).collect();
    let mut selected = targets.select(&indices)?;
    if config.training.value_classes_from == ValueClassesFrom::ObjectQuantiles {
        let classes = object_quantile_classes(&targets.value, &targets.objectness, config.value_classes)?;
        selected.dov = indices.iter().map(|&i| classes[i]).collect();
    }
    Ok((SceneInput::new(&chosen, config, seed)?, selected))
}

/// The seed of a sample's dropout masks in an epoch: apart from the items of augmentation
/// (`index + 1`) and point sampling (`!index`) by its high bits.
fn dropout_seed(seed: u64, epoch: usize, index: usize) -> u64 {
    mix(seed, epoch as u64, (index as u64) << 32 | 0xd0)
}

/// A seed for one (run, epoch, item): SplitMix-style mixing, so neighbouring inputs differ.
fn mix(seed: u64, epoch: u64, item: u64) -> u64 {
    mix64(seed ^ epoch.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ item.wrapping_mul(0xbf58_476d_1ce4_e5b9))
}

#[derive(Default)]
struct LossSums {
    n: usize,
    sum: [f64; 7],
}

impl LossSums {
    fn add(&mut self, v: &LossValues) {
        let terms = [v.total, v.objectness, v.value, v.view, v.score, v.angle, v.width];
        for (s, t) in self.sum.iter_mut().zip(terms) {
            *s += f64::from(t);
        }
        self.n += 1;
    }

    fn mean(&self) -> Option<LossValues> {
        (self.n > 0).then(|| {
            let m = self.sum.map(|s| (s / self.n as f64) as f32);
            LossValues { total: m[0], objectness: m[1], value: m[2], view: m[3], score: m[4], angle: m[5], width: m[6] }
        })
    }
}

/// Mean loss over the validation samples, teacher-forced, without augmentation, with the
/// same point sampling every epoch.
fn validation_loss(
    model: &GranetModel,
    dataset: &Dataset,
    indices: &[usize],
    seed: u64,
) -> Result<Option<LossValues>, TrainError> {
    let mut sums = LossSums::default();
    for &index in indices {
        let sample = dataset.load(index)?;
        let (input, targets) =
            prepare(&sample.points, &sample.targets, &model.config, mix(seed, u64::MAX, index as u64))?;
        let out = model.forward(&input, Guide::Labels(&targets))?;
        sums.add(&granet_loss(&out, &input, &targets, &model.config)?.values()?);
    }
    Ok(sums.mean())
}

fn describe(r: &EpochRecord) -> String {
    let mut s = format!("lr {:e}, train loss {:.4}", r.lr, r.train.total);
    if let Some(v) = &r.validation {
        s += &format!(", validation loss {:.4}", v.total);
    }
    if let Some(ap) = &r.ap {
        s += &format!(", AP {:.2} on {} scenes", ap.ap, ap.scenes);
    }
    s + &format!(" ({:.0} s)", r.seconds)
}

fn progress(len: usize, epoch: usize, epochs: usize) -> indicatif::ProgressBar {
    let template =
        format!("epoch {}/{epochs} {{bar:40}} {{pos}}/{{len}} samples {{elapsed}} (eta {{eta}}) {{msg}}", epoch + 1);
    indicatif::ProgressBar::new(len as u64).with_style(
        indicatif::ProgressStyle::with_template(&template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    )
}

/// Writes `train.json`, or checks that the one there is ours.
fn claim_out(out: &Path, spec: &RunSpec) -> Result<(), TrainError> {
    let path = out.join(SPEC_FILE);
    if path.is_file() {
        // As JSON text read back: the fields left out of the file (`--out`, `--epochs`) do not
        // count, and an f32 compares as it was written.
        let theirs: serde_json::Value = read_json(&path)?;
        let ours: serde_json::Value = serde_json::to_string(spec)
            .and_then(|text| serde_json::from_str(&text))
            .map_err(|e| TrainError::Io { path: path.clone(), reason: e.to_string() })?;
        if theirs != ours {
            return Err(TrainError::OtherRun { path, theirs: theirs.to_string(), ours: ours.to_string() });
        }
        return Ok(());
    }
    std::fs::create_dir_all(out).map_err(|e| TrainError::Io { path: out.into(), reason: e.to_string() })?;
    write_json(&path, spec)
}

fn checkpoint_dir(out: &Path, epoch: usize) -> PathBuf {
    out.join("checkpoints").join(format!("epoch-{:03}", epoch + 1))
}

/// The epoch number NNN of a `checkpoints/epoch-NNN` folder (counted from 1), if it is one.
fn checkpoint_number(dir: &Path) -> Option<usize> {
    dir.file_name()?.to_str()?.strip_prefix("epoch-")?.parse().ok()
}

/// The latest epoch whose checkpoint is complete (its history is written last).
fn latest_checkpoint(out: &Path) -> Option<(usize, PathBuf)> {
    let entries = std::fs::read_dir(out.join("checkpoints")).ok()?;
    entries
        .filter_map(|e| {
            let path = e.ok()?.path();
            let epoch = checkpoint_number(&path)?;
            path.join(HISTORY_FILE).is_file().then_some((epoch, path))
        })
        .max_by_key(|(epoch, _)| *epoch)
}

fn save_checkpoint(
    out: &Path,
    epoch: usize,
    model: &GranetModel,
    optimizer: &burn::optim::ModuleOptimizer,
    history: &[EpochRecord],
) -> Result<(), TrainError> {
    let dir = checkpoint_dir(out, epoch);
    model.save(&dir)?;
    let path = dir.join(OPTIMIZER_FILE);
    optimizer.save(&path).map_err(|e| TrainError::Io { path: path.clone(), reason: e.to_string() })?;
    write_json(&dir.join(HISTORY_FILE), &history)?;
    remove_checkpoints_before(out, epoch)
}

/// Removes the checkpoints of epochs before `epoch`, whose own is complete: a long run's folder
/// (committed with the model to resume elsewhere) holds one checkpoint, not one per epoch.
fn remove_checkpoints_before(out: &Path, epoch: usize) -> Result<(), TrainError> {
    let root = out.join("checkpoints");
    let entries = std::fs::read_dir(&root).map_err(|e| TrainError::Io { path: root.clone(), reason: e.to_string() })?;
    for entry in entries.flatten() {
        let path = entry.path();
        if checkpoint_number(&path).is_some_and(|n| n <= epoch) {
            std::fs::remove_dir_all(&path).map_err(|e| TrainError::Io { path: path.clone(), reason: e.to_string() })?;
        }
    }
    Ok(())
}

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), TrainError> {
    let io = |reason: String| TrainError::Io { path: path.into(), reason };
    let bytes = serde_json::to_vec_pretty(value).map_err(|e| io(e.to_string()))?;
    atomic_file::write_bytes(path, &bytes).map_err(|e| io(e.to_string()))
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, TrainError> {
    let io = |reason: String| TrainError::Io { path: path.into(), reason };
    let bytes = std::fs::read(path).map_err(|e| io(e.to_string()))?;
    serde_json::from_slice(&bytes).map_err(|e| io(e.to_string()))
}
