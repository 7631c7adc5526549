//! A VISION flood against a real `stp ai` over udpm: the team stays on the newest frame and its
//! memory stays flat.
//!
//! The test stands in for the vision system: it publishes plausible frames of a Division B field
//! (six robots a team on their halves, the ball rolling slowly) on `VISION` and reads the team's
//! answers on `COMMANDS_YELLOW`. A second at 100 Hz first (the team answers, its resident memory
//! is read), then a flood (tens of thousands of frames as fast as this process can send them,
//! numbers and clock going on at 10 ms a frame), then 100 Hz again: the answers must name the
//! newest frame again within half a second and never an older one after that (the team did not
//! work through a backlog), the team's resident memory must be about what it was before the
//! flood (its vision queue keeps the newest 64 frames) and the process must still be running.
//!
//! The flood's clock runs on at 10 ms a frame, far ahead of the wall clock, so between two turns
//! of the team its newest frame is often more than a second ahead of the last one it took: the
//! clock rule refuses it until three in a row agree (logged). That is the clock rule at work,
//! not what this test is about; the queues are.

mod support;

use std::io::BufRead;
use std::process::{Child, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use lcm_rs::{Lcm, Received, Subscription};
use msgs::channels;
use msgs::stp::{Pose2d, TeamCommands, Twist2d, VisionFrame, VisionRobot};

/// The shipped team: the whole playbook and `pd_move`, as in a game.
const TEAM_FILE: &str = "configs/team_default.ron";
/// The camera's period, wall clock and frame clock.
const PERIOD: Duration = Duration::from_millis(10);
const PERIOD_S: f64 = 0.01;
/// 100 Hz before the flood.
const WARM_UP: Duration = Duration::from_secs(1);
/// The flood: this many frames, or as many as go out in `FLOOD_MAX`. On the wire a frame is
/// about 750 bytes, so a team that kept them all would hold some 37 MB more (decoded, more
/// still): far beyond the memory tolerance below.
const FLOOD_FRAMES: i64 = 50_000;
const FLOOD_MAX: Duration = Duration::from_secs(5);
/// After the flood, the team must answer the newest frame (or the one before) this soon after
/// the first frame at 100 Hz again. Measured: 10 to 90 ms, and up to 150 ms in runs where
/// LCM's own queue had grown during the flood (see `RSS_SLACK_KB`) and was emptied first;
/// 500 ms leaves room for a loaded machine. A team that ran on the frames of a backlog in turn
/// would need seconds (it answers a few thousand frames a second).
const CATCH_UP: Duration = Duration::from_millis(500);
/// How long the test waits for things that only have to happen eventually (the start line, the
/// first answers, the answer to the last frame): generous, for a loaded machine.
const EVENTUALLY: Duration = Duration::from_secs(5);
/// Resident memory at any time during and after the flood may exceed the warm-up's by at most
/// the larger of these. What a flood may pile up is bounded: the team's vision queue holds the
/// newest 64 decoded frames (under 100 KB) and LCM's own queue for the subscription at most
/// 1,024 received frames (16 per frame kept, `lcm_rs::LCM_QUEUE_PER_KEPT`; about 1.3 MB here). Before that bound LCM's
/// queue was unbounded, and in one run of ten the peak was 13 to 21 MB up while the team's
/// thread fell behind LCM's receive thread. 10 MB absorbs the allocator's freed memory and the
/// team's own growth in its first seconds (Lua's heap, the tracker); a quarter covers a build
/// with a larger baseline.
const RSS_SLACK_KB: u64 = 10 * 1024;
const RSS_SLACK_SHARE: f64 = 0.25;

/// Where the robots stand, yellow's side (x < 0); blue's are mirrored.
const SPOTS: [(f64, f64); 6] = [
    (-4.0, 0.0),
    (-3.0, 1.0),
    (-3.0, -1.0),
    (-1.5, 0.0),
    (-1.0, 1.5),
    (-1.0, -1.5),
];

/// Frame `n`: captured and sent at `n` periods (a camera without delay), wall clock from
/// `epoch_us`. The robots stand on their spots with a few millimetres of vision noise; the ball
/// rolls slowly around the centre.
fn frame(n: i64, epoch_us: i64) -> VisionFrame {
    let t = n as f64 * PERIOD_S;
    let mut robots = Vec::with_capacity(2 * SPOTS.len());
    for (team, side, theta) in [
        (VisionFrame::TEAM_YELLOW, 1.0, 0.0),
        (VisionFrame::TEAM_BLUE, -1.0, std::f64::consts::PI),
    ] {
        for (id, &(x, y)) in SPOTS.iter().enumerate() {
            let noise = 0.002 * (n as f64 * 0.7 + id as f64 + 6.0 * team as f64).sin();
            robots.push(VisionRobot {
                team,
                id: id as i32,
                visible: true,
                pose: Pose2d {
                    x: side * x + noise,
                    y: y - noise,
                    theta,
                },
                velocity: Twist2d::default(),
            });
        }
    }
    VisionFrame {
        frame_number: n,
        sim_time: t,
        send_time: t,
        capture_time_us: epoch_us + n * PERIOD.as_micros() as i64,
        ball_visible: true,
        ball_position: [1.5 * (0.3 * t).sin(), 1.0 * (0.2 * t).sin(), 0.0],
        ball_velocity: [0.45 * (0.3 * t).cos(), 0.2 * (0.2 * t).cos(), 0.0],
        num_robots: robots.len() as i32,
        robots,
        ..VisionFrame::default()
    }
}

/// `stp ai` as a child process, killed when dropped; what it says on stderr is kept.
struct Ai {
    child: Child,
    said: Arc<Mutex<Vec<String>>>,
}

impl Ai {
    /// An `stp ai --team yellow` on `url`, returned once it has subscribed (its start line).
    fn start(url: &str) -> Ai {
        let mut child = support::stp_in_repo()
            .args([
                "ai", "--team", "yellow", "--url", url, "--config", TEAM_FILE,
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("stp ai starts");
        let stderr = child.stderr.take().expect("stp ai's stderr is piped");
        let said = Arc::new(Mutex::new(Vec::new()));
        let (started, on_start) = mpsc::channel();
        let lines = said.clone();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if line.contains(" team on ") {
                    let _ = started.send(());
                }
                lines.lock().expect("stderr lines").push(line);
            }
        });
        let ai = Ai { child, said };
        if on_start.recv_timeout(EVENTUALLY).is_err() {
            panic!("stp ai did not start: {}", ai.stderr());
        }
        ai
    }

    fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Resident memory (`VmRSS` of /proc/<pid>/status), kB.
    fn rss_kb(&self) -> u64 {
        let path = format!("/proc/{}/status", self.pid());
        let status = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{path}: {e} (has stp ai ended? {})", self.stderr()));
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().strip_suffix("kB"))
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or_else(|| panic!("no VmRSS in {path}: {status}"))
    }

    /// The exit status, if the process has ended.
    fn ended(&mut self) -> Option<std::process::ExitStatus> {
        self.child.try_wait().expect("waiting on stp ai")
    }

    /// What the team said on stderr so far (its warnings), for failure messages.
    fn stderr(&self) -> String {
        self.said.lock().expect("stderr lines").join("\n")
    }
}

