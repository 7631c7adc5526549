//! The viewer's server side: the log index, seeks and steps, bookmarks, and the WebSocket
//! messages of a replay and of a live view, over real sockets.

mod support;

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use lcm_rs::Message;
use msgs::stp::SimControl;
use serde_json::Value;
use support::Game;
use tungstenite::stream::MaybeTlsStream;
use view::replay::{Replay, KEYFRAME_EVERY};
use view::{ViewOptions, Viewer};
use vocab::FieldConfig;

const GAME: Game = Game {
    frames: 1200,
    command_every: 300,
    goal_at: 777,
    shapes: 3,
};

fn log(dir: &tempfile::TempDir) -> std::path::PathBuf {
    let path = dir.path().join("game.lcm");
    support::write(&GAME, &path);
    path
}

fn options(control: bool) -> ViewOptions {
    ViewOptions {
        addr: "127.0.0.1:0".parse().unwrap(),
        control,
        record_dir: std::env::temp_dir(),
        robot_radius: 0.09,
        ball_radius: 0.0215,
    }
}

#[test]
fn the_index_finds_every_frame_and_bookmarks_every_command_and_the_goal() {
    let dir = tempfile::tempdir().unwrap();
    let replay = Replay::open(&log(&dir), FieldConfig::division_b()).unwrap();
    assert_eq!(replay.frames(), GAME.frames);
    assert_eq!(replay.damage, None);
    let commands: Vec<_> = replay
        .bookmarks()
        .iter()
        .filter(|b| b.kind == "command")
        .map(|b| (b.index, b.label.as_str()))
        .collect();
    assert_eq!(
        commands,
        vec![
            (0, "force_start"),
            (299, "stop"),
            (599, "force_start"),
            (899, "stop")
        ]
    );
    let goals: Vec<_> = replay
        .bookmarks()
        .iter()
        .filter(|b| b.kind == "goal")
        .collect();
    assert_eq!(goals.len(), 1);
    assert_eq!(goals[0].index, support::goal_index(&GAME));
    assert!(goals[0].label.contains("blue"), "{}", goals[0].label);
    assert!((replay.duration() - 11.99).abs() < 1e-9);
}

/// The state a seek lands on is the one playing from the start reaches: at a keyframe, either
/// side of one, and at the ends; a step back equals a seek.
#[test]
fn a_seek_lands_where_playing_from_the_start_arrives() {
    let dir = tempfile::tempdir().unwrap();
    let path = log(&dir);
    let mut sequential = Replay::open(&path, FieldConfig::division_b()).unwrap();
    let mut states = vec![sequential.state().clone()];
    for _ in 1..GAME.frames {
        sequential.step_forward().unwrap();
        states.push(sequential.state().clone());
    }
    // At the last frame a step on changes nothing.
    sequential.step_forward().unwrap();
    assert_eq!(sequential.index(), GAME.frames - 1);
    let mut replay = Replay::open(&path, FieldConfig::division_b()).unwrap();
    let k = KEYFRAME_EVERY;
    for index in [
        0,
        1,
        k - 1,
        k,
        k + 1,
        777,
        3 * k,
        GAME.frames - 1,
        5,
        2 * k + 3,
    ] {
        replay.seek(index).unwrap();
        assert_eq!(replay.index(), index);
        assert_eq!(replay.frame_number(index), Some(index as i64 + 1));
        assert!(replay.state() == &states[index], "seek to {index}");
        assert_eq!(replay.state().frame_number(), index as i64 + 1);
    }
    replay.seek(k + 1).unwrap();
    replay.step_back().unwrap();
    assert!(replay.state() == &states[k]);
    // Seeking past the end shows the last frame.
    replay.seek(10 * GAME.frames).unwrap();
    assert_eq!(replay.index(), GAME.frames - 1);
    // The goal's bookmark shows the new score.
    let goal = support::goal_index(&GAME);
    replay.seek(goal).unwrap();
    assert_eq!(replay.state().referee.as_ref().unwrap().score, [0, 1]);
    replay.seek(goal - 1).unwrap();
    assert_eq!(replay.state().referee.as_ref().unwrap().score, [0, 0]);
    // Jumping to a bookmark makes it the current one, also where another shares its frame.
    let kinds: Vec<_> = replay.bookmarks().iter().map(|b| b.kind).collect();
    for k in 0..kinds.len() {
        replay.seek_bookmark(k).unwrap().unwrap();
        assert_eq!(replay.current_bookmark(), Some(k), "{kinds:?}");
    }
    assert!(replay.seek_bookmark(kinds.len()).is_none());
}

