//! Ground-truth labels: one object's full grid (300 views x 12 angles x 4 depths per grasp
//! point) and one scene's collision labels for a settled 10-object pile of seen objects
//! (issue 3 budgets: the whole library under an hour on 2 cores, a scene under 10 s), the
//! latter by the reference and the pruned search side by side (issue 14: pruned >= 3x faster),
//! after checking that they give the same bits.

mod common;

use std::sync::Arc;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};

use binpick::assets::{ObjectLibrary, Split};
use binpick::config::load_cell;
use binpick::grasp::annotate::{
    CollisionSearch, LabelParams, SceneLabelOptions, SceneLabels, SceneObject, annotate_object, load_or_annotate,
};
use binpick::sim::settle::generate;

fn annotate(c: &mut Criterion) {
    let cell = load_cell(None).expect("embedded cell config");
    let library = ObjectLibrary::load(&cell.objects).expect("committed object library");
    let params = LabelParams::from_config(&cell.grasping.annotation).expect("label grid");
    let mut group = c.benchmark_group("annotate");
    group.sample_size(10);
    for id in ["ycb-057_racquetball", "rnd-015"] {
        let model = library.model(id).expect("library object");
        let points = annotate_object(id, &model.mesh, &params, None).expect("labels").len();
        println!("{id}: {points} grasp points x {} candidates", params.per_point());
        group.bench_function(format!("object_{id}"), |b| {
            b.iter(|| annotate_object(id, &model.mesh, &params, None).unwrap())
        });
    }

    let spec = common::pile("bench-seen-pile", Split::Seen, 10, 11);
    let scene = generate(&cell, &library, &spec).expect("scene");
    let objects: Vec<SceneObject> = scene
        .state
        .objects
        .iter()
        .map(|o| {
            let model = &scene.models[&o.label];
            // From the configured cache (filled on the first run).
            let (labels, _) = load_or_annotate(&cell.grasping.annotation.cache, &o.id, &model.mesh, &params, None)
                .expect("object labels");
            SceneObject {
                label: o.label,
                id: o.id.clone(),
                mesh: &model.mesh,
                pose: o.pose.isometry(),
                labels: Arc::new(labels),
            }
        })
        .collect();
    let options = SceneLabelOptions::new(cell.grasping.evaluation_gripper);
    let label = |search| SceneLabels::with_search(objects.clone(), Some(&cell.bin), options, search).unwrap();
    let labels = label(CollisionSearch::Pruned);
    let reference = label(CollisionSearch::Reference);
    let points: usize = labels.objects.iter().map(|o| o.points.len()).sum();
    let per_point = labels.params().per_point();
    for (o, r) in labels.objects.iter().zip(&reference.objects) {
        let same = (0..o.points.len()).all(|p| (0..per_point).all(|c| o.collides(p, c) == r.collides(p, c)));
        assert!(same, "object {}: the pruned search's bits differ from the reference's", o.id);
    }
    let (colliding, valid) =
        labels.objects.iter().map(|o| o.collision_counts()).fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    println!(
        "scene: {} objects, {points} grasp points, {valid} valid candidates, {colliding} colliding, {} model points; pruned bits = reference bits",
        objects.len(),
        labels.model.points.len()
    );
    group.finish();
    interleaved_ratio(|| drop(label(CollisionSearch::Reference)), || drop(label(CollisionSearch::Pruned)));

    let mut group = c.benchmark_group("scene_collision_10_objects");
    group.sample_size(10);
    for (name, search) in [("reference", CollisionSearch::Reference), ("pruned", CollisionSearch::Pruned)] {
        group.bench_function(name, |b| b.iter(|| label(search)));
    }
    group.finish();
}

/// Times `reference` and `pruned` alternately (so both see the same load on a shared
/// machine) and prints the medians of wall and process CPU time and their ratios.
fn interleaved_ratio(reference: impl Fn(), pruned: impl Fn()) {
    const ROUNDS: usize = 3;
    let time = |f: &dyn Fn()| {
        let (wall, cpu) = (Instant::now(), cpu_seconds());
        f();
        (wall.elapsed().as_secs_f64(), cpu_seconds() - cpu)
    };
    let (mut slow, mut fast) = (Vec::new(), Vec::new());
    for _ in 0..ROUNDS {
        slow.push(time(&reference));
        fast.push(time(&pruned));
    }
    // Medians of wall and CPU seconds.
    let median = |runs: &[(f64, f64)]| {
        let mut wall: Vec<f64> = runs.iter().map(|r| r.0).collect();
        let mut cpu: Vec<f64> = runs.iter().map(|r| r.1).collect();
        wall.sort_by(f64::total_cmp);
        cpu.sort_by(f64::total_cmp);
        (wall[runs.len() / 2], cpu[runs.len() / 2])
    };
    let ((slow_wall, slow_cpu), (fast_wall, fast_cpu)) = (median(&slow), median(&fast));
    println!(
        "interleaved x{ROUNDS}, medians: reference {slow_wall:.2} s wall / {slow_cpu:.2} s CPU, pruned {fast_wall:.2} s wall / {fast_cpu:.2} s CPU: {:.1}x wall, {:.1}x CPU",
        slow_wall / fast_wall,
        slow_cpu / fast_cpu,
    );
}

/// User + system CPU seconds of this process, all threads (`/proc/self/stat`, 100 ticks a
/// second; 0 where there is no procfs).
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the command name's closing parenthesis start at field 3 (state); utime and stime are 14 and 15.
    let fields: Vec<&str> =
        stat.rsplit_once(')').map(|(_, rest)| rest.split_whitespace().collect()).unwrap_or_default();
    let ticks = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

criterion_group!(benches, annotate);
criterion_main!(benches);
