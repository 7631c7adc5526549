//! A fake skill set and role set for engine tests: the engine knows no concrete skill or role,
//! so its tests bring their own, as a plugin crate would.
#![allow(dead_code)]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use engine::geometry::{Pose, Vec2};
use engine::registry::Registry;
use engine::role::{Role, RoleContext, RoleError, RoleRegistry, RoleSpec};
use engine::skill::{
    Command, Skill, SkillContext, SkillError, SkillOutput, SkillRegistry, SkillStatus,
};
use engine::world::World;
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Go {
    pub target: Pose,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "skill", content = "params", rename_all = "snake_case")]
pub enum FakeCommand {
    Go(Go),
    Hold {},
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FakeMove;

impl Command for FakeCommand {
    type MoveSkill = FakeMove;
    fn skill_name(&self) -> &'static str {
        match self {
            FakeCommand::Go(_) => "go",
            FakeCommand::Hold {} => "hold",
        }
    }
    fn skill_names() -> &'static [&'static str] {
        &["go", "hold"]
    }
    fn target(&self) -> Option<Pose> {
        match self {
            FakeCommand::Go(g) => Some(g.target),
            FakeCommand::Hold {} => None,
        }
    }
    fn parse(skill: &str, params: &str) -> Result<Self, SkillError> {
        let bad = |detail: String| SkillError::Params {
            skill: skill.into(),
            detail,
        };
        match skill {
            "go" => Ok(FakeCommand::Go(
                ron::from_str(params).map_err(|e| bad(e.to_string()))?,
            )),
            "hold" => Ok(FakeCommand::Hold {}),
            other => Err(SkillError::Unknown(engine::registry::UnknownName {
                kind: "skill",
                name: other.into(),
                known: "go, hold".into(),
            })),
        }
    }
}

/// Counts of skills made and of updates taken, shared by every fake skill of one registry.
#[derive(Debug, Default)]
pub struct Counts {
    pub made: AtomicUsize,
    pub updated: AtomicUsize,
}

impl Counts {
    pub fn made(&self) -> usize {
        self.made.load(Ordering::Relaxed)
    }
    pub fn updated(&self) -> usize {
        self.updated.load(Ordering::Relaxed)
    }
}

/// `go`: drives straight at its target at 1 m/s; succeeds within 5 cm.
struct GoSkill {
    target: Pose,
    counts: Arc<Counts>,
}

impl Skill<FakeCommand> for GoSkill {
    fn name(&self) -> &'static str {
        "go"
    }
    fn update(&mut self, command: &FakeCommand) -> Result<(), SkillError> {
        let FakeCommand::Go(g) = command else {
            return Err(SkillError::WrongCommand {
                skill: "go",
                given: command.skill_name(),
            });
        };
        self.target = g.target;
        self.counts.updated.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }
    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let offset = self.target.position() - ctx.robot.pose.position();
        if offset.norm() < 0.05 {
            return SkillOutput::drive([0.0; 3], SkillStatus::Succeeded);
        }
        let v = engine::geometry::to_robot_frame(offset.normalize(), ctx.robot.pose.theta);
        SkillOutput::drive([v.x, v.y, 0.0], SkillStatus::Running)
    }
}

struct HoldSkill;

impl Skill<FakeCommand> for HoldSkill {
    fn name(&self) -> &'static str {
        "hold"
    }
    fn update(&mut self, _command: &FakeCommand) -> Result<(), SkillError> {
        Ok(())
    }
    fn tick(&mut self, _ctx: &SkillContext<'_>) -> SkillOutput {
        SkillOutput::drive([0.0; 3], SkillStatus::Running)
    }
}

pub fn skills(counts: Arc<Counts>) -> SkillRegistry<FakeCommand> {
    let mut r: SkillRegistry<FakeCommand> = Registry::new("skill");
    r.register(
        "go",
        Arc::new(
            move |c: &FakeCommand| -> Result<Box<dyn Skill<FakeCommand>>, SkillError> {
                let FakeCommand::Go(g) = c else {
                    return Err(SkillError::WrongCommand {
                        skill: "go",
                        given: c.skill_name(),
                    });
                };
                counts.made.fetch_add(1, Ordering::Relaxed);
                Ok(Box::new(GoSkill {
                    target: g.target,
                    counts: counts.clone(),
                }))
            },
        ),
    );
    r.register(
        "hold",
        Arc::new(
            |_: &FakeCommand| -> Result<Box<dyn Skill<FakeCommand>>, SkillError> {
                Ok(Box::new(HoldSkill))
            },
        ),
    );
    r
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtParams {
    pub at: Pose,
    #[serde(default)]
    pub tags: Option<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoParams {}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(
    tag = "role",
    content = "params",
    rename_all = "snake_case",
    deny_unknown_fields
)]
pub enum FakeSpec {
    /// Goes to `at` and stays.
    Waiter(AtParams),
    /// Also goes to `at`, under another name.
    Marker(AtParams),
    /// The goalie: holds.
    Goalie(NoParams),
    /// Goes to `at`; once there, reports it and holds (sequencing on the skill's status).
    Visitor(AtParams),
}

impl RoleSpec for FakeSpec {
    fn role_name(&self) -> &'static str {
        match self {
            FakeSpec::Waiter(_) => "waiter",
            FakeSpec::Marker(_) => "marker",
            FakeSpec::Goalie(_) => "goalie",
            FakeSpec::Visitor(_) => "visitor",
        }
    }
    fn role_names() -> &'static [&'static str] {
        &["waiter", "marker", "goalie", "visitor"]
    }
}

