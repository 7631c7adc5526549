//! `ball_placer`: our ball placement: take the ball and `dribble` it to the referee's designated
//! position, then stand clear of it.

use engine::geometry::Vec2;
use engine::role::{Role, RoleContext, RoleDecision, RoleError};
use engine::world::World;

pub struct BallPlacer;

impl BallPlacer {
    pub fn factory(_params: &ron::Value) -> Result<Box<dyn Role>, RoleError> {
        Ok(Box::new(BallPlacer))
    }
}

impl Role for BallPlacer {
    fn name(&self) -> &'static str {
        "ball_placer"
    }
    fn set_params(&mut self, _params: &ron::Value) -> Result<(), RoleError> {
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        world.ball.map(|b| b.position)
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> RoleDecision {
        let to = ctx.world.game.designated_position;
        let text = format!("(to: ({}, {}), max_speed: 1.0)", to.x, to.y);
        RoleDecision {
            skill: "dribble".into(),
            params: ron::from_str(&text).unwrap_or(ron::Value::Unit),
        }
    }
}
