//! The closed loop in simulation: `binpick trials` clears a bin, ends scenes by its rules
//! with the right reasons, resumes after a kill with the same result, and shards merge to
//! the unsharded campaign.

use std::path::{Path, PathBuf};

use binpick::app::trials::run;
use binpick::cell::trial_log::{ATTEMPTS_FILE, SCENES_FILE, read_lines};
use binpick::cell::trials::{SceneResult, TrialEnd};
use binpick::grasp::{Grasp, write_npy};
use binpick::sim::campaign::{PredictorKind, RunOptions, TrialsCommand, TrialsOptions};
use nalgebra::Isometry3;

fn options(out: &Path, scenes: Vec<PathBuf>) -> RunOptions {
    RunOptions {
        config: None,
        scenes,
        predictor: PredictorKind::Baseline,
        command: None,
        model: None,
        rounds: 1,
        seed: None,
        limit: None,
        pictures: false,
        traces: false,
        shard: None,
        out: out.into(),
    }
}

fn trials(run_options: RunOptions) -> String {
    run(&TrialsOptions { merge: None, run: run_options }).unwrap()
}

fn results(dir: &Path) -> Vec<SceneResult> {
    read_lines(&dir.join(SCENES_FILE)).unwrap()
}

fn scene_set(dir: &Path, yaml: &str) -> PathBuf {
    let path = dir.join("set.yaml");
    std::fs::write(&path, yaml).unwrap();
    path
}

fn attempts(dir: &Path) -> Vec<serde_json::Value> {
    read_lines(&dir.join(ATTEMPTS_FILE)).unwrap()
}

#[test]
fn the_loop_clears_a_one_object_bin() {
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: one\nscenes:\n  - { name: can, seed: 3, layout: packed, objects: [ycb-005_tomato_soup_can] }\n",
    );
    trials(RunOptions { pictures: true, traces: true, ..options(&dir.path().join("run"), vec![set]) });
    let r = &results(&dir.path().join("run"))[0];
    assert_eq!((r.objects, r.removed, r.ended_by), (1, 1, TrialEnd::BinEmpty), "{r:?}");
    let last = format!("can-r0-a{}-delivered.png", r.attempts - 1);
    assert!(dir.path().join("run/pictures").join(&last).exists(), "{last}");
    assert!(dir.path().join("run/thumbnails").join(&last).exists(), "{last}");
    // The report beside summary.md: self-contained, every attempt's thumbnail linking to its
    // picture; the charts as PNGs, linked from summary.md.
    let report = std::fs::read_to_string(dir.path().join("run/report.html")).unwrap();
    assert!(!report.contains("<script"), "no scripts in the report");
    assert_eq!(report.matches("<img src=\"data:image/png;base64,").count() as u32, r.attempts);
    assert!(report.contains(&format!("href=\"pictures/{last}\"")), "the thumbnail links to the picture");
    let summary = std::fs::read_to_string(dir.path().join("run/summary.md")).unwrap();
    for chart in ["sr-cr", "outcomes", "stage-times"] {
        assert!(dir.path().join(format!("run/charts/{chart}.png")).is_file(), "{chart}");
        assert!(summary.contains(&format!("(charts/{chart}.png)")), "{summary}");
    }
    // The delivering attempt's physics trace: every phase of the pick, the can held in the carry.
    let trace = std::fs::read_to_string(dir.path().join("run/traces").join(last.replace(".png", ".csv"))).unwrap();
    for phase in ["approach", "close", "carry", "open", "return"] {
        assert!(trace.lines().any(|l| l.split(',').nth(1) == Some(phase)), "no {phase} step in the trace");
    }
    let held = trace
        .lines()
        .filter(|l| l.split(',').nth(1) == Some("carry"))
        .all(|l| !l.split(',').nth(16).unwrap_or("").is_empty());
    assert!(held, "the grip holds the can through the carry");
    let log = attempts(&dir.path().join("run"));
    assert_eq!(log.len() as u32, r.attempts);
    assert_eq!(log.last().unwrap()["removed"][0], "ycb-005_tomato_soup_can");
    assert_eq!(log.last().unwrap()["outcome"], "delivered");
    assert_eq!(log.last().unwrap()["end"]["end"], "executed");
    assert_eq!(log.last().unwrap()["end"]["gripper"], "held_to_drop", "the gripper's account, beside the outcome");
}

