//! The simulator as an LCM node over `memq://` (real LCM, in one process): lockstep with a
//! scripted team, byte-identical frames for the same seed, braking in realtime when commands stop.

use crate::support;

use std::thread;
use std::time::{Duration, Instant};

use lcm_rs::{Lcm, Message};
use msgs::channels;
use msgs::stp::{RobotCommand, SimControl, TeamCommands, Twist2d, VisionFrame};
use sim::{ModelKind, NodeOptions, SimConfig, SimNode, Simulator, StepMode, TeamColor, WaitFor};

type VisionQueue = lcm_rs::Subscription<lcm_rs::Received<VisionFrame>>;

/// A subscription to every vision frame, unbounded so a test never misses one.
fn vision_queue(lcm: &Lcm) -> VisionQueue {
    let vision = lcm
        .subscribe_message::<VisionFrame>(channels::VISION)
        .expect("subscribe");
    vision.set_queue_capacity(0);
    vision
}

/// One team's answer to a frame: the same velocity for robots `0..robots`.
fn command(team: TeamColor, frame: i64, robots: i32, vx: f64, omega: f64) -> TeamCommands {
    TeamCommands {
        frame_number: frame,
        team: team.index() as i8,
        num_commands: robots,
        commands: (0..robots)
            .map(|id| RobotCommand {
                id,
                velocity: Twist2d { vx, vy: 0.0, omega },
                ..RobotCommand::default()
            })
            .collect(),
    }
}

/// Runs a lockstep node for `frames` frames with both teams scripted: every frame, each team
/// answers with a command that depends on the frame it saw. Returns the encoded frames the
/// yellow team received, and the node's stats.
fn lockstep_run(config: SimConfig, frames: u64) -> (Vec<Vec<u8>>, sim::SimStats) {
    let lcm = Lcm::new("memq://").expect("memq");
    let mut teams = Vec::new();
    for team in TeamColor::BOTH {
        let vision = vision_queue(&lcm);
        let lcm = lcm.clone();
        teams.push(thread::spawn(move || {
            let channel = match team {
                TeamColor::Yellow => channels::COMMANDS_YELLOW,
                TeamColor::Blue => channels::COMMANDS_BLUE,
            };
            let mut seen = Vec::new();
            while let Some(received) = vision.recv_timeout(Duration::from_secs(5)) {
                let frame = received.message;
                let n = frame.frame_number;
                // A command that depends on what was seen, so a difference would spread.
                let x = frame.robots.first().map(|r| r.pose.x).unwrap_or(0.0);
                let vx = 1.0 + 0.5 * (n as f64 * 0.05).sin() - 0.1 * x;
                lcm.publish_message(channel, &command(team, n, 3, vx, 0.8))
                    .expect("publish");
                seen.push(frame.encode().expect("encode"));
                if seen.len() as u64 == frames {
                    break;
                }
            }
            seen
        }));
    }
    let options = NodeOptions {
        wait_for: WaitFor::Teams(TeamColor::BOTH.to_vec()),
        max_frames: Some(frames),
        max_sim_time: None,
    };
    let mut node = SimNode::new(Simulator::new(config), lcm, options).expect("node");
    let stats = node.run().expect("run");
    let mut received: Vec<Vec<Vec<u8>>> =
        teams.into_iter().map(|t| t.join().expect("team")).collect();
    let yellow = received.remove(0);
    (yellow, stats)
}

/// The same scripted team as a peer on the simulator's thread.
struct ScriptedPeer {
    lcm: Lcm,
    team: TeamColor,
    vision: VisionQueue,
    seen: std::sync::Arc<std::sync::Mutex<Vec<Vec<u8>>>>,
}

impl sim::Peer for ScriptedPeer {
    fn pump(&mut self) -> Result<(), String> {
        let channel = match self.team {
            TeamColor::Yellow => channels::COMMANDS_YELLOW,
            TeamColor::Blue => channels::COMMANDS_BLUE,
        };
        while let Some(received) = self.vision.try_recv() {
            let frame = received.message;
            let n = frame.frame_number;
            let x = frame.robots.first().map(|r| r.pose.x).unwrap_or(0.0);
            let vx = 1.0 + 0.5 * (n as f64 * 0.05).sin() - 0.1 * x;
            self.lcm
                .publish_message(channel, &command(self.team, n, 3, vx, 0.8))
                .map_err(|e| e.to_string())?;
            self.seen
                .lock()
                .map_err(|_| "poisoned".to_string())?
                .push(frame.encode().map_err(|e| e.to_string())?);
        }
        Ok(())
    }
    fn name(&self) -> String {
        format!("scripted {}", self.team.name())
    }
}

