//! Input from outside that makes no sense is refused with a reason and counted; the simulation
//! keeps running and nothing else changes.

use crate::support::*;
use msgs::stp::{RobotCommand, SimControl, TeamCommands, Twist2d};
use sim::{ModelKind, SimConfig, TeamColor};

fn commands(team: i8, list: Vec<RobotCommand>) -> TeamCommands {
    TeamCommands {
        frame_number: 0,
        team,
        num_commands: list.len() as i32,
        commands: list,
    }
}

fn go(id: i32, vx: f64) -> RobotCommand {
    RobotCommand {
        id,
        velocity: Twist2d {
            vx,
            vy: 0.0,
            omega: 0.0,
        },
        ..RobotCommand::default()
    }
}

#[test]
fn bad_robot_commands_are_refused_one_by_one() {
    let mut sim = simulator(ModelKind::Ideal, 2, 0);
    let bad = vec![
        go(7, 1.0),           // no such robot
        go(-1, 1.0),          // no such robot
        go(1, f64::NAN),      // NaN
        go(1, f64::INFINITY), // infinite
        RobotCommand {
            dribbler: 3.0,
            ..go(1, 0.5)
        },
        RobotCommand {
            kick_speed: -2.0,
            ..go(1, 0.5)
        },
        go(0, 1.0), // the one good command
    ];
    assert_eq!(
        sim.receive_commands(TeamColor::Yellow, &commands(0, bad)),
        1
    );
    // Claims to be blue on the yellow channel: all refused.
    assert_eq!(
        sim.receive_commands(TeamColor::Yellow, &commands(1, vec![go(1, 1.0)])),
        0
    );
    assert_eq!(sim.stats().commands_rejected, 7);
    // Within the command timeout (100 ms) the good command drives its robot.
    for _ in 0..8 {
        sim.advance();
    }
    let moving = robot(&sim, TeamColor::Yellow, 0).velocity.x;
    let still = robot(&sim, TeamColor::Yellow, 1).velocity.norm();
    assert!(
        moving > 0.1,
        "the good command was not applied ({moving} m/s)"
    );
    assert!(still < 1e-12, "a refused command moved robot 1");
    assert!(robot(&sim, TeamColor::Yellow, 1)
        .position
        .iter()
        .all(|v| v.is_finite()));
}

#[test]
fn bad_control_requests_change_nothing() {
    let mut sim = simulator(ModelKind::Wheels, 1, 1);
    for _ in 0..10 {
        sim.advance();
    }
    let before = (sim.world.robots.clone(), sim.world.ball.clone(), sim.time());
    let positions = |r: &Vec<sim::robot::Robot>| {
        r.iter()
            .map(|r| (r.position, r.heading))
            .collect::<Vec<_>>()
    };
    let mut outside = teleport(TeamColor::Yellow, 0, 1.0, 1.0, 0.0);
    outside.pose.y = 9.0;
    let mut nan = teleport(TeamColor::Blue, 0, 1.0, 1.0, 0.0);
    nan.pose.theta = f64::NAN;
    let requests = vec![
        // A good teleport and one outside the field: the whole request is refused.
        SimControl {
            request_id: 1,
            num_teleports: 2,
            teleports: vec![teleport(TeamColor::Blue, 0, 0.5, 0.5, 0.0), outside],
            ..SimControl::default()
        },
        SimControl {
            request_id: 2,
            num_teleports: 1,
            teleports: vec![nan],
            ..SimControl::default()
        },
        SimControl {
            request_id: 3,
            num_teleports: 1,
            teleports: vec![teleport(TeamColor::Yellow, 99, 0.0, 0.0, 0.0)],
            ..SimControl::default()
        },
        SimControl {
            request_id: 4,
            num_teleports: 1,
            teleports: vec![msgs::stp::RobotTeleport {
                team: 5,
                ..teleport(TeamColor::Yellow, 0, 0.0, 0.0, 0.0)
            }],
            ..SimControl::default()
        },
        SimControl {
            request_id: 5,
            teleport_ball: true,
            ball_position: [20.0, 0.0, 0.0],
            ..SimControl::default()
        },
        SimControl {
            request_id: 6,
            teleport_ball: true,
            ball_velocity: [f64::NAN, 0.0, 0.0],
            ..SimControl::default()
        },
        SimControl {
            request_id: 7,
            realism_profile: "nonexistent".into(),
            ..SimControl::default()
        },
        SimControl {
            request_id: 8,
            realism_profile: "../sim".into(),
            ..SimControl::default()
        },
        SimControl {
            request_id: 9,
            pause: 7,
            ..SimControl::default()
        },
        SimControl {
            request_id: 10,
            step_mode: -1,
            ..SimControl::default()
        },
        SimControl {
            request_id: 11,
            reset: true,
            reset_seed: -5,
            ..SimControl::default()
        },
    ];
    for request in &requests {
        let error = sim.apply_control(request).expect_err("refused");
        assert_eq!(error.request_id, request.request_id);
        assert!(!error.message.is_empty());
    }
    assert_eq!(sim.stats().controls_rejected, requests.len() as u64);
    assert_eq!(sim.stats().controls_applied, 0);
    assert_eq!(positions(&sim.world.robots), positions(&before.0));
    assert_eq!(sim.world.ball, before.1);
    assert_eq!(sim.time(), before.2);
    assert_eq!(sim.realism_name(), "none");
    assert!(!sim.paused());
    // And it runs on.
    sim.advance();
    assert!(sim.time() > before.2);
}

