//! `stp log show` on a log written by LCM's own file:// provider, and on a damaged log.

mod support;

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
    let lines = support::json_lines(out.stdout);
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

#[test]
fn shows_a_log_recorded_by_lcm_logger() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("recorded.lcmlog");
    let port = 40000 + (std::process::id() % 5000) as u16;
    let url = format!("udpm://239.255.76.67:{port}?ttl=0");
    let mut logger = Command::new("lcm-logger")
        .arg(format!("--lcm-url={url}"))
        .arg("--quiet")
        .arg(&path)
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("lcm-logger (run `make setup`)");
    let lcm = Lcm::new(&url).unwrap();
    // lcm-logger gives no sign that it has subscribed, so publish until it has written a few
    // frames (at most 10 s).
    let mut n = 0;
    while n < 200 && std::fs::metadata(&path).map_or(0, |m| m.len()) < 2000 {
        let frame = stp::VisionFrame {
            frame_number: n,
            ..Default::default()
        };
        lcm.publish("VISION", &frame.encode().unwrap()).unwrap();
        n += 1;
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let _ = Command::new("kill")
        .args(["-INT", &logger.id().to_string()])
        .status();
    let _ = logger.wait();
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["log", "show", "--json", "--channel", "VISION"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let frames: Vec<i64> = support::json_lines(out.stdout)
        .iter()
        .map(|v| {
            assert_eq!(v["type"], "stp.vision_frame");
            v["message"]["frame_number"].as_i64().unwrap()
        })
        .collect();
    assert!(frames.len() >= 10, "{frames:?}");
    // Consecutive frame numbers: nothing lost or reordered once the logger listened.
    assert!(frames.windows(2).all(|w| w[1] == w[0] + 1), "{frames:?}");
}
