//! The simulation protocol's simulator command (port 10300) read into a `SIM_CONTROL` request.
//!
//! Supported: teleporting the ball and robots (adding and removing robots), pausing
//! (`simulation_speed` 0), resuming at a speed (1: real time), and the vision port. Everything else is answered
//! with an error naming the field, as the protocol asks, and the rest of the command still
//! applies. The protocol reads an unset field as "unchanged": the server fills it from the
//! newest frame the cameras saw, so a ball or robot the cameras do not see cannot be moved
//! without a position.

use msgs::stp::{Pose2d, RobotTeleport, SimControl, Twist2d, VisionFrame};
use ssl_proto::referee_map::team_from_wire;
use ssl_proto::simulation::{
    SimulatorCommand, SimulatorConfig, SimulatorError, TeleportBall, TeleportRobot,
};
use vocab::TeamColor;

use crate::serve::simulator_error as error;

/// What a simulator command asks, as far as the simulator can do it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimulatorRequest {
    /// The request for `SIM_CONTROL`, when there is anything to ask of the simulator.
    pub control: Option<SimControl>,
    /// The port to send vision to from now on.
    pub vision_port: Option<u16>,
    /// One per field that is not supported or cannot be done.
    pub errors: Vec<SimulatorError>,
}

/// `command` as a request with id `request_id`; `seen` is the newest frame the cameras sent.
pub fn simulator_request(
    command: &SimulatorCommand,
    seen: Option<&VisionFrame>,
    request_id: i64,
) -> SimulatorRequest {
    let mut request = SimulatorRequest::default();
    let mut control = SimControl {
        request_id,
        ..Default::default()
    };
    let mut asks = false;
    if let Some(c) = &command.control {
        if let Some(ball) = &c.teleport_ball {
            if let Some((position, velocity)) = ball_teleport(ball, seen, &mut request.errors) {
                control.teleport_ball = true;
                control.ball_position = position;
                control.ball_velocity = velocity;
                asks = true;
            }
        }
        for robot in &c.teleport_robot {
            if let Some(teleport) = robot_teleport(robot, seen, &mut request.errors) {
                control.teleports.push(teleport);
            }
        }
        control.num_teleports = control.teleports.len() as i32;
        asks |= !control.teleports.is_empty();
        if let Some(speed) = c.simulation_speed {
            let speed = f64::from(speed);
            if speed == 0.0 {
                control.pause = SimControl::PAUSE;
                asks = true;
            } else if vocab::SIM_SPEED_RANGE.contains(&speed) {
                control.pause = SimControl::RESUME;
                control.realtime_speed = speed;
                asks = true;
            } else {
                request.errors.push(error(
                    "UNSUPPORTED_SIMULATION_SPEED",
                    format!(
                        "simulation_speed {speed}: 0 (pause) or a speed in [0.01, 100] (1: real time)"
                    ),
                ));
            }
        }
    }
    if let Some(config) = &command.config {
        request.vision_port = vision_port(config, &mut request.errors);
    }
    request.control = asks.then_some(control);
    request
}

