//! GraNet's training dataset: the sample file format, malformed files, the scene-wise split,
//! epoch orders, augmentation and `binpick dataset generate` (labels, resume, shards).

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{Rotation3, Vector3};
use sha2::{Digest, Sha256};

use crate::support::binpick;
use binpick::app::dataset::view_cell;
use binpick::geometry::BACKGROUND;
use binpick::granet::dataset::{DatasetError, FORMAT_VERSION};
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::{Augmentation, Dataset, GraNetConfig, Sample, augment, read_sample, write_sample};
use binpick::grasp::views::grasp_views;
use binpick::grasp::views::view_sources;
use binpick::grasp::workspace::Workspace;

fn synthetic(name: &str, points: usize, seed: u64) -> Sample {
    let (points, targets) = synthetic_scene(&GraNetConfig::paper(), points, 4, seed);
    Sample { name: name.into(), points, viewpoint: nalgebra::Point3::new(0.1, -0.2, 0.9), targets }
}

fn sample_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("{name}.bpds"))
}

/// The largest error the u16 quantisation over a table's [min, max] allows.
fn quantisation_bound(table: &[f32]) -> f32 {
    let (lo, hi) = table.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    (hi - lo) / 131_070.0 + 1e-6 * hi.abs().max(lo.abs())
}

#[test]
fn samples_round_trip_exactly_and_quantised_tables_within_their_bound() {
    let dir = tempfile::tempdir().unwrap();
    let sample = synthetic("scene-v0", 3000, 1);
    let path = sample_path(dir.path(), &sample.name);
    write_sample(&path, &sample).unwrap();
    let back = read_sample(&path).unwrap();
    let (t, b) = (&sample.targets, &back.targets);
    assert_eq!(back.name, sample.name);
    assert_eq!(back.points, sample.points, "points are exact");
    assert_eq!(back.viewpoint, sample.viewpoint);
    assert_eq!((&b.objectness, &b.value, &b.dov, &b.row), (&t.objectness, &t.value, &t.dov, &t.row));
    assert_eq!((b.views, b.angles, b.depths), (t.views, t.angles, t.depths));
    for (what, got, want) in [
        ("view scores", &b.view_scores, &t.view_scores),
        ("scores", &b.scores, &t.scores),
        ("widths", &b.widths, &t.widths),
    ] {
        assert_eq!(got.len(), want.len(), "{what}");
        let bound = quantisation_bound(want);
        let worst = got.iter().zip(want.iter()).map(|(g, w)| (g - w).abs()).fold(0.0, f32::max);
        assert!(worst <= bound, "{what}: error {worst} over the bound {bound}");
        assert!(got.iter().zip(want.iter()).all(|(g, w)| *w != 0.0 || *g == 0.0), "{what}: zeros stay exact");
    }
    b.check(back.points.len()).unwrap();
    // The file is well below the raw size: lz4 and u16 tables.
    let raw = 3000 * 22 + (t.view_scores.len() + 2 * t.scores.len()) * 4;
    assert!((std::fs::metadata(&path).unwrap().len() as usize) < raw * 2 / 3);
}

/// Rewrites the payload of a sample file with `edit`, keeping the header's lengths and
/// checksum true, so only the parser can catch what `edit` broke.
fn edit_payload(path: &Path, edit: impl FnOnce(&mut Vec<u8>)) {
    let bytes = std::fs::read(path).unwrap();
    let raw_len = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    let mut raw = lz4_flex::block::decompress(&bytes[44..], raw_len).unwrap();
    edit(&mut raw);
    let compressed = lz4_flex::block::compress(&raw);
    let mut out = bytes[..12].to_vec();
    out.extend_from_slice(&(raw.len() as u64).to_le_bytes());
    out.extend_from_slice(&(compressed.len() as u64).to_le_bytes());
    out.extend_from_slice(&Sha256::digest(&raw)[..16]);
    out.extend_from_slice(&compressed);
    std::fs::write(path, out).unwrap();
}

