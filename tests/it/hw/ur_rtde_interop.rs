//! The RTDE emulator against a real RTDE client: SDU's `ur_rtde` (PyPI `ur-rtde`, C++ with Python bindings) reads
//! the joints, modes, TCP pose and a protective stop through `rtde_receive.RTDEReceiveInterface` with its default
//! recipe, which asks for the whole variable set a controller of the reported version has (CB3 at 125 Hz, e-Series
//! at 500 Hz). The interpreter is `$BINPICK_UR_RTDE_PYTHON`
//! or `python3`; the test skips (with the reason on stderr) when `rtde_receive` does not import there or port 30004
//! (which `ur_rtde` always connects to) is taken on 127.0.0.1.

use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use binpick::hw::rtde::emulator::ur5_tcp_pose;
use binpick::hw::rtde::{Emulator, EmulatorConfig, RTDE_PORT};

use crate::support::OnRuntimeThread;

/// Reads one state through ur_rtde and prints it as JSON.
const SCRIPT: &str = r#"
import json, sys, time
import rtde_receive
r = rtde_receive.RTDEReceiveInterface(sys.argv[1])
time.sleep(0.2)
out = {
    "connected": r.isConnected(),
    "q": r.getActualQ(),
    "tcp": r.getActualTCPPose(),
    "timestamp": r.getTimestamp(),
    "robot_mode": r.getRobotMode(),
    "safety_mode": r.getSafetyMode(),
    "runtime_state": r.getRuntimeState(),
    "protective_stop": r.isProtectiveStopped(),
    "speed_scaling": r.getSpeedScaling(),
}
r.disconnect()
print(json.dumps(out))
"#;

/// Longest the client may take: connecting, negotiating and one read take well under a second.
const CLIENT_TIMEOUT: Duration = Duration::from_secs(30);

fn python() -> String {
    std::env::var("BINPICK_UR_RTDE_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// Why the test cannot run here, if it cannot.
fn missing_client(python: &str) -> Option<String> {
    match Command::new(python).args(["-c", "import rtde_receive"]).output() {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(format!(
            "{python} -c 'import rtde_receive' failed: {}",
            String::from_utf8_lossy(&o.stderr).trim().lines().last().unwrap_or("")
        )),
        Err(e) => Some(format!("cannot run {python}: {e}")),
    }
}

/// Runs the client script against `host`, killing it after `CLIENT_TIMEOUT`; its stdout, or why it failed.
fn run_client(python: &str, host: &str) -> Result<String, String> {
    let mut child = Command::new(python)
        .args(["-c", SCRIPT, host])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run {python}: {e}"))?;
    let begin = Instant::now();
    while child.try_wait().map_err(|e| e.to_string())?.is_none() {
        if begin.elapsed() > CLIENT_TIMEOUT {
            let _ = child.kill();
            let o = child.wait_with_output().map_err(|e| e.to_string())?;
            return Err(format!(
                "ur_rtde client did not finish within {CLIENT_TIMEOUT:?}; stdout: {} stderr: {}",
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().map_err(|e| e.to_string())?;
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    if !o.status.success() {
        return Err(format!("ur_rtde client failed ({}); stdout: {stdout} stderr: {stderr}", o.status));
    }
    Ok(stdout.into_owned())
}

fn floats(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key].as_array().unwrap_or_else(|| panic!("{key} in {v}")).iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Runs the client against an emulated controller of `config`, optionally in a protective stop, and checks what
/// it read; `Err` is why it could not run.
fn check_against(config: EmulatorConfig, python: &str, protective_stop: bool) -> Result<(), String> {
    let q0 = [0.1, -1.2, 1.3, -1.4, 1.5, 0.6];
    let config = EmulatorConfig { initial_q: q0, ..config };
    let addr = SocketAddr::from(([127, 0, 0, 1], RTDE_PORT));
    // On its own runtime thread, so the test thread can wait for the client process.
    let controller = OnRuntimeThread::try_start(Emulator::start_at(config, addr))
        .map_err(|e| format!("cannot listen on {addr} (ur_rtde connects only there): {e}"))?;
    let emu = controller.get();
    if protective_stop {
        emu.inject_protective_stop();
    }
    let stdout = run_client(python, "127.0.0.1").unwrap();
    let line = stdout.lines().last().unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {stdout}"));
    eprintln!("ur_rtde read: {v}");
    assert_eq!(v["connected"], true, "{v}");
    let q = floats(&v, "q");
    let joints = emu.joints();
    assert_eq!(joints, q0, "the emulated arm is at rest");
    assert_eq!(q, joints, "ur_rtde's actual_q is the emulator's, bit for bit");
    let tcp = floats(&v, "tcp");
    assert_eq!(tcp.len(), 6, "{tcp:?}");
    for (a, b) in tcp.iter().zip(ur5_tcp_pose(&q0)) {
        assert!((a - b).abs() < 1e-12, "TCP pose {tcp:?}");
    }
    let t = v["timestamp"].as_f64().unwrap();
    assert!(t > 0.0 && t <= emu.time(), "controller time {t} s, emulator at {} s", emu.time());
    assert_eq!(v["robot_mode"], 7, "RUNNING");
    // ur_rtde reads a protective stop from bit 2 of safety_status_bits.
    assert_eq!(v["protective_stop"], protective_stop);
    let (safety_mode, runtime_state) = if protective_stop { (3, 4) } else { (1, 2) };
    assert_eq!(v["safety_mode"], safety_mode, "NORMAL or PROTECTIVE_STOP");
    assert_eq!(v["runtime_state"], runtime_state, "PLAYING or PAUSED");
    assert_eq!(v["speed_scaling"], 1.0);
    Ok(())
}

#[test]
fn ur_rtde_reads_the_emulated_cb3_and_e_series_controllers() {
    let python = python();
    if let Some(reason) = missing_client(&python) {
        return eprintln!("skipped: {reason}");
    }
    // Both in one test: they share port 30004.
    let run = check_against(EmulatorConfig::cb3(), &python, false)
        .and_then(|()| check_against(EmulatorConfig::e_series(), &python, true));
    if let Err(reason) = run {
        eprintln!("skipped: {reason}");
    }
}
