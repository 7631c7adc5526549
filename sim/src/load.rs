//! Loading and checking configuration files. Errors name the file and, for syntax errors, the
//! line and column; the built-in copies are the files of `configs/` compiled into the binary.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use vocab::config_file::{count, positive, probability, within, FieldError};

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
const BUILTIN_REALISM: [(&str, &str); 3] = [
    ("none", include_str!("../../configs/realism/none.ron")),
    (
        "realistic",
        include_str!("../../configs/realism/realistic.ron"),
    ),
    (
        "slow_radio",
        include_str!("../../configs/realism/slow_radio.ron"),
    ),
];

/// A parsed RON document of type `T`; `origin` names it in errors, with the line, column and
/// field.
pub fn parse_ron<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, ConfigError> {
    ron::from_str(text).map_err(|e| ConfigError::Parse {
        path: origin.to_string(),
        detail: vocab::config_file::describe_ron_error(text, &e),
    })
}

/// Reads and parses one RON file (a regular file of at most `vocab::config_file::
/// MAX_CONFIG_BYTES`).
pub fn read_ron<T: DeserializeOwned>(path: &Path) -> Result<T, ConfigError> {
    let text = vocab::read_config_file(path).map_err(|source| ConfigError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_ron(&text, &path.display().to_string())
}

/// A `FieldError` of the file `origin`, the field seen from that file under `prefix`.
fn invalid_in(origin: &str, prefix: &str, e: FieldError) -> ConfigError {
    ConfigError::Invalid {
        path: origin.to_string(),
        field: format!("{prefix}{}", e.field),
        message: e.message,
    }
}

/// A config file with its own check (the field, the robot, the ball).
trait Checked: DeserializeOwned {
    fn check_values(&self) -> Result<(), FieldError>;
}

impl Checked for FieldConfig {
    fn check_values(&self) -> Result<(), FieldError> {
        self.check()
    }
}

impl Checked for RobotConfig {
    fn check_values(&self) -> Result<(), FieldError> {
        self.check()
    }
}

impl Checked for BallConfig {
    fn check_values(&self) -> Result<(), FieldError> {
        self.check()
    }
}

/// `text` parsed and checked; errors name `origin`.
fn parsed<T: Checked>(text: &str, origin: &str) -> Result<T, ConfigError> {
    let value: T = parse_ron(text, origin)?;
    value
        .check_values()
        .map_err(|e| invalid_in(origin, "", e))?;
    Ok(value)
}

/// The file at `path` read, parsed and checked; errors name the file.
fn read_checked<T: Checked>(path: &Path) -> Result<T, ConfigError> {
    let value: T = read_ron(path)?;
    value
        .check_values()
        .map_err(|e| invalid_in(&path.display().to_string(), "", e))?;
    Ok(value)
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
        match self {
            RealismSource::Builtin => {
                let Some((_, text)) = BUILTIN_REALISM.iter().find(|(n, _)| *n == name) else {
                    return Err(ConfigError::UnknownRealism {
                        name: name.to_string(),
                        known: BUILTIN_REALISM.map(|(n, _)| n).join(", "),
                    });
                };
                let origin = format!("configs/realism/{name}.ron (built in)");
                let profile = parse_ron(text, &origin)?;
                check_realism(&profile, &origin)?;
                Ok(profile)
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
                Ok(profile)
            }
        }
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
        let field = parsed(field_text, &format!("configs/{} (built in)", file.field))?;
        let robot = parsed(BUILTIN_ROBOT, "configs/robot.ron (built in)")?;
        let ball = parsed(BUILTIN_BALL, "configs/ball.ron (built in)")?;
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
        let field = read_checked(&dir.join(&file.field))?;
        let robot = read_checked(&dir.join(&file.robot))?;
        let ball = read_checked(&dir.join(&file.ball))?;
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

    /// Checks every value of the run and of the files it holds (field, robot, ball, realism
    /// profile); `origin` names the file, and the field is named as seen from it
    /// (`robot.limits.max_speed`). Times: the physics step in [0.00001, 0.01] s, the control
    /// period a whole number of at most 1000 physics steps and at most 1 s, the lockstep timeout
    /// in (0, 3600] s, the command timeout in (0, 60] s, a half in (0, 3600] s, half time in [0,
    /// 3600] s, the referee's other times in [0, 600] s; robots per team at most what the field
    /// allows.
    pub fn check(&self, origin: &str) -> Result<(), ConfigError> {
        let invalid = |e: FieldError| invalid_in(origin, "", e);
        within("physics_step_s", self.physics_step_s, 1e-5, 0.01)
            .map_err(|e| {
                FieldError::new(
                    e.field,
                    format!("{} (coarser steps break the contacts)", e.message),
                )
            })
            .map_err(invalid)?;
        positive("control_period_s", self.control_period_s, 1.0).map_err(invalid)?;
        let ratio = self.control_period_s / self.physics_step_s;
        if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 || ratio.round() > 1000.0 {
            return Err(invalid(FieldError::new(
                "control_period_s",
                format!(
                    "must be a whole number of physics steps, at most 1000 ({} / {} = {ratio})",
                    self.control_period_s, self.physics_step_s
                ),
            )));
        }
        positive("lockstep_timeout_s", self.lockstep_timeout_s, 3600.0).map_err(invalid)?;
        positive("command_timeout_s", self.command_timeout_s, 60.0).map_err(invalid)?;
        check_referee(&self.referee).map_err(|e| invalid(e.under("referee")))?;
        // The field's, the robot's and the ball's own checks (vocab), the ones every reader of
        // those configs uses.
        self.field.check().map_err(|e| invalid(e.under("field")))?;
        self.robot.check().map_err(|e| invalid(e.under("robot")))?;
        self.ball.check().map_err(|e| invalid(e.under("ball")))?;
        check_realism(
            &self.realism,
            &format!("{origin}: realism {:?}", self.realism_name),
        )?;
        let per_team = self.field.robots_per_team;
        for (team, n) in [("yellow", self.robots.yellow), ("blue", self.robots.blue)] {
            count(&format!("robots.{team}"), n.into(), 0, per_team.into()).map_err(|e| {
                invalid(FieldError::new(
                    e.field,
                    format!("{n} robots, the field allows {per_team}"),
                ))
            })?;
        }
        Ok(())
    }
}

/// The referee's times: a half in (0, 3600] s, half time in [0, 3600] s, the others in
/// [0, 600] s.
fn check_referee(r: &RefereeConfig) -> Result<(), FieldError> {
    positive("half_duration_s", r.half_duration_s, 3600.0)?;
    within("half_time_s", r.half_time_s, 0.0, 3600.0)?;
    within("stop_s", r.stop_s, 0.0, 600.0)?;
    within("prepare_kickoff_s", r.prepare_kickoff_s, 0.0, 600.0)?;
    within("free_kick_timeout_s", r.free_kick_timeout_s, 0.0, 600.0)?;
    Ok(())
}

/// Checks a realism profile's values; `origin` names it in errors. The camera rate is 0 (a
/// capture in every frame) or in [1, 1000] Hz; delays in [0, 1] s; noise deviations finite, at
/// most 1 m, pi rad, 10 m/s; probabilities in [0, 1].
pub fn check_realism(profile: &RealismProfile, origin: &str) -> Result<(), ConfigError> {
    realism_values(profile).map_err(|e| invalid_in(origin, "", e))
}

fn realism_values(p: &RealismProfile) -> Result<(), FieldError> {
    if p.camera_rate_hz != 0.0 {
        within("camera_rate_hz", p.camera_rate_hz, 1.0, 1000.0).map_err(|e| {
            FieldError::new(
                e.field,
                format!("{} (or 0: a capture in every frame)", e.message),
            )
        })?;
    }
    within("vision_delay_s", p.vision_delay_s, 0.0, 1.0)?;
    within("command_delay_s", p.command_delay_s, 0.0, 1.0)?;
    within("position_noise_m", p.position_noise_m, 0.0, 1.0)?;
    within(
        "angle_noise_rad",
        p.angle_noise_rad,
        0.0,
        std::f64::consts::PI,
    )?;
    within("velocity_noise_mps", p.velocity_noise_mps, 0.0, 10.0)?;
    within("ball_noise_m", p.ball_noise_m, 0.0, 1.0)?;
    probability("command_loss_probability", p.command_loss_probability)?;
    probability("robot_miss_probability", p.robot_miss_probability)?;
    probability("ball_miss_probability", p.ball_miss_probability)?;
    Ok(())
}