#[test]
fn malformed_samples_and_folders_are_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let sample = synthetic("bad-v0", 500, 2);
    let good = sample_path(dir.path(), "good");
    write_sample(&good, &sample).unwrap();
    let len = std::fs::read(&good).unwrap().len();
    let name_len = sample.name.len();
    let points_at = 4 + name_len;
    let first_point_at = points_at + 20 + 12;
    type Damage = Box<dyn Fn(&Path)>;
    let cases: Vec<(&str, Damage, &str)> = vec![
        ("magic", Box::new(|p| std::fs::write(p, b"PLY not a sample").unwrap()), "bad magic"),
        (
            "version",
            Box::new(|p| {
                let mut b = std::fs::read(p).unwrap();
                b[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
                std::fs::write(p, b).unwrap();
            }),
            "version",
        ),
        (
            "truncated",
            Box::new(move |p| std::fs::write(p, &std::fs::read(p).unwrap()[..len - 9]).unwrap()),
            "compressed bytes",
        ),
        ("header only", Box::new(|p| std::fs::write(p, &std::fs::read(p).unwrap()[..20]).unwrap()), "header"),
        (
            "flipped",
            Box::new(|p| {
                let mut b = std::fs::read(p).unwrap();
                let last = b.len() - 1;
                b[last] ^= 0x55;
                std::fs::write(p, b).unwrap();
            }),
            "corrupt",
        ),
        (
            "counts",
            Box::new(move |p| {
                edit_payload(p, |raw| raw[points_at..points_at + 4].copy_from_slice(&501u32.to_le_bytes()))
            }),
            "501 points",
        ),
        (
            "nan",
            Box::new(move |p| {
                edit_payload(p, |raw| raw[first_point_at..first_point_at + 4].copy_from_slice(&f32::NAN.to_le_bytes()))
            }),
            "point 0 is not finite",
        ),
        (
            "row",
            Box::new(move |p| {
                // The first object point's row beyond the table.
                let object = sample.targets.row.iter().position(Option::is_some).unwrap();
                let rows_at = first_point_at + 500 * 12 + 500 * 6 + object * 4;
                edit_payload(p, |raw| raw[rows_at..rows_at + 4].copy_from_slice(&1_000_000u32.to_le_bytes()))
            }),
            "out of range",
        ),
    ];
    for (name, damage, expected) in cases {
        let path = sample_path(dir.path(), name);
        std::fs::copy(&good, &path).unwrap();
        damage(&path);
        let message = read_sample(&path).expect_err(name).to_string();
        assert!(message.contains(&format!("{name}.bpds")) && message.contains(expected), "{name}: {message}");
    }

    // Nothing unstorable is written.
    let mut nan = synthetic("nan-v0", 200, 3);
    nan.points[7].y = f32::NAN;
    let path = sample_path(dir.path(), "nan-write");
    let message = write_sample(&path, &nan).unwrap_err().to_string();
    assert!(message.contains("nan-write.bpds") && message.contains("point 7"), "{message}");
    assert!(!path.exists());
    let mut short = synthetic("short-v0", 200, 3);
    short.targets.value.pop();
    assert!(write_sample(&path, &short).unwrap_err().to_string().contains("values"));

    // Folders: missing, empty, another version.
    let missing = Dataset::open(&dir.path().join("nowhere")).unwrap_err().to_string();
    assert!(missing.contains("nowhere"), "{missing}");
    let empty = tempfile::tempdir().unwrap();
    assert!(Dataset::open(empty.path()).unwrap_err().to_string().contains("no .bpds samples"));
    let message = Dataset::open(dir.path()).unwrap_err().to_string();
    assert!(message.contains("bpds"), "a folder with a bad sample does not open: {message}");
    let versioned = tempfile::tempdir().unwrap();
    write_sample(&sample_path(versioned.path(), "a-v0"), &synthetic("a-v0", 100, 4)).unwrap();
    assert_eq!(Dataset::open(versioned.path()).unwrap().len(), 1);
    std::fs::write(
        versioned.path().join("dataset.json"),
        r#"{"format_version": 99, "options": {}, "config": {}, "scenes": 1, "views": 1, "samples": 1}"#,
    )
    .unwrap();
    let err = Dataset::open(versioned.path()).unwrap_err();
    assert!(matches!(err, DatasetError::Version { found: 99, .. }), "{err}");
    assert!(err.to_string().contains("dataset.json"));
}

