//! `stp log show` on a log written by LCM's own file:// provider, and on a damaged log.

use std::process::Command;

use lcm_rs::{Lcm, Message};
use msgs::stp;

#[test]
fn shows_a_log_written_by_lcm_and_names_damage() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("match.lcmlog");
    {
        let lcm = Lcm::new(&format!("file://{}?mode=w", path.display())).unwrap();
        for n in 0..3 {
            let frame = stp::VisionFrame {
                frame_number: n,
                ..Default::default()
            };
            lcm.publish("VISION", &frame.encode().unwrap()).unwrap();
        }
        lcm.publish("OTHER", b"not an lcm type").unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["log", "show", "--json", "--channel", "VISION"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success());
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[2]["message"]["frame_number"], 2);

    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["log", "show"])
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("OTHER") && text.contains("unknown type"),
        "{text}"
    );

    let mut bytes = std::fs::read(&path).unwrap();
    bytes.truncate(bytes.len() - 3);
    std::fs::write(&path, &bytes).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["log", "show"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("match.lcmlog") && err.contains("ends inside an event"),
        "{err}"
    );
}
