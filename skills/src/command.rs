//! The skill commands of this crate: one serde-tagged enum, each variant carrying its skill's
//! parameter struct. Roles return it, the team makes and updates skills from it, and text
//! becomes it once where it enters: Lua (`{ skill = "pd_move", params = { ... } }` through
//! mlua's serde) and `SKILL_REQUEST` / `stp skill` (a skill name and RON parameters).

use engine::geometry::Pose;
use engine::skill::{Command, MoveParams, SkillError};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::ball_skills::GetBallParams;
use crate::basic::VelocityParams;
use crate::dribble::DribbleParams;
use crate::gp_move::GpMoveParams;
use crate::kick::KickParams;
use crate::pd_move::PdMoveParams;
use crate::trajectory_move::TrajectoryMoveParams;

/// The parameters of a skill that takes none (refusing any given).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoParams {}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "skill",
    content = "params",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum SkillCommand {
    PdMove(PdMoveParams),
    TrajectoryMove(TrajectoryMoveParams),
    GpMove(GpMoveParams),
    /// A given robot-frame velocity (a role's own controller).
    Velocity(VelocityParams),
    /// A move under the STOP rules.
    Stop(MoveParams),
    /// Stand still.
    Halt(NoParams),
    Kick(KickParams),
    GetBall(GetBallParams),
    Dribble(DribbleParams),
    Intercept(NoParams),
}

/// The move skill a team moves with; written as its name, a string (team files, Lua, flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MoveSkill {
    PdMove,
    TrajectoryMove,
    GpMove,
}

impl MoveSkill {
    pub const ALL: [MoveSkill; 3] = [
        MoveSkill::PdMove,
        MoveSkill::TrajectoryMove,
        MoveSkill::GpMove,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MoveSkill::PdMove => "pd_move",
            MoveSkill::TrajectoryMove => "trajectory_move",
            MoveSkill::GpMove => "gp_move",
        }
    }

    /// The move to `params` with this skill (its own options at their defaults).
    pub fn command(self, params: MoveParams) -> SkillCommand {
        let MoveParams { target, max_speed } = params;
        match self {
            MoveSkill::PdMove => SkillCommand::PdMove(PdMoveParams {
                target,
                max_speed,
                gains: None,
            }),
            MoveSkill::TrajectoryMove => SkillCommand::TrajectoryMove(TrajectoryMoveParams {
                target,
                max_speed,
                limits: None,
            }),
            MoveSkill::GpMove => SkillCommand::GpMove(GpMoveParams {
                target,
                max_speed,
                ..GpMoveParams::default()
            }),
        }
    }

    /// The move to `target` at the skill's own speed.
    pub fn to(self, target: Pose) -> SkillCommand {
        self.command(MoveParams::to(target))
    }
}

impl std::fmt::Display for MoveSkill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for MoveSkill {
    type Err = String;
    fn from_str(s: &str) -> Result<MoveSkill, String> {
        MoveSkill::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown move skill {s:?} (known: {})",
                    MoveSkill::ALL.map(MoveSkill::name).join(", ")
                )
            })
    }
}

impl Serialize for MoveSkill {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for MoveSkill {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<MoveSkill, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

const NAMES: &[&str] = &[
    "pd_move",
    "trajectory_move",
    "gp_move",
    "velocity",
    "stop",
    "halt",
    "kick",
    "get_ball",
    "dribble",
    "intercept",
];

/// Parameters from RON text, a bare value taken for `Some` (as a request's author writes it);
/// empty text is `()`.
fn from_ron<T: DeserializeOwned>(skill: &str, text: &str) -> Result<T, SkillError> {
    let text = if text.trim().is_empty() { "()" } else { text };
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .map_err(|e| SkillError::Params {
            skill: skill.to_string(),
            detail: e.to_string(),
        })
}

impl SkillCommand {
    /// Stand still.
    pub fn halt() -> SkillCommand {
        SkillCommand::Halt(NoParams {})
    }

    /// The same command going to `target` instead, when it is a move.
    pub fn with_target(&self, target: Pose) -> Option<SkillCommand> {
        let mut c = self.clone();
        match &mut c {
            SkillCommand::PdMove(p) => p.target = target,
            SkillCommand::TrajectoryMove(p) => p.target = target,
            SkillCommand::GpMove(p) => p.target = target,
            SkillCommand::Stop(p) => p.target = target,
            _ => return None,
        }
        Some(c)
    }
}

impl Command for SkillCommand {
    type MoveSkill = MoveSkill;

    fn skill_name(&self) -> &'static str {
        match self {
            SkillCommand::PdMove(_) => "pd_move",
            SkillCommand::TrajectoryMove(_) => "trajectory_move",
            SkillCommand::GpMove(_) => "gp_move",
            SkillCommand::Velocity(_) => "velocity",
            SkillCommand::Stop(_) => "stop",
            SkillCommand::Halt(_) => "halt",
            SkillCommand::Kick(_) => "kick",
            SkillCommand::GetBall(_) => "get_ball",
            SkillCommand::Dribble(_) => "dribble",
            SkillCommand::Intercept(_) => "intercept",
        }
    }

