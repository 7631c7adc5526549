//! A league log written by `stp sim --ssl --record`, replayed through `stp ssl-bridge --replay`,
//! drives the team (`stp ai`) to the same commands as live, for the same frames: live, the
//! yellow team plays through its bridge while the simulator records what it sends; then the
//! log is played into a fresh team on another LCM URL. Frames are matched by their capture
//! time. (Live, a team that falls behind drops a frame and its history differs from then on;
//! the comparison runs up to the first frame one of the runs lacks, which must be most of it.)

mod support;

use std::collections::BTreeMap;
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::{TeamCommands, VisionFrame};
use support::{free_udp_port, stp_in_repo as stp, Killed};

const LIVE_SECONDS: f64 = 6.0;

/// What the team saw and answered on one LCM URL, by capture time.
struct Watch {
    lcm: Lcm,
    vision: Subscription<Received<VisionFrame>>,
    commands: Subscription<Received<TeamCommands>>,
    frames: BTreeMap<i64, VisionFrame>,
    answers: BTreeMap<i64, TeamCommands>,
}

impl Watch {
    fn new(url: &str) -> Watch {
        let lcm = Lcm::new(url).expect("the test's LCM");
        let vision = lcm
            .subscribe_message::<VisionFrame>(channels::VISION)
            .expect("VISION");
        vision.set_queue_capacity(100_000);
        let commands = lcm
            .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
            .expect("COMMANDS_YELLOW");
        commands.set_queue_capacity(100_000);
        Watch {
            lcm,
            vision,
            commands,
            frames: BTreeMap::new(),
            answers: BTreeMap::new(),
        }
    }

    /// Listens until `child` exits (at most `limit`), then a little longer.
    fn until_exit(&mut self, child: &mut Child, limit: Duration) {
        let start = Instant::now();
        while child.try_wait().expect("the child").is_none() {
            assert!(start.elapsed() < limit, "the child did not finish");
            self.lcm
                .handle_timeout(Duration::from_millis(10))
                .expect("LCM");
        }
        let tail = Instant::now();
        while tail.elapsed() < Duration::from_millis(500) {
            self.lcm
                .handle_timeout(Duration::from_millis(10))
                .expect("LCM");
        }
        assert!(child.wait().expect("exited").success());
    }

    /// Vision by capture time; each answer under the capture time of the frame it answers.
    fn collect(mut self) -> (BTreeMap<i64, VisionFrame>, BTreeMap<i64, TeamCommands>) {
        let mut by_number = BTreeMap::new();
        for frame in self.vision.drain() {
            let frame = frame.message;
            by_number.insert(frame.frame_number, frame.capture_time_us);
            self.frames.insert(frame.capture_time_us, frame);
        }
        for answer in self.commands.drain() {
            if let Some(capture) = by_number.get(&answer.message.frame_number) {
                self.answers.insert(*capture, answer.message);
            }
        }
        (self.frames, self.answers)
    }
}

fn team(url: &str) -> Child {
    stp()
        .args([
            "ai",
            "--team",
            "yellow",
            "--config",
            "configs/team_default.ron",
        ])
        .args(["--url", url])
        .stderr(Stdio::null())
        .spawn()
        .expect("stp ai starts")
}

#[test]
fn a_recorded_log_replayed_through_the_bridge_drives_the_team_as_live() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let log = dir.path().join("match.log.gz");
    let vision = format!("224.5.23.2:{}", free_udp_port());
    let referee = format!("224.5.23.1:{}", free_udp_port());
    let yellow_port = free_udp_port();
    let live_url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());
    let replay_url = format!("udpm://239.255.76.67:{}?ttl=0", free_udp_port());

    let mut live = Watch::new(&live_url);
    let mut others = Killed::default();
    others.0.push(
        stp()
            .args(["ssl-bridge", "--team", "yellow", "--interface", "127.0.0.1"])
            .args([
                "--vision",
                &vision,
                "--referee",
                &referee,
                "--url",
                &live_url,
            ])
            .args(["--simulator", &format!("127.0.0.1:{yellow_port}")])
            .stderr(Stdio::null())
            .spawn()
            .expect("stp ssl-bridge starts"),
    );
    others.0.push(team(&live_url));
    std::thread::sleep(Duration::from_secs(1));
    let mut sim = stp()
        .args(["sim", "--ssl", "--url", "memq://"])
        .args(["--seconds", &LIVE_SECONDS.to_string()])
        .args(["--ssl-vision", &vision, "--ssl-referee", &referee])
        .args([
            "--ssl-control-ports",
            &format!("{},{yellow_port}", free_udp_port()),
        ])
        .arg("--record")
        .arg(&log)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("stp sim starts");
    live.until_exit(&mut sim, Duration::from_secs_f64(LIVE_SECONDS + 30.0));
    drop(others);
    let (live_frames, live_answers) = live.collect();

    let mut replayed = Watch::new(&replay_url);
    let _team = Killed(vec![team(&replay_url)]);
    std::thread::sleep(Duration::from_secs(1));
    let mut bridge = stp()
        .args(["ssl-bridge", "--team", "yellow", "--commands", "off"])
        .arg("--replay")
        .arg(&log)
        .args(["--url", &replay_url])
        .stderr(Stdio::null())
        .spawn()
        .expect("stp ssl-bridge --replay starts");
    replayed.until_exit(&mut bridge, Duration::from_secs_f64(LIVE_SECONDS + 30.0));
    let (replay_frames, replay_answers) = replayed.collect();

    // Every camera frame of the log becomes the same VISION frame live and replayed.
    let expected = (LIVE_SECONDS * 100.0) as usize;
    assert!(
        live_frames.len() >= expected * 9 / 10,
        "{} live frames",
        live_frames.len()
    );
    let mut common = 0;
    for (capture, frame) in &live_frames {
        if let Some(again) = replay_frames.get(capture) {
            common += 1;
            assert_eq!(
                (&frame.robots, frame.ball_position, frame.sim_time),
                (&again.robots, again.ball_position, again.sim_time),
                "the frame captured at {capture} us"
            );
        }
    }
    assert!(
        common >= live_frames.len() * 99 / 100,
        "{common} frames in both runs"
    );
    // The same commands for the same frames, while both runs answered the same frames.
    let captures: Vec<i64> = live_frames
        .keys()
        .chain(replay_frames.keys())
        .copied()
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut compared = 0;
    for capture in &captures {
        match (live_answers.get(capture), replay_answers.get(capture)) {
            (Some(a), Some(b)) => {
                assert!(
                    a.commands == b.commands,
                    "the frame captured at {capture} us: live {:?}, replayed {:?}",
                    a.commands,
                    b.commands
                );
                compared += 1;
            }
            _ => break,
        }
    }
    eprintln!(
        "{} live frames, {} replayed, {common} in both; the same commands for the first {compared}",
        live_frames.len(),
        replay_frames.len()
    );
    assert!(
        compared >= captures.len() / 2,
        "only the first {compared} of {} frames were answered in both runs",
        captures.len()
    );
}
