//! The rules' numbers (SSL rules, as summarised in `docs/ssl.md`), and the margins the AI keeps
//! inside them. Everything that checks or obeys a rule reads it here.

/// In STOP no robot may move faster than this, m/s.
pub const STOP_MAX_SPEED: f64 = 1.5;
/// In STOP (and for the defending team at a free kick) robots keep this far from the ball, m.
pub const STOP_BALL_DISTANCE: f64 = 0.5;
/// The fastest legal kick, m/s.
pub const MAX_KICK_SPEED: f64 = 6.5;
/// A robot's largest diameter, m.
pub const MAX_ROBOT_DIAMETER: f64 = 0.18;
/// Play without progress (the ball not moving) for this long is stopped and resumed with a
/// force start (the game controller's Division B timeout; Division A: 5 s), s.
pub const NO_PROGRESS_S: f64 = 10.0;
/// The ball moving less than this does not count as progress, m.
pub const NO_PROGRESS_DISTANCE: f64 = 0.05;
/// A ball placed for a restart keeps at least this far from both defense areas (the game
/// controller's), m.
pub const PLACEMENT_AREA_DISTANCE: f64 = 0.7;
/// After HALT every robot must stand within this, s.
pub const HALT_STOP_TIME_S: f64 = 2.0;
/// The grace a team has after STOP to slow down (the game controller's), s: speed checks start
/// after it.
pub const STOP_BRAKING_GRACE_S: f64 = 1.0;

/// What the AI keeps under the STOP speed: a margin for the tracker's noise and the robot's
/// tracking error, m/s.
pub const STOP_SPEED_MARGIN: f64 = 0.1;
/// The speed the AI moves at in STOP, m/s.
pub const STOP_SPEED_KEPT: f64 = STOP_MAX_SPEED - STOP_SPEED_MARGIN;
/// The distance from the ball the AI keeps in STOP (robot centre to ball centre), m.
pub const STOP_BALL_DISTANCE_KEPT: f64 = STOP_BALL_DISTANCE + 0.1;
/// The highest robot id: SSL-Vision's patterns number a team's robots 0-15, so a team fields at
/// most 16 and a vision frame holds at most 32 robots.
pub const MAX_ROBOT_ID: u32 = 15;