    fn skill_names() -> &'static [&'static str] {
        NAMES
    }

    fn target(&self) -> Option<Pose> {
        match self {
            SkillCommand::PdMove(p) => Some(p.target),
            SkillCommand::TrajectoryMove(p) => Some(p.target),
            SkillCommand::GpMove(p) => Some(p.target),
            SkillCommand::Stop(p) => Some(p.target),
            _ => None,
        }
    }

    fn parse(skill: &str, params: &str) -> Result<SkillCommand, SkillError> {
        let command = SkillCommand::parse_unchecked(skill, params)?;
        command.check().map_err(|detail| SkillError::Params {
            skill: skill.to_string(),
            detail,
        })?;
        Ok(command)
    }
}

/// Finite, within `limit` in size.
fn number(name: &str, v: f64, limit: f64) -> Result<(), String> {
    if v.is_finite() && v.abs() <= limit {
        Ok(())
    } else {
        Err(format!("{name} must be finite and within {limit}, is {v}"))
    }
}

/// Finite and positive.
fn positive(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 && v <= 1e6 {
        Ok(())
    } else {
        Err(format!("{name} must be positive and finite, is {v}"))
    }
}

fn pose(name: &str, p: &Pose) -> Result<(), String> {
    number(&format!("{name}.x"), p.x, 100.0)?;
    number(&format!("{name}.y"), p.y, 100.0)?;
    number(&format!("{name}.theta"), p.theta, 1e3)
}

fn point(name: &str, p: (f64, f64)) -> Result<(), String> {
    number(&format!("{name}.0"), p.0, 100.0)?;
    number(&format!("{name}.1"), p.1, 100.0)
}

fn speed_limit(v: Option<f64>) -> Result<(), String> {
    v.map_or(Ok(()), |v| positive("max_speed", v))
}

impl SkillCommand {
    /// Every number finite and in range: what a command from outside (a request) must be
    /// before a skill runs it.
    pub fn check(&self) -> Result<(), String> {
        match self {
            SkillCommand::PdMove(p) => {
                pose("target", &p.target)?;
                speed_limit(p.max_speed)?;
                if let Some(g) = &p.gains {
                    for (name, v) in [
                        ("gains.kp_xy", g.kp_xy),
                        ("gains.kd_xy", g.kd_xy),
                        ("gains.kp_theta", g.kp_theta),
                        ("gains.kd_theta", g.kd_theta),
                    ] {
                        number(name, v, 1e3)?;
                    }
                    for (name, v) in [
                        ("gains.max_speed", g.max_speed),
                        ("gains.max_acceleration", g.max_acceleration),
                        ("gains.max_angular_speed", g.max_angular_speed),
                        ("gains.max_angular_acceleration", g.max_angular_acceleration),
                        ("gains.position_tolerance", g.position_tolerance),
                        ("gains.angle_tolerance", g.angle_tolerance),
                        ("gains.settle_speed", g.settle_speed),
                    ] {
                        positive(name, v)?;
                    }
                }
                Ok(())
            }
            SkillCommand::TrajectoryMove(p) => {
                pose("target", &p.target)?;
                speed_limit(p.max_speed)?;
                if let Some(l) = &p.limits {
                    for (name, v) in [
                        ("limits.max_speed", l.max_speed),
                        ("limits.max_acceleration", l.max_acceleration),
                        ("limits.max_angular_speed", l.max_angular_speed),
                        (
                            "limits.max_angular_acceleration",
                            l.max_angular_acceleration,
                        ),
                        ("limits.position_tolerance", l.position_tolerance),
                        ("limits.angle_tolerance", l.angle_tolerance),
                        ("limits.settle_speed", l.settle_speed),
                    ] {
                        positive(name, v)?;
                    }
                }
                Ok(())
            }
            SkillCommand::GpMove(p) => {
                pose("target", &p.target)?;
                speed_limit(p.max_speed)
            }
            SkillCommand::Stop(p) => {
                pose("target", &p.target)?;
                speed_limit(p.max_speed)
            }
            SkillCommand::Velocity(v) => {
                number("vx", v.vx, 100.0)?;
                number("vy", v.vy, 100.0)?;
                number("omega", v.omega, 1e3)
            }
            SkillCommand::Kick(k) => {
                point("target", k.target)?;
                number("speed", k.speed, vocab::rules::MAX_KICK_SPEED * 10.0)
            }
            SkillCommand::GetBall(g) => point("facing", g.facing),
            SkillCommand::Dribble(d) => {
                point("to", d.to)?;
                positive("max_speed", d.max_speed)
            }
            SkillCommand::Halt(_) | SkillCommand::Intercept(_) => Ok(()),
        }
    }

