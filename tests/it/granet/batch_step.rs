//! One optimiser step's gradients (`granet::batch_step`) and the per-thread dropout masks
//! (`granet::modules::dropout`): the samples of a batch on threads of their own give the
//! gradients they give one after the other, to the bit; the batch's gradients are the mean of
//! each sample's alone (so a sample's masks depend on its seed only); the masks drop the
//! layer's fraction and rescale the rest.

use binpick::granet::batch_step::{BatchGradients, BatchThreads, batch_gradients};
use binpick::granet::model_folder::GranetModel;
use binpick::granet::modules::{Formulation, dropout};
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::train::prepare;
use binpick::granet::{GraNet, GraNetConfig, GranetError, SceneTargets};
use burn::module::{Module, ModuleVisitor, Param};
use burn::nn::DropoutConfig;
use burn::prelude::*;
use nalgebra::Point3;

/// Every parameter's gradient, flattened, in the module's order.
struct Flatten<'a> {
    grads: &'a BatchGradients,
    values: Vec<f32>,
}

impl ModuleVisitor for Flatten<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(g) = self.grads.grads.get::<D>(param.id) {
            self.values.extend(to_vec(g).unwrap());
        }
    }
}

fn flat(network: &GraNet, grads: &BatchGradients) -> Vec<f32> {
    let mut v = Flatten { grads, values: Vec::new() };
    network.visit(&mut v);
    assert!(!v.values.is_empty(), "no gradient found");
    v.values
}

/// The tiny config with the paper's dropout, so that the masks matter.
fn config() -> GraNetConfig {
    GraNetConfig { dropout: 0.2, ..GraNetConfig::tiny() }
}

fn step(
    network: &GraNet,
    config: &GraNetConfig,
    samples: &[&(Vec<Point3<f32>>, SceneTargets)],
    seeds: &[u64],
    threads: BatchThreads,
) -> BatchGradients {
    batch_gradients(network, config, Formulation::Fast, threads, seeds, |k| -> Result<_, GranetError> {
        prepare(&samples[k].0, &samples[k].1, config, 7 + seeds[k])
    })
    .unwrap()
}

#[test]
fn samples_on_their_own_threads_give_the_same_gradients_and_the_batch_is_their_mean() {
    let config = config();
    let device = cpu_device().autodiff();
    let network = GranetModel::new(config.clone(), &device, 3).unwrap().network;
    let a = synthetic_scene(&config, config.points + 200, 6, 11);
    let b = synthetic_scene(&config, config.points + 200, 6, 12);

    let one = step(&network, &config, &[&a, &b], &[1, 2], BatchThreads::One);
    let threaded = step(&network, &config, &[&a, &b], &[1, 2], BatchThreads::PerSample);
    assert_eq!(one.losses, threaded.losses);
    assert_eq!(flat(&network, &one), flat(&network, &threaded), "the threads changed the gradients");

    // Each sample alone, with its seed: the batch's gradient is their mean.
    let ga = flat(&network, &step(&network, &config, &[&a], &[1], BatchThreads::One));
    let gb = flat(&network, &step(&network, &config, &[&b], &[2], BatchThreads::One));
    let batch = flat(&network, &threaded);
    assert_eq!((ga.len(), gb.len()), (batch.len(), batch.len()));
    let scale = batch.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(scale > 0.0);
    let diff = (ga.iter().zip(&gb).zip(&batch)).map(|((x, y), g)| (0.5 * (x + y) - g).abs()).fold(0.0, f32::max);
    assert!(diff <= 1e-4 * scale, "the batch's gradient is off the samples' mean by {diff} (largest {scale})");

    // Another seed for the second sample's masks changes the gradients: the masks are in play.
    let other = step(&network, &config, &[&a, &b], &[1, 3], BatchThreads::PerSample);
    assert_ne!(flat(&network, &other), batch);
}

#[test]
fn dropout_masks_follow_the_threads_seed_and_drop_the_layers_fraction() {
    let layer = DropoutConfig::new(0.2).init();
    let device = cpu_device().autodiff();
    let x = || Tensor::<2>::ones([500, 40], &device);
    let masked = |seed: u64| {
        dropout::seed_thread(seed);
        to_vec(dropout::apply(&layer, x())).unwrap()
    };
    let (first, again, other) = (masked(4), masked(4), masked(5));
    assert_eq!(first, again, "the same seed gave other masks");
    assert_ne!(first, other, "another seed gave the same masks");
    let zeros = first.iter().filter(|&&v| v == 0.0).count() as f64;
    // 20000 Bernoulli(0.2) draws: 4000 +- 57 (one standard deviation); 5 of them either side.
    assert!((zeros - 4000.0).abs() < 5.0 * 56.6, "{zeros} of 20000 dropped");
    assert!(first.iter().all(|&v| v == 0.0 || (v - 1.25).abs() < 1e-6), "survivors are not scaled by 1 / 0.8");
    // Without autodiff (inference): unchanged.
    let plain = Tensor::<2>::ones([50, 4], &cpu_device());
    assert!(to_vec(dropout::apply(&layer, plain)).unwrap().iter().all(|&v| v == 1.0));
}
