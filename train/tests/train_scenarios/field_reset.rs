//! The external trainer's team at the frame level, on a field that takes resets: a job that
//! asks for a reset while the field's clock is still near zero (a field just started) waits
//! until the clock is far enough from zero for the reset to show as the clock going back, and
//! its worker's first frame is the first one after the reset. (Asked for at once, the reset
//! of a field at 0.03 s would not show: the job started 100 frames later without it, and the
//! first run on a freshly started field differed from the runs after it.)

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;
use std::time::Duration;

use engine::geometry::Vec2;
use engine::node::NodeTeam;
use engine::world::TeamColor;
use lcm_rs::{HandleOutcome, Lcm};
use msgs::stp::{Pose2d, SimControl, VisionFrame, VisionRobot};
use train::external::robot::{ExternalRobot, TELEPORT_TAKEN, TELEPORT_UNKNOWN};
use train::external::team::{worker_link, FieldCounts, Join, TrainerTeam};
use train::harness::{Area, RobotHarness};

fn frame(n: i64, time: f64) -> VisionFrame {
    VisionFrame {
        frame_number: n,
        sim_time: time,
        send_time: time,
        num_robots: 1,
        robots: vec![VisionRobot {
            team: 0,
            id: 2,
            visible: true,
            pose: Pose2d::default(),
            ..VisionRobot::default()
        }],
        ..VisionFrame::default()
    }
}

#[test]
fn a_reset_asked_for_on_a_field_just_started_waits_for_its_clock_and_is_seen() {
    let lcm = Lcm::new("memq://").expect("memq");
    let requests = lcm
        .subscribe_message::<SimControl>(msgs::channels::SIM_CONTROL)
        .expect("subscribe");
    let (joining, joined) = std::sync::mpsc::channel();
    let resets = Arc::new(AtomicU8::new(TELEPORT_UNKNOWN));
    let area = Area {
        centre: Vec2::zeros(),
        half: (2.0, 2.0),
    };
    let mut team = TrainerTeam::new(
        TeamColor::Yellow,
        vocab::FieldConfig::division_b(),
        vocab::robot::builtin().clone(),
        &[2],
        area,
        lcm.clone(),
        joined,
        Arc::new(FieldCounts::default()),
        Duration::from_secs(5),
        resets.clone(),
    );
    let (attach, frames, answers) = worker_link(2, "sample");
    joining
        .send(Join::Job {
            reset: Some(42),
            workers: vec![attach],
        })
        .expect("join");
    let worker = std::thread::spawn(move || {
        let mut robot = ExternalRobot::new(
            2,
            frames,
            answers,
            vocab::robot::builtin().clone(),
            area,
            0.01,
            Arc::new(AtomicU8::new(TELEPORT_UNKNOWN)),
        );
        robot.observe();
        let first = robot.time();
        robot.step([0.0; 3]);
        first
    });
    let mut asked_at = Vec::new();
    let pump = |lcm: &Lcm| {
        while lcm.handle_timeout(Duration::ZERO).expect("handle") == HandleOutcome::Handled {}
        requests.drain().len()
    };
    // The field starts at 0 s; the job comes with its first frame.
    let mut n = 0;
    for k in 0..15 {
        n += 1;
        team.on_vision(&frame(n, 0.01 * k as f64)).expect("a frame");
        if pump(&lcm) > 0 {
            asked_at.push(0.01 * k as f64);
        }
    }
    assert_eq!(asked_at.len(), 1, "one reset asked for: {asked_at:?}");
    assert!(
        asked_at[0] >= 0.1 - 1e-9,
        "not before the field's clock is past 0.1 s: {asked_at:?}"
    );
    // The field resets: its clock goes back to 0 and runs on.
    for k in 0..5 {
        n += 1;
        team.on_vision(&frame(n, 0.01 * k as f64)).expect("a frame");
    }
    let first = worker.join().expect("the worker");
    assert_eq!(first, 0.0, "the worker's first frame is the reset's");
    assert_eq!(resets.load(Ordering::Relaxed), TELEPORT_TAKEN);
}
