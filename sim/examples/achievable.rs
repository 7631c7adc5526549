//! What a robot config can do on the `wheels` model, measured as `configs/robot.ron` states
//! its `achievable` block: the mean acceleration from rest to 2 m/s and the deceleration from
//! there to a stop (`v^2 / 2d`), each in the weakest of 24 field directions (the heading held),
//! and the angular
//! acceleration from rest to 5 rad/s, with the file's firmware limits in between. The file's
//! `angular_acceleration` is a planning choice below what the robot spins up at (see its
//! comment); compare a variant's spin-up with the built-in robot's.
//!
//!   cargo run --release -p sim --example achievable -- [ROBOT.ron]

use msgs::stp::{RobotCommand, TeamCommands, Twist2d};
use sim::config::TeamColor;
use sim::{ModelKind, SimConfig, Simulator};
use vocab::geometry::{Pose, Vec2};

/// A field with the robot at rest at `at`, heading along x.
fn simulator(robot: &vocab::RobotConfig, at: Vec2) -> Simulator {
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
    let pose = Pose {
        x: at.x,
        y: at.y,
        theta: 0.0,
    };
    sim.teleport(TeamColor::Yellow, 0, pose)
        .expect("a robot to place");
    sim
}

/// Sends `command` for one control period: a field-frame velocity (turned into the robot
/// frame at the heading now, the heading held at zero) or, for a spin, a turn rate alone.
fn step(sim: &mut Simulator, command: [f64; 3]) {
    let heading = sim.world.robots[0].heading;
    let (v, omega) = if command[2] != 0.0 {
        (Vec2::zeros(), command[2])
    } else {
        (
            vocab::geometry::to_robot_frame(Vec2::new(command[0], command[1]), heading),
            -5.0 * heading,
        )
    };
    let message = TeamCommands {
        frame_number: 0,
        team: 0,
        num_commands: 1,
        commands: vec![RobotCommand {
            id: 0,
            velocity: Twist2d {
                vx: v.x,
                vy: v.y,
                omega,
            },
            ..RobotCommand::default()
        }],
    };
    sim.receive_commands(TeamColor::Yellow, &message);
    sim.advance();
}

/// Time until `done` while `command` is held, s (None: not in 5 s).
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
    let position = |sim: &Simulator| sim.world.robots[0].position;
    let (mut acceleration, mut deceleration) = (f64::INFINITY, f64::INFINITY);
    // The strongest direction too: how much a law with one deceleration for every direction
    // leaves unused (docs/research-log.md, the GP's headroom).
    let (mut best_acceleration, mut best_deceleration) = (0.0f64, 0.0f64);
    for k in 0..24 {
        let angle = (k as f64 * 15.0).to_radians();
        let d = Vec2::new(angle.cos(), angle.sin());
        let full = [
            d.x * robot.limits.max_speed,
            d.y * robot.limits.max_speed,
            0.0,
        ];
        // From rest to 2 m/s, from where there is room to stop again inside the field.
        let mut sim = simulator(&robot, d * -2.8);
        if let Some(t) = time_until(&mut sim, full, |s| speed(s) >= 2.0) {
            acceleration = acceleration.min(2.0 / t);
            best_acceleration = best_acceleration.max(2.0 / t);
        }
        let (v0, from) = (speed(&sim), position(&sim));
        if let Some(t) = time_until(&mut sim, [0.0; 3], |s| speed(s) <= 0.05) {
            let distance = (position(&sim) - from).norm();
            if std::env::var_os("ACHIEVABLE_DEBUG").is_some() {
                eprintln!(
                    "{:5.0} deg: from {v0:.2} m/s, stopped in {t:.2} s over {distance:.2} m",
                    angle.to_degrees()
                );
            }
            let d = v0 * v0 / (2.0 * distance.max(1e-6));
            deceleration = deceleration.min(d);
            best_deceleration = best_deceleration.max(d);
        }
    }
    let mut sim = simulator(&robot, Vec2::zeros());
    let spin = [0.0, 0.0, robot.limits.max_angular_speed];
    let angular = time_until(&mut sim, spin, |s| s.world.robots[0].angular.abs() >= 5.0)
        .map_or(0.0, |t| 5.0 / t);
    println!(
        "achievable: (\n    acceleration: {acceleration:.2},\n    deceleration: {deceleration:.2},\n    angular_acceleration: {angular:.1},\n),"
    );
    println!(
        "(weakest direction of 24; the strongest: acceleration {best_acceleration:.2}, deceleration {best_deceleration:.2}; firmware limits {} m/s^2 up, {} m/s^2 down, {} rad/s^2)",
        robot.limits.max_acceleration,
        robot.limits.max_deceleration,
        robot.limits.max_angular_acceleration
    );
}
