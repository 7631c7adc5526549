//! `stp view` and `--view` end to end: a simulator node serves the viewer in its own process and
//! a page gets its robots over the WebSocket; a recorded match replays with its goals
//! bookmarked; bad arguments are refused naming what is wrong.

mod support;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

use support::{stp_in_repo as stp, succeeds, Killed};

/// The address a server printed ("stp view: http://ADDR/") on stdout or stderr.
fn address(child: &mut Child, on_stderr: bool) -> String {
    let pipe: Box<dyn Read + Send> = if on_stderr {
        Box::new(child.stderr.take().expect("stderr"))
    } else {
        Box::new(child.stdout.take().expect("stdout"))
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(pipe).lines().map_while(Result::ok) {
            if let Some(rest) = line.split("stp view: http://").nth(1) {
                let _ = tx.send(rest.trim_end_matches('/').to_string());
            }
        }
    });
    rx.recv_timeout(Duration::from_secs(60))
        .expect("the viewer's address")
}

fn frame_with(addr: &str, check: impl Fn(&serde_json::Value) -> bool) -> serde_json::Value {
    let (mut ws, _) = tungstenite::connect(format!("ws://{addr}/ws")).expect("websocket");
    let deadline = Instant::now() + Duration::from_secs(30);
    while Instant::now() < deadline {
        if let Ok(tungstenite::Message::Text(text)) = ws.read() {
            let v: serde_json::Value = serde_json::from_str(text.as_str()).expect("JSON");
            if v["type"] == "frame" && check(&v) {
                return v;
            }
        }
    }
    panic!("no such frame from {addr} in 30 s");
}

