//! Lockstep with a team that misses frames: the node sends an unanswered frame again after the
//! retransmission timeout (byte for byte), a repeated answer is applied once, and the run is
//! the run of a team that missed nothing; with retransmission off a missed frame waits out the
//! lockstep timeout.

use crate::support;

use std::collections::BTreeMap;
use std::thread;
use std::time::{Duration, Instant};

use lcm_rs::{Lcm, Message};
use msgs::channels;
use msgs::stp::{RefereeState, RobotCommand, TeamCommands, Twist2d, VisionFrame};
use sim::{ModelKind, NodeOptions, SimConfig, SimNode, Simulator, TeamColor, WaitFor};

fn config() -> SimConfig {
    let mut config = support::config(ModelKind::Wheels, 3, 0);
    config.referee.enabled = true;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.realism_name = "realistic".into();
    config.seed = 11;
    config.lockstep_timeout_s = 0.3;
    config
}

/// What the scripted team saw and what the node did.
struct Run {
    /// Every copy of every frame received, in order.
    copies: Vec<Vec<u8>>,
    /// The frame number of every copy of every referee state received, in order.
    referee_copies: Vec<i64>,
    stats: sim::SimStats,
    counts: sim::node::LockstepCounts,
    wall: Duration,
}

/// A yellow team in its own thread answering every frame with a command that depends on it;
/// it ignores the first copy of each frame `lose` picks (a lost packet) and sends its answer to
/// each frame `repeat` picks twice.
fn run(
    frames: u64,
    retransmit: Option<Duration>,
    lose: fn(i64) -> bool,
    repeat: fn(i64) -> bool,
) -> Run {
    let lcm = Lcm::new("memq://").expect("memq");
    let vision = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("subscribe");
    vision.set_queue_capacity(0);
    let referee = lcm
        .subscribe_message::<RefereeState>(channels::REFEREE)
        .expect("subscribe");
    referee.set_queue_capacity(0);
    let team_lcm = lcm.clone();
    let team = thread::spawn(move || {
        let mut copies = Vec::new();
        let mut seen = BTreeMap::<i64, u32>::new();
        while let Some(received) = vision.recv_timeout(Duration::from_secs(1)) {
            let frame = received.message;
            let n = frame.frame_number;
            copies.push(frame.encode().expect("encode"));
            let count = seen.entry(n).or_insert(0);
            *count += 1;
            if lose(n) && *count == 1 {
                continue;
            }
            let x = frame.robots.first().map(|r| r.pose.x).unwrap_or(0.0);
            let answer = TeamCommands {
                frame_number: n,
                team: 0,
                num_commands: 3,
                commands: (0..3)
                    .map(|id| RobotCommand {
                        id,
                        velocity: Twist2d {
                            vx: 1.0 + 0.5 * (n as f64 * 0.05).sin() - 0.1 * x,
                            vy: 0.0,
                            omega: 0.8,
                        },
                        ..RobotCommand::default()
                    })
                    .collect(),
            };
            let times = if repeat(n) { 2 } else { 1 };
            for _ in 0..times {
                team_lcm
                    .publish_message(channels::COMMANDS_YELLOW, &answer)
                    .expect("publish");
            }
        }
        copies
    });
    let options = NodeOptions {
        wait_for: WaitFor::Teams(vec![TeamColor::Yellow]),
        max_frames: Some(frames),
        max_sim_time: None,
    };
    let mut node = SimNode::new(Simulator::new(config()), lcm, options).expect("node");
    node.set_retransmit_after(retransmit);
    let started = Instant::now();
    let stats = node.run().expect("run");
    let wall = started.elapsed();
    let counts = node.lockstep_counts();
    drop(node);
    Run {
        copies: team.join().expect("team"),
        referee_copies: referee
            .drain()
            .into_iter()
            .map(|r| r.message.frame_number)
            .collect(),
        stats,
        counts,
        wall,
    }
}

/// The first copy of each frame, in frame order.
fn frames_of(copies: &[Vec<u8>]) -> Vec<Vec<u8>> {
    let mut first = BTreeMap::new();
    for c in copies {
        let n = VisionFrame::decode(c).expect("decodes").frame_number;
        first.entry(n).or_insert_with(|| c.clone());
    }
    first.into_values().collect()
}

#[test]
fn a_missed_frame_is_sent_again_within_milliseconds_and_the_run_is_unchanged() {
    let clean = run(200, Some(Duration::from_millis(20)), |_| false, |_| false);
    assert_eq!(clean.counts, sim::node::LockstepCounts::default());
    assert_eq!(clean.copies.len(), 200);

    let lossy = run(
        200,
        Some(Duration::from_millis(5)),
        |n| n % 10 == 3,
        |n| n % 7 == 0,
    );
    assert_eq!(lossy.stats.lockstep_timeouts, 0);
    // 20 frames missed, each sent again once (after 5 ms), identical.
    assert_eq!(lossy.counts.retransmissions, 20);
    assert_eq!(lossy.copies.len(), 220);
    for n in (3..200).step_by(10) {
        let copies: Vec<_> = lossy
            .copies
            .iter()
            .filter(|c| VisionFrame::decode(c).expect("decodes").frame_number == n)
            .collect();
        assert_eq!(copies.len(), 2, "frame {n}");
        assert_eq!(copies[0], copies[1], "frame {n} sent again byte for byte");
    }
    // Every frame names the referee state sent with or before it (one at least every 0.1 s),
    // and every retransmission sent that state again: a team that lost it gets it.
    for copy in &lossy.copies {
        let frame = VisionFrame::decode(copy).expect("decodes");
        let n = frame.frame_number;
        assert!(
            lossy.referee_copies.contains(&frame.referee_frame),
            "frame {n}"
        );
        assert!((0..=10).contains(&(n - frame.referee_frame)), "frame {n}");
    }
    let states = |r: &Run| {
        let mut s = r.referee_copies.clone();
        s.dedup();
        s.len()
    };
    assert_eq!(states(&lossy), states(&clean));
    assert_eq!(
        clean.referee_copies.len(),
        states(&clean),
        "memq: one copy each"
    );
    assert_eq!(lossy.referee_copies.len(), states(&lossy) + 20);
    // Every seventh answer came twice: the second one was ignored.
    assert_eq!(lossy.counts.repeated_answers, 29);
    // The same frames and the same commands applied as without loss.
    assert_eq!(frames_of(&lossy.copies), frames_of(&clean.copies));
    assert_eq!(lossy.stats.commands_applied, clean.stats.commands_applied);
    assert_eq!(lossy.stats.commands_lost, clean.stats.commands_lost);
    // Far below one lockstep timeout (0.3 s) per missed frame.
    assert!(
        lossy.wall < Duration::from_secs(3),
        "{:?} for 200 frames",
        lossy.wall
    );
}

#[test]
fn with_retransmission_off_a_missed_frame_waits_out_the_lockstep_timeout() {
    let off = run(20, None, |n| n == 5, |_| false);
    assert_eq!(off.counts.retransmissions, 0);
    assert_eq!(off.stats.lockstep_timeouts, 1);
    assert_eq!(off.copies.len(), 20);
    assert!(off.wall >= Duration::from_millis(300), "{:?}", off.wall);
}
