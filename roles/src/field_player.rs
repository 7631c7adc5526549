//! `defender` (between the ball and our goal, outside the penalty area) and `attacker` (to the
//! ball and a shot at their goal).

use engine::geometry::{Pose, Vec2};
use engine::role::{parse_role_params, Role, RoleContext, RoleDecision, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use serde::{Deserialize, Serialize};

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

impl Defender {
    pub fn factory(params: &ron::Value) -> Result<Box<dyn Role>, RoleError> {
        let params = if *params == ron::Value::Unit {
            DefenderParams::default()
        } else {
            parse_role_params("defender", params)?
        };
        Ok(Box::new(Defender { params }))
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
        let p = goal + direction * DEFENCE_RADIUS + side * self.params.offset;
        let facing = ball - p;
        Pose {
            x: p.x,
            y: p.y,
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role for Defender {
    fn name(&self) -> &'static str {
        "defender"
    }
    fn set_params(&mut self, params: &ron::Value) -> Result<(), RoleError> {
        self.params = parse_role_params("defender", params)?;
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(self.spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> RoleDecision {
        RoleDecision {
            skill: ctx.move_skill.to_string(),
            params: MoveParams {
                target: self.spot(ctx.world),
                max_speed: None,
            }
            .to_value(),
        }
    }
}

pub struct Attacker;

impl Attacker {
    pub fn factory(_params: &ron::Value) -> Result<Box<dyn Role>, RoleError> {
        Ok(Box::new(Attacker))
    }

    /// Where to shoot: the side of their goal farther from their nearest robot.
    fn aim(world: &World) -> Vec2 {
        let goal = world.their_goal();
        let half = world.field.goal_width / 2.0 - 0.12;
        let keeper = world
            .theirs
            .iter()
            .min_by(|a, b| {
                let da = (a.pose.position() - goal).norm();
                let db = (b.pose.position() - goal).norm();
                da.total_cmp(&db)
            })
            .map(|r| r.pose.y)
            .unwrap_or(0.0);
        Vec2::new(
            goal.x - world.our_side * 0.1,
            if keeper > 0.0 { -half } else { half },
        )
    }
}

impl Role for Attacker {
    fn name(&self) -> &'static str {
        "attacker"
    }
    fn set_params(&mut self, _params: &ron::Value) -> Result<(), RoleError> {
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        world.ball.map(|b| b.position)
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> RoleDecision {
        let aim = Attacker::aim(ctx.world);
        let text = format!("(target: ({}, {}), speed: 5.5)", aim.x, aim.y);
        RoleDecision {
            skill: "kick".into(),
            params: ron::from_str(&text).unwrap_or(ron::Value::Unit),
        }
    }
}
