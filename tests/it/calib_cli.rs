//! `binpick calibrate scanner|bin` from the binary, in simulation: the printed scanner pose is
//! within the accuracy (0.5 mm, 0.1 deg), a perturbed scanner and a moved bin are
//! recovered, a bad pose file is a clear error that writes nothing, and `--out` is written only
//! on a pass.

use binpick::config::load_cell;

use crate::support::binpick;

/// The numbers after `key` in `text`'s first `[...]` following it.
fn numbers_after(text: &str, key: &str) -> Vec<f64> {
    let rest = &text[text.find(key).unwrap_or_else(|| panic!("no `{key}` in\n{text}")) + key.len()..];
    let inside = &rest[rest.find('[').unwrap() + 1..rest.find(']').unwrap()];
    inside.split(',').map(|v| v.trim().parse().unwrap()).collect()
}

/// The `calibrated pose error A mm, B deg` figures.
fn pose_error(text: &str) -> (f64, f64) {
    let rest = &text[text.find("calibrated pose error ").unwrap() + "calibrated pose error ".len()..];
    let mut words = rest.split_whitespace();
    let mm: f64 = words.next().unwrap().parse().unwrap();
    words.next();
    let deg: f64 = words.next().unwrap().parse().unwrap();
    (mm, deg)
}

#[test]
fn calibrate_scanner_recovers_the_scanner_and_writes_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("result");
    let (ok, text, err) = binpick(&["calibrate", "scanner", "--out", out.to_str().unwrap()]);
    println!("{text}");
    assert!(ok, "{text}{err}");
    assert!(text.contains("verdict: PASS") && text.contains("outliers rejected: 0"), "{text}");
    let (mm, deg) = pose_error(&text);
    assert!(mm <= 0.5 && deg <= 0.1, "{mm} mm, {deg} deg");
    // The printed line is the configured pose within the accuracy.
    let cell = load_cell(None).unwrap();
    let xyz = numbers_after(&text, "  scanner_to_base: { xyz:");
    assert!(xyz.iter().zip(&cell.scanner.pose.xyz).all(|(a, b)| (a - b).abs() <= 0.5e-3), "{xyz:?}");
    let written = std::fs::read_to_string(out.join("calibration.yaml")).unwrap();
    assert!(written.contains("scanner_to_base: { xyz: [0.5") && written.contains("residuals_mm: ["), "{written}");
    let parsed: yaml_serde::Value = yaml_serde::from_str(&written).unwrap();
    assert!(parsed.get("scanner_to_base").is_some());
}

#[test]
fn calibrate_scanner_recovers_a_perturbed_scanner() {
    let (ok, text, err) =
        binpick(&["calibrate", "scanner", "--true-scanner-offset", "12", "-10", "12", "1.2", "-1.0", "1.1"]);
    println!("{text}");
    assert!(ok, "{text}{err}");
    assert!(text.contains("from the config's pose"), "{text}");
    let (mm, deg) = pose_error(&text);
    assert!(mm <= 0.5 && deg <= 0.1, "{mm} mm, {deg} deg");
    // The line printed is the real (moved) pose, not the configured one.
    let xyz = numbers_after(&text, "  scanner_to_base: { xyz:");
    let cell = load_cell(None).unwrap();
    assert!((xyz[0] - cell.scanner.pose.xyz[0]).abs() > 5e-3, "{xyz:?}");
}

#[test]
fn a_bad_pose_file_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let poses = dir.path().join("nan.yaml");
    std::fs::write(&poses, "joints_deg:\n  - [0, -90, 90, -90, -90, 0]\n  - [0, -90, .nan, -90, -90, 0]\n").unwrap();
    let out = dir.path().join("result");
    let (ok, text, err) =
        binpick(&["calibrate", "scanner", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok, "{text}");
    assert!(err.contains("nan.yaml") && err.contains("pose 1"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "something was written");
}

#[test]
fn a_failing_calibration_writes_nothing() {
    // A pose file of one pose (home, where the scanner does not see the sphere): no usable
    // pose, an error, and no calibration.yaml.
    let dir = tempfile::tempdir().unwrap();
    let poses = dir.path().join("few.csv");
    std::fs::write(&poses, "0,-90,90,-90,-90,0\n").unwrap();
    let out = dir.path().join("result");
    let (ok, text, err) =
        binpick(&["calibrate", "scanner", "--poses", poses.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok, "{text}");
    assert!(err.contains("error: 0 usable poses") && !err.contains("panicked"), "{err}");
    assert!(!out.exists(), "something was written: {text}{err}");
}

#[test]
fn calibrate_bin_recovers_a_moved_and_turned_bin() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bin");
    let (ok, text, err) =
        binpick(&["calibrate", "bin", "--true-bin-offset", "32", "-24", "3.5", "--out", out.to_str().unwrap()]);
    println!("{text}");
    assert!(ok, "{text}{err}");
    let check = &text[text.find("simulation's check").unwrap()..];
    let figures: Vec<f64> = check
        .split([',', ':'])
        .filter_map(|part| part.split_whitespace().find_map(|w| w.parse::<f64>().ok()))
        .collect();
    // x, y (mm), yaw (deg), floor (mm).
    assert!(figures.len() >= 4, "{check}");
    assert!(figures[0].abs() <= 2.0 && figures[1].abs() <= 2.0 && figures[2].abs() <= 0.5 && figures[3].abs() <= 2.0);
    assert!(text.contains("  pose: { xyz: ["), "{text}");
    assert!(std::fs::read_to_string(out.join("bin.yaml")).unwrap().contains("pose: { xyz: ["));
}
