//! Input from outside does not stop a team: bad-time and oversized vision frames are refused
//! and the next good frames are answered; a team that fell behind answers the newest frame
//! and drops the backlog; skill requests for robots that cannot exist keep no state.

use crate::support;

use crate::support::{FakeCommand, FakeSpec};
use engine::node::TeamNode;
use engine::team::Team;
use lcm_rs::Lcm;
use msgs::channels;
use msgs::stp::{SkillRequest, TeamCommands, VisionFrame, VisionRobot};

fn team() -> Team<FakeCommand, FakeSpec> {
    support::waiting_team()
}

/// Frame `n` at `n * 10 ms` with our robot 0 at `x`.
fn frame(n: i64, x: f64) -> VisionFrame {
    support::one_robot_frame(n, n as f64 * 0.01, x)
}

#[test]
fn bad_time_and_crowded_frames_are_refused_and_the_next_good_ones_answered() {
    let mut team = team();
    let mut n = 0;
    let good = |team: &mut Team<FakeCommand, FakeSpec>, n: &mut i64| {
        *n += 1;
        let out = team
            .on_vision(&frame(*n, 0.0))
            .expect("a good frame is taken");
        assert_eq!(out.commands.frame_number, *n);
        assert_eq!(out.commands.commands.len(), 1, "robot 0 is commanded");
        // The waiter drives towards x = 1.
        assert!(out.commands.commands[0].velocity.vx > 0.5);
    };
    for _ in 0..10 {
        good(&mut team, &mut n);
    }
    let mut bad = Vec::new();
    for (sim, send) in [
        (0.0, f64::INFINITY),
        (0.0, 1e300),
        (0.0, 1e6),
        (f64::NAN, 0.0),
        (f64::INFINITY, 0.0),
        (1e6, 1e6),
    ] {
        let mut f = frame(n + 1, 0.0);
        f.sim_time = n as f64 * 0.01 + sim;
        f.send_time = n as f64 * 0.01 + send;
        bad.push(f);
    }
    let mut crowd = frame(n + 1, 0.0);
    crowd.robots = (0..5000)
        .map(|i| VisionRobot {
            id: i % 16,
            ..crowd.robots[0].clone()
        })
        .collect();
    crowd.num_robots = 5000;
    bad.push(crowd);
    for f in &bad {
        let started = std::time::Instant::now();
        let e = team.on_vision(f).expect_err("refused");
        assert!(e.to_string().contains("VISION frame"), "{e}");
        // Refused at once (a refused frame costs no team frame).
        assert!(started.elapsed().as_millis() < 50);
        // The next good frame is answered as if nothing had come.
        good(&mut team, &mut n);
        good(&mut team, &mut n);
    }
}

/// A node on its own memq:// instance; the test's messages go through the same instance.
fn node() -> (TeamNode<engine::team::Team<FakeCommand, FakeSpec>>, Lcm) {
    let lcm = Lcm::new("memq://").expect("memq");
    (TeamNode::new(team(), lcm.clone()).expect("node"), lcm)
}

#[test]
fn a_team_behind_answers_the_newest_frame_and_drops_the_backlog() {
    let (mut node, lcm) = node();
    let answers = lcm
        .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
        .expect("subscribe");
    answers.set_queue_capacity(0);
    // 200 frames waiting (a stall of two seconds), one of them hostile, the newest one good.
    for n in 1..=200 {
        let mut f = frame(n, 0.0);
        if n == 150 {
            f.sim_time = f64::NAN;
        }
        lcm.publish_message(channels::VISION, &f).expect("publish");
    }
    lcm.handle_pending().expect("dispatch");
    assert_eq!(node.pump().expect("pump"), 1);
    lcm.handle_pending().expect("dispatch");
    let sent: Vec<_> = answers.drain().into_iter().map(|m| m.message).collect();
    assert_eq!(sent.len(), 1);
    assert_eq!(sent[0].frame_number, 200, "the newest frame");
    // The queue keeps the newest 64 frames (the older ones never wait in memory); the node
    // answers the newest of those and drops the other 63.
    assert_eq!(node.counts().frames_dropped, 63);
    // The newest frame is hostile: the newest good one before it is answered.
    for n in 201..=205 {
        let mut f = frame(n, 0.0);
        if n == 205 {
            f.send_time = f64::INFINITY;
        }
        lcm.publish_message(channels::VISION, &f).expect("publish");
    }
    lcm.handle_pending().expect("dispatch");
    assert_eq!(node.pump().expect("pump"), 1);
    lcm.handle_pending().expect("dispatch");
    let sent: Vec<_> = answers.drain().into_iter().map(|m| m.message).collect();
    assert_eq!(
        sent.iter().map(|c| c.frame_number).collect::<Vec<_>>(),
        [204]
    );
    assert_eq!(node.counts().frames_refused, 1);
}

#[test]
fn skill_requests_for_robots_that_cannot_exist_keep_no_state() {
    let (mut node, lcm) = node();
    for id in 0..100_000 {
        let request = SkillRequest {
            request_id: id,
            team: 0,
            robot_id: 16 + id as i32 * 21_000,
            release: false,
            skill: "hold".into(),
            parameters: String::new(),
        };
        lcm.publish_message(channels::SKILL_REQUEST, &request)
            .expect("publish");
        if id % 1000 == 999 {
            lcm.handle_pending().expect("dispatch");
            node.pump().expect("pump");
        }
    }
    assert_eq!(node.counts().requests_refused, 100_000);
    assert_eq!(node.team().robots_kept(), 0);
    // A request for a robot that can exist is kept.
    let request = SkillRequest {
        request_id: 1,
        team: 0,
        robot_id: 15,
        release: false,
        skill: "hold".into(),
        parameters: String::new(),
    };
    lcm.publish_message(channels::SKILL_REQUEST, &request)
        .expect("publish");
    lcm.handle_pending().expect("dispatch");
    node.pump().expect("pump");
    assert_eq!(node.team().robots_kept(), 1);
}

#[test]
fn a_stalled_team_acts_on_the_first_frame_after_the_stall() {
    let (mut node, lcm) = node();
    let answers = lcm
        .subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)
        .expect("subscribe");
    let mut turn = |f: VisionFrame| {
        lcm.publish_message(channels::VISION, &f).expect("publish");
        lcm.handle_pending().expect("dispatch");
        node.pump().expect("pump");
        lcm.handle_pending().expect("dispatch");
        answers
            .drain()
            .into_iter()
            .map(|c| c.message.frame_number)
            .collect::<Vec<_>>()
    };
    assert_eq!(turn(frame(1, 0.0)), [1]);
    // The team was away 1.5 s (stopped, swapped out); the field went on in real time.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert_eq!(turn(frame(200, 0.0)), [200], "2 s on: taken at once");
    // A frame far beyond the time away is still a jump to be confirmed.
    assert!(turn(frame(100_000, 0.0)).is_empty());
    assert_eq!(turn(frame(201, 0.0)), [201]);
}