#[test]
fn a_predictor_with_nothing_to_offer_ends_by_the_budget_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: two\nscenes:\n  - { name: pair, seed: 5, layout: pile, sample: { split: seen, count: [2, 2] } }\n",
    );
    let run_options = RunOptions {
        predictor: PredictorKind::Command,
        command: Some("echo '[]' > {grasps.json}".into()),
        ..options(&dir.path().join("run"), vec![set])
    };
    trials(run_options);
    let r = &results(&dir.path().join("run"))[0];
    assert_eq!((r.attempts, r.successes, r.removed, r.ended_by), (7, 0, 0, TrialEnd::AttemptBudget), "{r:?}");
    assert!(r.completion_rate() < 1.0);
    for a in attempts(&dir.path().join("run")) {
        assert_eq!(a["end"]["end"], "no_grasp");
        assert!(a["end"]["reason"].as_str().unwrap().contains("no grasp"), "{a}");
    }
}

#[test]
fn the_command_predictors_cloud_holds_what_a_scanner_gives_and_no_labels() {
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: one\nscenes:\n  - { name: can, seed: 3, layout: packed, objects: [ycb-005_tomato_soup_can] }\n",
    );
    let seen = dir.path().join("seen.ply");
    let run_options = RunOptions {
        predictor: PredictorKind::Command,
        command: Some(format!("cp {{cloud}} {} && echo '[]' > {{grasps.json}}", seen.display())),
        ..options(&dir.path().join("run"), vec![set])
    };
    trials(run_options);
    let bytes = std::fs::read(&seen).unwrap();
    let end = bytes.windows(10).position(|w| w == b"end_header").expect("a PLY header");
    let header = String::from_utf8_lossy(&bytes[..end]).into_owned();
    for banned in ["label", "red", "green", "blue"] {
        assert!(!header.contains(banned), "`{banned}` in the cloud handed to the predictor:\n{header}");
    }
    let cloud = binpick::geometry::ply::read_cloud(&seen, binpick::geometry::ply::Unit::Metres).unwrap();
    assert_eq!(cloud.labels, None);
    let points = attempts(&dir.path().join("run"))[0]["counts"]["cloud_points"].as_u64().unwrap();
    assert_eq!(cloud.len() as u64, points, "the cropped cloud, every point");
}

/// The embedded cell config with one attempt per scene and the label cache in `dir`, as a file.
fn one_attempt_config(dir: &Path) -> PathBuf {
    let mut cell = binpick::config::load_cell(None).unwrap();
    cell.grasping.annotation.cache = dir.join("labels");
    cell.trials.max_attempts = 1;
    let path = dir.join("cell.yaml");
    std::fs::write(&path, yaml_serde::to_string(&cell).unwrap()).unwrap();
    path
}

#[test]
fn ground_truth_and_the_oracle_run_in_the_loop_on_the_objects_in_the_bin() {
    use binpick::assets::ObjectLibrary;
    use binpick::scene::SceneSet;
    use binpick::sim::settle::generate;
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: one\nscenes:\n  - { name: can, seed: 3, layout: packed, objects: [ycb-005_tomato_soup_can] }\n",
    );
    let config = one_attempt_config(dir.path());
    // Where the can stands: the same scene, settled the same way.
    let cell = binpick::config::load_cell(Some(&config)).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let spec = SceneSet::load(&set).unwrap().find(None, cell.seeds.scenes).unwrap();
    let scene = generate(&cell, &library, &spec).unwrap();
    let can = &scene.state.objects[0];
    let can_at = scene.world.object_position(can.label).unwrap();
    for (kind, name) in [(PredictorKind::GroundTruth, "ground-truth"), (PredictorKind::Oracle, "oracle")] {
        let out = dir.path().join(name);
        trials(RunOptions { config: Some(config.clone()), predictor: kind, ..options(&out, vec![set.clone()]) });
        let first = &attempts(&out)[0];
        assert_eq!(first["predictor"], name);
        assert!(first["counts"]["predicted"].as_u64().unwrap() > 0, "{first}");
        let chosen = &first["chosen"];
        assert_eq!(chosen["object"], can.label, "{name}: a grasp labelled with the can: {first}");
        let t: Vec<f64> = serde_json::from_value(chosen["pose"]["translation"].clone()).unwrap();
        let off = ((t[0] - can_at.x).powi(2) + (t[1] - can_at.y).powi(2)).sqrt();
        assert!(off < 0.05, "{name}: grasp point {t:?}, {off:.3} m beside the can at {can_at:?}");
        assert!(cell.bin.contains(&nalgebra::Point3::new(t[0], t[1], t[2]), 0.0, 0.1), "{name}: {t:?}");
        assert_eq!(results(&out)[0].predictor, name);
    }
    assert!(std::fs::read_dir(dir.path().join("labels")).unwrap().count() > 0, "the can was annotated into the cache");
}

