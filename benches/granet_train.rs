//! One training step of the CPU-sized GraNet on the flex CPU device, as `binpick train` takes
//! it for one sample: draw the network's N points of the sample and build its graph
//! (`train::prepare`), the teacher-forced forward pass, the loss, the backward pass and an Adam
//! step. The sample is synthetic (`granet::synthetic`: 12000 points, the size of a dataset
//! sample), the model freshly initialised. The step runs in `Formulation::Fast` (what training
//! uses) and, side by side in the same run, `Formulation::Reference` (burn's batch norm, the
//! crop MLP over every slot: the training step before issue 14), so the speed-up is a ratio
//! measured under the same load; before criterion, the CPU and each part's median time.
//!
//! Then a step of a batch of two (`binpick train`'s batch) through `batch_step::batch_gradients`
//! as training takes it, both samples at once on threads of their own (`cpu_batch2`), and, in
//! the same run, one after the other (`cpu_batch2_one_thread`).

mod common;

use std::time::{Duration, Instant};

use burn::optim::{AdamConfig, GradientsParams};
use criterion::{Criterion, criterion_group, criterion_main};

use binpick::granet::batch_step::{BatchThreads, batch_gradients};
use binpick::granet::model_folder::GranetModel;
use binpick::granet::modules::Formulation;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::cpu_device;
use binpick::granet::train::prepare;
use binpick::granet::{GraNet, GraNetConfig, Guide, SceneTargets, granet_loss};
use nalgebra::Point3;

/// A model and its optimiser between steps.
struct Trainer {
    config: GraNetConfig,
    network: Option<GraNet>,
    optimizer: burn::optim::ModuleOptimizer,
}

impl Trainer {
    fn new(config: &GraNetConfig, device: &burn::prelude::Device) -> Self {
        let model = GranetModel::new(config.clone(), device, 0).expect("model");
        Self { config: config.clone(), network: Some(model.network), optimizer: AdamConfig::new().init() }
    }

    /// One step; returns the seconds of (prepare, forward + loss, backward, optimiser).
    fn step(&mut self, sample: &(Vec<Point3<f32>>, SceneTargets), seed: u64, formulation: Formulation) -> [f64; 4] {
        let network = self.network.take().expect("a network between steps");
        let t = Instant::now();
        let (input, targets) = prepare(&sample.0, &sample.1, &self.config, seed).expect("prepare");
        let prepared = t.elapsed().as_secs_f64();
        let out = network.forward_as(&self.config, &input, Guide::Labels(&targets), formulation).expect("forward");
        let loss = granet_loss(&out, &input, &targets, &self.config).expect("loss");
        let forward = t.elapsed().as_secs_f64();
        let grads = GradientsParams::from_grads(loss.total.backward(), &network);
        let backward = t.elapsed().as_secs_f64();
        self.network = Some(self.optimizer.step(1e-3, network, grads));
        let done = t.elapsed().as_secs_f64();
        [prepared, forward - prepared, backward - forward, done - backward]
    }

    /// One step of a batch of `samples` as `binpick train` takes it.
    fn batch_step(&mut self, samples: &[(Vec<Point3<f32>>, SceneTargets)], seed: u64, threads: BatchThreads) {
        let network = self.network.take().expect("a network between steps");
        let step = batch_gradients(
            &network,
            &self.config,
            Formulation::Fast,
            threads,
            &(0..samples.len() as u64).map(|k| seed + k).collect::<Vec<_>>(),
            |k| prepare(&samples[k].0, &samples[k].1, &self.config, seed + k as u64),
        )
        .expect("batch");
        self.network = Some(self.optimizer.step(1e-3, network, step.grads));
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn train_step(c: &mut Criterion) {
    println!("{}", common::cpu_line());
    let config = GraNetConfig::cpu().expect("config/granet.yaml");
    let device = cpu_device().autodiff();
    let sample = synthetic_scene(&config, 12000, 10, 3);
    let formulations = [("cpu_step", Formulation::Fast), ("cpu_step_reference", Formulation::Reference)];
    for (name, formulation) in formulations {
        let mut trainer = Trainer::new(&config, &device);
        let (cpu_start, passes) = (common::process_cpu_seconds(), 6);
        let parts: Vec<[f64; 4]> = (0..passes).map(|i| trainer.step(&sample, i, formulation)).collect();
        let cpu = common::process_cpu_seconds().zip(cpu_start).map(|(end, start)| (end - start) / passes as f64);
        let part = |i: usize| median(parts.iter().map(|p| p[i]).collect()) * 1e3;
        println!(
            "{name}, median of {passes}: prepare {:.1} ms, forward + loss {:.1} ms, backward {:.1} ms, Adam {:.1} ms; \
             {:.0} ms CPU time per step (all threads)",
            part(0),
            part(1),
            part(2),
            part(3),
            cpu.unwrap_or(f64::NAN) * 1e3
        );
    }
    let mut group = c.benchmark_group("granet_train");
    group.sample_size(10).measurement_time(Duration::from_secs(15)).warm_up_time(Duration::from_secs(2));
    for (name, formulation) in formulations {
        let mut trainer = Trainer::new(&config, &device);
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                trainer.step(&sample, seed, formulation)
            })
        });
    }
    let batch = [synthetic_scene(&config, 12000, 10, 3), synthetic_scene(&config, 12000, 10, 4)];
    for (name, threads) in [("cpu_batch2", BatchThreads::PerSample), ("cpu_batch2_one_thread", BatchThreads::One)] {
        let mut trainer = Trainer::new(&config, &device);
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 2;
                trainer.batch_step(&batch, seed, threads)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, train_step);
criterion_main!(benches);