pub fn waiter(x: f64, y: f64) -> FakeSpec {
    FakeSpec::Waiter(AtParams {
        at: Pose { x, y, theta: 0.0 },
        tags: None,
    })
}

pub fn marker(x: f64, y: f64) -> FakeSpec {
    FakeSpec::Marker(AtParams {
        at: Pose { x, y, theta: 0.0 },
        tags: None,
    })
}

struct AtRole {
    name: &'static str,
    at: Pose,
    goalie: bool,
    /// The visitor: arrived once.
    arrived: bool,
    visitor: bool,
}

impl Role<FakeCommand, FakeSpec> for AtRole {
    fn name(&self) -> &'static str {
        self.name
    }
    fn update(&mut self, spec: &FakeSpec) -> Result<(), RoleError> {
        match spec {
            FakeSpec::Waiter(p) | FakeSpec::Marker(p) | FakeSpec::Visitor(p) => {
                if p.at.x.abs() > 100.0 {
                    return Err(RoleError::Params {
                        role: self.name.into(),
                        detail: "off the field".into(),
                    });
                }
                self.at = p.at;
                Ok(())
            }
            FakeSpec::Goalie(_) => Ok(()),
        }
    }
    fn position(&self, _world: &World) -> Option<Vec2> {
        (!self.goalie).then(|| self.at.position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_, FakeCommand>) -> FakeCommand {
        if self.goalie {
            return FakeCommand::Hold {};
        }
        if self.visitor {
            if let Some(last) = ctx.last {
                if matches!(last.command, FakeCommand::Go(_))
                    && *last.status == SkillStatus::Succeeded
                {
                    self.arrived = true;
                }
            }
            if self.arrived {
                return FakeCommand::Hold {};
            }
        }
        FakeCommand::Go(Go { target: self.at })
    }
    fn is_goalie(&self) -> bool {
        self.goalie
    }
}

pub fn roles() -> RoleRegistry<FakeCommand, FakeSpec> {
    let mut r: RoleRegistry<FakeCommand, FakeSpec> = Registry::new("role");
    for name in ["waiter", "marker", "goalie", "visitor"] {
        r.register(
            name,
            Arc::new(
                move |spec: &FakeSpec| -> Result<Box<dyn Role<FakeCommand, FakeSpec>>, RoleError> {
                    let mut role = AtRole {
                        name,
                        at: Pose::default(),
                        goalie: name == "goalie",
                        arrived: false,
                        visitor: name == "visitor",
                    };
                    role.update(spec)?;
                    Ok(Box::new(role))
                },
            ),
        );
    }
    r
}

/// A yellow team of the fake plugins playing one waiter at (1, 0).
pub fn waiting_team() -> engine::team::Team<FakeCommand, FakeSpec> {
    let config = engine::team::TeamConfig::new(
        engine::world::TeamColor::Yellow,
        FakeCommand::Hold {},
        FakeMove,
    );
    let mut team = engine::team::Team::new(config, skills(Arc::new(Counts::default())), roles())
        .expect("team");
    team.set_roles("wait", &[waiter(1.0, 0.0)]).expect("play");
    team
}

/// Frame `n` captured and sent at `t` s with our robot 0 at `x`.
pub fn one_robot_frame(n: i64, t: f64, x: f64) -> msgs::stp::VisionFrame {
    msgs::stp::VisionFrame {
        frame_number: n,
        sim_time: t,
        send_time: t,
        num_robots: 1,
        robots: vec![msgs::stp::VisionRobot {
            team: 0,
            id: 0,
            visible: true,
            pose: msgs::stp::Pose2d {
                x,
                y: 0.0,
                theta: 0.0,
            },
            velocity: Default::default(),
        }],
        ..Default::default()
    }
}