#[test]
fn the_split_keeps_scenes_whole_and_epoch_orders_are_seeded_permutations() {
    let dir = tempfile::tempdir().unwrap();
    for scene in 0..10 {
        for view in 0..3 {
            let name = Sample::name_of(&format!("train-pile-{scene:03}"), view);
            write_sample(&sample_path(dir.path(), &name), &synthetic(&name, 60, scene * 3 + view as u64)).unwrap();
        }
    }
    let dataset = Dataset::open(dir.path()).unwrap();
    assert_eq!(dataset.len(), 30);
    let names = dataset.names();
    assert!(names.windows(2).all(|w| w[0] < w[1]), "sorted");
    assert_eq!(dataset.load(4).unwrap().name, names[4]);
    assert!(dataset.load(30).is_err());
    let (train, validation) = dataset.split(0.2);
    assert_eq!((train.len(), validation.len()), (24, 6), "2 of 10 scenes validate");
    let scenes = |indices: &[usize]| -> std::collections::BTreeSet<String> {
        indices.iter().map(|&i| Sample::scene_of(&names[i]).to_string()).collect()
    };
    assert!(scenes(&train).is_disjoint(&scenes(&validation)), "no scene on both sides");
    let mut all: Vec<usize> = train.iter().chain(&validation).copied().collect();
    all.sort();
    assert_eq!(all, (0..30).collect::<Vec<_>>());
    assert_eq!(dataset.split(0.2), (train.clone(), validation.clone()), "deterministic");
    assert_eq!(dataset.split(0.0).1.len(), 0);
    assert_eq!(dataset.split(0.01).1.len(), 3, "a positive fraction holds out a scene");
    assert_eq!(dataset.split(0.99).0.len(), 3, "and keeps one to train on");

    let order = Dataset::epoch_order(&train, 7, 0);
    let mut sorted = order.clone();
    sorted.sort();
    assert_eq!(sorted, train, "a permutation");
    assert_ne!(order, train);
    assert_eq!(order, Dataset::epoch_order(&train, 7, 0));
    assert_ne!(order, Dataset::epoch_order(&train, 7, 1));
    assert_ne!(order, Dataset::epoch_order(&train, 8, 0));
}

#[test]
fn several_folders_open_as_one_dataset_sorted_and_a_sample_in_two_is_refused() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for (dir, prefix) in [(a.path(), "train-pile"), (b.path(), "shapes-pile")] {
        for scene in 0..2 {
            let name = Sample::name_of(&format!("{prefix}-{scene:03}"), 0);
            write_sample(&sample_path(dir, &name), &synthetic(&name, 60, scene)).unwrap();
        }
    }
    let both = Dataset::open_all(&[a.path().into(), b.path().into()]).unwrap();
    assert_eq!(both.names(), ["shapes-pile-000-v0", "shapes-pile-001-v0", "train-pile-000-v0", "train-pile-001-v0"]);
    assert_eq!(both.load(0).unwrap().name, "shapes-pile-000-v0");
    assert_eq!(both.load(3).unwrap().name, "train-pile-001-v0");
    assert_eq!(Dataset::open_all(&[a.path().into()]).unwrap().names(), Dataset::open(a.path()).unwrap().names());
    let message = Dataset::open_all(&[a.path().into(), a.path().into()]).unwrap_err().to_string();
    assert!(message.contains("train-pile-000-v0 is also in"), "{message}");
    assert!(Dataset::open_all(&[]).unwrap_err().to_string().contains("no dataset folder"));
}

