//! Skills: the lowest level of STP, one robot's command for this frame. A skill is made from a
//! typed command (the engine is generic over the command type, which the skills crate defines)
//! and takes new commands of its own kind while it runs (a new target) without starting over.
//! Text (a `SKILL_REQUEST`'s RON, a Lua table) becomes a command once, where it enters.

use std::fmt::Debug;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::geometry::Pose;
use crate::registry::{Registry, UnknownName};
use crate::tracker::Estimate;
use crate::world::World;

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SkillStatus {
    Running,
    Succeeded,
    Failed(String),
}

impl SkillStatus {
    /// `robot_telemetry.status`: 1 running, 2 succeeded, 3 failed.
    pub fn wire(&self) -> i8 {
        match self {
            SkillStatus::Running => 1,
            SkillStatus::Succeeded => 2,
            SkillStatus::Failed(_) => 3,
        }
    }
}

/// One frame's output of a skill.
#[derive(Debug, Clone, PartialEq)]
pub struct SkillOutput {
    /// Robot frame: forward, left, counter-clockwise.
    pub velocity: [f64; 3],
    pub kick_speed: f64,
    pub chip: bool,
    pub dribbler: f64,
    pub status: SkillStatus,
}

impl SkillOutput {
    pub fn drive(velocity: [f64; 3], status: SkillStatus) -> SkillOutput {
        SkillOutput {
            velocity,
            kick_speed: 0.0,
            chip: false,
            dribbler: 0.0,
            status,
        }
    }
}

/// What a skill sees: the world, its own robot, the control period.
pub struct SkillContext<'a> {
    pub world: &'a World,
    pub robot: &'a Estimate,
    pub dt: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkillError {
    #[error(transparent)]
    Unknown(#[from] UnknownName),
    #[error("skill {skill}: parameters: {detail}")]
    Params { skill: String, detail: String },
    /// A running skill was handed a command for another skill (the team never does this).
    #[error("skill {skill} cannot run a {given} command")]
    WrongCommand {
        skill: &'static str,
        given: &'static str,
    },
}

/// The type of skill commands a team runs: one enum of every skill's parameters (the skills
/// crate's `SkillCommand`; an engine test has its own).
pub trait Command: Clone + PartialEq + Debug + Send + Sync + 'static {
    /// Which move skill a team moves with (`pd_move`, `trajectory_move`, `gp_move`): roles get
    /// it in their context and move with it.
    type MoveSkill: Copy + PartialEq + Debug + Send + Sync + 'static;
    /// The registered name of the skill that runs this command (also in telemetry).
    fn skill_name(&self) -> &'static str;
    /// Every name `skill_name` can give: a team checks its registry has them all.
    fn skill_names() -> &'static [&'static str];
    /// Where the command takes the robot, when it is a move (telemetry, arrival times).
    fn target(&self) -> Option<Pose>;
    /// A command from a skill name and its parameters as RON text (`SKILL_REQUEST`, `stp
    /// skill`); an unknown skill or parameter is refused, naming it.
    fn parse(skill: &str, params: &str) -> Result<Self, SkillError>;
}

pub trait Skill<C>: Send {
    fn name(&self) -> &'static str;
    /// What telemetry shows as the skill: its name, unless it is standing in for itself (a
    /// `gp_move` without its policy drives with `pd_move` and says so).
    fn shown_name(&self) -> &'static str {
        self.name()
    }
    /// A new command for this skill while it runs; a refused one leaves the old.
    fn update(&mut self, command: &C) -> Result<(), SkillError>;
    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput;
    /// The plan the last `tick` drove by, when the skill moves by the planner: telemetry shows
    /// its path and the team-mates' planners keep clear of it.
    fn plan(&self) -> Option<&crate::planner::Plan> {
        None
    }
    /// Debug shapes of this frame's tick for `stp view`; `planned` says whether the skill
    /// planned this frame. By default a planning skill draws its plan: where it steers now (the
    /// planner's sub-target, the detour point when the direct way is blocked) and its target.
    /// (The planned path itself travels in telemetry.)
    fn draw(&self, ctx: &SkillContext<'_>, planned: bool, out: &mut crate::draw::Drawing) {
        if let Some(plan) = self.plan().filter(|_| planned) {
            let (s, t) = (plan.sub_target, plan.target);
            let from = ctx.robot.pose.position();
            crate::draw::plan(
                out,
                ctx.world.color,
                ctx.robot.id,
                [from.x, from.y],
                [s.x, s.y],
                [t.x, t.y, t.theta],
            );
        }
    }
}

/// The parameters every move skill takes, so that a role can use any of them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveParams {
    /// Field frame.
    pub target: Pose,
    /// A lower speed limit than the skill's own (STOP).
    #[serde(default)]
    pub max_speed: Option<f64>,
}

impl MoveParams {
    pub fn to(target: Pose) -> MoveParams {
        MoveParams {
            target,
            max_speed: None,
        }
    }
}

/// Makes a skill from its command.
pub type SkillFactory<C> = dyn Fn(&C) -> Result<Box<dyn Skill<C>>, SkillError> + Send + Sync;

/// Skills by name.
pub type SkillRegistry<C> = Registry<SkillFactory<C>>;

/// Makes the skill `command` names.
pub fn create<C: Command>(
    registry: &SkillRegistry<C>,
    command: &C,
) -> Result<Box<dyn Skill<C>>, SkillError> {
    registry.get(command.skill_name())?(command)
}

/// A skill registry with nothing in it yet.
pub fn skill_registry<C>() -> SkillRegistry<C> {
    Registry::new("skill")
}

/// A factory from a plain function.
pub fn factory<C: Command>(
    f: impl Fn(&C) -> Result<Box<dyn Skill<C>>, SkillError> + Send + Sync + 'static,
) -> Arc<SkillFactory<C>> {
    Arc::new(f)
}
