//! `binpick train`: the training loop (`granet::train`) with the hooks the command adds: the
//! AP of every epoch's model on held-out scenes (`binpick eval`'s evaluation, when
//! `--eval-limit` is not 0) and `curves.png`.

use std::path::{Path, PathBuf};

use super::args::{PredictorArg, PredictorArgs};
use super::eval::{EvalOptions, run_with_predictor};
use crate::assets::ObjectLibrary;
use crate::config::{self, CellConfig, project_file};
use crate::granet::model_folder::GranetModel;
use crate::granet::predictor::GranetPredictor;
use crate::granet::train::{ApFigures, EpochHooks, EpochRecord, TrainError, TrainOptions, train};
use crate::plot::{Figure, Panel, Series, palette, write_figure_png};

/// Command-line options of `binpick train` ([`TrainOptions`]).
#[derive(Debug, Clone, clap::Args)]
pub struct TrainArgs {
    /// GraNet sizes (default: the embedded CPU-sized config/granet.yaml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Dataset folder (`binpick dataset generate`); repeat to train on several as one. Not
    /// `--data`: that global flag names the shipped data, and clap merges two arguments of one name.
    #[arg(long, value_name = "DIR", required = true)]
    pub dataset: Vec<PathBuf>,
    /// Output model folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Epochs in all (a finished run resumes to train more when this grows).
    #[arg(long, default_value_t = 10)]
    pub epochs: usize,
    /// Scenes per optimiser step.
    #[arg(long, default_value_t = 2)]
    pub batch: usize,
    /// Learning rate (Adam) until epoch `--late-from`.
    #[arg(long, default_value_t = 1e-3)]
    pub lr: f64,
    /// Learning rate from epoch `--late-from` on (counting from 0; the paper: after 8 of 10).
    #[arg(long, default_value_t = 5e-4)]
    pub late_lr: f64,
    /// The epoch (from 0) from which `--late-lr` applies.
    #[arg(long, default_value_t = 8)]
    pub late_from: usize,
    /// Fraction of the dataset's scenes held out for the validation loss.
    #[arg(long, default_value_t = 0.1)]
    pub validation: f64,
    /// Seed of the weights, the epoch order, the augmentation and the sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Jitter added to every point, metres (standard deviation).
    #[arg(long, default_value_t = 0.001)]
    pub jitter: f32,
    /// No random rotation about the vertical axis.
    #[arg(long)]
    pub no_rotate: bool,
    /// Train on the first N samples only.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Scene set for the AP on held-out scenes after every epoch (default: scenes/seen.yaml).
    #[arg(long)]
    pub eval_scenes: Option<PathBuf>,
    /// Scenes of that set to evaluate per epoch (0: no AP).
    #[arg(long, default_value_t = 3)]
    pub eval_limit: usize,
    /// Cell config for the AP evaluation (default: the embedded config/sim.yaml).
    #[arg(long)]
    pub cell_config: Option<PathBuf>,
    /// Where the network runs: cpu, or cuda / cuda:N in a build with `--features cuda`.
    #[arg(long, default_value = "cpu")]
    pub device: String,
    /// Fine-tune: start from this model folder's weights, with a fresh optimiser (its network
    /// config must be `--config`'s; decoding may differ).
    #[arg(long, value_name = "DIR")]
    pub init_from: Option<PathBuf>,
}

impl From<TrainArgs> for TrainOptions {
    fn from(mut a: TrainArgs) -> Self {
        // clap guarantees one at least (`required`).
        let data = if a.dataset.is_empty() { PathBuf::new() } else { a.dataset.remove(0) };
        Self {
            config: a.config,
            data,
            more_data: a.dataset,
            out: a.out,
            epochs: a.epochs,
            batch: a.batch,
            lr: a.lr,
            late_lr: a.late_lr,
            late_from: a.late_from,
            validation: a.validation,
            seed: a.seed,
            jitter: a.jitter,
            no_rotate: a.no_rotate,
            limit: a.limit,
            eval_scenes: a.eval_scenes,
            eval_limit: a.eval_limit,
            cell_config: a.cell_config,
            device: a.device,
            init_from: a.init_from,
        }
    }
}

/// Trains (or resumes) as `binpick train` does and returns the history.
pub fn run(options: &TrainOptions) -> Result<Vec<EpochRecord>, TrainError> {
    let mut hooks = CommandHooks { eval: None, out: options.out.clone() };
    train(options, &mut hooks)
}