#[test]
fn rotation_remaps_views_to_the_rotated_best_view_and_keeps_per_point_targets() {
    let sample = synthetic("aug-v0", 3000, 5);
    let views = grasp_views(sample.targets.views);
    let rotate = Augmentation { rotate: true, jitter: 0.0 };
    let (mut exact, mut rows) = (0usize, 0usize);
    for seed in 0..4 {
        let out = augment(&sample, &rotate, seed);
        let (t, o) = (&sample.targets, &out.targets);
        assert_eq!((&o.objectness, &o.value, &o.dov, &o.row), (&t.objectness, &t.value, &t.dov, &t.row));
        assert_eq!((&o.scores, &o.widths), (&t.scores, &t.widths), "the grids stay");
        o.check(out.points.len()).unwrap();
        // Recover the rotation from the points: about z through the centroid, z unchanged.
        let centroid = |s: &Sample| s.points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / s.points.len() as f32;
        let (c0, c1) = (centroid(&sample), centroid(&out));
        assert!((c0 - c1).norm() < 1e-5, "the centroid stays");
        let (a, b) = (sample.points[1] - c0, out.points[1] - c1);
        let angle = b.y.atan2(b.x) - a.y.atan2(a.x);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), f64::from(angle));
        for (p, q) in sample.points.iter().zip(&out.points) {
            assert!((q.z - p.z).abs() < 1e-6);
            assert!(((r.cast::<f32>() * (p - c0)) - (q - c1)).norm() < 1e-5, "one rigid turn about z");
        }
        let v = (r.cast::<f32>() * (sample.viewpoint - c0)) - (out.viewpoint - c1);
        assert!(v.norm() < 1e-5, "the viewpoint turns with the cloud");
        for i in 0..sample.points.len() {
            let Some(before) = t.best_view(i) else { continue };
            if t.view_scores_of(i).unwrap()[before] <= 0.0 {
                continue;
            }
            rows += 1;
            let after = o.best_view(i).unwrap();
            let turned = r * views[before];
            let nearest =
                (0..views.len()).max_by(|&x, &y| views[x].dot(&turned).total_cmp(&views[y].dot(&turned))).unwrap();
            exact += usize::from(after == nearest);
            let off = views[after].angle(&turned).to_degrees();
            assert!(off < 10.0, "point {i}: the best view lands {off:.1} deg from the turned one");
            let (old, new) = (t.view_scores_of(i).unwrap(), o.view_scores_of(i).unwrap());
            assert_eq!(new[after], old[before], "point {i}: the best score is kept");
        }
        // Scores move with their views; every old view lands somewhere.
        let sources = view_sources(t.views, &r);
        let mut landed = vec![false; t.views];
        for from in &sources {
            from.iter().for_each(|&v| landed[v] = true);
        }
        assert!(landed.iter().all(|&l| l));
        let row = t.row.iter().flatten().next().copied().unwrap() as usize;
        for (u, from) in sources.iter().enumerate() {
            let best = from.iter().map(|&v| t.view_scores[row * t.views + v]).fold(f32::MIN, f32::max);
            assert_eq!(o.view_scores[row * t.views + u], best);
        }
    }
    assert!(rows > 1000);
    assert!(
        exact as f64 > 0.98 * rows as f64,
        "{exact} of {rows} best views are exactly the nearest to the turned one"
    );

    assert_eq!(augment(&sample, &rotate, 3), augment(&sample, &rotate, 3), "seeded");
    assert_ne!(augment(&sample, &rotate, 3).points, augment(&sample, &rotate, 4).points);
    let jitter = augment(&sample, &Augmentation { rotate: false, jitter: 0.002 }, 9);
    assert_eq!(jitter.targets, sample.targets, "jitter alone keeps every target");
    let d: Vec<f32> = sample
        .points
        .iter()
        .zip(&jitter.points)
        .flat_map(|(p, q)| (q - p).iter().copied().collect::<Vec<_>>())
        .collect();
    let sigma = (d.iter().map(|x| x * x).sum::<f32>() / d.len() as f32).sqrt();
    assert!((sigma - 0.002).abs() < 0.0002, "jitter sigma {sigma}");
}

