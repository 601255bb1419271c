//! GraNet's whole forward pass on the flex CPU device (inference, `Guide::Predicted`) on a
//! synthetic pile, at the CPU-sized config (budget 150 ms, docs/performance.md) and the paper's:
//! criterion times the scene preparation (`SceneInput`: kNN graph, SIGN hops) plus the
//! forward; before that, a table of each stage's median time over 10 passes, its FLOPs
//! (`granet::flops`) and the achieved GFLOP/s. `BINPICK_GRANET_DEVICE=cuda` (in a build with
//! `--features cuda`) runs it on a GPU.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::granet::flops::stage_flops;
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, device_named};
use binpick::granet::{GraNetConfig, Guide, SceneInput};

fn configs() -> [(&'static str, GraNetConfig); 2] {
    [("cpu", GraNetConfig::cpu().expect("embedded config")), ("paper", GraNetConfig::paper())]
}

fn device() -> burn::prelude::Device {
    match std::env::var("BINPICK_GRANET_DEVICE") {
        Ok(name) => device_named(&name).expect("BINPICK_GRANET_DEVICE"),
        Err(_) => cpu_device(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn stage_table() {
    for (name, config) in configs() {
        let model = GranetModel::new(config.clone(), &device(), 1).expect("model");
        let (points, _) = synthetic_scene(&config, config.points, 10, 2);
        let (mut graph, mut stages) = (Vec::new(), vec![Vec::new(); binpick::granet::STAGES.len()]);
        for _ in 0..10 {
            let t = std::time::Instant::now();
            let input = SceneInput::new(&points, &config, 0).expect("input");
            graph.push(t.elapsed().as_secs_f64());
            let out = model.forward(&input, Guide::Predicted).expect("forward");
            for (i, (_, d)) in out.timings.iter().enumerate() {
                stages[i].push(d.as_secs_f64());
            }
        }
        let times: Vec<f64> = std::iter::once(median(graph)).chain(stages.into_iter().map(median)).collect();
        println!("\n{name} model ({} points, k = {}): stage, median ms, GFLOP, GFLOP/s", config.points, config.k);
        let (mut total_t, mut total_f) = (0.0, 0.0);
        for ((stage, flops), t) in stage_flops(&config).into_iter().zip(times) {
            println!("  {stage:<10} {:>8.1} {:>8.3} {:>8.1}", t * 1e3, flops / 1e9, flops / 1e9 / t);
            (total_t, total_f) = (total_t + t, total_f + flops);
        }
        println!("  {:<10} {:>8.1} {:>8.3} {:>8.1}", "total", total_t * 1e3, total_f / 1e9, total_f / 1e9 / total_t);
    }
}

fn forward(c: &mut Criterion) {
    stage_table();
    let mut group = c.benchmark_group("granet_forward");
    group.sample_size(10).measurement_time(Duration::from_secs(10)).warm_up_time(Duration::from_secs(2));
    for (name, config) in configs() {
        let model = GranetModel::new(config.clone(), &device(), 1).expect("model");
        let (points, _) = synthetic_scene(&config, config.points, 10, 2);
        group.bench_function(name, |b| {
            b.iter(|| {
                let input = SceneInput::new(&points, &config, 0).expect("input");
                model.forward(&input, Guide::Predicted).expect("forward")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, forward);
criterion_main!(benches);
