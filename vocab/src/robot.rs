//! One robot (`configs/robot.ron`): its shape, the limits its firmware enforces, its kicker and
//! dribbler, and the two models the simulator drives it with. The AI reads the same file: its
//! trajectories, assignment and ball skills use these numbers, not copies.

use serde::{Deserialize, Serialize};

/// Speed and acceleration limits the robot's firmware enforces on every command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    pub max_speed: f64,
    pub max_acceleration: f64,
    pub max_deceleration: f64,
    pub max_angular_speed: f64,
    pub max_angular_acceleration: f64,
}

/// The paper's simulated robot (eq. 21).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdealConfig {
    /// Share of the velocity error removed per `damping_period_s`, for x, y and theta.
    pub damping: (f64, f64, f64),
    pub damping_period_s: f64,
}

/// The four-wheel base with motors and wheel-carpet friction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsConfig {
    pub angles_deg: [f64; 4],
    pub radius: f64,
    pub distance: f64,
    pub inertia: f64,
    pub no_load_speed: f64,
    pub stall_torque: f64,
    pub max_torque: f64,
    pub velocity_gain: f64,
    pub integral_gain: f64,
    pub feedforward_inertia: f64,
    pub friction: f64,
    pub viscous: f64,
    pub roller_viscous: f64,
    pub center_of_mass_height: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KickerConfig {
    pub max_speed: f64,
    pub chip_angle_deg: f64,
    pub recharge_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DribblerConfig {
    pub max_grip_acceleration: f64,
}

/// One robot (`configs/robot.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    pub radius: f64,
    pub height: f64,
    pub front_distance: f64,
    pub mass: f64,
    pub inertia: f64,
    pub limits: Limits,
    pub ideal: IdealConfig,
    pub wheels: WheelsConfig,
    pub kicker: KickerConfig,
    pub dribbler: DribblerConfig,
}

const BUILTIN_ROBOT: &str = include_str!("../../configs/robot.ron");

impl RobotConfig {
    /// `configs/robot.ron` as compiled in (a test checks it parses).
    pub fn builtin() -> Result<RobotConfig, String> {
        ron::from_str(BUILTIN_ROBOT).map_err(|e| format!("configs/robot.ron (built in):{e}"))
    }

    /// Centre of the robot to the centre of a ball of `ball_radius` touching its front, m.
    pub fn front_to_ball(&self, ball_radius: f64) -> f64 {
        self.front_distance + ball_radius
    }
}

/// The built-in robot, parsed once (what skills and the world model read when not given
/// another robot).
pub fn builtin() -> &'static RobotConfig {
    static ROBOT: std::sync::OnceLock<RobotConfig> = std::sync::OnceLock::new();
    ROBOT.get_or_init(|| match RobotConfig::builtin() {
        Ok(robot) => robot,
        // The file is part of the program; a test proves it parses.
        Err(e) => panic!("{e}"),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_built_in_robot_parses() {
        let r = super::RobotConfig::builtin().expect("parses");
        assert_eq!(r.limits.max_speed, 3.0);
        assert!(r.front_distance < r.radius);
    }
}