/// Two scenes of three seen objects: few objects to annotate on a clean checkout.
const SCENES: &str = "name: dataset-test\nscenes:\n  - { name: small-a, seed: 11, sample: { split: seen, count: [3, 3] } }\n  - { name: small-b, seed: 12, layout: packed, sample: { split: seen, count: [3, 3] } }\n";

#[test]
fn generate_writes_labelled_samples_resumes_and_shards() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes.yaml");
    std::fs::write(&scenes, SCENES).unwrap();
    let out = dir.path().join("data");
    let args = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = [
            "dataset",
            "generate",
            "--scenes-file",
            scenes.to_str().unwrap(),
            "--scenes",
            "2",
            "--views",
            "2",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from)
        .to_vec();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |extra: &[&str]| {
        let a = args(extra);
        binpick(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };

    // Shard 1 of 2 makes scene 1's views only.
    let (ok, report, err) = run(&["--shard", "1/2"]);
    assert!(ok, "{report}{err}");
    let files = |dir: &Path| -> Vec<String> {
        let mut names: Vec<String> =
            std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    };
    assert_eq!(files(&out), ["dataset.json", "small-b-v0.bpds", "small-b-v1.bpds"], "{report}");
    // The whole run makes scene 0's and keeps scene 1's.
    let (ok, report, err) = run(&[]);
    assert!(ok && report.contains("2 samples written, 2 kept"), "{report}{err}");
    let dataset = Dataset::open(&out).unwrap();
    assert_eq!(dataset.names(), ["small-a-v0", "small-a-v1", "small-b-v0", "small-b-v1"]);
    let info = dataset.info().unwrap();
    assert_eq!((info.scenes, info.views, info.samples, info.format_version), (2, 2, 4, FORMAT_VERSION));
    let stamps: Vec<_> =
        (0..4).map(|i| std::fs::metadata(dataset.path(i).unwrap()).unwrap().modified().unwrap()).collect();
    let (ok, report, err) = run(&[]);
    assert!(ok && report.contains("0 samples written, 4 kept"), "{report}{err}");
    let again: Vec<_> =
        (0..4).map(|i| std::fs::metadata(dataset.path(i).unwrap()).unwrap().modified().unwrap()).collect();
    assert_eq!(stamps, again, "a resumed run rewrites nothing");
    // Other options into the same folder are refused before any work.
    let (ok, _, err) = run(&["--seed", "5"]);
    assert!(!ok && err.contains("different dataset"), "{err}");

    // Each sample is the workspace crop of its scene's capture from its view, labelled.
    let cell = binpick::config::load_cell(None).unwrap();
    let library = binpick::assets::ObjectLibrary::load(&cell.objects).unwrap();
    let specs = binpick::scene::SceneSet::load(&scenes).unwrap().expand(cell.seeds.scenes);
    let mut viewpoints = Vec::new();
    for (index, name) in dataset.names().iter().enumerate() {
        let sample = dataset.load(index).unwrap();
        let t = &sample.targets;
        t.check(sample.points.len()).unwrap();
        assert!(
            sample.points.len() <= cell.trials.points && sample.points.len() > 1000,
            "{name}: {} points",
            sample.points.len()
        );
        let objects = t.objectness.iter().filter(|&&o| o).count();
        assert!(objects > 100 && objects < t.len() - 100, "{name}: {objects} object points of {}", t.len());
        assert!(t.rows() > 10 && t.value.iter().any(|&v| v > 0.0), "{name}: {} rows", t.rows());
        assert!(t.row.iter().zip(&t.objectness).all(|(r, &o)| o || r.is_none()), "{name}: background has no rows");
        let view = index % 2;
        let spec = &specs[index / 2];
        let scene = binpick::sim::settle::generate(&cell, &library, spec).unwrap();
        let moved = view_cell(&cell, 0, scene.state.seed, view).unwrap();
        let seed = scene.capture_seed(&cell, view as u64);
        let cloud = binpick::sim::SimScanner::new(&moved).capture(&scene.scan_objects().unwrap(), seed).unwrap();
        let cloud = Workspace::from_config(&cell.trials).crop(&cloud, &cell.bin, seed);
        assert_eq!(cloud.points, sample.points, "{name}: the pick loop's crop of the capture");
        let labels = cloud.labels.unwrap();
        assert!(
            labels.iter().zip(&t.objectness).all(|(&l, &o)| o == (l != BACKGROUND)),
            "{name}: objectness is the cloud's labels"
        );
        assert!((sample.viewpoint.coords - moved.scanner.isometry().translation.vector.cast()).norm() < 1e-6);
        viewpoints.push(sample.viewpoint);
    }
    assert_eq!(viewpoints[0], viewpoints[2], "view 0 is the configured scanner");
    assert!(
        (viewpoints[0] - viewpoints[1]).norm() > 1e-3 && (viewpoints[1] - viewpoints[3]).norm() > 1e-3,
        "other views move"
    );
}

