//! Helpers shared by the simulator's scenario tests.
#![allow(dead_code)]

use msgs::stp::{Pose2d, RobotTeleport, SimControl, Twist2d};
use sim::geometry::Vec2;
use sim::robot::Command;
use sim::{ModelKind, SimConfig, Simulator, TeamColor};

/// The built-in config with `model`, the given robot counts, referee off, realism none.
pub fn config(model: ModelKind, yellow: u32, blue: u32) -> SimConfig {
    let mut config = SimConfig::builtin().expect("built-in config");
    config.model = model;
    config.robots.yellow = yellow;
    config.robots.blue = blue;
    config.referee.enabled = false;
    config
}

pub fn simulator(model: ModelKind, yellow: u32, blue: u32) -> Simulator {
    Simulator::new(config(model, yellow, blue))
}

pub fn teleport(team: TeamColor, id: i32, x: f64, y: f64, theta: f64) -> RobotTeleport {
    RobotTeleport {
        team: team.index() as i8,
        id,
        present: true,
        pose: Pose2d { x, y, theta },
        velocity: Twist2d::default(),
    }
}

/// Puts one robot at a pose, at rest.
pub fn place(sim: &mut Simulator, team: TeamColor, id: u32, x: f64, y: f64, theta: f64) {
    let control = SimControl {
        num_teleports: 1,
        teleports: vec![teleport(team, id as i32, x, y, theta)],
        ..SimControl::default()
    };
    sim.apply_control(&control)
        .expect("teleport inside the field");
}

pub fn drive(velocity: [f64; 3]) -> Command {
    Command {
        velocity,
        ..Command::default()
    }
}

/// Runs `periods` control periods, renewing `command` for the robot every period.
pub fn run_with(sim: &mut Simulator, team: TeamColor, id: u32, command: Command, periods: usize) {
    for _ in 0..periods {
        sim.set_command(team, id, command);
        sim.advance();
    }
}

pub fn robot(sim: &Simulator, team: TeamColor, id: u32) -> &sim::robot::Robot {
    let i = sim.world.robot_index(team, id).expect("robot on the field");
    &sim.world.robots[i]
}

pub fn speed(v: Vec2) -> f64 {
    v.norm()
}