#[test]
fn an_unreachable_grasp_ends_attempts_with_the_planners_reason_and_a_failing_command_is_logged() {
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: one\nscenes:\n  - { name: box, seed: 2, layout: packed, objects: [ycb-003_cracker_box] }\n",
    );
    // Every attempt gets the same grasp, 3 m from the robot.
    let far = dir.path().join("far.npy");
    let grasp = Grasp {
        pose: Isometry3::translation(3.0, 0.0, 0.1),
        width: 0.05,
        height: 0.02,
        depth: 0.02,
        score: 1.0,
        object: None,
    };
    write_npy(&far, &[grasp]).unwrap();
    let run_options = RunOptions {
        predictor: PredictorKind::Command,
        command: Some(format!("cp {} {{grasps}}", far.display())),
        ..options(&dir.path().join("far"), vec![set.clone()])
    };
    trials(run_options);
    let r = &results(&dir.path().join("far"))[0];
    assert_eq!((r.removed, r.ended_by), (0, TrialEnd::AttemptBudget));
    for a in attempts(&dir.path().join("far")) {
        assert_eq!(a["end"]["end"], "no_plan", "{a}");
        assert!(a["end"]["reason"].as_str().unwrap().contains("no joint solution"), "{a}");
        // Executed exactly as the file says (opened to the stroke for the filter and planner).
        assert_eq!(a["best_candidate"]["pose"]["translation"], serde_json::json!([3.0, 0.0, 0.1]));
        assert_eq!(a["chosen"], serde_json::Value::Null);
    }
    let failing = RunOptions {
        predictor: PredictorKind::Command,
        command: Some("echo weights missing >&2; exit 1".into()),
        ..options(&dir.path().join("failing"), vec![set])
    };
    trials(failing);
    let a = &attempts(&dir.path().join("failing"))[0];
    assert_eq!(a["end"]["end"], "predictor_failed");
    assert!(a["end"]["reason"].as_str().unwrap().contains("weights missing"), "{a}");
}