fn finite(values: &[f32]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn ball_teleport(
    ball: &TeleportBall,
    seen: Option<&VisionFrame>,
    errors: &mut Vec<SimulatorError>,
) -> Option<([f64; 3], [f64; 3])> {
    if ball.teleport_safely() {
        errors.push(error(
            "UNSUPPORTED_TELEPORT_SAFELY",
            "teleport_ball.teleport_safely: the ball is put exactly where asked",
        ));
    }
    if ball.by_force() {
        errors.push(error(
            "UNSUPPORTED_BY_FORCE",
            "teleport_ball.by_force: teleports are immediate",
        ));
    }
    let asked = [ball.x, ball.y, ball.z, ball.vx, ball.vy, ball.vz];
    if !finite(&asked.iter().flatten().copied().collect::<Vec<_>>()) {
        errors.push(error(
            "INVALID_VALUE",
            "teleport_ball: a number that is not finite",
        ));
        return None;
    }
    let seen_ball = seen.filter(|f| f.ball_visible);
    let now = |k: usize| -> Option<f64> {
        let f = seen_ball?;
        Some(if k < 3 {
            f.ball_position[k]
        } else {
            f.ball_velocity[k - 3]
        })
    };
    let mut state = [0.0; 6];
    for (k, value) in asked.iter().enumerate() {
        state[k] = match (value, now(k)) {
            (Some(v), _) => f64::from(*v),
            (None, Some(v)) => v,
            // Height and speed of a ball nobody sees: at rest on the floor.
            (None, None) if k >= 2 => 0.0,
            (None, None) => {
                errors.push(error(
                    "BALL_NOT_SEEN",
                    "teleport_ball: x and y are needed while the cameras do not see the ball",
                ));
                return None;
            }
        };
    }
    Some((
        [state[0], state[1], state[2]],
        [state[3], state[4], state[5]],
    ))
}

fn robot_teleport(
    robot: &TeleportRobot,
    seen: Option<&VisionFrame>,
    errors: &mut Vec<SimulatorError>,
) -> Option<RobotTeleport> {
    let Some(team) = team_from_wire(robot.id.team.unwrap_or(0)) else {
        errors.push(error(
            "INVALID_ROBOT_ID",
            "teleport_robot.id.team: yellow or blue",
        ));
        return None;
    };
    let id = robot.id.id.unwrap_or(u32::MAX);
    if id > vocab::rules::MAX_ROBOT_ID {
        errors.push(error(
            "INVALID_ROBOT_ID",
            format!(
                "teleport_robot.id.id {id}: ids are 0-{}",
                vocab::rules::MAX_ROBOT_ID
            ),
        ));
        return None;
    }
    let name = format!("teleport_robot {} {id}", team.name());
    if robot.by_force() {
        errors.push(error(
            "UNSUPPORTED_BY_FORCE",
            format!("{name}: by_force: teleports are immediate"),
        ));
    }
    let values = [
        robot.x,
        robot.y,
        robot.orientation,
        robot.v_x,
        robot.v_y,
        robot.v_angular,
    ];
    if !finite(&values.iter().flatten().copied().collect::<Vec<_>>()) {
        errors.push(error(
            "INVALID_VALUE",
            format!("{name}: a number that is not finite"),
        ));
        return None;
    }
    let present = robot.present.unwrap_or(true);
    let mut teleport = RobotTeleport {
        team: team.wire(),
        id: id as i32,
        present,
        ..Default::default()
    };
    if !present {
        return Some(teleport);
    }
    let now = seen.and_then(|f| {
        f.robots
            .iter()
            .find(|r| r.visible && r.id == id as i32 && TeamColor::from_wire(r.team) == Some(team))
    });
    let pose = match (robot.x, robot.y, now) {
        (Some(x), Some(y), _) => Pose2d {
            x: x.into(),
            y: y.into(),
            theta: robot
                .orientation
                .map(f64::from)
                .or(now.map(|r| r.pose.theta))
                .unwrap_or(0.0),
        },
        (x, y, Some(r)) => Pose2d {
            x: x.map_or(r.pose.x, f64::from),
            y: y.map_or(r.pose.y, f64::from),
            theta: robot.orientation.map_or(r.pose.theta, f64::from),
        },
        _ => {
            errors.push(error(
                "ROBOT_NOT_SEEN",
                format!("{name}: x and y are needed while the cameras do not see it"),
            ));
            return None;
        }
    };
    teleport.pose = pose;
    // The protocol's default velocity is zero, not "unchanged".
    teleport.velocity = Twist2d {
        vx: robot.v_x().into(),
        vy: robot.v_y().into(),
        omega: robot.v_angular().into(),
    };
    Some(teleport)
}

fn vision_port(config: &SimulatorConfig, errors: &mut Vec<SimulatorError>) -> Option<u16> {
    if config.geometry.is_some() {
        errors.push(error(
            "UNSUPPORTED_CONFIG_GEOMETRY",
            "config.geometry: the field comes from the simulator's config file (stp sim --config)",
        ));
    }
    if !config.robot_specs.is_empty() {
        errors.push(error(
            "UNSUPPORTED_CONFIG_ROBOT_SPECS",
            "config.robot_specs: robots come from the simulator's config file (stp sim --config)",
        ));
    }
    if config.realism_config.is_some() {
        errors.push(error(
            "UNSUPPORTED_CONFIG_REALISM",
            "config.realism_config: choose a realism profile with stp sim --realism",
        ));
    }
    let port = config.vision_port?;
    match u16::try_from(port) {
        Ok(port) if port > 0 => Some(port),
        _ => {
            errors.push(error(
                "INVALID_VALUE",
                format!("config.vision_port {port}: a UDP port is 1-65535"),
            ));
            None
        }
    }
}
