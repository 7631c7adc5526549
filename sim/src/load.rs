//! Loading and checking configuration files. Errors name the file and, for syntax errors, the
//! line and column; the built-in copies are the files of `configs/` compiled into the binary.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::config::{
    BallConfig, FieldConfig, ModelKind, RealismProfile, RefereeConfig, RobotConfig, RobotCounts,
    SimFile, StepMode,
};

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}:{detail}")]
    Parse { path: String, detail: String },
    #[error("{path}: {field}: {message}")]
    Invalid {
        path: String,
        field: String,
        message: String,
    },
    #[error("unknown realism profile {name:?} (known: {known})")]
    UnknownRealism { name: String, known: String },
}

const BUILTIN_SIM: &str = include_str!("../../configs/sim.ron");
const BUILTIN_FIELD_B: &str = include_str!("../../configs/field_div_b.ron");
const BUILTIN_FIELD_A: &str = include_str!("../../configs/field_div_a.ron");
const BUILTIN_ROBOT: &str = include_str!("../../configs/robot.ron");
const BUILTIN_BALL: &str = include_str!("../../configs/ball.ron");
const BUILTIN_REALISM: [(&str, &str); 2] = [
    ("none", include_str!("../../configs/realism/none.ron")),
    (
        "realistic",
        include_str!("../../configs/realism/realistic.ron"),
    ),
];

/// A parsed RON document of type `T`; `origin` names it in errors.
pub fn parse_ron<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, ConfigError> {
    ron::from_str(text).map_err(|e| ConfigError::Parse {
        path: origin.to_string(),
        detail: e.to_string(),
    })
}

/// Reads and parses one RON file.
pub fn read_ron<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_ron(&text, &path.display().to_string())
}

/// Where realism profiles come from: the compiled-in ones or a folder of RON files.
#[derive(Debug, Clone, PartialEq)]
pub enum RealismSource {
    Builtin,
    Dir(PathBuf),
}

impl RealismSource {
    /// The profile called `name`, checked.
    pub fn load(&self, name: &str) -> Result<RealismProfile, ConfigError> {
        let valid_name = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        let profile: RealismProfile = match self {
            RealismSource::Builtin => {
                let Some((_, text)) = BUILTIN_REALISM.iter().find(|(n, _)| *n == name) else {
                    return Err(ConfigError::UnknownRealism {
                        name: name.to_string(),
                        known: BUILTIN_REALISM.map(|(n, _)| n).join(", "),
                    });
                };
                parse_ron(text, &format!("realism/{name}.ron (built in)"))?
            }
            RealismSource::Dir(dir) => {
                let path = dir.join(format!("{name}.ron"));
                if !valid_name || !path.is_file() {
                    return Err(ConfigError::UnknownRealism {
                        name: name.to_string(),
                        known: self.known_names().join(", "),
                    });
                }
                let profile = read_ron(&path)?;
                check_realism(&profile, &path.display().to_string())?;
                return Ok(profile);
            }
        };
        check_realism(&profile, name)?;
        Ok(profile)
    }