impl Drop for Ai {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The frame numbers the team's answers named, in arrival order, with when they were taken off
/// the subscription.
struct Answers {
    sub: Subscription<Received<TeamCommands>>,
    seen: Vec<(Instant, i64)>,
}

impl Answers {
    /// Takes what has arrived.
    fn take(&mut self) {
        let now = Instant::now();
        let new = self.sub.drain().into_iter();
        self.seen.extend(new.map(|a| (now, a.message.frame_number)));
    }

    /// The frame number of the latest answer.
    fn latest(&self) -> Option<i64> {
        self.seen.last().map(|&(_, n)| n)
    }
}

/// Sends frames `first..` at 100 Hz until `done` says so (given the last frame sent) or `limit`
/// has passed; the last frame sent.
fn at_100_hz(
    lcm: &Lcm,
    answers: &mut Answers,
    first: i64,
    epoch_us: i64,
    limit: Duration,
    mut done: impl FnMut(&Answers, i64) -> bool,
) -> i64 {
    let start = Instant::now();
    let mut n = first;
    loop {
        lcm.publish_message(channels::VISION, &frame(n, epoch_us))
            .expect("publish VISION");
        let next = start + PERIOD * (n - first + 1) as u32;
        std::thread::sleep(next.saturating_duration_since(Instant::now()));
        answers.take();
        if done(answers, n) || start.elapsed() >= limit {
            return n;
        }
        n += 1;
    }
}

#[test]
fn a_vision_flood_leaves_the_team_on_the_newest_frame_with_flat_memory() {
    let test_start = Instant::now();
    // A port range no other test of the cli uses (they take 24000..59000).
    let port = 59000 + (std::process::id() % 4000) as u16;
    let url = format!("udpm://239.255.76.67:{port}?ttl=0");
    let lcm = Lcm::new(&url).expect("udpm (is there a multicast route?)");
    let sub = lcm
        .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
        .expect("subscribe COMMANDS_YELLOW");
    // Every answer is kept: the test counts them all.
    sub.set_queue_capacity(0);
    let mut answers = Answers {
        sub,
        seen: Vec::new(),
    };
    let _dispatcher = lcm.spawn_dispatcher().expect("dispatcher");
    let mut ai = Ai::start(&url);
    let epoch_us = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .expect("the clock is after 1970")
        .as_micros() as i64;

    // Phase 1: a second at 100 Hz, longer if the team is slow to answer the newest frame.
    let warm_up_start = Instant::now();
    let last_warm = at_100_hz(
        &lcm,
        &mut answers,
        1,
        epoch_us,
        WARM_UP + EVENTUALLY,
        |a, n| warm_up_start.elapsed() >= WARM_UP && a.latest().is_some_and(|l| l >= n - 1),
    );
    let warm_answers = answers.seen.len();
    let warm_lag = answers.latest().map(|l| last_warm - l);
    assert!(
        warm_lag.is_some_and(|lag| lag <= 1),
        "before the flood: {warm_answers} answers to {last_warm} frames, the latest naming \
         frame {:?}; stp ai said: {}",
        answers.latest(),
        ai.stderr()
    );
    let rss_before = ai.rss_kb();

    // Phase 2: the flood, as fast as this process sends.
    let flood_start = Instant::now();
    let first_flood = last_warm + 1;
    let mut n = first_flood;
    let mut rss_during = Vec::new();
    while n < first_flood + FLOOD_FRAMES && flood_start.elapsed() < FLOOD_MAX {
        lcm.publish_message(channels::VISION, &frame(n, epoch_us))
            .expect("publish VISION");
        if (n - first_flood) % 2000 == 1999 {
            rss_during.push(ai.rss_kb());
            answers.take();
        }
        n += 1;
    }
    let last_flood = n - 1;
    let flooded = last_flood - last_warm;
    let flood_seconds = flood_start.elapsed().as_secs_f64();
    answers.take();
    let flood_answers = answers.seen.len() - warm_answers;
    // The flood frames the team answered while they came: it was hearing the flood throughout.
    let flood_named = answers.seen[warm_answers..]
        .iter()
        .map(|&(_, f)| f)
        .filter(|&f| f >= first_flood);
    let flood_span = (flood_named.clone().min(), flood_named.max());
    let rss_just_after = ai.rss_kb();

    // Phase 3: 100 Hz again, until the team names the newest frame and a while after.
    let resumed = Instant::now();
    let first_after = last_flood + 1;
    let mut caught_up: Option<(Duration, i64)> = None;
    let last_sent = at_100_hz(
        &lcm,
        &mut answers,
        first_after,
        epoch_us,
        EVENTUALLY,
        |a, n| {
            if caught_up.is_none() && a.latest().is_some_and(|l| l >= n - 1) {
                caught_up = Some((resumed.elapsed(), n - a.latest().unwrap_or(n)));
            }
            // Half a second on 100 Hz after catching up.
            caught_up.is_some_and(|(at, _)| resumed.elapsed() >= at + Duration::from_millis(500))
        },
    );
    // The answer to the last frame sent, eventually.
    let until = Instant::now() + EVENTUALLY;
    while answers.latest() != Some(last_sent) && Instant::now() < until {
        std::thread::sleep(PERIOD);
        answers.take();
    }
    let rss_after = ai.rss_kb();
    let status = ai.ended();

    // Answers that named a flood frame once the team had answered a frame sent at 100 Hz again:
    // a team working through a backlog would give many.
    let after: Vec<i64> = answers
        .seen
        .iter()
        .filter(|&&(at, _)| at >= resumed)
        .map(|&(_, f)| f)
        .collect();
    let first_current = after.iter().position(|&f| f >= first_after);
    let stale_before = first_current.unwrap_or(after.len());
    let stale_later = first_current.map_or(0, |i| {
        after[i..].iter().filter(|&&f| f < first_after).count()
    });
    let rss_peak = rss_during
        .iter()
        .copied()
        .chain([rss_just_after, rss_after])
        .max()
        .unwrap_or(rss_after);
    let slack = RSS_SLACK_KB.max((rss_before as f64 * RSS_SLACK_SHARE) as u64);
    eprintln!(
        "before the flood: {warm_answers} answers to {last_warm} frames at 100 Hz, lag {} \
         frames, VmRSS {rss_before} kB\n\
         flood: {flooded} frames in {flood_seconds:.2} s ({:.0} frames/s), {flood_answers} \
         answers naming flood frames {flood_span:?}; VmRSS during {rss_during:?} kB, just \
         after {rss_just_after} kB\n\
         after: newest frame answered {:?} after resuming (lag then {:?} frames); {} frames \
         sent, {} answers: {stale_before} naming flood frames (in flight), then \
         {stale_later} after the first naming a new frame; the last naming {:?} (last sent \
         {last_sent}); VmRSS {rss_after} kB ({:+} kB against the warm-up, tolerance \
         {slack} kB; peak {rss_peak} kB, {:+} kB)\n\
         test wall time {:.1} s",
        warm_lag.unwrap_or(-1),
        flooded as f64 / flood_seconds,
        caught_up.map(|(at, _)| at),
        caught_up.map(|(_, lag)| lag),
        last_sent - last_flood,
        after.len(),
        answers.latest(),
        rss_after as i64 - rss_before as i64,
        rss_peak as i64 - rss_before as i64,
        test_start.elapsed().as_secs_f64(),
    );

    assert!(
        status.is_none(),
        "stp ai ended during the flood ({status:?}): {}",
        ai.stderr()
    );
    assert!(
        flooded >= 10_000,
        "only {flooded} flood frames went out in {FLOOD_MAX:?}"
    );
    let (at, _) = caught_up.unwrap_or_else(|| {
        panic!(
            "after the flood the team never answered the newest frame in {EVENTUALLY:?}: \
             answers {:?}; stp ai said: {}",
            &after[after.len().saturating_sub(20)..],
            ai.stderr()
        )
    });
    assert!(
        at <= CATCH_UP,
        "after the flood the team answered the newest frame only {at:?} after 100 Hz resumed \
         (a backlog?): answers {:?}",
        &after[..after.len().min(40)]
    );
    assert_eq!(
        stale_later, 0,
        "answers named flood frames after the team had answered a newer frame: {after:?}"
    );
    assert_eq!(
        answers.latest(),
        Some(last_sent),
        "the last answer does not name the last frame sent; stp ai said: {}",
        ai.stderr()
    );
    assert!(
        rss_peak <= rss_before + slack,
        "VmRSS grew from {rss_before} kB before the flood to a peak of {rss_peak} kB \
         (tolerance {slack} kB; during the flood {rss_during:?}, just after {rss_just_after} kB, \
         once on the newest frame again {rss_after} kB)"
    );
}
