//! `--rerun` (docs/rerun.md). Without the `rerun` feature it stops the command at once and
//! says how to build with it. With it, `binpick trials --rerun` and `binpick plan --scene ...
//! --rerun` write a recording whose entity paths and timelines are those the docs promise
//! (read back by the `rerun` CLI of the `rerun-sdk` PyPI package, `$BINPICK_RERUN_CLI`), and
//! recording leaves the trial logs as they are without it.

use std::path::Path;

use crate::support::binpick;

/// A one-object bin: a can the baseline delivers in an attempt or two.
fn can_scene(dir: &Path) -> String {
    let path = dir.join("set.yaml");
    std::fs::write(
        &path,
        "name: one\nscenes:\n  - { name: can, seed: 3, layout: packed, objects: [ycb-005_tomato_soup_can] }\n",
    )
    .unwrap();
    path.to_str().unwrap().into()
}

#[cfg(not(feature = "rerun"))]
#[test]
fn without_the_feature_rerun_stops_at_once_and_says_how_to_build() {
    let dir = tempfile::tempdir().unwrap();
    let (set, out) = (can_scene(dir.path()), dir.path().join("run"));
    let rrd = dir.path().join("run.rrd");
    let (ok, _, err) =
        binpick(&["trials", "--scenes", &set, "--out", out.to_str().unwrap(), "--rerun", rrd.to_str().unwrap()]);
    assert!(!ok, "trials --rerun ran in a build without Rerun");
    assert!(err.contains("cargo build --release --features rerun") && err.contains("run.rrd"), "{err}");
    assert!(!out.exists() && !rrd.exists(), "nothing ran, nothing was written");
    let (ok, _, err) = binpick(&["plan", "--grasp", "0.5", "0", "0.06", "180", "0", "0", "--rerun"]);
    assert!(!ok && err.contains("--features rerun") && err.contains("plan.rrd"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[cfg(feature = "rerun")]
mod recorded {
    use std::path::{Path, PathBuf};
    use std::process::Command;

    use super::{binpick, can_scene};

    /// The `rerun` CLI to read recordings back with, or why there is none.
    fn cli() -> Result<PathBuf, String> {
        let Ok(path) = std::env::var("BINPICK_RERUN_CLI") else {
            return Err("BINPICK_RERUN_CLI is not set (CI sets it to a venv's `rerun` from `pip install \
                        rerun-sdk==0.36.*`)"
                .into());
        };
        match Command::new(&path).arg("--version").output() {
            Ok(o) if o.status.success() && String::from_utf8_lossy(&o.stdout).contains("0.36") => Ok(path.into()),
            Ok(o) => Err(format!("{path} --version: not a 0.36 rerun: {}", String::from_utf8_lossy(&o.stdout).trim())),
            Err(e) => Err(format!("cannot run {path}: {e}")),
        }
    }

    /// `rerun rrd verify` passes on `rrd`, and `rerun rrd print -vv` (every chunk's header:
    /// its entity path and its timelines as `index_name: <timeline>`) names every entity path
    /// of `entities` and every timeline of `timelines`, and the file carries the viewer's layout
    /// (a blueprint store with a viewport).
    fn check_with_cli(rrd: &Path, entities: &[&str], timelines: &[&str]) {
        let cli = match cli() {
            Ok(cli) => cli,
            Err(why) => {
                eprintln!("skipping the check of {} by the rerun CLI: {why}", rrd.display());
                return;
            }
        };
        let run = |args: &[&str]| {
            let out = Command::new(&cli).args(args).arg(rrd).output().unwrap();
            let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
            assert!(out.status.success(), "rerun {args:?} {}: {text}", rrd.display());
            text
        };
        run(&["rrd", "verify"]);
        let printed = run(&["rrd", "print", "-vv"]);
        let shown = |what: &str| {
            let short: String = printed.lines().filter(|l| l.starts_with("Chunk(")).collect::<Vec<_>>().join("\n");
            format!("`{what}` is not in {}; its chunks:\n{short}", rrd.display())
        };
        for entity in entities {
            assert!(printed.contains(&format!("/{entity}")), "{}", shown(entity));
        }
        for timeline in timelines {
            assert!(printed.contains(&format!("index_name: {timeline} ")), "{}", shown(timeline));
        }
        assert!(printed.contains("Blueprint,") && printed.contains(" - /viewport - "), "{}", shown("the blueprint"));
    }

    /// The lines of a log file with the wall times (`"times"`) taken out.
    fn without_times(path: &Path) -> Vec<serde_json::Value> {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        for line in &mut lines {
            if let Some(o) = line.as_object_mut() {
                o.remove("times");
            }
        }
        lines
    }

    #[test]
    fn trials_record_the_cell_the_captures_grasps_motions_and_objects_and_log_as_without() {
        let dir = tempfile::tempdir().unwrap();
        let set = can_scene(dir.path());
        let (plain, recorded) = (dir.path().join("plain"), dir.path().join("recorded"));
        let rrd = dir.path().join("out/run.rrd");
        let (ok, _, err) = binpick(&["trials", "--scenes", &set, "--out", plain.to_str().unwrap()]);
        assert!(ok, "{err}");
        let args: &[&str] =
            &["trials", "--scenes", &set, "--out", recorded.to_str().unwrap(), "--rerun", rrd.to_str().unwrap()];
        let (ok, out, err) = binpick(&args);
        assert!(ok, "{err}");
        assert!(out.contains("Rerun recording") && out.contains("run.rrd"), "{out}");
        assert!(std::fs::metadata(&rrd).unwrap().len() > 10_000, "the recording holds the run");
        // Recording changes nothing the trial logs say, wall times apart.
        for file in ["attempts.jsonl", "scenes.jsonl"] {
            assert_eq!(without_times(&plain.join(file)), without_times(&recorded.join(file)), "{file}");
        }
        let attempts = without_times(&recorded.join("attempts.jsonl"));
        let first = &attempts[0];
        assert_eq!(first["end"]["end"], "executed", "the first attempt ran a pick: {first}");
        check_with_cli(
            &rrd,
            &[
                "world/cell/table",
                "world/cell/bin_floor",
                "world/cell/bin_wall_pos_x",
                "world/cell/scanner_housing",
                "world/ur5/wrist_3_link",
                "world/gripper",
                "world/objects/1-ycb-005_tomato_soup_can",
                "world/capture",
                "world/grasps/candidates",
                "world/grasps/chosen",
                "world/plan/tcp",
                "plan/joints/shoulder_pan_joint",
                "arm/joints/wrist_3_joint",
                "gripper/opening_mm",
                "attempt/summary",
            ],
            &["can-r0-a0", "attempt"],
        );
    }

    #[test]
    fn plan_records_the_arm_and_the_objects_on_the_plan_timeline() {
        let dir = tempfile::tempdir().unwrap();
        let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
        let (ok, _, err) = binpick(&["scene", "--name", "novel-b", "--out", &path("saved.yaml")]);
        assert!(ok, "{err}");
        let grasp = ["--grasp", "0.5", "0", "0.06", "180", "0", "0"];
        let plan = |more: &[&str]| binpick(&["plan"].iter().chain(&grasp).chain(more).copied().collect::<Vec<_>>());
        let (saved, out_dir) = (path("saved.yaml"), path("plan"));
        let (ok, out, err) = plan(&["--scene", &saved, "--out", &out_dir, "--rerun"]);
        assert!(ok, "{err}");
        let rrd = dir.path().join("plan/plan.rrd");
        assert!(out.contains("plan.rrd") && rrd.is_file(), "{out}");
        let entities = ["world/ur5/shoulder_link", "world/gripper", "world/objects/", "plan/joints/", "arm/joints/"];
        check_with_cli(&rrd, &entities, &["plan", "attempt"]);
        // A file that cannot be made is named, and nothing is planned.
        let blocked = dir.path().join("saved.yaml/run.rrd");
        let (ok, out, err) = plan(&["--rerun", blocked.to_str().unwrap()]);
        assert!(!ok && err.contains("saved.yaml/run.rrd") && !out.contains("waypoints"), "{out}{err}");
    }
}
