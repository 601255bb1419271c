//! The `binpick` binary: config commands report bad files with file, field and value.

use std::process::Command;

use crate::support::binpick;

#[test]
fn config_show_prints_a_config_that_checks() {
    let (ok, yaml, err) = binpick(&["config", "show"]);
    assert!(ok, "{err}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("shown.yaml");
    std::fs::write(&path, &yaml).unwrap();
    let (ok, out, err) = binpick(&["config", "check", path.to_str().unwrap()]);
    assert!(ok && out.contains("ok"), "{out}{err}");
}

#[test]
fn config_check_names_file_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let (_, yaml, _) = binpick(&["config", "show"]);
    let cases = [
        ("syntax.yaml", "bin: [unclosed\n".to_string(), vec!["syntax.yaml", "line"]),
        (
            "negative.yaml",
            yaml.replace("wall_thickness: 0.01", "wall_thickness: -0.01"),
            vec!["bin.wall_thickness", "-0.01"],
        ),
        ("typo.yaml", yaml.replace("friction:", "fricton:"), vec!["fricton"]),
        ("nan.yaml", yaml.replace("time_step: 0.005", "time_step: .nan"), vec!["physics.time_step", "NaN"]),
    ];
    for (name, text, expected) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let (ok, _, err) = binpick(&["config", "check", path.to_str().unwrap()]);
        assert!(!ok, "{name} was accepted");
        assert!(err.contains(name), "{name}: {err}");
        for e in expected {
            assert!(err.contains(e), "{name}: expected `{e}` in {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn scanning_a_saved_scene_gives_the_cloud_of_the_generated_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (ok, _, err) = binpick(&["scene", "--name", "novel-b", "--out", &path("saved.yaml")]);
    assert!(ok, "{err}");
    let (ok, out, err) = binpick(&["scan", "--name", "novel-b", "--out", &path("direct.ply")]);
    assert!(ok && out.contains("direct.png"), "{out}{err}");
    let (ok, _, err) = binpick(&["scan", "--scene", &path("saved.yaml"), "--out", &path("restored/cloud.ply")]);
    assert!(ok, "{err}");
    let read = |p: &str| std::fs::read(p).unwrap();
    assert!(read(&path("direct.ply")) == read(&path("restored/cloud.ply")), "restored scene scans differently");
    assert!(dir.path().join("restored/cloud.scene.yaml").is_file() && dir.path().join("restored/cloud.png").is_file());
    // A saved scene with a broken pose is refused with the file, field and value.
    let broken =
        std::fs::read_to_string(path("saved.yaml")).unwrap().replacen("quat_xyzw:\n", "quat_xyzw:\n  - 5.0\n", 1);
    std::fs::write(path("broken.yaml"), broken).unwrap();
    let (ok, _, err) = binpick(&["scan", "--scene", &path("broken.yaml")]);
    assert!(!ok && err.contains("broken.yaml") && err.contains("objects[0]"), "{err}");
}

#[test]
fn ik_lists_solutions_that_reach_the_pose_and_refuses_unreachable_ones() {
    let (ok, out, err) = binpick(&["ik", "--pose", "0.5", "0.1", "0.3", "180", "0", "30"]);
    assert!(ok, "{err}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().take(6).map(|v| v.parse::<f64>().unwrap().to_radians()).collect())
        .collect();
    assert!(!rows.is_empty() && out.matches("chosen").count() == 1, "{out}");
    let cell = binpick::config::load_cell(None).unwrap();
    let model = binpick::robot::model::RobotModel::from_cell(&cell).unwrap();
    let target = binpick::geometry::PoseSpec { xyz: [0.5, 0.1, 0.3], rpy_deg: [180.0, 0.0, 30.0] }.isometry();
    for q in rows {
        // Printed to 0.01 degree: the TCP lands within a millimetre.
        let tcp = model.tcp(&[q[0], q[1], q[2], q[3], q[4], q[5]]);
        assert!((tcp.translation.vector - target.translation.vector).norm() < 1e-3, "{q:?} -> {tcp}");
    }
    let (ok, _, err) = binpick(&["ik", "--pose", "2.0", "0", "0.3", "180", "0", "0"]);
    assert!(!ok && err.contains("no joint solution"), "{err}");
}

#[test]
fn plan_writes_a_trajectory_runs_it_in_a_scene_and_explains_rejections() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (ok, _, err) = binpick(&["scene", "--name", "novel-a", "--out", &path("scene.yaml")]);
    assert!(ok, "{err}");
    let (scene, out_dir) = (path("scene.yaml"), path("plan"));
    let grasp = ["0.5", "0.0", "0.06", "180", "0", "0"];
    let args: Vec<&str> =
        ["plan", "--grasp"].into_iter().chain(grasp).chain(["--scene", &scene, "--out", &out_dir]).collect();
    let (ok, out, err) = binpick(&args);
    assert!(ok && out.contains("simulated in"), "{out}{err}");
    let csv = std::fs::read_to_string(dir.path().join("plan/trajectory.csv")).unwrap();
    assert!(csv.starts_with("t,q1") && csv.lines().count() > 500, "{}", &csv[..100.min(csv.len())]);
    assert!(dir.path().join("plan/trajectory.png").is_file());
    // Fingers 5 cm below the bin floor: rejected, with the reason.
    let (ok, _, err) = binpick(&["plan", "--grasp", "0.5", "0.0", "-0.04", "180", "0", "0", "--out", &path("bad")]);
    assert!(!ok && err.contains("grasp rejected"), "{err}");
}

#[test]
fn trials_runs_the_papers_protocol_by_default_and_names_its_predictor() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("trials");
    let (ok, stdout, stderr) = binpick(&["trials", "--limit", "1", "--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("| paper-novel | novel-a | 0 |") && stdout.contains("predictor: baseline"), "{stdout}");
    for file in ["campaign.json", "attempts.jsonl", "scenes.jsonl", "scenes.csv", "summary.md"] {
        assert!(out.join(file).exists(), "{file}");
    }
    let (ok, _, stderr) = binpick(&["trials", "--shard", "2/2", "--out", out.to_str().unwrap()]);
    assert!(!ok && stderr.contains("--shard 2/2"), "{stderr}");
}

#[test]
fn the_shipped_data_is_found_from_any_directory_and_a_wrong_data_root_is_named() {
    let elsewhere = tempfile::tempdir().unwrap();
    let repo = env!("CARGO_MANIFEST_DIR");
    let run = |args: &[&str], env: Option<&std::path::Path>| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_binpick"));
        command.args(args).current_dir(elsewhere.path()).env("RUST_LOG", "warn").env_remove("BINPICK_DATA");
        if let Some(dir) = env {
            command.env("BINPICK_DATA", dir);
        }
        let out = command.output().unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    // Another working directory: the checkout the binary was built from.
    let (ok, yaml, err) = run(&["config", "show"], None);
    assert!(ok, "{err}");
    assert!(yaml.contains(&format!("{repo}/robots/ur5/ur5.urdf")), "{yaml}");
    // A folder without the data, by either way of naming it: the error names it and the way.
    let wrong = elsewhere.path().to_str().unwrap();
    for (args, env, origin) in [
        (vec!["--data", wrong, "config", "show"], None, "--data"),
        (vec!["config", "show"], Some(elsewhere.path()), "BINPICK_DATA"),
    ] {
        let (ok, _, err) = run(&args, env);
        assert!(!ok, "{args:?} ran without its data");
        assert!(err.contains(wrong) && err.contains(origin), "{err}");
    }
    // The flag wins over the environment.
    let (ok, _, err) = run(&["--data", repo, "config", "show"], Some(elsewhere.path()));
    assert!(ok, "{err}");
}

#[test]
fn train_names_its_dataset_apart_from_the_shipped_data() {
    // `--data` is the global flag of the shipped data; the dataset has its own flag, so the
    // two cannot be mistaken for each other.
    let missing = tempfile::tempdir().unwrap();
    let dataset = missing.path().join("no-such-dataset");
    let out = missing.path().join("model");
    let (ok, _, stderr) = binpick(&[
        "train",
        "--dataset",
        dataset.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--eval-limit",
        "0",
    ]);
    assert!(!ok, "trained without a dataset");
    assert!(stderr.contains("no-such-dataset") && !stderr.contains("binpick's data"), "{stderr}");
    assert!(!out.join("weights.bpk").exists());
}
