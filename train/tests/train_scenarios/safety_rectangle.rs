//! The external trainer's team at the frame level: a robot driven out of the safety rectangle
//! is stopped by the answer to the first frame that shows it outside, its worker sees it as
//! cut off (its episode ends), and it is driven back in before the learning has it again.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;
use std::time::Duration;

use engine::geometry::Vec2;
use engine::node::NodeTeam;
use engine::world::TeamColor;
use lcm_rs::Lcm;
use msgs::stp::{Pose2d, Twist2d, VisionFrame, VisionRobot};
use train::external::team::{worker_link, FieldCounts, Join, TrainerTeam};
use train::harness::{Area, RobotHarness};

fn frame(n: i64, x: f64) -> VisionFrame {
    VisionFrame {
        frame_number: n,
        sim_time: n as f64 * 0.01,
        send_time: n as f64 * 0.01,
        num_robots: 1,
        robots: vec![VisionRobot {
            team: 0,
            id: 3,
            visible: true,
            pose: Pose2d {
                x,
                y: 0.0,
                theta: 0.0,
            },
            velocity: Twist2d {
                vx: 1.0,
                vy: 0.0,
                omega: 0.0,
            },
        }],
        ..VisionFrame::default()
    }
}

#[test]
fn a_robot_leaving_the_safety_rectangle_is_stopped_within_one_period_and_its_episode_ends() {
    let lcm = Lcm::new("memq://").expect("memq");
    let (joining, joined) = std::sync::mpsc::channel();
    let counts = Arc::new(FieldCounts::default());
    let safety = Area {
        centre: Vec2::zeros(),
        half: (1.0, 1.0),
    };
    let mut team = TrainerTeam::new(
        TeamColor::Yellow,
        vocab::FieldConfig::division_b(),
        vocab::robot::builtin().clone(),
        &[3],
        safety,
        lcm,
        joined,
        counts.clone(),
        Duration::from_secs(5),
        Arc::new(AtomicU8::new(train::external::robot::TELEPORT_REFUSED)),
    );
    let (attach, frames, answers) = worker_link(3, "sample");
    joining
        .send(Join::Job {
            reset: None,
            workers: vec![attach],
        })
        .expect("join");
    // The worker drives on at 1 m/s, whatever it sees, and says what it saw.
    let worker = std::thread::spawn(move || {
        let mut robot = train::external::robot::ExternalRobot::new(
            3,
            frames,
            answers,
            vocab::robot::builtin().clone(),
            safety,
            0.01,
            Arc::new(AtomicU8::new(train::external::robot::TELEPORT_REFUSED)),
        );
        let mut seen = Vec::new();
        for _ in 0..200 {
            let r = robot.observe();
            seen.push((r.map(|r| r.pose.x), robot.interruptions()));
            robot.step([1.0, 0.0, 0.0]);
        }
        seen
    });
    let mut sent = Vec::new();
    // Inside for ten frames, then out at 1.02 m, held out for 0.6 s, then coming back in.
    let xs: Vec<f64> = (0..200)
        .map(|k| match k {
            0..10 => 0.9 + 0.01 * k as f64,
            10..80 => 1.02,
            _ => 1.02 - 0.01 * (k - 80) as f64,
        })
        .collect();
    for (k, x) in xs.iter().enumerate() {
        let out = team.on_vision(&frame(k as i64 + 1, *x)).expect("a frame");
        sent.push(out.commands.commands[0].velocity.vx);
    }
    let seen = worker.join().expect("the worker");
    // Inside: the worker's command goes out.
    assert!(
        sent[..10].iter().all(|v| (*v - 1.0).abs() < 1e-12),
        "{:?}",
        &sent[..10]
    );
    // The first frame outside is answered with a stop, and the worker sees nothing from it.
    assert_eq!(sent[10], 0.0);
    assert_eq!(seen[10].0, None);
    assert_eq!(
        seen[10].1,
        seen[9].1 + 1,
        "the episode ends: one interruption"
    );
    assert_eq!(counts.safety_stops.load(Ordering::Relaxed), 1);
    // Held still for half a second, then driven back towards the centre (negative x).
    assert!(sent[11..60].iter().all(|v| *v == 0.0));
    assert!(
        sent[70..100].iter().all(|v| *v < 0.0),
        "{:?}",
        &sent[70..100]
    );
    assert!(seen[10..100].iter().all(|(x, _)| x.is_none()));
    // Back inside by the margin: the learning has it again (and its command goes out).
    let back = seen
        .iter()
        .position(|(x, _)| x.is_some_and(|x| x < 0.7))
        .expect("the worker has the robot again");
    assert!(back > 100);
    assert!((sent[back] - 1.0).abs() < 1e-12);
}
