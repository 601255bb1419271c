//! GraNet's whole forward pass on the flex CPU device (inference, `Guide::Predicted`): the
//! shipped CPU-sized model (`--model`'s default, `granet::predictor::default_model_dir`; budget
//! 150 ms, docs/performance.md) and a freshly initialised paper-sized one, on a synthetic pile
//! and, for the shipped model, on 4096 points of a scanned bin. Each runs in `Formulation::Fast`
//! and, side by side in the same run, `Formulation::Reference` (burn's batch norm, the crop MLP
//! over every slot), so the speed-up is a ratio measured under the same load. Criterion times
//! the scene preparation (`SceneInput`: kNN graph, SIGN hops) plus the forward; before that, a
//! table of each stage's median time, its FLOPs (`granet::flops`) and the achieved GFLOP/s, and
//! the CPU's name and SIMD flags. `BINPICK_GRANET_DEVICE=cuda` (in a build with `--features
//! cuda`) runs it on a GPU.

mod common;

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point3;

use binpick::config::load_cell;
use binpick::granet::flops::stage_flops;
use binpick::granet::model_folder::GranetModel;
use binpick::granet::modules::Formulation;
use binpick::granet::predictor::default_model_dir;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, device_named};
use binpick::granet::{GraNetConfig, Guide, SceneInput};

fn device() -> burn::prelude::Device {
    match std::env::var("BINPICK_GRANET_DEVICE") {
        Ok(name) => device_named(&name).expect("BINPICK_GRANET_DEVICE"),
        Err(_) => cpu_device(),
    }
}

/// The shipped model and a fresh paper-sized one, each with its synthetic pile.
fn models() -> Vec<(&'static str, GranetModel, Vec<Point3<f32>>)> {
    let shipped = GranetModel::load(&default_model_dir(), &device()).expect("the shipped model");
    let paper = GranetModel::new(GraNetConfig::paper(), &device(), 1).expect("model");
    [("cpu", shipped), ("paper", paper)]
        .into_iter()
        .map(|(name, model)| {
            let (points, _) = synthetic_scene(&model.config, model.config.points, 10, 2);
            (name, model, points)
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn stage_table(name: &str, model: &GranetModel, points: &[Point3<f32>], formulation: Formulation, passes: usize) {
    let config = &model.config;
    let (mut graph, mut stages) = (Vec::new(), vec![Vec::new(); binpick::granet::STAGES.len()]);
    let (cpu_start, wall_start) = (common::process_cpu_seconds(), std::time::Instant::now());
    for _ in 0..passes {
        let t = std::time::Instant::now();
        let input = SceneInput::new(points, config, 0).expect("input");
        graph.push(t.elapsed().as_secs_f64());
        let out = model.network.forward_as(config, &input, Guide::Predicted, formulation).expect("forward");
        for (i, (_, d)) in out.timings.iter().enumerate() {
            stages[i].push(d.as_secs_f64());
        }
    }
    let wall = wall_start.elapsed().as_secs_f64() / passes as f64;
    let cpu = common::process_cpu_seconds().zip(cpu_start).map(|(end, start)| (end - start) / passes as f64);
    let times: Vec<f64> = std::iter::once(median(graph)).chain(stages.into_iter().map(median)).collect();
    println!(
        "\n{name} model ({} points, k = {}), {formulation:?}, median of {passes}: stage, ms, GFLOP, GFLOP/s",
        config.points, config.k
    );
    if let Some(cpu) = cpu {
        println!("  per pass: {:.1} ms wall, {:.1} ms CPU time (all threads)", wall * 1e3, cpu * 1e3);
    }
    let (mut total_t, mut total_f) = (0.0, 0.0);
    for ((stage, flops), t) in stage_flops(config).into_iter().zip(times) {
        println!("  {stage:<10} {:>8.1} {:>8.3} {:>8.1}", t * 1e3, flops / 1e9, flops / 1e9 / t);
        (total_t, total_f) = (total_t + t, total_f + flops);
    }
    println!("  {:<10} {:>8.1} {:>8.3} {:>8.1}", "total", total_t * 1e3, total_f / 1e9, total_f / 1e9 / total_t);
}

fn forward(c: &mut Criterion) {
    println!("{}", common::cpu_line());
    let models = models();
    for (name, model, points) in &models {
        let reference_passes = if *name == "paper" { 3 } else { 10 };
        stage_table(name, model, points, Formulation::Fast, 10);
        stage_table(name, model, points, Formulation::Reference, reference_passes);
    }
    let scanned =
        common::scanned_bin_points(&load_cell(None).expect("embedded cell config"), models[0].1.config.points);
    let mut group = c.benchmark_group("granet_forward");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    let cases = [
        ("cpu", 0, &models[0].2, Formulation::Fast),
        ("cpu_reference", 0, &models[0].2, Formulation::Reference),
        ("cpu_scanned_bin", 0, &scanned, Formulation::Fast),
        ("cpu_scanned_bin_reference", 0, &scanned, Formulation::Reference),
        ("paper", 1, &models[1].2, Formulation::Fast),
    ];
    for (name, m, points, formulation) in cases {
        let model = &models[m].1;
        group.bench_function(name, |b| {
            b.iter(|| {
                let input = SceneInput::new(points, &model.config, 0).expect("input");
                model.network.forward_as(&model.config, &input, Guide::Predicted, formulation).expect("forward")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, forward);
criterion_main!(benches);
