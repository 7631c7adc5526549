//! The simulation protocol's robot control read into `team_commands`: local velocities, kick
//! speed (a kick angle above zero is a chip), dribbler rpm as a fraction of the robot spec's top
//! speed. What the simulator does not support (wheel or global velocities, a robot id past the
//! league's, a number that is not finite) is left out and answered with an error naming it.

use msgs::stp::{RobotCommand as StpCommand, TeamCommands, Twist2d};
use ssl_proto::simulation::{robot_move_command, RobotControl, RobotControlResponse};
use vocab::rules::MAX_ROBOT_ID;
use vocab::{RobotConfig, TeamColor};

use crate::serve::simulator_error as error;

/// `control` from `team` as the team's commands for frame `frame_number`, and the response.
pub fn team_commands(
    control: &RobotControl,
    team: TeamColor,
    frame_number: i64,
    robot: &RobotConfig,
) -> (TeamCommands, RobotControlResponse) {
    let mut errors = Vec::new();
    let mut commands = Vec::new();
    for c in &control.robot_commands {
        if c.id > MAX_ROBOT_ID {
            errors.push(error(
                "INVALID_ROBOT_ID",
                format!("robot {}: ids are 0-{MAX_ROBOT_ID}", c.id),
            ));
            continue;
        }
        let velocity = match c.move_command.as_ref().and_then(|m| m.command) {
            Some(robot_move_command::Command::LocalVelocity(v)) => [v.forward, v.left, v.angular],
            Some(robot_move_command::Command::WheelVelocity(_)) => {
                errors.push(error(
                    "UNSUPPORTED_MOVE_COMMAND",
                    format!(
                        "robot {}: wheel velocities are not supported; send local_velocity",
                        c.id
                    ),
                ));
                continue;
            }
            Some(robot_move_command::Command::GlobalVelocity(_)) => {
                errors.push(error(
                    "UNSUPPORTED_MOVE_COMMAND",
                    format!(
                        "robot {}: global velocities are not supported; send local_velocity",
                        c.id
                    ),
                ));
                continue;
            }
            None => [0.0; 3],
        };
        let kick = c.kick_speed.unwrap_or(0.0);
        let angle = c.kick_angle.unwrap_or(0.0);
        let dribbler = c.dribbler_speed.unwrap_or(0.0);
        let numbers = [velocity[0], velocity[1], velocity[2], kick, angle, dribbler];
        if !numbers.iter().all(|v| v.is_finite()) {
            errors.push(error(
                "INVALID_VALUE",
                format!("robot {}: a number that is not finite", c.id),
            ));
            continue;
        }
        commands.push(StpCommand {
            id: c.id as i32,
            velocity: Twist2d {
                vx: velocity[0].into(),
                vy: velocity[1].into(),
                omega: velocity[2].into(),
            },
            kick_speed: kick.max(0.0),
            chip: angle > 0.0,
            dribbler: (f64::from(dribbler) / robot.dribbler.max_rpm).clamp(0.0, 1.0) as f32,
        });
    }
    (
        TeamCommands {
            frame_number,
            team: team.wire(),
            num_commands: commands.len() as i32,
            commands,
        },
        RobotControlResponse {
            errors,
            feedback: Vec::new(),
        },
    )
}