#[test]
fn control_errors_name_the_field() {
    let mut sim = simulator(ModelKind::Ideal, 1, 0);
    let mut outside = teleport(TeamColor::Yellow, 0, 1.0, 1.0, 0.0);
    outside.pose.x = -30.0;
    let request = SimControl {
        request_id: 42,
        num_teleports: 2,
        teleports: vec![teleport(TeamColor::Yellow, 0, 0.0, 0.0, 0.0), outside],
        ..SimControl::default()
    };
    let text = sim
        .apply_control(&request)
        .expect_err("refused")
        .to_string();
    assert!(
        text.contains("request 42") && text.contains("teleports[1]") && text.contains("outside"),
        "{text}"
    );
}

#[test]
fn config_files_match_the_built_in_copy_and_broken_ones_name_file_and_line() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs");
    let from_files = SimConfig::load(&root.join("sim.ron")).expect("configs/sim.ron loads");
    let builtin = SimConfig::builtin().expect("built in");
    assert_eq!(from_files.field, builtin.field);
    assert_eq!(from_files.robot, builtin.robot);
    assert_eq!(from_files.realism, builtin.realism);
    let realistic = from_files
        .realism_source
        .load("realistic")
        .expect("realistic profile");
    assert!(realistic.vision_delay_s > 0.0);

    let dir = tempfile::tempdir().expect("tempdir");
    for name in ["field_div_b.ron", "robot.ron", "ball.ron"] {
        std::fs::copy(root.join(name), dir.path().join(name)).expect("copy");
    }
    std::fs::create_dir(dir.path().join("realism")).expect("mkdir");
    std::fs::copy(
        root.join("realism/none.ron"),
        dir.path().join("realism/none.ron"),
    )
    .expect("copy");
    let text = std::fs::read_to_string(root.join("sim.ron")).expect("read");
    let broken = text.replace(
        "physics_step_s: 0.001,",
        "physics_step_s: 0.001,\n    physics_stepp: 2,",
    );
    std::fs::write(dir.path().join("sim.ron"), broken).expect("write");
    let error = SimConfig::load(&dir.path().join("sim.ron"))
        .expect_err("unknown field")
        .to_string();
    assert!(
        error.contains("sim.ron:") && error.contains("physics_stepp"),
        "{error}"
    );
    let line = text
        .lines()
        .position(|l| l.contains("physics_step_s"))
        .expect("line")
        + 2;
    assert!(
        error.contains(&format!(":{line}:")),
        "{error} (expected line {line})"
    );

    let invalid = text.replace("control_period_s: 0.01,", "control_period_s: 0.0125,");
    std::fs::write(dir.path().join("sim.ron"), invalid).expect("write");
    let error = SimConfig::load(&dir.path().join("sim.ron"))
        .expect_err("not whole steps")
        .to_string();
    assert!(error.contains("control_period_s"), "{error}");
}

#[test]
fn a_field_the_rules_cannot_have_is_refused_naming_it() {
    type Change = fn(&mut SimConfig);
    let changes: [(Change, &str); 3] = [
        (|c| c.field.length = f64::NAN, "length"),
        (|c| c.field.goal_width = 0.0, "goal_width"),
        (|c| c.field.penalty_area_depth = 5.0, "penalty areas"),
    ];
    for (change, wanted) in changes {
        let mut config = SimConfig::builtin().expect("config");
        change(&mut config);
        let e = config.check("test.ron").expect_err(wanted).to_string();
        assert!(e.contains("field") && e.contains(wanted), "{e}");
    }
}
