//! The ball (`configs/ball.ron`): its size and how it slides, rolls and bounces.

use serde::{Deserialize, Serialize};

use crate::config_file::{parse_ron, positive, probability, within, FieldError};

/// The ball (`configs/ball.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallConfig {
    pub radius: f64,
    pub mass: f64,
    pub sliding_deceleration: f64,
    pub rolling_deceleration: f64,
    pub roll_speed_ratio: f64,
    pub stop_speed: f64,
    pub restitution_robot: f64,
    pub restitution_wall: f64,
    pub restitution_ground: f64,
}

const BUILTIN_BALL: &str = include_str!("../../configs/ball.ron");

impl BallConfig {
    /// `configs/ball.ron` as compiled in.
    pub fn builtin() -> Result<BallConfig, String> {
        parse_ron(BUILTIN_BALL, "configs/ball.ron (built in)")
    }

    /// A ball file's text, checked; `name` (the file) starts every error.
    pub fn from_ron(name: &str, text: &str) -> Result<BallConfig, String> {
        let ball: BallConfig = parse_ron(text, name)?;
        ball.check().map_err(|e| format!("{name}: {e}"))?;
        Ok(ball)
    }

    /// Every value finite and in its range: radius in (0, 0.5] m, mass in (0, 10] kg, the
    /// decelerations in [0, 100] m/s^2, the stop speed in [0, 10] m/s, the roll speed ratio and
    /// the restitutions in [0, 1]. An error names the field.
    pub fn check(&self) -> Result<(), FieldError> {
        positive("radius", self.radius, 0.5)?;
        positive("mass", self.mass, 10.0)?;
        within(
            "sliding_deceleration",
            self.sliding_deceleration,
            0.0,
            100.0,
        )?;
        within(
            "rolling_deceleration",
            self.rolling_deceleration,
            0.0,
            100.0,
        )?;
        probability("roll_speed_ratio", self.roll_speed_ratio)?;
        within("stop_speed", self.stop_speed, 0.0, 10.0)?;
        probability("restitution_robot", self.restitution_robot)?;
        probability("restitution_wall", self.restitution_wall)?;
        probability("restitution_ground", self.restitution_ground)?;
        Ok(())
    }
}

/// The built-in ball, parsed once.
pub fn builtin() -> &'static BallConfig {
    static BALL: std::sync::OnceLock<BallConfig> = std::sync::OnceLock::new();
    BALL.get_or_init(|| match BallConfig::builtin() {
        Ok(ball) => ball,
        // The file is part of the program; a test proves it parses.
        Err(e) => panic!("{e}"),
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_built_in_ball_parses() {
        let b = super::BallConfig::builtin().expect("parses");
        assert!(b.radius > 0.02 && b.radius < 0.023);
        assert_eq!(b.check(), Ok(()));
    }

    #[test]
    fn every_number_of_the_ball_file_is_checked() {
        // Zero friction, a ball that never stops by itself and dead bounces are physics.
        let allowed: Vec<(&str, &str)> = [
            "sliding_deceleration",
            "rolling_deceleration",
            "roll_speed_ratio",
            "stop_speed",
            "restitution_robot",
            "restitution_wall",
            "restitution_ground",
        ]
        .iter()
        .map(|f| (*f, "0"))
        .collect();
        let wrong = crate::config_file::senseless_values_accepted(
            "ball.ron",
            super::BUILTIN_BALL,
            &allowed,
            |name, text| super::BallConfig::from_ron(name, text).map(|_| ()),
        );
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }
}
