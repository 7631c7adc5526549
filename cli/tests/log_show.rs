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

#[test]
fn shows_a_league_log_recorded_by_the_ssl_simulator_and_names_damage() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("match.log.gz");
    let port = support::free_udp_port;
    support::succeeds(
        support::stp_in_repo()
            .args(["sim", "--ssl", "--url", "memq://", "--seconds", "0.5"])
            .args(["--ssl-vision", &format!("224.5.23.2:{}", port())])
            .args(["--ssl-referee", &format!("224.5.23.1:{}", port())])
            .args(["--ssl-control-ports", &format!("{},{}", port(), port())])
            .arg("--record")
            .arg(&path),
    );
    let out = support::succeeds(
        Command::new(env!("CARGO_BIN_EXE_stp"))
            .args(["log", "show", "--json"])
            .arg(&path),
    );
    let records = support::json_lines(out.stdout);
    let vision: Vec<_> = records.iter().filter(|r| r["type"] == "vision").collect();
    let referee: Vec<_> = records.iter().filter(|r| r["type"] == "referee").collect();
    // Four cameras a frame, 50 frames; the referee at least every 100 ms.
    assert_eq!(vision.len(), 200);
    assert!(referee.len() >= 5, "{} referee records", referee.len());
    assert_eq!(vision[0]["message"]["geometry"]["field_length_mm"], 9000);
    let cameras: std::collections::BTreeSet<_> = vision
        .iter()
        .map(|r| r["message"]["camera_id"].as_u64().unwrap())
        .collect();
    assert_eq!(cameras.len(), 4);
    assert!(referee[0]["message"]["command"].is_string());

    // Cut inside a record: the records before it are shown, then the error names the file,
    // the record and the byte.
    let plain = dir.path().join("cut.log");
    let mut bytes = b"SSL_LOG_FILE\0\0\0\x01".to_vec();
    bytes.extend_from_slice(&7i64.to_be_bytes());
    bytes.extend_from_slice(&4i32.to_be_bytes());
    bytes.extend_from_slice(&100i32.to_be_bytes());
    bytes.extend_from_slice(&[0; 10]);
    std::fs::write(&plain, &bytes).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_stp"))
        .args(["log", "show"])
        .arg(&plain)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cut.log") && err.contains("record 1") && err.contains("byte 16"),
        "{err}"
    );
}
