//! What a robot config can do on the `wheels` model: the acceleration from rest in its weakest
//! direction, the deceleration to a stop from 2 m/s in its weakest direction, and the angular
//! acceleration from rest, each with the firmware limits of the file in between (the numbers a
//! robot file's `achievable` block states; the spec's move skills plan with them).
//!
//!   cargo run --release -p sim --example achievable -- [ROBOT.ron]

use msgs::stp::{RobotCommand, TeamCommands, Twist2d};
use sim::config::TeamColor;
use sim::{ModelKind, SimConfig, Simulator};
use vocab::geometry::{Pose, Vec2};

fn simulator(robot: &vocab::RobotConfig) -> Simulator {
    let mut config = SimConfig::builtin().expect("the built-in simulator config");
    config.model = ModelKind::Wheels;
    config.robot = robot.clone();
    config.robots.yellow = 1;
    config.robots.blue = 0;
    config.referee.enabled = false;
    config.realism = config
        .realism_source
        .load("none")
        .expect("the none profile");
    let mut sim = Simulator::new(config);
    sim.teleport(TeamColor::Yellow, 0, Pose::default())
        .expect("a robot to place");
    sim
}

/// Sends one robot-frame command and advances one control period.
fn step(sim: &mut Simulator, command: [f64; 3]) {
    let message = TeamCommands {
        frame_number: 0,
        team: 0,
        num_commands: 1,
        commands: vec![RobotCommand {
            id: 0,
            velocity: Twist2d {
                vx: command[0],
                vy: command[1],
                omega: command[2],
            },
            ..RobotCommand::default()
        }],
    };
    sim.receive_commands(TeamColor::Yellow, &message);
    sim.advance();
}

/// Time for the robot's speed to pass `to` while `command` is held, s (None: not in 5 s).
fn time_until(
    sim: &mut Simulator,
    command: [f64; 3],
    done: impl Fn(&Simulator) -> bool,
) -> Option<f64> {
    let t0 = sim.time();
    while sim.time() - t0 < 5.0 {
        step(sim, command);
        if done(sim) {
            return Some(sim.time() - t0);
        }
    }
    None
}

fn main() {
    let robot = match std::env::args().nth(1) {
        Some(path) => {
            let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
            vocab::RobotConfig::from_ron(&path, &text).unwrap_or_else(|e| panic!("{e}"))
        }
        None => vocab::RobotConfig::builtin().expect("the built-in robot"),
    };
    let speed = |sim: &Simulator| sim.world.robots[0].velocity.norm();
    let (mut acceleration, mut deceleration) = (f64::INFINITY, f64::INFINITY);
    for k in 0..24 {
        let angle = (k as f64 * 15.0).to_radians();
        let d = Vec2::new(angle.cos(), angle.sin());
        let full = [
            d.x * robot.limits.max_speed,
            d.y * robot.limits.max_speed,
            0.0,
        ];
        // From rest to 1 m/s.
        let mut sim = simulator(&robot);
        if let Some(t) = time_until(&mut sim, full, |s| speed(s) >= 1.0) {
            acceleration = acceleration.min(1.0 / t);
        }
        // Up to 2 m/s, then a stop.
        let to_two = [d.x * 2.0, d.y * 2.0, 0.0];
        let _ = time_until(&mut sim, to_two, |s| speed(s) >= 1.98);
        if let Some(t) = time_until(&mut sim, [0.0; 3], |s| speed(s) <= 0.05) {
            deceleration = deceleration.min(1.95 / t);
        }
    }
    let mut sim = simulator(&robot);
    let spin = [0.0, 0.0, robot.limits.max_angular_speed];
    let angular = time_until(&mut sim, spin, |s| s.world.robots[0].angular.abs() >= 5.0)
        .map_or(0.0, |t| 5.0 / t);
    println!(
        "achievable: (\n    acceleration: {acceleration:.2},\n    deceleration: {deceleration:.2},\n    angular_acceleration: {angular:.1},\n),"
    );
    println!(
        "(weakest direction of 24; firmware limits {} m/s^2 up, {} m/s^2 down, {} rad/s^2)",
        robot.limits.max_acceleration,
        robot.limits.max_deceleration,
        robot.limits.max_angular_acceleration
    );
}
