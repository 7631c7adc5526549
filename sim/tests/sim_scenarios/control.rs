//! `SIM_CONTROL` while running: pause and resume, realism and mode changes, reset with a seed.

use crate::support;

use crate::support::*;
use msgs::stp::SimControl;
use sim::{ModelKind, Simulator, StepMode, TeamColor};

#[test]
fn pause_stops_time_and_resume_continues() {
    let mut sim = simulator(ModelKind::Wheels, 1, 0);
    sim.advance();
    let pause = SimControl {
        pause: 1,
        ..SimControl::default()
    };
    sim.apply_control(&pause).expect("pause");
    let t = sim.time();
    for _ in 0..10 {
        sim.advance();
    }
    assert_eq!(sim.time(), t);
    let resume = SimControl {
        pause: 2,
        ..SimControl::default()
    };
    sim.apply_control(&resume).expect("resume");
    sim.advance();
    assert!(sim.time() > t);
}

#[test]
fn a_resume_for_some_periods_runs_them_and_pauses_again() {
    let mut sim = simulator(ModelKind::Wheels, 1, 0);
    sim.set_paused(true);
    let t = sim.time();
    let run = |periods: i32, pause: i8| SimControl {
        pause,
        run_periods: periods,
        ..SimControl::default()
    };
    sim.apply_control(&run(3, SimControl::RESUME))
        .expect("three periods");
    for _ in 0..10 {
        sim.advance();
    }
    let period = sim.config().control_period_s;
    assert!(
        (sim.time() - t - 3.0 * period).abs() < 1e-9,
        "{}",
        sim.time() - t
    );
    assert!(sim.paused());
    // Periods without a resume, or a negative number: refused, nothing changes.
    assert!(sim
        .apply_control(&run(2, SimControl::PAUSE_NO_CHANGE))
        .is_err());
    assert!(sim.apply_control(&run(-1, SimControl::RESUME)).is_err());
    assert!(sim.paused());
    // A plain pause ends a run early.
    sim.apply_control(&run(100, SimControl::RESUME))
        .expect("a run");
    sim.advance();
    sim.apply_control(&run(0, SimControl::PAUSE))
        .expect("a pause");
    sim.apply_control(&run(0, SimControl::RESUME))
        .expect("resume");
    for _ in 0..200 {
        sim.advance();
    }
    assert!(!sim.paused(), "a plain resume runs on");
}

#[test]
fn realism_and_mode_change_while_running() {
    let mut sim = simulator(ModelKind::Ideal, 2, 0);
    let exact = sim.vision_frame();
    let change = SimControl {
        realism_profile: "realistic".into(),
        step_mode: 2,
        ..SimControl::default()
    };
    sim.apply_control(&change).expect("known profile");
    assert_eq!(sim.realism_name(), "realistic");
    assert_eq!(sim.mode(), StepMode::Realtime);
    for _ in 0..20 {
        sim.advance();
    }
    let noisy = sim.vision_frame();
    // Same robots at rest, now seen with noise and from a 45 ms old capture.
    let dx = noisy.robots[0].pose.x - exact.robots[0].pose.x;
    assert!(dx != 0.0 && dx.abs() < 0.01, "noise {dx}");
    assert!((noisy.send_time - noisy.sim_time) >= 0.045 - 1e-9);
}

#[test]
fn a_realtime_speed_is_taken_within_its_range_and_refused_outside() {
    let mut sim = simulator(ModelKind::Ideal, 1, 0);
    assert_eq!(sim.speed(), 1.0);
    let pace = |speed: f64| SimControl {
        realtime_speed: speed,
        ..SimControl::default()
    };
    sim.apply_control(&pace(4.0)).expect("four times real time");
    assert_eq!(sim.speed(), 4.0);
    // 0: no change.
    sim.apply_control(&pace(0.0)).expect("no change");
    assert_eq!(sim.speed(), 4.0);
    for bad in [-1.0, 0.001, 101.0, f64::NAN, f64::INFINITY] {
        let refused = sim.apply_control(&pace(bad)).expect_err("out of range");
        assert_eq!(refused.field, "realtime_speed", "{bad}");
        assert_eq!(sim.speed(), 4.0, "{bad}");
    }
}

#[test]
fn reset_restores_the_start_and_takes_a_new_seed() {
    let mut config = support::config(ModelKind::Wheels, 2, 2);
    config.realism = config.realism_source.load("realistic").expect("profile");
    let mut sim = Simulator::new(config);
    let start = sim.vision_frame();
    run_with(&mut sim, TeamColor::Yellow, 1, drive([2.0, 0.0, 1.0]), 50);
    assert!(robot(&sim, TeamColor::Yellow, 1).velocity.norm() > 0.5);
    let reset = SimControl {
        reset: true,
        reset_seed: 99,
        ..SimControl::default()
    };
    sim.apply_control(&reset).expect("reset");
    assert_eq!(sim.time(), 0.0);
    assert_eq!(sim.seed(), 99);
    let after = sim.vision_frame();
    // Frame numbers go on; the robots are back where they started (up to the new noise).
    assert!(after.frame_number > start.frame_number);
    for (a, b) in start.robots.iter().zip(&after.robots) {
        assert!((a.pose.x - b.pose.x).abs() < 0.01 && (a.pose.y - b.pose.y).abs() < 0.01);
    }
    assert!(robot(&sim, TeamColor::Yellow, 1).velocity.norm() < 1e-12);
}

#[test]
fn teleport_adds_and_removes_robots() {
    let mut sim = simulator(ModelKind::Ideal, 1, 0);
    let mut remove = teleport(TeamColor::Yellow, 0, 0.0, 0.0, 0.0);
    remove.present = false;
    let control = SimControl {
        num_teleports: 2,
        teleports: vec![teleport(TeamColor::Blue, 7, 1.0, 2.0, 0.3), remove],
        ..SimControl::default()
    };
    sim.apply_control(&control).expect("valid");
    let frame = sim.vision_frame();
    assert_eq!(frame.robots.len(), 1);
    assert_eq!((frame.robots[0].team, frame.robots[0].id), (1, 7));
    // A command for the removed robot is now refused.
    let commands = msgs::stp::TeamCommands {
        frame_number: 0,
        team: 0,
        num_commands: 1,
        commands: vec![msgs::stp::RobotCommand::default()],
    };
    assert_eq!(sim.receive_commands(TeamColor::Yellow, &commands), 0);
}
