//! One simulated robot: its state, its current command and the model that moves it.

use crate::config::{ModelKind, RobotConfig, TeamColor};
use crate::geometry::{small_angle_sin_cos, wrap_angle, Vec2};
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

/// The sine and cosine of a heading, carried along with it: each step composes them with the
/// (small) turn instead of calling libm, which was a tenth of the physics time. Recomputed from
/// the heading when the heading was set from outside, and every few thousand steps so rounding
/// cannot build up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingTrig {
    heading: f64,
    sin: f64,
    cos: f64,
    steps: u32,
}

const TRIG_REFRESH_STEPS: u32 = 4096;

impl HeadingTrig {
    pub fn of(heading: f64) -> HeadingTrig {
        let (sin, cos) = heading.sin_cos();
        HeadingTrig {
            heading,
            sin,
            cos,
            steps: 0,
        }
    }

    /// `(sin, cos)` of `heading`.
    pub fn get(&mut self, heading: f64) -> (f64, f64) {
        if self.heading.to_bits() != heading.to_bits() {
            *self = HeadingTrig::of(heading);
        }
        (self.sin, self.cos)
    }

    /// The heading turned by `turn` and is now `heading`.
    fn turned(&mut self, turn: f64, heading: f64) {
        if self.steps >= TRIG_REFRESH_STEPS {
            *self = HeadingTrig::of(heading);
            return;
        }
        let (s, c) = small_angle_sin_cos(turn);
        let (sin, cos) = (self.sin * c + self.cos * s, self.cos * c - self.sin * s);
        *self = HeadingTrig {
            heading,
            sin,
            cos,
            steps: self.steps + 1,
        };
    }
}

#[derive(Debug, Clone)]
pub struct Robot {
    pub team: TeamColor,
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
    trig: HeadingTrig,
}

impl Robot {
    pub fn new(team: TeamColor, id: u32, position: Vec2, heading: f64) -> Robot {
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
            trig: HeadingTrig::of(wrap_angle(heading)),
        }
    }

    /// `(sin, cos)` of the heading.
    pub fn heading_sin_cos(&mut self) -> (f64, f64) {
        self.trig.get(self.heading)
    }

    /// Velocity in the robot frame.
    pub fn body_velocity(&self) -> BodyVelocity {
        let (s, c) = if self.trig.heading.to_bits() == self.heading.to_bits() {
            (self.trig.sin, self.trig.cos)
        } else {
            self.heading.sin_cos()
        };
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
            ModelKind::Wheels => Model::Wheels(Box::new(WheelsModel::new(robot, dt))),
        }
    }

    /// One physics step of one robot: the limiter, then the model. A command older than
    /// `command_timeout` is the firmware's stop, as on real SSL robots when their radio goes
    /// quiet: braking at once at the firmware's deceleration limit (`limits.max_deceleration`,
    /// above what the carpet gives, so the wheels brake as hard as traction allows). A setpoint
    /// dropped to zero without the ramp was tried: it stopped no sooner, and a robot left at
    /// 2.7 m/s spun up to 3.1 rad/s while braking.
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
        let trig = robot.heading_sin_cos();
        let before = robot.heading;
        let Robot {
            position,
            heading,
            velocity,
            angular,
            wheels,
            ..
        } = robot;
        match self {
            Model::Ideal(m) => m.step(setpoint, position, heading, trig, velocity, angular, dt),
            Model::Wheels(m) => m.step(
                wheels, setpoint, position, heading, trig, velocity, angular, dt,
            ),
        }
        let turn = robot.heading - before;
        robot.heading = wrap_angle(robot.heading);
        robot.trig.turned(turn, robot.heading);
    }
}
