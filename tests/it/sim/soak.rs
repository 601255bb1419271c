//! Kill-and-resume soak of `binpick trials`: a campaign killed with SIGKILL at random
//! moments and started again each time ends with the log and summary of an uninterrupted
//! run, wall times apart. The suite runs 8 scene runs and 4 kills; the long soak (60 scene
//! runs, 20 kills) is `cargo test --release --test it soak -- --ignored --nocapture`.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn trials(out: &Path, rounds: u32) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_binpick"));
    command
        .args(["trials", "--scenes", "scenes/paper-novel.yaml", "--rounds", &rounds.to_string(), "--out"])
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    command
}

/// `attempts.jsonl` without the wall times, and the other files as they are, line-sorted
/// (scene runs finish in any order when they run in parallel).
fn log_without_wall_times(dir: &Path) -> Vec<(String, Vec<String>)> {
    let mut files = Vec::new();
    for name in ["attempts.jsonl", "scenes.jsonl", "scenes.csv", "summary.md"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut lines: Vec<String> = text
            .lines()
            .map(|line| match name {
                "attempts.jsonl" => {
                    let mut record: serde_json::Value = serde_json::from_str(line).expect("an attempt record");
                    record.as_object_mut().expect("an object").remove("times");
                    record.to_string()
                }
                _ => line.to_string(),
            })
            .collect();
        lines.sort();
        files.push((name.to_string(), lines));
    }
    files
}

/// Runs the campaign uninterrupted and again killed `kills` times, and compares.
fn soak(rounds: u32, kills: usize, seed: u64) {
    let dir = tempfile::tempdir().unwrap();
    let (reference, soaked) = (dir.path().join("reference"), dir.path().join("soaked"));
    let started = Instant::now();
    assert!(trials(&reference, rounds).status().unwrap().success(), "the uninterrupted run");
    let whole = started.elapsed();

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Kills of the campaign that is compared, and of every campaign started.
    let (mut killed, mut killed_in_all, mut finished_early) = (0, 0, 0);
    while killed < kills {
        let mut child = trials(&soaked, rounds).spawn().unwrap();
        // Moments between the start-up and 2 / kills of the uninterrupted run, so that the
        // kills spread over one campaign rather than ending it early.
        let latest = (2.0 * whole.as_secs_f64() / kills as f64).max(1.0);
        std::thread::sleep(Duration::from_secs_f64(rng.random_range(0.2..latest)));
        match child.try_wait().unwrap() {
            Some(status) => {
                assert!(status.success(), "a resumed run failed");
                // The campaign ended before its kills were all made: start a fresh one, so the
                // one compared has been killed `kills` times.
                finished_early += 1;
                killed = 0;
                std::fs::remove_dir_all(&soaked).unwrap();
            }
            None => {
                child.kill().unwrap(); // SIGKILL on Unix
                child.wait().unwrap();
                killed += 1;
                killed_in_all += 1;
            }
        }
        assert!(finished_early < 10, "the campaign keeps finishing before its {kills} kills");
    }
    assert!(trials(&soaked, rounds).status().unwrap().success(), "the last resume");
    println!(
        "soak: {} scene runs ({rounds} rounds of scenes/paper-novel.yaml), {killed} kills of the campaign compared \
         ({killed_in_all} in all, {finished_early} campaigns finished before their kills), uninterrupted {:.1} s, all {:.1} s",
        4 * rounds,
        whole.as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    for ((name, want), (_, got)) in log_without_wall_times(&reference).iter().zip(log_without_wall_times(&soaked)) {
        assert_eq!(want.len(), got.len(), "{name}: line count");
        for (w, g) in want.iter().zip(&got) {
            assert_eq!(w, g, "{name} differs after {killed} kills");
        }
    }
}

#[test]
fn a_campaign_killed_four_times_ends_as_an_uninterrupted_one() {
    soak(2, 4, 1);
}

#[test]
#[ignore = "the long soak, about 5 minutes: cargo test --release --test it soak -- --ignored --nocapture"]
fn sixty_scene_runs_killed_twenty_times_end_as_an_uninterrupted_run() {
    soak(15, 20, 2);
}
