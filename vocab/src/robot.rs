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

    /// A robot file's text, checked; `name` (the file) starts every error.
    pub fn from_ron(name: &str, text: &str) -> Result<RobotConfig, String> {
        let robot: RobotConfig = ron::from_str(text).map_err(|e| format!("{name}:{e}"))?;
        robot
            .check()
            .map_err(|(field, message)| format!("{name}: {field}: {message}"))?;
        Ok(robot)
    }

    /// The values without which neither the physics nor a plan means anything: sizes, masses
    /// and limits positive and finite, the front inside the radius, the damping shares in
    /// (0, 1], the chip angle between 0 and 90 degrees. An error names the field.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let l = &self.limits;
        let positive = [
            ("radius", self.radius),
            ("height", self.height),
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("limits.max_speed", l.max_speed),
            ("limits.max_acceleration", l.max_acceleration),
            ("limits.max_deceleration", l.max_deceleration),
            ("limits.max_angular_speed", l.max_angular_speed),
            (
                "limits.max_angular_acceleration",
                l.max_angular_acceleration,
            ),
            ("wheels.radius", self.wheels.radius),
            ("wheels.inertia", self.wheels.inertia),
            ("wheels.no_load_speed", self.wheels.no_load_speed),
            ("kicker.max_speed", self.kicker.max_speed),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err((name, format!("must be positive, is {value}")));
            }
        }
        let (front, radius) = (self.front_distance, self.radius);
        if !(front > 0.0 && front < radius) {
            return Err((
                "front_distance",
                format!("must lie between 0 and the radius {radius}, is {front}"),
            ));
        }
        let damping = self.ideal.damping;
        for (axis, k) in [("x", damping.0), ("y", damping.1), ("theta", damping.2)] {
            if !(k > 0.0 && k <= 1.0) {
                return Err((
                    "ideal.damping",
                    format!("{axis}: must lie in (0, 1], is {k}"),
                ));
            }
        }
        let chip = self.kicker.chip_angle_deg;
        if !(chip > 0.0 && chip < 90.0) {
            return Err((
                "kicker.chip_angle_deg",
                format!("must lie between 0 and 90, is {chip}"),
            ));
        }
        Ok(())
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
        assert_eq!(r.check(), Ok(()));
    }

    #[test]
    fn a_robot_file_with_a_senseless_value_is_refused_naming_file_and_field() {
        let text = include_str!("../../configs/robot.ron");
        for (from, to, field) in [
            ("max_speed: 3.0", "max_speed: -3.0", "limits.max_speed"),
            (
                "chip_angle_deg: 45.0",
                "chip_angle_deg: 95.0",
                "kicker.chip_angle_deg",
            ),
            (
                "front_distance: 0.073",
                "front_distance: 0.5",
                "front_distance",
            ),
        ] {
            assert!(text.contains(from), "{from}");
            let e = super::RobotConfig::from_ron("mine.ron", &text.replace(from, to))
                .expect_err("refused");
            assert!(e.starts_with("mine.ron: ") && e.contains(field), "{e}");
        }
        let e = super::RobotConfig::from_ron("mine.ron", "(radius: 0.09)").expect_err("short");
        assert!(e.starts_with("mine.ron:1:"), "{e}");
    }
}
