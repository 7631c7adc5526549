//! Stopping: `stp run --timeout` ends an endless script; Ctrl-C (SIGINT) ends a script with an
//! error and a simulator cleanly, with its summary line.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn interrupt(pid: u32) {
    let sent = Command::new("kill")
        .args(["-INT", &pid.to_string()])
        .status()
        .expect("kill");
    assert!(sent.success());
}

fn endless_script() -> tempfile::NamedTempFile {
    let file = tempfile::Builder::new()
        .suffix(".lua")
        .tempfile()
        .expect("script");
    std::fs::write(file.path(), "while true do end\n").expect("write");
    file
}

#[test]
fn a_script_stops_at_its_timeout_and_on_ctrl_c() {
    let script = endless_script();
    let started = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["run", "--timeout", "0.5"])
        .arg(script.path())
        .output()
        .expect("stp run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--timeout"));
    assert!(started.elapsed() < Duration::from_secs(10));

    let child = Command::new(env!("CARGO_BIN_EXE_stp"))
        .arg("run")
        .arg(script.path())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp run");
    std::thread::sleep(Duration::from_millis(500));
    interrupt(child.id());
    let out = child.wait_with_output().expect("wait");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
}

#[test]
fn ctrl_c_stops_a_simulator_with_its_summary() {
    let child = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["sim", "--url", "memq://"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp sim");
    std::thread::sleep(Duration::from_millis(700));
    interrupt(child.id());
    let out = child.wait_with_output().expect("wait");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("s simulated"), "{summary}");
}
