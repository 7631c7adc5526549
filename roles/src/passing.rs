//! The roles a play sequences a pass with: `kicker` (to the ball and a kick at a given point:
//! a pass or a shot the play chooses) and `receiver` (waits at a spot facing the ball and meets a
//! ball passed its way).

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use serde::{Deserialize, Serialize};
use skills::kick::KickParams;
use skills::{NoParams, SkillCommand};

use crate::field_player::ball_coming;
use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KickerParams {
    /// Where the ball should go, field frame.
    pub target: (f64, f64),
    /// m/s.
    pub speed: f64,
    #[serde(default)]
    pub chip: bool,
}

pub struct Kicker {
    params: KickerParams,
}

impl Kicker {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Kicker(params) = spec else {
            return Err(wrong("kicker", spec));
        };
        check_speed(params)?;
        Ok(Box::new(Kicker {
            params: params.clone(),
        }))
    }
}

fn check_speed(p: &KickerParams) -> Result<(), RoleError> {
    if p.speed.is_finite() && p.speed > 0.0 && p.speed <= vocab::rules::MAX_KICK_SPEED {
        return Ok(());
    }
    Err(RoleError::Params {
        role: "kicker".into(),
        detail: format!(
            "speed must lie in (0, {}] m/s, is {}",
            vocab::rules::MAX_KICK_SPEED,
            p.speed
        ),
    })
}

impl Role<SkillCommand, RoleSpec> for Kicker {
    fn name(&self) -> &'static str {
        "kicker"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Kicker(params) = spec else {
            return Err(wrong("kicker", spec));
        };
        check_speed(params)?;
        self.params = params.clone();
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        world.ball.map(|b| b.position)
    }
    fn decide(&mut self, _ctx: &RoleContext<'_>) -> SkillCommand {
        SkillCommand::Kick(KickParams {
            target: self.params.target,
            speed: self.params.speed,
            chip: self.params.chip,
        })
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReceiverParams {
    /// Where to wait, field frame (the heading turns to the ball).
    pub at: (f64, f64),
}

pub struct Receiver {
    params: ReceiverParams,
}

impl Receiver {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Receiver(params) = spec else {
            return Err(wrong("receiver", spec));
        };
        Ok(Box::new(Receiver {
            params: params.clone(),
        }))
    }
}

impl Role<SkillCommand, RoleSpec> for Receiver {
    fn name(&self) -> &'static str {
        "receiver"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Receiver(params) = spec else {
            return Err(wrong("receiver", spec));
        };
        self.params = params.clone();
        Ok(())
    }
    fn position(&self, _world: &World) -> Option<Vec2> {
        Some(Vec2::new(self.params.at.0, self.params.at.1))
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let at = Vec2::new(self.params.at.0, self.params.at.1);
        let Some(ball) = ctx.world.ball else {
            return ctx
                .move_skill
                .to(Pose::new(at.x, at.y, ctx.robot.pose.theta));
        };
        if ball_coming(ctx.robot.pose.position(), &ball) {
            return SkillCommand::Intercept(NoParams {});
        }
        let facing = ball.position - at;
        ctx.move_skill.command(MoveParams::to(Pose::new(
            at.x,
            at.y,
            facing.y.atan2(facing.x),
        )))
    }
}
