//! When a move is done: within a distance and an angle of its target and slower than a speed.
//! The one test every move skill reports `Succeeded` by.

use engine::geometry::{wrap_angle, Pose};
use engine::tracker::Estimate;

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
