//! The physical world: robots and ball, moved one physics step at a time.

use crate::ball::Ball;
use crate::ball_events::BallEvents;
use crate::config::{BallConfig, RobotConfig, TeamColor};
use crate::contacts::{ball_robot_impulse, ball_walls, resolve_robots};
use crate::geometry::{rotate, Field, RobotShape, Vec2};
use crate::load::SimConfig;
use crate::robot::{Command, Model, Robot};

/// How close (m) the ball must be to the front for the kicker to fire or the dribbler to grip.
const FRONT_REACH: f64 = 0.002;
/// A held ball slips out of the dribbler when the front moves this much faster than the ball, m/s.
const RELEASE_SPEED: f64 = 0.3;

#[derive(Debug, Clone)]
pub struct World {
    pub field: Field,
    pub robot_config: RobotConfig,
    pub ball_config: BallConfig,
    pub model: Model,
    pub shape: RobotShape,
    /// Sorted by team (yellow first), then id.
    pub robots: Vec<Robot>,
    pub ball: Ball,
    /// Index into `robots` of the robot whose dribbler holds the ball, and where on its front.
    pub held: Option<(usize, f64)>,
    /// Touches, kicks, shots and passes.
    pub events: BallEvents,
    pub kicks: u64,
    /// Which half blue defends (set by `line_up`), for telling shots from other kicks.
    pub blue_on_positive_half: bool,
    /// Robot-robot contacts closing faster than `contacts::COLLISION_SPEED`.
    pub collisions: u64,
}

impl World {
    pub fn new(config: &SimConfig, blue_on_positive_half: bool) -> World {
        let field = Field::new(&config.field);
        let mut world = World {
            field,
            robot_config: config.robot.clone(),
            ball_config: config.ball.clone(),
            model: Model::new(config.model, &config.robot, config.physics_step_s),
            shape: RobotShape::new(config.robot.radius, config.robot.front_distance),
            robots: Vec::new(),
            ball: Ball::at_rest(Vec2::zeros(), &config.ball),
            held: None,
            events: BallEvents::default(),
            kicks: 0,
            blue_on_positive_half,
            collisions: 0,
        };
        for (team, count) in [
            (TeamColor::Yellow, config.robots.yellow),
            (TeamColor::Blue, config.robots.blue),
        ] {
            for id in 0..count {
                world.robots.push(Robot::new(team, id, Vec2::zeros(), 0.0));
            }
        }
        world.line_up(blue_on_positive_half);
        world
    }

    /// Puts every robot at rest in its kickoff formation in its own half and the ball at the
    /// centre.
    pub fn line_up(&mut self, blue_on_positive_half: bool) {
        self.blue_on_positive_half = blue_on_positive_half;
        let half_length = self.field.half_length;
        let half_width = self.field.half_width;
        let model = self.model.clone();
        for robot in &mut self.robots {
            let positive = (robot.team == TeamColor::Blue) == blue_on_positive_half;
            let side = if positive { 1.0 } else { -1.0 };
            let (x, y) = formation_spot(robot.id, half_length, half_width);
            let heading = if positive { std::f64::consts::PI } else { 0.0 };
            robot.teleport(Vec2::new(side * x, y), heading, Vec2::zeros(), 0.0, &model);
            robot.command = Command::default();
        }
        self.place_ball(Vec2::zeros());
    }

    /// The ball at rest at `position`, released from any dribbler.
    pub fn place_ball(&mut self, position: Vec2) {
        self.ball = Ball::at_rest(position, &self.ball_config);
        self.held = None;
    }

    pub fn robot_index(&self, team: TeamColor, id: u32) -> Option<usize> {
        self.robots
            .iter()
            .position(|r| r.team == team && r.id == id)
    }

    /// Adds a robot keeping the order (team, id); replaces one with the same team and id.
    pub fn insert_robot(&mut self, robot: Robot) -> usize {
        if let Some(i) = self.robot_index(robot.team, robot.id) {
            self.robots[i] = robot;
            return i;
        }
        let key = (robot.team.index(), robot.id);
        let at = self
            .robots
            .iter()
            .position(|r| (r.team.index(), r.id) > key)
            .unwrap_or(self.robots.len());
        self.robots.insert(at, robot);
        if let Some((holder, y)) = self.held {
            if holder >= at {
                self.held = Some((holder + 1, y));
            }
        }
        at
    }

