//! `ball_placer`: our ball placement: take the ball and `dribble` it to the referee's designated
//! position, then stand clear of it.

use engine::geometry::Vec2;
use engine::role::{Role, RoleError};
use engine::world::World;
use skills::dribble::DribbleParams;
use skills::SkillCommand;

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// Carrying speed, m/s.
const CARRY_SPEED: f64 = 1.0;

pub struct BallPlacer;

impl BallPlacer {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::BallPlacer(_) = spec else {
            return Err(wrong("ball_placer", spec));
        };
        Ok(Box::new(BallPlacer))
    }
}

impl Role<SkillCommand, RoleSpec> for BallPlacer {
    fn name(&self) -> &'static str {
        "ball_placer"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::BallPlacer(_) = spec else {
            return Err(wrong("ball_placer", spec));
        };
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        world.ball.map(|b| b.position)
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let to = ctx.world.game.designated_position;
        SkillCommand::Dribble(DribbleParams {
            to: (to.x, to.y),
            max_speed: CARRY_SPEED,
        })
    }
}