    /// A command from a skill name and RON parameters, its numbers not yet checked.
    fn parse_unchecked(skill: &str, params: &str) -> Result<SkillCommand, SkillError> {
        Ok(match skill {
            "pd_move" => SkillCommand::PdMove(from_ron(skill, params)?),
            "trajectory_move" => SkillCommand::TrajectoryMove(from_ron(skill, params)?),
            "gp_move" => SkillCommand::GpMove(from_ron(skill, params)?),
            "velocity" => SkillCommand::Velocity(from_ron(skill, params)?),
            "stop" => SkillCommand::Stop(from_ron(skill, params)?),
            "halt" => SkillCommand::Halt(from_ron(skill, params)?),
            "kick" => SkillCommand::Kick(from_ron(skill, params)?),
            "get_ball" => SkillCommand::GetBall(from_ron(skill, params)?),
            "dribble" => SkillCommand::Dribble(from_ron(skill, params)?),
            "intercept" => SkillCommand::Intercept(from_ron(skill, params)?),
            other => {
                let mut known = NAMES.to_vec();
                known.sort_unstable();
                return Err(SkillError::Unknown(engine::registry::UnknownName {
                    kind: "skill",
                    name: other.to_string(),
                    known: known.join(", "),
                }));
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_names_a_listed_skill_and_parses_back_from_its_name() {
        for (name, params) in [
            (
                "pd_move",
                "(target: (x: 1, y: 2, theta: 0), max_speed: 1.5)",
            ),
            ("trajectory_move", "(target: (x: 1, y: 2, theta: 0))"),
            ("gp_move", "(target: (x: 1, y: 2, theta: 0), explore: true)"),
            ("velocity", "(vx: 1, vy: 0, omega: 0)"),
            (
                "stop",
                "(target: (x: 1, y: 2, theta: 0), max_speed: Some(1.0))",
            ),
            ("halt", ""),
            ("kick", "(target: (4.5, 0))"),
            ("get_ball", "(facing: (4.5, 0))"),
            ("dribble", "(to: (1, 1))"),
            ("intercept", "()"),
        ] {
            let c = SkillCommand::parse(name, params).expect(name);
            assert_eq!(c.skill_name(), name);
            assert!(NAMES.contains(&name));
        }
        let c = SkillCommand::parse(
            "pd_move",
            "(target: (x: 1, y: 2, theta: 0), max_speed: 1.5)",
        )
        .expect("bare option");
        assert_eq!(c.target().map(|t| t.y), Some(2.0));
        let SkillCommand::PdMove(p) = c else {
            panic!("not a pd_move");
        };
        assert_eq!(p.max_speed, Some(1.5));
    }

    #[test]
    fn unknown_skills_and_parameters_are_refused_naming_them() {
        let e = SkillCommand::parse("pd_mov", "").expect_err("unknown");
        assert!(
            e.to_string().contains("\"pd_mov\"") && e.to_string().contains("pd_move"),
            "{e}"
        );
        let e = SkillCommand::parse("pd_move", "(targett: (x: 1, y: 2, theta: 0))")
            .expect_err("misspelt");
        assert!(
            e.to_string().contains("pd_move") && e.to_string().contains("targett"),
            "{e}"
        );
        let e = SkillCommand::parse("halt", "(now: true)").expect_err("halt takes nothing");
        assert!(e.to_string().contains("now"), "{e}");
        // Numbers a skill cannot run with are refused where the request enters.
        for (name, params, wanted) in [
            ("pd_move", "(target: (x: NaN, y: 0, theta: 0))", "target.x"),
            ("velocity", "(vx: 1e308, vy: 0, omega: 0)", "vx"),
            (
                "trajectory_move",
                "(target: (x: 0, y: 0, theta: 0), max_speed: -3)",
                "max_speed",
            ),
            (
                "pd_move",
                "(target: (x: 1, y: 0, theta: 0), gains: (kp_xy: 3, kd_xy: 0.3, kp_theta: 6, \
                 kd_theta: 0.1, max_speed: 2.2, max_acceleration: 2.55, max_angular_speed: -1, \
                 max_angular_acceleration: 30, position_tolerance: 0.02, angle_tolerance: 0.035, \
                 settle_speed: 0.1))",
                "gains.max_angular_speed",
            ),
        ] {
            let e = SkillCommand::parse(name, params).expect_err(params);
            assert!(e.to_string().contains(wanted), "{e}");
        }
        assert!("gp_mov".parse::<MoveSkill>().is_err());
        let file: MoveSkill = ron::from_str("\"trajectory_move\"").expect("a string");
        assert_eq!(file, MoveSkill::TrajectoryMove);
        let e = ron::from_str::<MoveSkill>("\"pd_mov\"").expect_err("unknown");
        assert!(
            e.to_string().contains("pd_mov") && e.to_string().contains("gp_move"),
            "{e}"
        );
        assert_eq!("gp_move".parse::<MoveSkill>(), Ok(MoveSkill::GpMove));
    }
}