    pub fn remove_robot(&mut self, index: usize) {
        self.robots.remove(index);
        self.held = match self.held {
            Some((holder, _)) if holder == index => None,
            Some((holder, y)) if holder > index => Some((holder - 1, y)),
            other => other,
        };
    }

    /// Total kinetic energy of robots and ball, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.robots
            .iter()
            .map(|r| r.kinetic_energy(&self.robot_config))
            .sum::<f64>()
            + self.ball.kinetic_energy(&self.ball_config)
    }

    /// One physics step of `dt` at simulation time `time`.
    pub fn step(&mut self, time: f64, dt: f64, command_timeout: f64) {
        for robot in &mut self.robots {
            self.model
                .step(robot, &self.robot_config, time, command_timeout, dt);
        }
        let (_, collisions) =
            resolve_robots(&mut self.robots, &self.field, self.robot_config.radius);
        self.collisions += collisions as u64;
        self.step_ball(time, dt, command_timeout);
    }

    /// The command a robot acts on now: a stale one counts as "stop, kicker and dribbler off".
    fn effective_command(robot: &Robot, time: f64, command_timeout: f64) -> Command {
        if time - robot.command_time <= command_timeout {
            robot.command
        } else {
            Command::default()
        }
    }

    fn step_ball(&mut self, time: f64, dt: f64, command_timeout: f64) {
        let ball_config = self.ball_config.clone();
        if let Some((index, local_y)) = self.held {
            if self.carry_ball(index, local_y, time, dt, command_timeout) {
                ball_walls(&mut self.ball, &self.field, &ball_config);
                return;
            }
            self.held = None;
            let v = self.ball.velocity;
            self.ball.hit(v, &ball_config);
        }
        self.ball.step(&ball_config, dt);
        if self.ball.z - ball_config.radius < self.robot_config.height {
            for index in 0..self.robots.len() {
                self.ball_against_robot(index, time, command_timeout);
            }
        }
        ball_walls(&mut self.ball, &self.field, &ball_config);
    }

    /// The front point of a robot at `local_y` along its flat side, where a held ball sits.
    fn front_point(&self, robot: &Robot, local_y: f64) -> (Vec2, Vec2) {
        let (s, c) = robot.heading.sin_cos();
        let local = Vec2::new(self.shape.front + self.ball_config.radius, local_y);
        let offset = rotate(local, c, s);
        let spin = Vec2::new(-robot.angular * offset.y, robot.angular * offset.x);
        (robot.position + offset, robot.velocity + spin)
    }

    /// Moves a held ball with its robot; false when the grip is lost or released.
    fn carry_ball(
        &mut self,
        index: usize,
        local_y: f64,
        time: f64,
        dt: f64,
        command_timeout: f64,
    ) -> bool {
        let robot = &self.robots[index];
        let command = Self::effective_command(robot, time, command_timeout);
        if command.dribbler <= 0.0 {
            return false;
        }
        if command.kick_speed > 0.0 && time >= robot.kicker_ready_at {
            self.kick(index, command, time);
            return false;
        }
        // The grip is a limited force: the ball's velocity follows the front's by at most the
        // grip acceleration; when the front runs away from it faster than that, it slips out.
        let (position, velocity) = self.front_point(robot, local_y);
        let grip = self.robot_config.dribbler.max_grip_acceleration * command.dribbler.min(1.0);
        let lag = velocity - self.ball.velocity;
        let lag_speed = lag.norm();
        let follow = (grip * dt).min(lag_speed);
        if lag_speed - follow > RELEASE_SPEED {
            return false;
        }
        let ball_velocity = if lag_speed > 0.0 {
            self.ball.velocity + lag * (follow / lag_speed)
        } else {
            velocity
        };
        self.ball.position = position;
        self.ball.velocity = ball_velocity;
        // The dribbler's spin pulls the ball towards the middle of the front.
        self.held = Some((index, local_y * (1.0 - (5.0 * dt).min(1.0))));
        self.events.touched(robot.team, robot.id);
        true
    }

    fn kick(&mut self, index: usize, command: Command, time: f64) {
        let robot = &mut self.robots[index];
        let (s, c) = robot.heading.sin_cos();
        let forward = Vec2::new(c, s);
        let kicker = &self.robot_config.kicker;
        let speed = command.kick_speed.clamp(0.0, kicker.max_speed);
        let (ground, up) = if command.chip {
            let (sa, ca) = kicker.chip_angle_deg.to_radians().sin_cos();
            (speed * ca, speed * sa)
        } else {
            (speed, 0.0)
        };
        let v = robot.velocity + forward * ground;
        self.ball.hit(v, &self.ball_config);
        self.ball.vz = up;
        robot.kicker_ready_at = time + kicker.recharge_s;
        self.kicks += 1;
        let defends_positive = (robot.team == TeamColor::Blue) == self.blue_on_positive_half;
        let attacked_x = if defends_positive {
            -self.field.half_length
        } else {
            self.field.half_length
        };
        let (team, id, from) = (robot.team, robot.id, self.ball.position);
        self.events.kicked(
            team,
            id,
            from,
            v,
            attacked_x,
            self.field.config.goal_width / 2.0,
        );
    }

    fn ball_against_robot(&mut self, index: usize, time: f64, command_timeout: f64) {
        let reach = self.shape.radius + self.ball_config.radius + FRONT_REACH;
        if (self.ball.position - self.robots[index].position).norm_squared() > reach * reach {
            return;
        }
        let (s, c) = self.robots[index].heading_sin_cos();
        let robot = &self.robots[index];
        let Some(contact) = self.shape.contact(
            robot.position,
            c,
            s,
            self.ball.position,
            self.ball_config.radius,
            FRONT_REACH,
        ) else {
            return;
        };
        let command = Self::effective_command(robot, time, command_timeout);
        let at_front = contact.on_front && contact.depth > -FRONT_REACH;
        if at_front && command.kick_speed > 0.0 && time >= robot.kicker_ready_at {
            self.kick(index, command, time);
            return;
        }
        if contact.depth > 0.0 {
            let offset = rotate(contact.local_point, c, s);
            let spin = Vec2::new(-robot.angular * offset.y, robot.angular * offset.x);
            let contact_velocity = robot.velocity + spin;
            let mass = self.robot_config.mass;
            let (team, id) = (robot.team, robot.id);
            ball_robot_impulse(
                &mut self.ball,
                &mut self.robots[index],
                contact.normal,
                contact.depth,
                contact_velocity,
                mass,
                &self.ball_config,
            );
            self.events.touched(team, id);
        }
        if at_front && command.dribbler > 0.0 && self.held.is_none() {
            let robot = &self.robots[index];
            let (_, velocity) = self.front_point(robot, contact.local_point.y);
            let needed = (velocity - self.ball.velocity).norm();
            // The dribbler catches a ball that arrives no faster than it can absorb in 50 ms.
            let grip = self.robot_config.dribbler.max_grip_acceleration * command.dribbler.min(1.0);
            if needed <= grip * 0.05 {
                self.held = Some((index, contact.local_point.y));
                self.events.touched(robot.team, robot.id);
            }
        }
    }
}

/// Kickoff formation in the own half, as distance from the centre line and y: the goalie (id 0)
/// in front of its goal, the others in rows of three.
fn formation_spot(id: u32, half_length: f64, half_width: f64) -> (f64, f64) {
    if id == 0 {
        return (half_length - 0.3, 0.0);
    }
    let k = id - 1;
    let column = (k / 3) as f64;
    let row = (k % 3) as f64 - 1.0;
    let x = (half_length * (0.2 + 0.25 * column)).min(half_length - 0.6);
    // Offset every other column so no two robots stand in one line along x.
    let shift = if (k / 3) % 2 == 1 { 0.25 } else { 0.0 };
    (x, (row * 0.5 + shift) * half_width * 0.75)
}