#[test]
fn a_simulator_node_serves_the_viewer_and_a_recorded_match_replays_with_its_goals() {
    let mut children = Killed::default();
    let sim = stp()
        .args([
            "sim",
            "--url",
            "memq://",
            "--view",
            "0",
            "--view-control",
            "--seconds",
            "60",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp sim");
    children.0.push(sim);
    let addr = address(&mut children.0[0], true);
    let frame = frame_with(&addr, |f| {
        f["robots"].as_array().is_some_and(|r| r.len() == 12)
    });
    assert_eq!(frame["meta"]["mode"], "live");
    assert_eq!(frame["meta"]["control"], true);
    // A robot dragged on the page is teleported by the simulator (no team moves it away).
    let (mut ws, _) = tungstenite::connect(format!("ws://{addr}/ws")).unwrap();
    ws.send(tungstenite::Message::text(
        r#"{"type":"teleport_robot","team":"blue","id":4,"x":1.25,"y":-2.0,"theta":0.5}"#,
    ))
    .unwrap();
    let placed = |f: &serde_json::Value| {
        f["robots"].as_array().is_some_and(|robots| {
            robots.iter().any(|r| {
                r["team"] == "blue"
                    && r["id"] == 4
                    && (r["x"].as_f64().unwrap() - 1.25).abs() < 0.05
                    && (r["y"].as_f64().unwrap() + 2.0).abs() < 0.05
            })
        })
    };
    frame_with(&addr, placed);
    // The page comes from the same port.
    let mut s = TcpStream::connect(&addr).unwrap();
    s.write_all(b"GET / HTTP/1.1\r\n\r\n").unwrap();
    let mut page = String::new();
    let _ = s.read_to_string(&mut page);
    assert!(page.contains("stp view"), "{page}");

    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("match.lcm");
    succeeds(
        stp()
            .args([
                "match",
                "--minutes",
                "1",
                "--robots",
                "6,0",
                "--seed",
                "2",
                "--record",
            ])
            .arg(&log),
    );
    let mut replay = stp()
        .args(["view", "--port", "0", "--seconds", "60", "--log"])
        .arg(&log)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp view");
    let addr = address(&mut replay, false);
    children.0.push(replay);
    let (mut ws, _) = tungstenite::connect(format!("ws://{addr}/ws")).unwrap();
    let hello: serde_json::Value = loop {
        if let Ok(tungstenite::Message::Text(t)) = ws.read() {
            let v: serde_json::Value = serde_json::from_str(t.as_str()).unwrap();
            if v["type"] == "hello" {
                break v;
            }
        }
    };
    let goals = hello["bookmarks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["kind"] == "goal")
        .count();
    assert!(goals >= 1, "{hello}");
    // The log is stamped with simulated time: a one-minute match lasts a minute.
    let frame = frame_with(&addr, |_| true);
    let duration = frame["meta"]["replay"]["duration"].as_f64().unwrap();
    assert!((duration - 62.0).abs() < 1.5, "{duration}");
}

/// A log `lcm-logger` (LCM's own tool) wrote of a live simulator replays.
#[test]
fn a_log_lcm_logger_wrote_replays() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("logger.lcm");
    let port = support::free_udp_port();
    let url = format!("udpm://239.255.76.98:{port}?ttl=0");
    let mut children = Killed::default();
    children.0.push(
        std::process::Command::new("lcm-logger")
            .arg(format!("--lcm-url={url}"))
            .arg("--quiet")
            .arg(&log)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("lcm-logger (liblcm-bin, installed by make setup)"),
    );
    std::thread::sleep(Duration::from_millis(300));
    succeeds(stp().args([
        "sim",
        "--url",
        &url,
        "--mode",
        "realtime",
        "--seconds",
        "1.5",
    ]));
    std::thread::sleep(Duration::from_millis(300));
    drop(children);
    let replay = view::replay::Replay::open(&log, vocab::FieldConfig::division_b()).unwrap();
    assert!(replay.frames() > 100, "{} frames", replay.frames());
    assert!(
        replay.duration() > 1.0 && replay.duration() < 2.5,
        "{}",
        replay.duration()
    );
    assert!(!replay.bookmarks().is_empty());
}

#[test]
fn bad_viewer_arguments_are_refused_naming_them() {
    let out = stp()
        .args(["view", "--log", "no/such/file.lcm", "--port", "0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no/such/file.lcm"), "{err}");
    for args in [
        &["view", "--seconds", "0", "--port", "0"][..],
        &["view", "--bind", "not-an-address"],
        &["match", "--speed", "3"],
        &["match", "--view-control"],
    ] {
        let out = stp().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--seconds")
                || err.contains("--bind")
                || err.contains("--speed")
                || err.contains("--view"),
            "{args:?}: {err}"
        );
    }
}

/// A script draws with the plays' `vis` calls and sends its drawing to a field a viewer
/// watches.
#[test]
fn a_script_sends_its_drawing() {
    let port = support::free_udp_port();
    let url = format!("udpm://239.255.76.97:{port}?ttl=0");
    let lcm = lcm_rs::Lcm::new(&url).unwrap();
    let sub = lcm
        .subscribe_message::<msgs::stp::DebugShapes>(msgs::channels::DEBUG)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("draw.lua");
    std::fs::write(
        &script,
        r#"
        vis.circle{ at = {1, 2}, radius = 0.5, keep = true, key = "zone", colour = "green" }
        vis.text{ at = {0, 0}, text = "hello" }
        local sent = vis.send{ url = stp.args[1], source = "experiment" }
        assert(sent == 2, "sent " .. tostring(sent))
        assert(vis.send{ url = stp.args[1] } == 0)
        local ok, e = pcall(vis.send, { adress = "x" })
        assert(not ok and tostring(e):find("no field"), tostring(e))
        "#,
    )
    .unwrap();
    succeeds(stp().arg("run").arg(&script).arg(&url));
    let mut got = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(5);
    while got.len() < 2 && Instant::now() < deadline {
        lcm.handle_timeout(Duration::from_millis(50)).unwrap();
        got.extend(sub.drain());
    }
    assert_eq!(got.len(), 2);
    assert_eq!(got[0].message.source, "experiment");
    assert_eq!(got[0].message.num_shapes, 2);
    assert!(got[0].message.shapes[0].keep);
    assert_eq!(got[1].message.source, "script");
    assert_eq!(got[1].message.num_shapes, 0);
}