/// `lockstep_run` with both teams as peers on the simulator's thread.
fn embedded_run(config: SimConfig, frames: u64) -> (Vec<Vec<u8>>, sim::SimStats) {
    let lcm = Lcm::new("memq://").expect("memq");
    let options = NodeOptions {
        wait_for: WaitFor::Teams(TeamColor::BOTH.to_vec()),
        max_frames: Some(frames),
        max_sim_time: None,
    };
    let mut node = SimNode::new(Simulator::new(config), lcm.clone(), options).expect("node");
    let yellow_seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    for team in TeamColor::BOTH {
        let vision = vision_queue(&lcm);
        let seen = if team == TeamColor::Yellow {
            yellow_seen.clone()
        } else {
            std::sync::Arc::new(std::sync::Mutex::new(Vec::new()))
        };
        node.add_peer(Box::new(ScriptedPeer {
            lcm: lcm.clone(),
            team,
            vision,
            seen,
        }));
    }
    let stats = node.run().expect("run");
    let seen = yellow_seen.lock().expect("lock").clone();
    (seen, stats)
}

fn realistic(seed: u64) -> SimConfig {
    let mut config = support::config(ModelKind::Wheels, 3, 3);
    config.referee.enabled = true;
    config.realism = config.realism_source.load("realistic").expect("profile");
    config.realism_name = "realistic".into();
    config.seed = seed;
    config
}

#[test]
fn lockstep_waits_for_both_teams_and_loses_no_frame() {
    let (frames, stats) = lockstep_run(realistic(3), 300);
    assert_eq!(frames.len(), 300);
    assert_eq!(stats.lockstep_timeouts, 0);
    assert_eq!(stats.frames, 300);
    // Every frame answered by both teams with three commands; some lost on purpose (3 %).
    let sent = 300 * 2 * 3;
    assert_eq!(stats.commands_applied + stats.commands_lost, sent);
    assert!(stats.commands_lost > 0 && stats.commands_lost < sent / 10);
    let numbers: Vec<i64> = frames
        .iter()
        .map(|f| VisionFrame::decode(f).expect("decodes").frame_number)
        .collect();
    assert_eq!(numbers, (0..300).collect::<Vec<i64>>());
    // The scripted robots moved: the team's commands reached the field.
    let last = VisionFrame::decode(frames.last().expect("frames")).expect("decodes");
    let yellow0 = &last.robots[0];
    assert!(yellow0.velocity.vx.hypot(yellow0.velocity.vy) > 0.5);
}

#[test]
fn the_same_seed_gives_byte_identical_frames_and_another_seed_does_not() {
    let (first, _) = lockstep_run(realistic(11), 250);
    let (second, _) = lockstep_run(realistic(11), 250);
    assert_eq!(first.len(), second.len());
    for (k, (a, b)) in first.iter().zip(&second).enumerate() {
        assert!(
            a == b,
            "frame {k} differs between two runs with the same seed"
        );
    }
    let (other, _) = lockstep_run(realistic(12), 250);
    assert!(first != other, "a different seed gave the same frames");
}

#[test]
fn embedded_peers_answer_every_frame_and_see_what_threaded_teams_see() {
    let (embedded, stats) = embedded_run(realistic(5), 200);
    assert_eq!(stats.lockstep_timeouts, 0);
    assert_eq!(stats.commands_applied + stats.commands_lost, 200 * 2 * 3);
    let (threaded, _) = lockstep_run(realistic(5), 200);
    assert_eq!(embedded.len(), 200);
    assert!(
        embedded == threaded,
        "peers and threads saw different frames"
    );
}