/// The sample files and `dataset.json` of `dir`, by name, with their bytes.
fn dataset_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "bpds" || x == "json"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    files.sort();
    files
}

#[test]
fn a_dataset_regenerates_byte_for_byte_from_its_dataset_json_on_one_thread_after_an_interruption() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes.yaml");
    std::fs::write(&scenes, SCENES).unwrap();
    let (first, again) = (dir.path().join("first"), dir.path().join("again"));
    let (ok, report, err) = binpick(&[
        "dataset",
        "generate",
        "--scenes-file",
        scenes.to_str().unwrap(),
        "--scenes",
        "2",
        "--views",
        "3",
        "--out",
        first.to_str().unwrap(),
    ]);
    assert!(ok && report.contains("6 samples written"), "{report}{err}");
    // The scene set file may change or go: dataset.json holds the set itself.
    std::fs::remove_file(&scenes).unwrap();
    let from = first.join("dataset.json");
    let args = ["dataset", "generate", "--from", from.to_str().unwrap(), "--out", again.to_str().unwrap()];
    // One thread, killed once its first sample is written...
    let mut child = Command::new(env!("CARGO_BIN_EXE_binpick"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .env("RUST_LOG", "warn")
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    let written = || {
        std::fs::read_dir(&again)
            .map(|d| d.flatten().filter(|e| e.path().extension().is_some_and(|x| x == "bpds")).count())
            .unwrap_or(0)
    };
    while written() == 0 && child.try_wait().unwrap().is_none() && started.elapsed().as_secs() < 300 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let _ = child.kill();
    child.wait().unwrap();
    let interrupted = written();
    assert!(interrupted >= 1, "the first run wrote no sample");
    // ...then resumed on all threads: the same bytes as the uninterrupted run.
    let (ok, report, err) = binpick(&args);
    assert!(
        ok && report.contains(&format!("{} samples written, {interrupted} kept", 6 - interrupted)),
        "{report}{err}"
    );
    let (a, b) = (dataset_files(&first), dataset_files(&again));
    assert_eq!(a.len(), 7, "6 samples and dataset.json");
    assert_eq!(a.iter().map(|f| &f.0).collect::<Vec<_>>(), b.iter().map(|f| &f.0).collect::<Vec<_>>());
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs");
    }

    // Bad spec files and dataset.json files are errors naming them.
    let spec = dir.path().join("spec.yaml");
    std::fs::write(&spec, "scene_set: nowhere.yaml\nscenes: 2\nviews: 0\n").unwrap();
    let (ok, _, err) = binpick(&["dataset", "generate", "--spec", spec.to_str().unwrap(), "--out", "unused"]);
    assert!(!ok && err.contains("spec.yaml") && err.contains("views"), "{err}");
    let junk = dir.path().join("junk.json");
    for text in ["not json", "{\"format_version\": 1}"] {
        std::fs::write(&junk, text).unwrap();
        let (ok, _, err) = binpick(&["dataset", "generate", "--from", junk.to_str().unwrap(), "--out", "unused"]);
        assert!(!ok && err.contains("junk.json") && err.contains("corrupt"), "{text}: {err}");
    }
}

