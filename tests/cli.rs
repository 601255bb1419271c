//! The `binpick` binary: config commands report bad files with file, field and value.

use std::process::Command;

fn binpick(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_binpick")).args(args).env("RUST_LOG", "warn").output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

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
