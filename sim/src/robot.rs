//! One simulated robot: its state, its current command and the model that moves it.

use crate::config::{ModelKind, RobotConfig, Team};
use crate::geometry::{wrap_angle, Vec2};
use crate::ideal::IdealModel;
use crate::limiter::{clamp_command, ramp, BodyVelocity};
use crate::wheels::{WheelsModel, WheelsState};

/// What a robot was last told to do.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Command {
    /// Robot frame: forward, left, counter-clockwise.
    pub velocity: BodyVelocity,
    /// m/s; 0 = kicker off.
    pub kick_speed: f64,
    pub chip: bool,
    /// 0..1 of the dribbler's maximum.
    pub dribbler: f64,
}

#[derive(Debug, Clone)]
pub struct Robot {
    pub team: Team,
    pub id: u32,
    pub position: Vec2,
    /// Field frame, wrapped to (-pi, pi].
    pub heading: f64,
    /// Field frame.
    pub velocity: Vec2,
    pub angular: f64,
    /// The limiter's output, which the motors follow.
    pub setpoint: BodyVelocity,
    pub wheels: WheelsState,
    pub command: Command,
    /// Simulation time the command was received; older than the command timeout means brake.
    pub command_time: f64,
    /// The kicker can fire again from this time.
    pub kicker_ready_at: f64,
}

impl Robot {
    pub fn new(team: Team, id: u32, position: Vec2, heading: f64) -> Robot {
        Robot {
            team,
            id,
            position,
            heading: wrap_angle(heading),
            velocity: Vec2::zeros(),
            angular: 0.0,
            setpoint: [0.0; 3],
            wheels: WheelsState::default(),
            command: Command::default(),
            command_time: f64::NEG_INFINITY,
            kicker_ready_at: 0.0,
        }
    }

    /// Velocity in the robot frame.
    pub fn body_velocity(&self) -> BodyVelocity {
        let (s, c) = self.heading.sin_cos();
        let v = self.velocity;
        [c * v.x + s * v.y, -s * v.x + c * v.y, self.angular]
    }

    pub fn kinetic_energy(&self, config: &RobotConfig) -> f64 {
        0.5 * config.mass * self.velocity.norm_squared()
            + 0.5 * config.inertia * self.angular * self.angular
    }

    /// Puts the robot at a pose with a velocity, its motors in step with it.
    pub fn teleport(
        &mut self,
        position: Vec2,
        heading: f64,
        velocity: Vec2,
        angular: f64,
        model: &Model,
    ) {
        self.position = position;
        self.heading = wrap_angle(heading);
        self.velocity = velocity;
        self.angular = angular;
        self.setpoint = self.body_velocity();
        self.wheels = WheelsState::default();
        if let Model::Wheels(w) = model {
            self.wheels.wheel_speed = w.wheel_speeds_for(self.setpoint);
            self.wheels.last_target = self.wheels.wheel_speed;
        }
    }
}

/// The robot model of a run.
#[derive(Debug, Clone)]
pub enum Model {
    Ideal(IdealModel),
    Wheels(Box<WheelsModel>),
}

impl Model {
    pub fn new(kind: ModelKind, robot: &RobotConfig, dt: f64) -> Model {
        match kind {
            ModelKind::Ideal => Model::Ideal(IdealModel::new(&robot.ideal, dt)),
            ModelKind::Wheels => Model::Wheels(Box::new(WheelsModel::new(robot))),
        }
    }

    /// One physics step of one robot: the limiter, then the model. A command older than
    /// `command_timeout` counts as "stop".
    pub fn step(
        &self,
        robot: &mut Robot,
        config: &RobotConfig,
        time: f64,
        command_timeout: f64,
        dt: f64,
    ) {
        let fresh = time - robot.command_time <= command_timeout;
        let wanted = if fresh {
            clamp_command(robot.command.velocity, &config.limits)
        } else {
            [0.0; 3]
        };
        ramp(&mut robot.setpoint, wanted, &config.limits, dt);
        let setpoint = robot.setpoint;
        let Robot {
            position,
            heading,
            velocity,
            angular,
            wheels,
            ..
        } = robot;
        match self {
            Model::Ideal(m) => m.step(setpoint, position, heading, velocity, angular, dt),
            Model::Wheels(m) => m.step(wheels, setpoint, position, heading, velocity, angular, dt),
        }
        robot.heading = wrap_angle(robot.heading);
    }
}