/// A shipped dataset spec and the scenes it generates (the first `scenes` of its set).
fn shipped_spec(file: &str) -> (binpick::app::dataset::DatasetSpecFile, Vec<binpick::scene::SceneSpec>) {
    let spec: binpick::app::dataset::DatasetSpecFile =
        binpick::config::load(&binpick::config::project_file(file)).unwrap();
    let scenes = scenes_of(&spec.scene_set).into_iter().take(spec.scenes).collect();
    (spec, scenes)
}

/// Every scene of the scene set file `path`, seeded as the embedded cell config seeds them.
fn scenes_of(path: &Path) -> Vec<binpick::scene::SceneSpec> {
    let set = binpick::scene::SceneSet::load(path).unwrap();
    set.expand(binpick::config::load_cell(None).unwrap().seeds.scenes)
}

#[test]
fn the_shipped_training_spec_asks_for_5000_samples_of_1000_pile_and_packed_scenes() {
    let (spec, scenes) = shipped_spec("config/dataset-train.yaml");
    assert!(scenes.len() >= 1000 && scenes.len() * spec.views >= 5000 && spec.views >= 3, "{spec:?}");
    let packed = scenes.iter().filter(|s| s.layout == binpick::scene::Layout::Packed).count();
    assert!(packed >= 100 && packed < scenes.len() - 100, "{packed} packed of {}", scenes.len());
    assert!(scenes.iter().all(|s| s.sample.is_some_and(|r| r.split == binpick::assets::Split::Seen)));
    let mut seeds: Vec<_> = scenes.iter().map(|s| s.seed).collect();
    seeds.sort();
    seeds.dedup();
    assert_eq!(seeds.len(), scenes.len(), "distinct scenes: one seed each");
}

/// The second training set piles only generated shapes, and no evaluation scene set holds one.
#[test]
fn the_shapes_training_spec_piles_generated_shapes_that_no_evaluation_set_samples() {
    use binpick::assets::Split;
    let (spec, scenes) = shipped_spec("config/dataset-train-shapes.yaml");
    assert_eq!(scenes.len(), spec.scenes, "the set has the scenes the spec asks for");
    assert!(scenes.iter().all(|s| s.sample.is_some_and(|r| r.split == Split::Shapes)));
    let train = scenes_of(&binpick::config::project_file("scenes/train.yaml"));
    let train_seeds: std::collections::HashSet<_> = train.iter().map(|s| s.seed).collect();
    assert!(scenes.iter().all(|s| !train_seeds.contains(&s.seed)), "seeds apart from scenes/train.yaml's");
    for name in ["seen", "similar", "novel", "validation", "paper-novel"] {
        for scene in scenes_of(&binpick::config::project_file(&format!("scenes/{name}.yaml"))) {
            assert!(scene.sample.is_none_or(|r| r.split != Split::Shapes), "{name}: {}", scene.name);
            assert!(scene.objects.iter().all(|id| !id.starts_with("shape-")), "{name}: {}", scene.name);
        }
    }
}
