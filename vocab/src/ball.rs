//! The ball (`configs/ball.ron`): its size and how it slides, rolls and bounces.

use serde::{Deserialize, Serialize};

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
        ron::from_str(BUILTIN_BALL).map_err(|e| format!("configs/ball.ron (built in):{e}"))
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
    }
}
