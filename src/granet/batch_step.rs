//! The gradients of one optimiser step: the mean loss over a batch of samples, differentiated.
//!
//! Each sample's forward pass, loss and backward pass run on a fork of the network (its own
//! autodiff graph: burn merges graphs that share nodes under one lock, so two samples on the
//! same parameters would serialise, and in burn-autodiff 0.22.1 deadlock), on a thread of its
//! own with [`BatchThreads::PerSample`]. A sample's loss is divided by the batch size before its
//! backward pass and the gradients are summed in the batch's order, so the result is the
//! gradient of the batch's mean loss whichever the threads, and the same from run to run.
//! Training one sample at a time left one of this project's two cores mostly idle: the
//! network's operations keep about 1.2 cores busy (docs/granet.md, "Training").

use burn::module::Module;
use burn::optim::{GradientsAccumulator, GradientsParams};

use super::loss::{LossValues, granet_loss};
use super::modules::{Formulation, dropout};
use super::network::{GraNet, Guide};
use super::{GranetError, SceneInput, SceneTargets};

/// Where the samples of a batch run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BatchThreads {
    /// One after the other on the calling thread.
    One,
    /// Each on a thread of its own, at the same time.
    PerSample,
}

/// The gradients of a batch's mean loss and each sample's loss terms (in the batch's order).
pub struct BatchGradients {
    /// Summed over the samples, each sample's loss divided by the batch size.
    pub grads: GradientsParams,
    /// Each sample's loss terms, undivided.
    pub losses: Vec<LossValues>,
}

/// Runs the samples of a batch through `network` (teacher-forced by their labels) and
/// differentiates their mean loss: sample k's dropout masks are seeded by `dropout_seeds[k]`
/// (`modules::dropout`), and `sample(k)` gives its prepared input and targets (it runs on the
/// sample's thread, so preparing overlaps too). An error of any sample is the batch's (the
/// first in the batch's order).
pub fn batch_gradients<E, F>(
    network: &GraNet,
    config: &super::GraNetConfig,
    formulation: Formulation,
    threads: BatchThreads,
    dropout_seeds: &[u64],
    sample: F,
) -> Result<BatchGradients, E>
where
    E: From<GranetError> + Send,
    F: Fn(usize) -> Result<(SceneInput, SceneTargets), E> + Sync,
{
    let len = dropout_seeds.len();
    let scale = 1.0 / len.max(1) as f32;
    let one = |k: usize, fork: GraNet| -> Result<(LossValues, GradientsParams), E> {
        let (input, targets) = sample(k)?;
        dropout::seed_thread(dropout_seeds[k]);
        let out = fork.forward_as(config, &input, Guide::Labels(&targets), formulation)?;
        let loss = granet_loss(&out, &input, &targets, config)?;
        let values = loss.values()?;
        let grads = GradientsParams::from_grads(loss.total.mul_scalar(scale).backward(), &fork);
        Ok((values, grads))
    };
    let device = network.device();
    let forks = (0..len).map(|_| network.clone().fork(&device));
    let results: Vec<Result<_, E>> = match threads {
        BatchThreads::One => forks.enumerate().map(|(k, fork)| one(k, fork)).collect(),
        BatchThreads::PerSample => std::thread::scope(|scope| {
            let handles: Vec<_> = forks.enumerate().map(|(k, fork)| scope.spawn(move || one(k, fork))).collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(GranetError::Invalid { what: "batch", reason: "a sample's thread panicked".into() }.into())
                    })
                })
                .collect()
        }),
    };
    // A fork keeps its parameters' ids, so the network itself names them for the sum.
    let mut accumulator = GradientsAccumulator::<GraNet>::new();
    let mut losses = Vec::with_capacity(len);
    for result in results {
        let (values, grads) = result?;
        accumulator.accumulate(network, grads);
        losses.push(values);
    }
    Ok(BatchGradients { grads: accumulator.grads(), losses })
}
