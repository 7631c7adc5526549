//! The simulator's configuration: field, robot, ball, realism profiles and the run itself, all
//! RON. Every struct refuses unknown fields so a misspelt setting is an error, not a default.

use serde::{Deserialize, Serialize};

pub use field::FieldConfig;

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

/// How far vision and commands are from the truth (`configs/realism/*.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealismProfile {
    /// Camera captures per second; 0 captures afresh for every frame.
    pub camera_rate_hz: f64,
    pub vision_delay_s: f64,
    pub command_delay_s: f64,
    pub command_loss_probability: f64,
    pub position_noise_m: f64,
    pub angle_noise_rad: f64,
    pub velocity_noise_mps: f64,
    pub ball_noise_m: f64,
    pub robot_miss_probability: f64,
    pub ball_miss_probability: f64,
}

/// Which robot model a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The paper's simulation, eqs. 21-23.
    Ideal,
    /// Four wheels with motors and friction.
    Wheels,
}

/// How the node advances time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepMode {
    /// One control period when every active team has answered the frame (or after a timeout).
    Lockstep,
    /// On the wall clock.
    Realtime,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Team {
    Yellow,
    Blue,
}

impl Team {
    pub const BOTH: [Team; 2] = [Team::Yellow, Team::Blue];

    /// The wire value (`vision_frame.TEAM_YELLOW` / `TEAM_BLUE`), also the index into per-team arrays.
    pub fn index(self) -> usize {
        match self {
            Team::Yellow => 0,
            Team::Blue => 1,
        }
    }

    pub fn from_wire(team: i8) -> Option<Team> {
        match team {
            0 => Some(Team::Yellow),
            1 => Some(Team::Blue),
            _ => None,
        }
    }

    pub fn other(self) -> Team {
        match self {
            Team::Yellow => Team::Blue,
            Team::Blue => Team::Yellow,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Team::Yellow => "yellow",
            Team::Blue => "blue",
        }
    }
}

impl std::str::FromStr for Team {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "yellow" => Ok(Team::Yellow),
            "blue" => Ok(Team::Blue),
            other => Err(format!("unknown team {other:?} (yellow or blue)")),
        }
    }
}

/// Robots on the field at the start, per team.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotCounts {
    pub yellow: u32,
    pub blue: u32,
}

/// The automatic game controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefereeConfig {
    /// Off: the game stays in FORCE_START and nothing is refereed (training, skill tests).
    pub enabled: bool,
    pub half_duration_s: f64,
    pub half_time_s: f64,
    /// STOP before every kickoff and free kick; the simulator places the ball at its end.
    pub stop_s: f64,
    /// PREPARE_KICKOFF before NORMAL_START.
    pub prepare_kickoff_s: f64,
    /// A kick not taken by then is forced (FORCE_START).
    pub free_kick_timeout_s: f64,
    pub first_kickoff: Team,
    pub blue_on_positive_half: bool,
}

/// A whole run as written in `configs/sim.ron`; file names are relative to that file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimFile {
    pub field: String,
    pub robot: String,
    pub ball: String,
    pub realism: String,
    pub realism_dir: String,
    pub model: ModelKind,
    pub physics_step_s: f64,
    pub control_period_s: f64,
    pub mode: StepMode,
    pub lockstep_timeout_s: f64,
    pub command_timeout_s: f64,
    pub robots: RobotCounts,
    pub referee: RefereeConfig,
    pub seed: u64,
}