#[test]
fn at_five_times_real_time_the_capture_clock_keeps_the_simulations_pace() {
    let mut config = support::config(ModelKind::Ideal, 1, 0);
    config.mode = StepMode::Realtime;
    let lcm = Lcm::new("memq://").expect("memq");
    let vision = vision_queue(&lcm);
    let options = NodeOptions {
        wait_for: WaitFor::Auto,
        max_sim_time: Some(1.0),
        max_frames: None,
    };
    let mut simulator = Simulator::new(config);
    simulator.set_speed(5.0);
    let mut node = SimNode::new(simulator, lcm, options).expect("node");
    let started = Instant::now();
    let stats = thread::spawn(move || node.run().expect("run"))
        .join()
        .expect("sim thread");
    let wall = started.elapsed();
    assert!(stats.frames >= 99, "{} frames", stats.frames);
    // Paced (not as fast as it can), and faster than real time.
    assert!(
        wall > Duration::from_millis(150) && wall < Duration::from_millis(900),
        "1 s simulated in {wall:?}"
    );
    let frames: Vec<VisionFrame> = std::iter::from_fn(|| vision.try_recv())
        .map(|r| r.message)
        .collect();
    let (first, last) = (&frames[0], &frames[frames.len() - 1]);
    let captured = (last.capture_time_us - first.capture_time_us) as f64 / 1e6;
    let simulated = last.sim_time - first.sim_time;
    assert!(
        (captured - simulated).abs() < 0.005,
        "captures {captured} s apart over {simulated} simulated s"
    );
}

#[test]
fn in_realtime_a_robot_without_fresh_commands_brakes_to_a_stop() {
    let mut config = support::config(ModelKind::Wheels, 1, 0);
    config.mode = StepMode::Realtime;
    let lcm = Lcm::new("memq://").expect("memq");
    let vision = vision_queue(&lcm);
    let options = NodeOptions {
        wait_for: WaitFor::Auto,
        max_sim_time: Some(2.0),
        max_frames: None,
    };
    let mut node = SimNode::new(Simulator::new(config), lcm.clone(), options).expect("node");
    let sim_thread = thread::spawn(move || node.run().expect("run"));
    // Drive forward for 0.6 s of wall time, then fall silent.
    let started = Instant::now();
    let mut last_command_at = 0.0;
    let mut samples = Vec::new();
    while let Some(received) = vision.recv_timeout(Duration::from_secs(3)) {
        let frame = received.message;
        let speed = frame.robots[0]
            .velocity
            .vx
            .hypot(frame.robots[0].velocity.vy);
        samples.push((frame.send_time, speed));
        if started.elapsed() < Duration::from_millis(600) {
            lcm.publish_message(
                channels::COMMANDS_YELLOW,
                &command(TeamColor::Yellow, frame.frame_number, 1, 1.5, 0.0),
            )
            .expect("publish");
            last_command_at = frame.send_time;
        }
        if frame.send_time >= 1.95 {
            break;
        }
    }
    let stats = sim_thread.join().expect("sim thread");
    assert!(stats.commands_applied > 20);
    let moving = samples
        .iter()
        .filter(|(t, _)| *t < last_command_at)
        .map(|(_, v)| *v)
        .fold(0.0, f64::max);
    assert!(moving > 1.0, "the robot never drove ({moving} m/s)");
    // Still driving until the command is 100 ms old, then braking (the wheeled robot brakes at
    // what its motors give, about 3.4 m/s^2), stopped for good a second later.
    let speed_at = |time: f64| {
        samples
            .iter()
            .find(|(t, _)| *t >= time)
            .map(|(_, v)| *v)
            .expect("a frame at that time")
    };
    assert!(speed_at(last_command_at + 0.08) > 1.0);
    assert!(speed_at(last_command_at + 0.4) < speed_at(last_command_at + 0.2));
    for (t, v) in &samples {
        if *t > last_command_at + 1.0 {
            assert!(
                *v < 0.02,
                "still at {v} m/s at {t} s (last command at {last_command_at} s)"
            );
        }
    }
    assert!(samples.iter().any(|(t, _)| *t > last_command_at + 1.2));
}