    fn known_names(&self) -> Vec<String> {
        match self {
            RealismSource::Builtin => BUILTIN_REALISM.iter().map(|(n, _)| n.to_string()).collect(),
            RealismSource::Dir(dir) => {
                let mut names: Vec<String> = std::fs::read_dir(dir)
                    .map(|entries| {
                        entries
                            .filter_map(|e| e.ok())
                            .filter_map(|e| {
                                let name = e.file_name().to_string_lossy().to_string();
                                name.strip_suffix(".ron").map(str::to_string)
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                names.sort();
                names
            }
        }
    }
}

/// Everything a simulator run needs, resolved and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    pub field: FieldConfig,
    pub robot: RobotConfig,
    pub ball: BallConfig,
    pub realism_name: String,
    pub realism: RealismProfile,
    pub realism_source: RealismSource,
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

impl SimConfig {
    /// The configuration of `configs/sim.ron` as compiled into the program.
    pub fn builtin() -> Result<SimConfig, ConfigError> {
        let file: SimFile = parse_ron(BUILTIN_SIM, "configs/sim.ron (built in)")?;
        let field_text = match file.field.as_str() {
            "field_div_a.ron" => BUILTIN_FIELD_A,
            _ => BUILTIN_FIELD_B,
        };
        let field = parse_ron(field_text, &format!("configs/{} (built in)", file.field))?;
        let robot = parse_ron(BUILTIN_ROBOT, "configs/robot.ron (built in)")?;
        let ball = parse_ron(BUILTIN_BALL, "configs/ball.ron (built in)")?;
        Self::resolve(
            file,
            field,
            robot,
            ball,
            RealismSource::Builtin,
            "configs/sim.ron",
        )
    }

    /// Reads `path` and the files it names (relative to its folder).
    pub fn load(path: &Path) -> Result<SimConfig, ConfigError> {
        let file: SimFile = read_ron(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let field = read_ron(&dir.join(&file.field))?;
        let robot = read_ron(&dir.join(&file.robot))?;
        let ball = read_ron(&dir.join(&file.ball))?;
        let source = RealismSource::Dir(dir.join(&file.realism_dir));
        Self::resolve(
            file,
            field,
            robot,
            ball,
            source,
            &path.display().to_string(),
        )
    }

    fn resolve(
        file: SimFile,
        field: FieldConfig,
        robot: RobotConfig,
        ball: BallConfig,
        realism_source: RealismSource,
        origin: &str,
    ) -> Result<SimConfig, ConfigError> {
        let realism = realism_source.load(&file.realism)?;
        let config = SimConfig {
            field,
            robot,
            ball,
            realism_name: file.realism,
            realism,
            realism_source,
            model: file.model,
            physics_step_s: file.physics_step_s,
            control_period_s: file.control_period_s,
            mode: file.mode,
            lockstep_timeout_s: file.lockstep_timeout_s,
            command_timeout_s: file.command_timeout_s,
            robots: file.robots,
            referee: file.referee,
            seed: file.seed,
        };
        config.check(origin)?;
        Ok(config)
    }

    /// Physics steps per control period (checked to be a whole number by `check`).
    pub fn steps_per_period(&self) -> u32 {
        (self.control_period_s / self.physics_step_s).round() as u32
    }

    /// Checks the values that would make the physics meaningless; `origin` names the file.
    pub fn check(&self, origin: &str) -> Result<(), ConfigError> {
        let invalid = |field: &str, message: String| ConfigError::Invalid {
            path: origin.to_string(),
            field: field.to_string(),
            message,
        };
        let positive = [
            ("physics_step_s", self.physics_step_s),
            ("control_period_s", self.control_period_s),
            ("lockstep_timeout_s", self.lockstep_timeout_s),
            ("command_timeout_s", self.command_timeout_s),
            ("ball.radius", self.ball.radius),
            ("ball.mass", self.ball.mass),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(name, format!("must be positive, is {value}")));
            }
        }
        // The field's and the robot's own checks (vocab), the ones every reader of those
        // configs uses.
        self.field
            .check()
            .map_err(|e| invalid(&format!("field.{}", e.field), e.message))?;
        self.robot
            .check()
            .map_err(|e| invalid(&format!("robot.{}", e.field), e.message))?;
        if self.physics_step_s > 0.01 {
            return Err(invalid(
                "physics_step_s",
                format!(
                    "{} s is too coarse for the contacts (at most 0.01)",
                    self.physics_step_s
                ),
            ));
        }
        let ratio = self.control_period_s / self.physics_step_s;
        if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 {
            return Err(invalid(
                "control_period_s",
                format!(
                    "must be a whole number of physics steps ({} / {} = {ratio})",
                    self.control_period_s, self.physics_step_s
                ),
            ));
        }
        let per_team = self.field.robots_per_team.min(16);
        for (team, count) in [("yellow", self.robots.yellow), ("blue", self.robots.blue)] {
            if count > per_team {
                return Err(invalid(
                    &format!("robots.{team}"),
                    format!("{count} robots, the field allows {per_team}"),
                ));
            }
        }
        Ok(())
    }
}

/// Checks a realism profile's values; `origin` names it in errors.
pub fn check_realism(profile: &RealismProfile, origin: &str) -> Result<(), ConfigError> {
    let invalid = |field: &str, message: String| ConfigError::Invalid {
        path: origin.to_string(),
        field: field.to_string(),
        message,
    };
    let non_negative = [
        ("camera_rate_hz", profile.camera_rate_hz),
        ("vision_delay_s", profile.vision_delay_s),
        ("command_delay_s", profile.command_delay_s),
        ("position_noise_m", profile.position_noise_m),
        ("angle_noise_rad", profile.angle_noise_rad),
        ("velocity_noise_mps", profile.velocity_noise_mps),
        ("ball_noise_m", profile.ball_noise_m),
    ];
    for (name, value) in non_negative {
        if !(value.is_finite() && value >= 0.0) {
            return Err(invalid(name, format!("must be 0 or more, is {value}")));
        }
    }
    let probabilities = [
        ("command_loss_probability", profile.command_loss_probability),
        ("robot_miss_probability", profile.robot_miss_probability),
        ("ball_miss_probability", profile.ball_miss_probability),
    ];
    for (name, value) in probabilities {
        if !(0.0..=1.0).contains(&value) {
            return Err(invalid(name, format!("must lie in [0, 1], is {value}")));
        }
    }
    if profile.vision_delay_s > 1.0 || profile.command_delay_s > 1.0 {
        return Err(invalid(
            "vision_delay_s",
            "delays above 1 s are not supported".into(),
        ));
    }
    Ok(())
}