#[test]
fn a_killed_run_resumes_to_the_same_result_and_shards_merge_to_it() {
    let dir = tempfile::tempdir().unwrap();
    let set = binpick::config::project_file("scenes/paper-novel.yaml");
    let whole = dir.path().join("whole");
    let limited = |out: &Path| RunOptions { limit: Some(2), ..options(out, vec![set.clone()]) };
    let summary = trials(limited(&whole));
    let full = results(&whole);
    assert_eq!(full.len(), 2);

    // Kill after the first scene and a half: keep its line and part of the second's attempts.
    let killed = dir.path().join("killed");
    std::fs::create_dir_all(&killed).unwrap();
    std::fs::copy(whole.join("campaign.json"), killed.join("campaign.json")).unwrap();
    let scenes = std::fs::read_to_string(whole.join(SCENES_FILE)).unwrap();
    std::fs::write(killed.join(SCENES_FILE), scenes.lines().next().unwrap().to_string() + "\n").unwrap();
    let lines: Vec<String> =
        std::fs::read_to_string(whole.join(ATTEMPTS_FILE)).unwrap().lines().map(String::from).collect();
    let first_scene = lines.iter().filter(|l| l.contains("\"index\":0")).count();
    let cut = lines[..first_scene + 2].join("\n") + "\n{\"index\":1,\"set";
    std::fs::write(killed.join(ATTEMPTS_FILE), cut).unwrap();
    let resumed = trials(limited(&killed));
    assert_eq!(results(&killed), full);
    let strip_times = |dir: &Path| {
        attempts(dir)
            .into_iter()
            .map(|mut a| {
                a.as_object_mut().unwrap().remove("times");
                a
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip_times(&killed), strip_times(&whole), "same attempts, apart from wall times");
    let table = |s: &str| s.lines().filter(|l| l.starts_with('|')).map(String::from).collect::<Vec<_>>();
    assert_eq!(table(&resumed), table(&summary));

    let shards: Vec<PathBuf> = (0..2).map(|i| dir.path().join(format!("shard-{i}"))).collect();
    for (i, shard) in shards.iter().enumerate() {
        trials(RunOptions { shard: Some(format!("{i}/2")), pictures: true, ..limited(shard) });
        assert_eq!(results(shard).len(), 1);
    }
    let merged = dir.path().join("merged");
    run(&TrialsOptions {
        merge: Some(TrialsCommand::Merge { dirs: shards, out: merged.clone() }),
        run: limited(&merged),
    })
    .unwrap();
    assert_eq!(results(&merged), full);
    assert_eq!(
        std::fs::read_to_string(merged.join("summary.md")).unwrap(),
        std::fs::read_to_string(whole.join("summary.md")).unwrap()
    );
    // The merged report shows every attempt of both shards, with the pictures copied over.
    let report = std::fs::read_to_string(merged.join("report.html")).unwrap();
    let attempts = attempts(&merged).len();
    assert_eq!(std::fs::read_dir(merged.join("pictures")).unwrap().count(), attempts);
    assert_eq!(report.matches("<img src=\"data:image/png;base64,").count(), attempts);
    assert!(report.contains("novel-a") && report.contains("novel-b"), "both shards' scenes");
}

#[test]
fn granet_runs_in_the_loop_from_a_model_folder_resumes_only_as_it_was_and_a_missing_one_is_named() {
    use binpick::granet::model_folder::GranetModel;
    use binpick::granet::tensor::cpu_device;
    let dir = tempfile::tempdir().unwrap();
    let set = scene_set(
        dir.path(),
        "name: one\nscenes:\n  - { name: can, seed: 3, layout: packed, objects: [ycb-005_tomato_soup_can] }\n",
    );
    // Untrained: the loop only has to run it and log what it did.
    let model = dir.path().join("model");
    GranetModel::new(binpick::granet::GraNetConfig::tiny(), &cpu_device(), 1).unwrap().save(&model).unwrap();
    let granet = |out: &str, model: PathBuf| RunOptions {
        predictor: PredictorKind::Granet,
        model: Some(model),
        ..options(&dir.path().join(out), vec![set.clone()])
    };
    trials(granet("run", model.clone()));
    let log = attempts(&dir.path().join("run"));
    assert!(!log.is_empty() && log.iter().all(|a| a["predictor"] == "granet"), "{log:?}");
    // The run resumes (with nothing left to do) as long as the folder is as it was; decoding
    // otherwise since, the same options would mix two predictors in one log.
    trials(granet("run", model.clone()));
    assert_eq!(attempts(&dir.path().join("run")), log);
    let mut changed = GranetModel::load(&model, &cpu_device()).unwrap();
    changed.config.decode.width_margin = 1.5;
    changed.save(&model).unwrap();
    let e = run(&TrialsOptions { merge: None, run: granet("run", model) }).unwrap_err();
    assert!(e.to_string().contains("other predictor settings"), "{e}");
    assert_eq!(attempts(&dir.path().join("run")), log, "the log is kept as it was");
    let e = run(&TrialsOptions { merge: None, run: granet("none", dir.path().join("none")) }).unwrap_err();
    assert!(e.to_string().contains("binpick train"), "{e}");
    let e = run(&TrialsOptions {
        merge: None,
        run: RunOptions { model: Some(dir.path().join("model")), ..options(&dir.path().join("b"), vec![set.clone()]) },
    })
    .unwrap_err();
    assert!(e.to_string().contains("--model goes with --predictor granet"), "{e}");
}