#[test]
fn sim_control_over_lcm_teleports_pauses_refuses_bad_requests_and_answers_each() {
    let config = support::config(ModelKind::Ideal, 2, 0);
    let lcm = Lcm::new("memq://").expect("memq");
    let vision = vision_queue(&lcm);
    let results = lcm
        .subscribe_message::<msgs::stp::SimControlResult>(channels::SIM_CONTROL_RESULT)
        .expect("SIM_CONTROL_RESULT");
    let options = NodeOptions {
        wait_for: WaitFor::Auto,
        max_frames: Some(40),
        max_sim_time: None,
    };
    let good = SimControl {
        request_id: 1,
        num_teleports: 1,
        teleports: vec![support::teleport(TeamColor::Yellow, 1, 2.0, -1.0, 0.5)],
        ..SimControl::default()
    };
    let outside = SimControl {
        request_id: 2,
        num_teleports: 1,
        teleports: vec![support::teleport(TeamColor::Yellow, 0, 40.0, 0.0, 0.0)],
        ..SimControl::default()
    };
    let unknown_profile = SimControl {
        request_id: 3,
        realism_profile: "no_such_profile".into(),
        ..SimControl::default()
    };
    let mut node = SimNode::new(Simulator::new(config), lcm.clone(), options).expect("node");
    lcm.publish_message(channels::SIM_CONTROL, &good)
        .expect("publish");
    lcm.publish_message(channels::SIM_CONTROL, &outside)
        .expect("publish");
    lcm.publish_message(channels::SIM_CONTROL, &unknown_profile)
        .expect("publish");
    let stats = node.run().expect("run");
    assert_eq!(stats.controls_applied, 1);
    assert_eq!(stats.controls_rejected, 2);
    let mut last = None;
    while let Some(r) = vision.try_recv() {
        last = Some(r.message);
    }
    let last = last.expect("frames arrived");
    let moved = last.robots.iter().find(|r| r.id == 1).expect("robot 1");
    assert!((moved.pose.x - 2.0).abs() < 1e-9 && (moved.pose.theta - 0.5).abs() < 1e-9);
    let kept = last.robots.iter().find(|r| r.id == 0).expect("robot 0");
    assert!(
        kept.pose.x.abs() < 5.0,
        "the refused teleport moved robot 0"
    );
    assert_eq!(node.simulator().realism_name(), "none");
    lcm.handle_timeout(std::time::Duration::from_millis(20))
        .expect("LCM");
    let answers: Vec<_> = results
        .drain()
        .into_iter()
        .map(|r| (r.message.request_id, r.message.applied, r.message.field))
        .collect();
    assert_eq!(
        answers,
        [
            (1, true, String::new()),
            (2, false, "teleports[0]".to_string()),
            (3, false, "realism_profile".to_string())
        ]
    );
}

/// A `SIM_CONTROL` reset in real time starts the wall clock again from the reset: the field
/// goes on at real time from zero, instead of racing to catch up with the clock it had (which
/// is what the external trainer, resetting before every job, found).
#[test]
fn in_realtime_a_reset_starts_the_clock_again_instead_of_racing() {
    let mut config = support::config(ModelKind::Ideal, 1, 0);
    config.mode = StepMode::Realtime;
    let lcm = Lcm::new("memq://").expect("memq");
    let vision = vision_queue(&lcm);
    let options = NodeOptions {
        wait_for: WaitFor::Auto,
        max_sim_time: None,
        max_frames: None,
    };
    let mut node = SimNode::new(Simulator::new(config), lcm.clone(), options).expect("node");
    let stop = node.stop_flag();
    let sim = thread::spawn(move || node.run().expect("run"));
    thread::sleep(Duration::from_millis(800));
    let reset = SimControl {
        request_id: 1,
        reset: true,
        ..SimControl::default()
    };
    lcm.publish_message(channels::SIM_CONTROL, &reset)
        .expect("publish");
    let sent = Instant::now();
    thread::sleep(Duration::from_millis(300));
    let wall = sent.elapsed().as_secs_f64();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    sim.join().expect("sim thread");
    let last = std::iter::from_fn(|| vision.try_recv())
        .map(|r| r.message.sim_time)
        .last()
        .expect("frames");
    // Since the reset: at most the wall time that passed (not the 0.8 s before it as well).
    assert!(
        last <= wall + 0.05,
        "{last} s simulated in the {wall} s since the reset"
    );
}
