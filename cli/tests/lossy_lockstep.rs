//! Lockstep over a lossy network: the simulator (`stp sim`) on one udpm URL, the two teams
//! (`stp ai`) on another, and between them a relay in this test that delays every packet by
//! 5 ms and loses 5 % of them in each direction. A lost frame or answer is sent again after the
//! retransmission timeout (20 ms), not after the 1 s lockstep timeout: the match runs at 50
//! frames a second or more and is the same game as the embedded match of the same seed.

mod support;

use std::collections::{HashMap, VecDeque};
use std::io::BufRead;
use std::process::{Child, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use lcm_rs::{Dispatcher, Lcm};
use support::stp_in_repo as stp;

/// Both directions of the relay: delay and share of packets lost.
const DELAY: Duration = Duration::from_millis(5);
const LOSS: f64 = 0.05;
const SEED: &str = "4";
const MINUTES: f64 = 0.3;
const TEAM_FILE: &str = "configs/team_default.ron";

/// Channels the teams' side sends; everything else goes from the simulator's side to theirs.
fn from_teams(channel: &str) -> bool {
    channel.starts_with("COMMANDS_") || channel.starts_with("TELEMETRY_")
}

/// FNV-1a, then a mixer: the loss of a packet depends on the seed, its channel, its bytes and
/// how many identical packets came before it, never on timing, so every run loses the same
/// packets (a retransmitted copy gets a draw of its own).
fn draw(seed: u64, channel: &str, data: &[u8], copy: u64) -> f64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ seed;
    for b in channel.bytes().chain([0]).chain(data.iter().copied()) {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    let mut z = h ^ copy.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

#[derive(Default)]
struct Counts {
    forwarded: AtomicU64,
    lost: AtomicU64,
}

/// One direction: every message on `from` whose channel `wanted` accepts is published on `to`
/// `DELAY` later, unless the draw loses it. Runs until `stop`.
fn direction(
    from: &Lcm,
    to: Lcm,
    wanted: fn(&str) -> bool,
    seed: u64,
    stop: Arc<AtomicBool>,
    counts: Arc<Counts>,
) -> JoinHandle<()> {
    let sub = from.subscribe(".*").expect("subscribe .*");
    sub.set_queue_capacity(0);
    std::thread::spawn(move || {
        let mut in_flight: VecDeque<(Instant, String, Vec<u8>)> = VecDeque::new();
        let mut copies: HashMap<(String, Vec<u8>), u64> = HashMap::new();
        while !stop.load(Ordering::Relaxed) {
            let now = Instant::now();
            while in_flight.front().is_some_and(|(due, _, _)| *due <= now) {
                let (_, channel, data) = in_flight.pop_front().expect("front");
                to.publish(&channel, &data).expect("relay publish");
                counts.forwarded.fetch_add(1, Ordering::Relaxed);
            }
            let wait = in_flight
                .front()
                .map_or(DELAY, |(due, _, _)| due.saturating_duration_since(now));
            let Some(message) = sub.recv_timeout(wait) else {
                continue;
            };
            // Our own publications come back on multicast: the filter keeps them from going
            // round again.
            if !wanted(&message.channel) {
                continue;
            }
            let copy = copies
                .entry((message.channel.clone(), message.data.clone()))
                .or_insert(0);
            let lost = draw(seed, &message.channel, &message.data, *copy) < LOSS;
            *copy += 1;
            if lost {
                counts.lost.fetch_add(1, Ordering::Relaxed);
                continue;
            }
            in_flight.push_back((Instant::now() + DELAY, message.channel, message.data));
        }
    })
}

/// The relay between the simulator's URL and the teams' URL.
struct Relay {
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
    _dispatchers: [Dispatcher; 2],
    counts: [Arc<Counts>; 2],
}

impl Relay {
    fn start(sim_url: &str, team_url: &str) -> Relay {
        let sim_side = Lcm::new(sim_url).expect("the simulator's URL");
        let team_side = Lcm::new(team_url).expect("the teams' URL");
        let stop = Arc::new(AtomicBool::new(false));
        let counts = [Arc::new(Counts::default()), Arc::new(Counts::default())];
        let threads = vec![
            direction(
                &sim_side,
                team_side.clone(),
                |c| !from_teams(c),
                1,
                stop.clone(),
                counts[0].clone(),
            ),
            direction(
                &team_side,
                sim_side.clone(),
                from_teams,
                2,
                stop.clone(),
                counts[1].clone(),
            ),
        ];
        let dispatchers = [
            sim_side.spawn_dispatcher().expect("dispatcher"),
            team_side.spawn_dispatcher().expect("dispatcher"),
        ];
        Relay {
            stop,
            threads,
            _dispatchers: dispatchers,
            counts,
        }
    }

    /// (forwarded, lost) per direction: to the teams, to the simulator.
    fn counts(&self) -> [(u64, u64); 2] {
        self.counts.clone().map(|c| {
            (
                c.forwarded.load(Ordering::Relaxed),
                c.lost.load(Ordering::Relaxed),
            )
        })
    }
}

impl Drop for Relay {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// An `stp ai` on `url`, started once it has subscribed (its start line).
fn start_ai(color: &str, url: &str, report: &std::path::Path) -> Child {
    let mut child = stp()
        .args(["ai", "--team", color, "--url", url, "--config", TEAM_FILE])
        .arg("--report")
        .arg(report)
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("stp ai starts");
    let stderr = child.stderr.take().expect("stderr");
    let mut lines = std::io::BufReader::new(stderr).lines();
    let mut said = Vec::new();
    loop {
        match lines.next() {
            Some(Ok(line)) if line.contains(" team on ") => break,
            Some(Ok(line)) => said.push(line),
            _ => {
                let _ = child.kill();
                panic!("stp ai {color} did not start: {}", said.join(" / "));
            }
        }
    }
    std::thread::spawn(move || for _ in lines {});
    child
}

/// What a run through the relay gave: the simulator's summary, both teams' time to position,
/// the wall time of the simulator and the relay's counts.
struct LossyRun {
    summary: serde_json::Value,
    arrivals: [serde_json::Value; 2],
    wall: f64,
    relay: [(u64, u64); 2],
}

fn lossy_match(dir: &std::path::Path, retransmit_ms: u64) -> LossyRun {
    let port = 53000 + (std::process::id() % 3000) as u16 * 2;
    let sim_url = format!("udpm://239.255.76.67:{port}?ttl=0");
    let team_url = format!("udpm://239.255.76.67:{}?ttl=0", port + 1);
    let relay = Relay::start(&sim_url, &team_url);
    let reports = ["yellow", "blue"].map(|c| dir.join(format!("{c}-arrivals.json")));
    let mut ais = [
        start_ai("yellow", &team_url, &reports[0]),
        start_ai("blue", &team_url, &reports[1]),
    ];
    let half = MINUTES * 30.0;
    let summary_path = dir.join("summary.json");
    let started = Instant::now();
    let out = stp()
        .args(["sim", "--url", &sim_url, "--wait-for", "yellow,blue"])
        .args([
            "--mode",
            "lockstep",
            "--model",
            "wheels",
            "--realism",
            "realistic",
        ])
        .args(["--seed", SEED, "--half-seconds", &half.to_string()])
        .args(["--seconds", &(2.0 * half + 2.5).to_string()])
        .args(["--retransmit-ms", &retransmit_ms.to_string()])
        .arg("--json")
        .arg(&summary_path)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .expect("stp sim runs");
    let wall = started.elapsed().as_secs_f64();
    for ai in &mut ais {
        drop(ai.stdin.take());
    }
    for ai in &mut ais {
        let until = Instant::now() + Duration::from_secs(10);
        while ai.try_wait().expect("wait").is_none() && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = ai.kill();
        let _ = ai.wait();
    }
    let relay_counts = relay.counts();
    drop(relay);
    assert!(
        out.status.success(),
        "stp sim: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    LossyRun {
        summary: support::read_json(&summary_path),
        arrivals: reports.map(|r| support::read_json(&r)),
        wall,
        relay: relay_counts,
    }
}

/// `embedded` (an `stp match --json` report) with every figure of the game replaced by the
/// lossy run's: equal to `embedded` exactly when the runs played the same game.
fn as_report(embedded: &serde_json::Value, run: &LossyRun) -> serde_json::Value {
    let s = &run.summary;
    let mut report = embedded.clone();
    let possession = |i: usize| {
        let frames = &s["watch"]["possession_frames"];
        let touched = (frames[0].as_u64().expect("n") + frames[1].as_u64().expect("n")).max(1);
        frames[i].as_u64().expect("n") as f64 / touched as f64
    };
    for (i, team) in ["yellow", "blue"].into_iter().enumerate() {
        let t = &mut report[team];
        t["score"] = s["score"][i].clone();
        t["kicks"] = s["kicks"][i].clone();
        t["shots"] = s["shots"][i].clone();
        t["passes"] = s["passes"][i].clone();
        t["time_to_position"] = run.arrivals[i].clone();
        // Through text, as the embedded report came (serde_json's parser may be 1 ulp off).
        t["possession_share"] =
            serde_json::from_str(&serde_json::json!(possession(i)).to_string()).expect("n");
        t["stop_speed_violation_robot_frames"] = s["watch"]["stop_speed_violations"][i].clone();
    }
    for key in [
        "robot_collisions",
        "goals",
        "balls_out",
        "sim_seconds",
        "frames",
        "lockstep_timeouts",
        "commands_rejected",
    ] {
        report[key] = s[key].clone();
    }
    report["kicks"] =
        serde_json::json!(s["kicks"][0].as_u64().expect("n") + s["kicks"][1].as_u64().expect("n"));
    report
}

#[test]
fn a_lossy_network_costs_lockstep_milliseconds_and_the_game_stays_the_same() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("embedded.json");
    support::succeeds(
        stp()
            .args(["match", "--minutes", &MINUTES.to_string(), "--seed", SEED])
            .args(["--yellow", TEAM_FILE, "--blue", TEAM_FILE, "--json"])
            .arg(&path),
    );
    let mut embedded = support::read_json(&path);
    embedded
        .as_object_mut()
        .expect("object")
        .remove("wall_seconds");

    let run = lossy_match(dir.path(), 20);
    let frames = run.summary["frames"].as_u64().expect("frames");
    let rate = frames as f64 / run.wall;
    let [(to_teams, lost_to_teams), (to_sim, lost_to_sim)] = run.relay;
    eprintln!(
        "{frames} frames in {:.1} s: {rate:.0} frames/s; relay: to the teams {to_teams} \
         forwarded, {lost_to_teams} lost; to the simulator {to_sim} forwarded, {lost_to_sim} lost",
        run.wall
    );
    // The relay did lose packets both ways (about one in twenty).
    for (forwarded, lost) in run.relay {
        assert!(
            lost * 50 > forwarded && lost * 10 < forwarded,
            "{:?}",
            run.relay
        );
    }
    assert_eq!(
        as_report(&embedded, &run),
        embedded,
        "the game through the lossy relay differs from the embedded one"
    );
    assert_eq!(run.summary["lockstep_timeouts"], 0);
    assert!(
        rate >= 50.0,
        "{rate:.0} frames/s through the lossy relay ({frames} frames in {:.1} s)",
        run.wall
    );
}
