//! `waiter`: go to a given pose with the team's move skill (or a named one) and stay there.

use engine::geometry::{Pose, Vec2};
use engine::role::{parse_role_params, Role, RoleContext, RoleDecision, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaiterParams {
    /// Field frame.
    pub at: Pose,
    /// Another skill than the team's move skill (`stop` in STOP).
    #[serde(default, deserialize_with = "engine::skill::lenient_option")]
    pub skill: Option<String>,
}

pub struct Waiter {
    params: WaiterParams,
}

impl Waiter {
    pub fn factory(params: &ron::Value) -> Result<Box<dyn Role>, RoleError> {
        Ok(Box::new(Waiter {
            params: parse_role_params("waiter", params)?,
        }))
    }
}

impl Role for Waiter {
    fn name(&self) -> &'static str {
        "waiter"
    }

    fn set_params(&mut self, params: &ron::Value) -> Result<(), RoleError> {
        self.params = parse_role_params("waiter", params)?;
        Ok(())
    }

    fn position(&self, _world: &World) -> Option<Vec2> {
        Some(self.params.at.position())
    }

    fn decide(&mut self, ctx: &RoleContext<'_>) -> RoleDecision {
        RoleDecision {
            skill: self
                .params
                .skill
                .clone()
                .unwrap_or_else(|| ctx.move_skill.to_string()),
            params: MoveParams {
                target: self.params.at,
                max_speed: None,
            }
            .to_value(),
        }
    }
}
