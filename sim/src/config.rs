//! The simulator's configuration: field, robot, ball, realism profiles and the run itself, all
//! RON. Every struct refuses unknown fields so a misspelt setting is an error, not a default.

use serde::{Deserialize, Serialize};

pub use vocab::ball::BallConfig;
pub use vocab::robot::{
    DribblerConfig, IdealConfig, KickerConfig, Limits, RobotConfig, WheelsConfig,
};
pub use vocab::FieldConfig;
pub use vocab::TeamColor;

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

impl ModelKind {
    pub const ALL: [ModelKind; 2] = [ModelKind::Ideal, ModelKind::Wheels];

    /// The name configs and command lines use.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Ideal => "ideal",
            ModelKind::Wheels => "wheels",
        }
    }
}

impl std::str::FromStr for ModelKind {
    type Err = String;
    fn from_str(name: &str) -> Result<ModelKind, String> {
        ModelKind::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("unknown robot model {name:?} (ideal or wheels)"))
    }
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
    pub first_kickoff: TeamColor,
    pub blue_on_positive_half: bool,
    /// The team that takes a free kick places the ball itself when it lies further than the
    /// rules' tolerance from the spot (BALL_PLACEMENT, judged as the rules do); the simulator
    /// places it when the team cannot or fails. Off: the simulator places every ball. On unless
    /// a config says otherwise.
    #[serde(default = "team_placement_default")]
    pub team_placement: bool,
}

fn team_placement_default() -> bool {
    true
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