#[test]
fn a_damaged_log_is_shown_up_to_the_damage_and_one_without_frames_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = log(&dir);
    let mut bytes = std::fs::read(&path).unwrap();
    let cut = bytes.len() * 2 / 3;
    bytes.truncate(cut);
    let damaged = dir.path().join("damaged.lcm");
    std::fs::write(&damaged, &bytes).unwrap();
    let mut replay = Replay::open(&damaged, FieldConfig::division_b()).unwrap();
    assert!(
        replay.frames() > 700 && replay.frames() < 820,
        "{}",
        replay.frames()
    );
    let damage = replay.damage.clone().unwrap();
    assert!(damage.contains("byte"), "{damage}");
    replay.seek(replay.frames() - 1).unwrap();

    for (name, content) in [
        ("empty.lcm", Vec::new()),
        ("text.lcm", b"hello".repeat(100)),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, content).unwrap();
        let e = Replay::open(&p, FieldConfig::division_b())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(name), "{e}");
    }
    let e = Replay::open(&dir.path().join("missing.lcm"), FieldConfig::division_b())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("missing.lcm"), "{e}");
}

type Socket = tungstenite::WebSocket<MaybeTlsStream<TcpStream>>;

fn connect(addr: SocketAddr) -> Socket {
    let (socket, _) = tungstenite::connect(format!("ws://{addr}/ws")).expect("websocket");
    if let MaybeTlsStream::Plain(s) = socket.get_ref() {
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    }
    socket
}

/// The next message of `type_` that satisfies `check`, within five seconds.
fn next(socket: &mut Socket, type_: &str, check: impl Fn(&Value) -> bool) -> Value {
    let deadline = Instant::now() + Duration::from_secs(5);
    while Instant::now() < deadline {
        let message = socket.read().expect("a message");
        if let tungstenite::Message::Text(text) = message {
            let v: Value = serde_json::from_str(text.as_str()).expect("JSON");
            if v["type"] == type_ && check(&v) {
                return v;
            }
        }
    }
    panic!("no {type_} message as expected within 5 s");
}

fn send(socket: &mut Socket, text: &str) {
    socket
        .send(tungstenite::Message::text(text.to_string()))
        .unwrap();
}

