//! The shared vocabulary of the simulator and the AI: one place for every fact both use. Team
//! colour; the referee's commands with what each means for each team (one table); geometry (SI
//! units, field frame with the origin at the centre and x along the long axis, robot frame x
//! forward, angles counter-clockwise in (-pi, pi]); the field and its predicates; the robot
//! (`configs/robot.ron`) and the ball (`configs/ball.ron`); the rules' numbers; and the
//! rate limit of repeated warnings both log through.

pub mod ball;
pub mod config_file;
pub mod field;
pub mod geometry;
pub mod log_gate;
pub mod referee;
pub mod robot;
pub mod rules;
pub mod stage;
pub mod team;

pub use ball::BallConfig;
pub use config_file::read_config_file;
pub use field::FieldConfig;
pub use geometry::{to_field_frame, to_robot_frame, wrap_angle, Pose, Vec2};
pub use referee::{GameState, RefereeCommand};
pub use robot::RobotConfig;
pub use stage::Stage;
pub use team::TeamColor;

/// The real-time speeds a simulator runs at, simulated seconds per wall second (1: real time);
/// `stp sim --speed`, `SIM_CONTROL` and the simulation protocol's `simulation_speed` all read it.
pub const SIM_SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.01..=100.0;
