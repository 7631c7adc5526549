//! When a move is done: within a distance and an angle of its target and slower than a speed.
//! The one test every move skill reports `Succeeded` by.

use engine::geometry::{to_field_frame, to_robot_frame, wrap_angle, Pose, Vec2};
use engine::tracker::Estimate;
use vocab::robot::Limits;

/// Tolerances of a settled move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// m.
    pub position: f64,
    /// rad.
    pub angle: f64,
    /// m/s.
    pub speed: f64,
}

impl Default for Tolerances {
    /// 2 cm, 2 degrees, 0.1 m/s (`configs/pd.ron`'s, which the evaluation's "reached" also uses).
    fn default() -> Self {
        Tolerances {
            position: 0.02,
            angle: 0.035,
            speed: 0.1,
        }
    }
}

impl Tolerances {
    /// Whether `robot` has settled on `target`.
    pub fn settled(&self, robot: &Estimate, target: Pose) -> bool {
        (target.position() - robot.pose.position()).norm() < self.position
            && wrap_angle(target.theta - robot.pose.theta).abs() < self.angle
            && robot.velocity.norm() < self.speed
    }
}

/// A command a move may send this frame, in both frames (`vx vy omega`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitedCommand {
    /// What goes to the robot.
    pub robot_frame: [f64; 3],
    /// The same in the field frame: the `last` of the next frame.
    pub field_frame: [f64; 3],
}

/// What turning a command into the robot frame reads of the robot: its firmware's limits, and
/// how long a command takes to take effect.
pub trait CommandSpec {
    fn limits(&self) -> &Limits;
    /// s (`vocab::RobotConfig::command_latency_s`).
    fn latency_s(&self) -> f64;
}

impl CommandSpec for vocab::RobotConfig {
    fn limits(&self) -> &Limits {
        &self.limits
    }
    fn latency_s(&self) -> f64 {
        self.command_latency_s
    }
}

/// The firmware's limits alone: a robot whose latency is not known (none assumed).
impl CommandSpec for Limits {
    fn limits(&self) -> &Limits {
        self
    }
    fn latency_s(&self) -> f64 {
        0.0
    }
}

/// The share of the firmware's ramp a moving command's turn may count on (the rest is margin:
/// the ramp is a hard limit, and a command beyond it turns with the robot).
const RAMP_SHARE: f64 = 0.9;

/// The fastest a command moving at `next` (field frame, m/s) after `last` may turn, rad/s. The
/// firmware ramps its setpoint in the robot's own frame: a command that keeps its course while
/// the robot turns at `omega` turns the other way in the robot frame, a change of `|v| omega`
/// per second on top of the change of the command itself. Beyond the ramp's limit (the
/// deceleration's when the command slows down, as the firmware judges it, the acceleration's
/// otherwise) the setpoint falls behind, the velocity turns with the robot and the path bows
/// off the line: so a fast robot turns slowly and a slow one (at the start and the end of a
/// move) at the full rate.
pub fn turn_limit(last: [f64; 3], next: Vec2, limits: &Limits, dt: f64) -> f64 {
    let before = Vec2::new(last[0], last[1]);
    let ramp = if next.norm() < before.norm() {
        limits.max_deceleration
    } else {
        limits.max_acceleration
    } * RAMP_SHARE;
    let used = (next - before).norm() / dt;
    let left = (ramp * ramp - used * used).max(0.0).sqrt();
    let speed = next.norm().max(before.norm());
    if speed * limits.max_angular_speed <= left {
        limits.max_angular_speed
    } else {
        left / speed
    }
}

/// How fast (m/s^2) a move's field-frame command may change from `last` towards `wanted`:
/// speeding up no faster than `spec`'s achievable acceleration (the robot's weakest direction:
/// a command that outruns the robot leaves its setpoint behind, and a wheeled robot's motors,
/// busy accelerating, have no torque left to stop a turn), slowing down at `otherwise` (the
/// move's own limit; `f64::INFINITY` for none).
pub fn change_rate(last: [f64; 3], wanted: Vec2, spec: &vocab::RobotConfig, otherwise: f64) -> f64 {
    if wanted.norm() > last[0].hypot(last[1]) {
        otherwise.min(spec.achievable.acceleration)
    } else {
        otherwise
    }
}

/// The field-frame command `wanted` as a move sends it after `last` (the field-frame command
/// sent the frame before): approached from `last` by at most `linear` m/s and `angular` rad/s,
/// the turn within [`turn_limit`], and turned into the robot frame at the heading the robot
/// will have when it takes effect (`spec`'s latency and half a control period `dt` on, at the
/// commanded turn rate): the heading of today would leave the velocity lagging the turn. The
/// one conversion every move skill sends through.
pub fn sent_command<S: CommandSpec + ?Sized>(
    robot: &Estimate,
    last: [f64; 3],
    wanted: [f64; 3],
    linear: f64,
    angular: f64,
    spec: &S,
    dt: f64,
) -> LimitedCommand {
    let mut field = crate::pd_move::limit_change(last, wanted, linear, angular);
    let cap = turn_limit(last, Vec2::new(field[0], field[1]), spec.limits(), dt);
    let turn = wanted[2].clamp(-cap, cap);
    // Approached within the angular limit, but never beyond the cap (the firmware ramps a turn
    // rate that falls faster).
    field[2] = (last[2] + (turn - last[2]).clamp(-angular, angular)).clamp(-cap, cap);
    let heading = robot.pose.theta + field[2] * (spec.latency_s() + dt / 2.0);
    let local = to_robot_frame(Vec2::new(field[0], field[1]), heading);
    LimitedCommand {
        robot_frame: [local.x, local.y, field[2]],
        field_frame: field,
    }
}

