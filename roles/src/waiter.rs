//! `waiter`: go to a given pose with the team's move skill (or a named one) and stay there.

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use serde::{Deserialize, Serialize};
use skills::{MoveSkill, SkillCommand};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// What a waiter moves with when not the team's move skill.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaitWith {
    /// Under the STOP rules (at most the STOP speed, clear of the ball).
    Stop,
    PdMove,
    TrajectoryMove,
    GpMove,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaiterParams {
    /// Field frame.
    pub at: Pose,
    /// Another skill than the team's move skill (`stop` in STOP).
    #[serde(default)]
    pub skill: Option<WaitWith>,
}

pub struct Waiter {
    params: WaiterParams,
}

impl Waiter {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Waiter(params) = spec else {
            return Err(wrong("waiter", spec));
        };
        Ok(Box::new(Waiter {
            params: params.clone(),
        }))
    }
}

impl Role<SkillCommand, RoleSpec> for Waiter {
    fn name(&self) -> &'static str {
        "waiter"
    }

    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Waiter(params) = spec else {
            return Err(wrong("waiter", spec));
        };
        self.params = params.clone();
        Ok(())
    }

    fn position(&self, _world: &World) -> Option<Vec2> {
        Some(self.params.at.position())
    }

    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let to = MoveParams::to(self.params.at);
        match self.params.skill {
            None => ctx.move_skill.command(to),
            Some(WaitWith::Stop) => SkillCommand::Stop(to),
            Some(WaitWith::PdMove) => MoveSkill::PdMove.command(to),
            Some(WaitWith::TrajectoryMove) => MoveSkill::TrajectoryMove.command(to),
            Some(WaitWith::GpMove) => MoveSkill::GpMove.command(to),
        }
    }
}