/// The command's hooks: per-epoch AP when enabled, and the curves.
struct CommandHooks {
    eval: Option<EvalSetup>,
    out: PathBuf,
}

/// What the per-epoch AP evaluation needs, loaded once.
struct EvalSetup {
    cell: CellConfig,
    library: ObjectLibrary,
    scenes: PathBuf,
    limit: usize,
    cell_config: Option<PathBuf>,
}

impl EpochHooks for CommandHooks {
    fn start(&mut self, options: &TrainOptions) -> Result<(), TrainError> {
        if options.eval_limit == 0 {
            return Ok(());
        }
        let cell = config::load_cell(options.cell_config.as_deref())?;
        let library = ObjectLibrary::load(&cell.objects)?;
        let scenes = options.eval_scenes.clone().unwrap_or_else(|| project_file("scenes/seen.yaml"));
        self.eval = Some(EvalSetup {
            cell,
            library,
            scenes,
            limit: options.eval_limit,
            cell_config: options.cell_config.clone(),
        });
        Ok(())
    }

    fn evaluate(&mut self, model: &GranetModel, epoch: usize) -> Result<Option<ApFigures>, TrainError> {
        let Some(setup) = &self.eval else { return Ok(None) };
        ap(setup, model, &self.out, epoch)
    }

    fn on_epoch(&mut self, history: &[EpochRecord]) -> Result<(), TrainError> {
        curves_png(&self.out.join("curves.png"), history)
    }
}

/// AP of the epoch's model on the first scenes of the held-out set, percent.
fn ap(setup: &EvalSetup, model: &GranetModel, out: &Path, epoch: usize) -> Result<Option<ApFigures>, TrainError> {
    let EvalSetup { cell, library, scenes, limit, cell_config } = setup;
    let options = EvalOptions {
        scenes: vec![scenes.clone()],
        predictor: PredictorArgs { predictor: PredictorArg::Granet, ..Default::default() },
        grasps: None,
        config: cell_config.clone(),
        out: out.join("eval").join(format!("epoch-{:03}", epoch + 1)),
        limit: Some(*limit),
        saved: None,
        captures: 1,
        model_voxel: 0.008,
        no_collision_filter: false,
    };
    let predictor = GranetPredictor::new(model.clone(), 0);
    let report =
        run_with_predictor(&options, cell, library, Box::new(predictor)).map_err(|e| TrainError::Eval(Box::new(e)))?;
    let scenes: usize = report.rows.iter().map(|r| r.scenes).sum();
    // The set's scenes share one split; a mixed set reports its splits' mean.
    let summaries: Vec<_> = report.rows.iter().filter_map(|r| r.summary.as_ref()).collect();
    if summaries.is_empty() {
        return Ok(None);
    }
    let mean = |f: &dyn Fn(&crate::grasp::eval::metrics::ApSummary) -> Option<f64>| -> Option<f64> {
        let v: Vec<f64> = summaries.iter().filter_map(|s| f(s)).collect();
        (!v.is_empty()).then(|| 100.0 * v.iter().sum::<f64>() / v.len() as f64)
    };
    Ok(Some(ApFigures {
        scenes,
        ap: mean(&|s| Some(s.ap)).unwrap_or(0.0),
        ap_08: mean(&|s| s.ap_08),
        ap_04: mean(&|s| s.ap_04),
    }))
}

/// Loss (train and validation) and AP per epoch.
fn curves_png(path: &Path, history: &[EpochRecord]) -> Result<(), TrainError> {
    let series = |label: &str, i: usize, f: &dyn Fn(&EpochRecord) -> Option<f64>| Series {
        label: label.into(),
        colour: palette(i),
        points: history.iter().filter_map(|r| f(r).map(|y| [r.epoch as f64 + 1.0, y])).collect(),
    };
    let mut panels = vec![Panel {
        title: "loss".into(),
        series: vec![
            series("train", 0, &|r| Some(f64::from(r.train.total))),
            series("validation", 1, &|r| r.validation.map(|v| f64::from(v.total))),
        ],
    }];
    if history.iter().any(|r| r.ap.is_some()) {
        panels.push(Panel {
            title: "AP (percent) on held-out scenes".into(),
            series: vec![series("AP", 2, &|r| r.ap.map(|a| a.ap))],
        });
    }
    let figure = Figure { panels, x_label: "epoch".into(), markers: Vec::new() };
    write_figure_png(path, &figure, [900, 600]).map_err(|e| TrainError::Io { path: path.into(), reason: e.to_string() })
}