/// The command a move may send `robot` this frame: `wanted` (robot frame) approached from
/// `last`, the field-frame command sent the frame before (None on a move's first frame: the
/// measured velocity, no faster than `max_speed`), by no more than `spec`'s accelerations over
/// `dt`: speeding up at its achievable acceleration (its weakest direction), slowing down and
/// turning at its firmware's. The change is limited in the field frame: the robot turns under
/// its command, and a change limited in its own frame would let the command swing with the
/// turn, off the robot's course. What `gp_move` sends, and what the training sends while it
/// learns `gp_move`'s policy (`train::field_robot::FieldRobot::drive`, the `policy_trainer`
/// role), so both move under one limit. Not through [`sent_command`]: under its turn limit the
/// policy (shipped or retrained under it) leaves its line by metres on long moves with large
/// turns (docs/measurements.md).
pub fn limited_command(
    robot: &Estimate,
    last: Option<[f64; 3]>,
    wanted: [f64; 3],
    spec: &vocab::RobotConfig,
    max_speed: f64,
    dt: f64,
) -> LimitedCommand {
    let heading = robot.pose.theta;
    let limits = &spec.limits;
    let last = last.unwrap_or_else(|| measured_command(robot, max_speed));
    let to = to_field_frame(Vec2::new(wanted[0], wanted[1]), heading);
    let linear = change_rate(last, to, spec, limits.max_acceleration);
    let field = crate::pd_move::limit_change(
        last,
        [to.x, to.y, wanted[2]],
        linear * dt,
        limits.max_angular_acceleration * dt,
    );
    let local = to_robot_frame(Vec2::new(field[0], field[1]), heading);
    LimitedCommand {
        robot_frame: [local.x, local.y, field[2]],
        field_frame: field,
    }
}

/// What a move taking over `robot` starts from: its measured velocity (field frame, `vx vy
/// omega`), the translation no faster than `max_speed` (an estimate can be far off for a
/// moment, a robot just placed elsewhere, and a move must not start from it).
pub fn measured_command(robot: &engine::tracker::Estimate, max_speed: f64) -> [f64; 3] {
    let mut v = robot.velocity;
    if v.norm() > max_speed {
        v *= max_speed / v.norm();
    }
    [v.x, v.y, robot.angular]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in robot, its firmware at 3 m/s^2 and 60 rad/s^2, its achievable 2 m/s^2.
    fn spec() -> vocab::RobotConfig {
        let mut spec = vocab::robot::builtin().clone();
        spec.limits = Limits {
            max_speed: 3.0,
            max_acceleration: 3.0,
            max_deceleration: 6.0,
            max_angular_speed: 10.0,
            max_angular_acceleration: 60.0,
        };
        spec.achievable.acceleration = 2.0;
        spec
    }

    #[test]
    fn a_limited_command_starts_from_the_measured_velocity_and_steps_in_the_field_frame() {
        // Facing +y, moving at 1 m/s along +x of the field, wanting 2 m/s forward (field +y).
        let robot = Estimate {
            id: 0,
            pose: Pose {
                x: 0.0,
                y: 0.0,
                theta: std::f64::consts::FRAC_PI_2,
            },
            velocity: Vec2::new(1.0, 0.0),
            angular: 0.0,
            visible: true,
        };
        let dt = 0.01;
        let first = limited_command(&robot, None, [2.0, 0.0, 5.0], &spec(), 3.0, dt);
        let f = first.field_frame;
        let step = ((f[0] - 1.0).powi(2) + f[1].powi(2)).sqrt();
        // Speeding up: at the achievable 2 m/s^2, not the firmware's 3.
        assert!((step - 0.02).abs() < 1e-12, "{f:?}");
        assert!((f[2] - 0.6).abs() < 1e-12, "{f:?}");
        // The robot frame is the field frame turned by the heading.
        assert!((first.robot_frame[0] - f[1]).abs() < 1e-12);
        assert!((first.robot_frame[1] + f[0]).abs() < 1e-12);
        // Within one step of the wanted command, it is the wanted command.
        let near = limited_command(
            &robot,
            Some([0.0, 1.99, 5.0]),
            [2.0, 0.0, 5.0],
            &spec(),
            3.0,
            dt,
        );
        assert!((near.field_frame[1] - 2.0).abs() < 1e-12);
        // Slowing down: at the firmware's 3 m/s^2.
        let slower = limited_command(
            &robot,
            Some([1.0, 0.0, 0.0]),
            [0.0, 0.0, 0.0],
            &spec(),
            3.0,
            dt,
        );
        assert!((slower.field_frame[0] - 0.97).abs() < 1e-12, "{slower:?}");
    }
}
