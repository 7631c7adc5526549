//! `defender` (between the ball and our goal, outside the penalty area) and `supporter` (open
//! for a pass ahead of the ball); the `attacker` is its own module.

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::world::World;
use serde::{Deserialize, Serialize};
use skills::{NoParams, SkillCommand};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefenderParams {
    /// Sideways from the ball-goal line, m (two defenders: -0.25 and 0.25).
    #[serde(default)]
    pub offset: f64,
}

pub struct Defender {
    params: DefenderParams,
}

/// Distance of the defenders from our goal centre, m (beyond the penalty area).
const DEFENCE_RADIUS: f64 = 1.4;
/// Kept between a defender's hull and the field's lines, m.
const LINE_MARGIN: f64 = 0.05;

/// `p` moved inside the field's lines, the robot's hull and `LINE_MARGIN` with it: a ball in a
/// corner of our half puts the circle's point beside our goal line or past it, where a
/// defender guards nothing and stands in the way of a ball going out (which comes back off it
/// into the robot as STOP begins).
fn inside_lines(world: &World, p: Vec2) -> Vec2 {
    let keep = world.robot.radius + LINE_MARGIN;
    let x = world.field.half_length() - keep;
    let y = world.field.half_width() - keep;
    Vec2::new(p.x.clamp(-x, x), p.y.clamp(-y, y))
}

impl Defender {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Defender(params) = spec else {
            return Err(wrong("defender", spec));
        };
        Ok(Box::new(Defender {
            params: params.clone(),
        }))
    }

    fn spot(&self, world: &World) -> Pose {
        let goal = world.our_goal();
        let ball = world.ball.map(|b| b.position).unwrap_or(Vec2::zeros());
        let mut direction = ball - goal;
        if direction.norm() < 1e-6 {
            direction = Vec2::new(-world.our_side, 0.0);
        }
        let direction = direction.normalize();
        let side = Vec2::new(-direction.y, direction.x);
        let p = inside_lines(
            world,
            goal + direction * DEFENCE_RADIUS + side * self.params.offset,
        );
        let facing = ball - p;
        Pose {
            x: p.x,
            y: p.y,
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role<SkillCommand, RoleSpec> for Defender {
    fn name(&self) -> &'static str {
        "defender"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Defender(params) = spec else {
            return Err(wrong("defender", spec));
        };
        self.params = params.clone();
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(self.spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        ctx.move_skill.to(self.spot(ctx.world))
    }
}

/// `supporter`: open for a pass ahead of the ball on the other side of the field; when a pass
/// comes its way, it goes to meet the ball.
pub struct Supporter {
    /// +1 or -1: the side of the field it waits on, opposite the ball, with hysteresis so a ball
    /// near the middle does not make it run back and forth.
    side: f64,
}

/// The ball must be this far over the middle for the supporter to change sides, m.
const SIDE_HYSTERESIS: f64 = 0.4;

impl Supporter {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Supporter(_) = spec else {
            return Err(wrong("supporter", spec));
        };
        Ok(Box::new(Supporter { side: 1.0 }))
    }

    fn spot(&self, world: &World) -> Pose {
        let ball = world.ball.map(|b| b.position).unwrap_or(Vec2::zeros());
        let forward = -world.our_side;
        let limit = world.field.half_length() - world.field.penalty_area_depth - 0.4;
        let x = (ball.x + forward * 1.8).clamp(-limit, limit);
        let y = self.side * 1.2;
        let facing = ball - Vec2::new(x, y);
        Pose {
            x,
            y,
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role<SkillCommand, RoleSpec> for Supporter {
    fn name(&self) -> &'static str {
        "supporter"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Supporter(_) = spec else {
            return Err(wrong("supporter", spec));
        };
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(self.spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        if let Some(ball) = ctx.world.ball {
            if ball.position.y * self.side > SIDE_HYSTERESIS {
                self.side = -self.side;
            }
            if ball_coming(ctx.robot.pose.position(), &ball) {
                return SkillCommand::Intercept(NoParams {});
            }
        }
        ctx.move_skill.to(self.spot(ctx.world))
    }
}

/// Whether `ball` is rolling at `at` (a pass on its way): faster than 0.5 m/s, more than 0.2 m
/// off, within about 25 degrees of the line to it.
pub fn ball_coming(at: Vec2, ball: &engine::world::Ball) -> bool {
    let to_me = at - ball.position;
    let speed = ball.velocity.norm();
    speed > 0.5 && to_me.norm() > 0.2 && ball.velocity.dot(&to_me) / (speed * to_me.norm()) > 0.9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Yellow's world on a Division B field with the ball lying at `ball`.
    fn world_with_ball(ball: Vec2) -> World {
        engine::test_world::with_ball(ball, Vec2::zeros())
    }

    #[test]
    fn defenders_stand_inside_the_lines_with_the_ball_in_a_corner_of_our_half() {
        for y in [-2.9, -2.0, -1.2, 1.2, 2.0, 2.9] {
            let probe = world_with_ball(Vec2::zeros());
            let ours = probe.our_side;
            let world = world_with_ball(Vec2::new(ours * (probe.field.half_length() - 0.2), y));
            let keep = world.robot.radius + LINE_MARGIN;
            for offset in [-0.3, 0.3] {
                let spot = Defender {
                    params: DefenderParams { offset },
                }
                .spot(&world);
                assert!(
                    spot.x.abs() <= world.field.half_length() - keep + 1e-12
                        && spot.y.abs() <= world.field.half_width() - keep + 1e-12,
                    "ball at y {y}, offset {offset}: spot ({:.3}, {:.3}) past the lines",
                    spot.x,
                    spot.y
                );
            }
        }
    }
}