struct Running {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Running {
    fn start(viewer: Viewer) -> Running {
        let addr = viewer.addr();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let thread = std::thread::spawn(move || viewer.run(&flag, Some(Duration::from_secs(60))));
        Running {
            addr,
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn replay_index(frame: &Value) -> u64 {
    frame["meta"]["replay"]["index"].as_u64().unwrap()
}

#[test]
fn a_page_steps_seeks_and_jumps_to_bookmarks_over_the_websocket() {
    let dir = tempfile::tempdir().unwrap();
    let viewer = Viewer::replay(&log(&dir), FieldConfig::division_b(), options(false)).unwrap();
    let running = Running::start(viewer);
    let mut ws = connect(running.addr);
    let hello = next(&mut ws, "hello", |_| true);
    assert_eq!(hello["mode"], "replay");
    assert_eq!(hello["control"], false);
    let bookmarks = hello["bookmarks"].as_array().unwrap().clone();
    let goal = bookmarks.iter().position(|b| b["kind"] == "goal").unwrap();
    let frame = next(&mut ws, "frame", |_| true);
    assert_eq!(replay_index(&frame), 0);
    assert_eq!(frame["robots"].as_array().unwrap().len(), 12);
    let shapes: usize = frame["shapes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|run| run["shapes"].as_array().unwrap().len())
        .sum();
    assert_eq!(shapes, 6);
    assert_eq!(frame["telemetry"].as_array().unwrap().len(), 2);

    send(&mut ws, r#"{"type":"step","delta":1}"#);
    let f = next(&mut ws, "frame", |f| replay_index(f) != 0);
    assert_eq!(replay_index(&f), 1);
    assert_eq!(f["frame"], 2);
    send(&mut ws, r#"{"type":"seek","index":500}"#);
    let f = next(&mut ws, "frame", |f| replay_index(f) == 500);
    assert_eq!(f["frame"], 501);
    send(&mut ws, r#"{"type":"step","delta":-1}"#);
    next(&mut ws, "frame", |f| replay_index(f) == 499);
    send(&mut ws, &format!(r#"{{"type":"bookmark","index":{goal}}}"#));
    let f = next(&mut ws, "frame", |f| replay_index(f) != 499);
    assert_eq!(replay_index(&f), bookmarks[goal]["index"].as_u64().unwrap());
    assert_eq!(f["meta"]["replay"]["bookmark"], goal);
    assert_eq!(f["referee"]["score"]["blue"], 1);

    // Bad messages are answered with an error and change nothing; the page stays connected.
    for bad in [
        "{",
        r#"{"type":"explode"}"#,
        r#"{"type":"speed","value":-1}"#,
        r#"{"type":"bookmark","index":999}"#,
        r#"{"type":"teleport_ball","x":0,"y":0}"#,
    ] {
        send(&mut ws, bad);
        let e = next(&mut ws, "error", |_| true);
        assert!(!e["message"].as_str().unwrap().is_empty(), "{bad}");
    }
    ws.send(tungstenite::Message::binary(vec![1u8, 2, 3]))
        .unwrap();
    next(&mut ws, "error", |_| true);
    send(&mut ws, r#"{"type":"play"}"#);
    let f = next(&mut ws, "frame", |f| f["meta"]["replay"]["playing"] == true);
    assert!(replay_index(&f) >= bookmarks[goal]["index"].as_u64().unwrap());
}

fn http(addr: SocketAddr, request: &str) -> String {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s.write_all(request.as_bytes()).unwrap();
    let mut out = String::new();
    let _ = s.read_to_string(&mut out);
    out
}

#[test]
fn the_page_is_served_and_other_sites_and_methods_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let viewer = Viewer::replay(&log(&dir), FieldConfig::division_b(), options(false)).unwrap();
    let running = Running::start(viewer);
    let addr = running.addr;
    let page = http(addr, "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
    assert!(page.starts_with("HTTP/1.1 200"), "{page}");
    assert!(page.contains("<canvas id=\"field\""));
    let script = http(addr, "GET /view.js HTTP/1.1\r\n\r\n");
    assert!(script.contains("text/javascript") && script.contains("WebSocket"));
    assert!(http(addr, "GET /secret HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 404"));
    assert!(http(addr, "POST / HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 405"));
    let foreign = http(
        addr,
        "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
         Origin: http://evil.example\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\
         Sec-WebSocket-Version: 13\r\n\r\n",
    );
    assert!(foreign.starts_with("HTTP/1.1 403"), "{foreign}");
    // Garbage, and a head that never ends, do not stop the server.
    assert!(http(addr, "\0\0\0\0\r\n\r\n").starts_with("HTTP/1.1 405"));
    let mut slow = TcpStream::connect(addr).unwrap();
    slow.write_all(b"GET / HTTP/1.1\r\n").unwrap();
    let mut ws = connect(addr);
    next(&mut ws, "hello", |_| true);
    drop(slow);
}

#[test]
fn a_live_view_draws_what_arrives_and_controls_only_when_asked() {
    for control in [false, true] {
        let lcm = lcm_rs::Lcm::new("memq://").unwrap();
        let controls = lcm
            .subscribe_message::<SimControl>(msgs::channels::SIM_CONTROL)
            .unwrap();
        let viewer = Viewer::live(
            lcm.clone(),
            true,
            FieldConfig::division_b(),
            options(control),
        )
        .unwrap();
        let running = Running::start(viewer);
        let mut ws = connect(running.addr);
        let hello = next(&mut ws, "hello", |_| true);
        assert_eq!(hello["control"], control);
        for frame in 0..5 {
            lcm.publish(
                msgs::channels::VISION,
                &support::vision(frame).encode().unwrap(),
            )
            .unwrap();
        }
        lcm.publish(msgs::channels::REFEREE, b"not a referee state")
            .unwrap();
        let f = next(&mut ws, "frame", |f| {
            f["frame"] == 5 && !f["last_refusal"].is_null()
        });
        assert_eq!(f["robots"].as_array().unwrap().len(), 12);
        assert!(f["last_refusal"].as_str().unwrap().contains("REFEREE"));
        send(
            &mut ws,
            r#"{"type":"teleport_robot","team":"blue","id":2,"x":1.5,"y":-1,"theta":0}"#,
        );
        send(&mut ws, r#"{"type":"step","delta":1}"#);
        let e = next(&mut ws, "error", |_| true);
        if control {
            // The record button: what arrives meanwhile becomes a log a replay opens.
            send(&mut ws, r#"{"type":"record","on":true}"#);
            let f = next(&mut ws, "frame", |f| !f["meta"]["recording"].is_null());
            let recording = std::path::PathBuf::from(f["meta"]["recording"].as_str().unwrap());
            for frame in 5..15 {
                lcm.publish(
                    msgs::channels::VISION,
                    &support::vision(frame).encode().unwrap(),
                )
                .unwrap();
            }
            next(&mut ws, "frame", |f| f["frame"] == 15);
            send(&mut ws, r#"{"type":"record","on":false}"#);
            next(&mut ws, "frame", |f| f["meta"]["recording"].is_null());
            let replay = Replay::open(&recording, FieldConfig::division_b()).unwrap();
            assert_eq!(replay.frames(), 10);
            assert_eq!(replay.frame_number(0), Some(6));
            std::fs::remove_file(&recording).unwrap();
            assert!(e["message"].as_str().unwrap().contains("replay"), "{e}");
            let sent = (0..50)
                .find_map(|_| {
                    lcm.handle_timeout(Duration::from_millis(20)).unwrap();
                    controls.try_recv()
                })
                .expect("a SIM_CONTROL")
                .message;
            assert_eq!(sent.num_teleports, 1);
            assert_eq!((sent.teleports[0].team, sent.teleports[0].id), (1, 2));
            assert_eq!(sent.teleports[0].pose.x, 1.5);
        } else {
            assert!(e["message"].as_str().unwrap().contains("--control"), "{e}");
            next(&mut ws, "error", |_| true);
            send(&mut ws, r#"{"type":"record","on":true}"#);
            let e = next(&mut ws, "error", |_| true);
            assert!(e["message"].as_str().unwrap().contains("--control"), "{e}");
            assert!(controls.try_recv().is_none());
        }
    }
}

/// One page sending seeks as fast as it can neither stops the frames to another page nor
/// leaves a backlog: the last seek is shown soon after the flood ends. (Found by hostile
/// testing: the driver used to work through every queued seek before sending a frame.)
#[test]
fn a_page_flooding_seeks_does_not_stop_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let viewer = Viewer::replay(&log(&dir), FieldConfig::division_b(), options(false)).unwrap();
    let running = Running::start(viewer);
    let mut flooder = connect(running.addr);
    let mut watcher = connect(running.addr);
    next(&mut watcher, "frame", |_| true);
    if let MaybeTlsStream::Plain(s) = flooder.get_ref() {
        s.set_read_timeout(Some(Duration::from_millis(1))).unwrap();
    }
    let flood = std::thread::spawn(move || {
        let started = Instant::now();
        let mut k = 0;
        while started.elapsed() < Duration::from_secs(2) {
            let index = [249, 1199, 500, 999][k % 4];
            flooder
                .send(tungstenite::Message::text(format!(
                    r#"{{"type":"seek","index":{index}}}"#
                )))
                .unwrap();
            k += 1;
            // It reads what it is sent (a page that does not is dropped, rightly).
            if k % 8 == 0 {
                while flooder.read().is_ok() {}
            }
        }
        flooder
            .send(tungstenite::Message::text(r#"{"type":"seek","index":777}"#))
            .unwrap();
        (k, flooder)
    });
    // Frames keep coming while it floods.
    let during = Instant::now();
    let mut frames = 0;
    while during.elapsed() < Duration::from_millis(1500) {
        if let Ok(tungstenite::Message::Text(t)) = watcher.read() {
            frames += usize::from(t.as_str().contains(r#""type":"frame""#));
        }
    }
    let (sent, _flooder) = flood.join().unwrap();
    assert!(sent > 1000, "{sent} seeks sent");
    assert!(frames > 20, "{frames} frames in 1.5 s of the flood");
    let started = Instant::now();
    next(&mut watcher, "frame", |f| replay_index(f) == 777);
    assert!(started.elapsed() < Duration::from_secs(3));
}

/// A message far over the limit is refused as it arrives, the connection closed, and the
/// server goes on serving.
#[test]
fn an_oversized_message_closes_its_page_only() {
    let dir = tempfile::tempdir().unwrap();
    let viewer = Viewer::replay(&log(&dir), FieldConfig::division_b(), options(false)).unwrap();
    let running = Running::start(viewer);
    let mut big = connect(running.addr);
    next(&mut big, "hello", |_| true);
    let _ = big.send(tungstenite::Message::text("x".repeat(1 << 20)));
    let deadline = Instant::now() + Duration::from_secs(5);
    let mut closed = false;
    while Instant::now() < deadline {
        match big.read() {
            Ok(tungstenite::Message::Close(_)) | Err(_) => {
                closed = true;
                break;
            }
            Ok(_) => {}
        }
    }
    assert!(closed, "the oversized page was not closed");
    let mut other = connect(running.addr);
    next(&mut other, "frame", |_| true);
}
