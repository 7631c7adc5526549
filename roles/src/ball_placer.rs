//! `ball_placer`: our ball placement: take the ball and `dribble` it to the referee's designated
//! position, then let go and get clear of it at once. The referee counts the placement when the
//! ball lies still within 0.15 m of the position with every robot 0.05 m off it, and then stops
//! the game: in STOP every robot must be 0.5 m from the ball within a second, so the placer
//! does not wait for the dribble's slow back-off but leaves for a point well outside that.

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use skills::dribble::DribbleParams;
use skills::SkillCommand;
use vocab::rules::{PLACEMENT_STATIONARY_SPEED, PLACEMENT_TOLERANCE, STOP_BALL_DISTANCE_KEPT};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// Carrying speed, m/s.
const CARRY_SPEED: f64 = 1.0;
/// The ball this close to the position is let go, m: well inside the rules' tolerance, so the
/// ball rolling on a little after the release still counts.
const RELEASE_AT: f64 = 0.06;
/// After the release the placer stands this far from the ball (centre to centre), m: outside
/// the distance the team keeps in STOP.
const CLEAR_AT: f64 = STOP_BALL_DISTANCE_KEPT + 0.15;
/// The retreat point keeps this far inside the field lines, m.
const FIELD_MARGIN: f64 = 0.2;

pub struct BallPlacer {
    /// The position the ball was let go at: the placer keeps clear while the ball stays there.
    released_at: Option<Vec2>,
}

impl BallPlacer {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::BallPlacer(_) = spec else {
            return Err(wrong("ball_placer", spec));
        };
        Ok(Box::new(BallPlacer { released_at: None }))
    }
}

/// Where the placer waits after letting go: straight away from the ball, or towards the
/// field's centre when that would leave the field.
fn retreat_point(world: &World, ball: Vec2, robot: Vec2) -> Vec2 {
    let inside = |p: Vec2| {
        p.x.abs() <= world.field.half_length() - FIELD_MARGIN
            && p.y.abs() <= world.field.half_width() - FIELD_MARGIN
    };
    let away = robot - ball;
    if away.norm() > 1e-6 {
        let p = ball + away.normalize() * CLEAR_AT;
        if inside(p) {
            return p;
        }
    }
    let centre = -ball;
    let direction = if centre.norm() > 1e-6 {
        centre.normalize()
    } else {
        Vec2::new(-1.0, 0.0)
    };
    ball + direction * CLEAR_AT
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
        let dribble = SkillCommand::Dribble(DribbleParams {
            to: (to.x, to.y),
            max_speed: CARRY_SPEED,
        });
        let Some(ball) = ctx.world.ball else {
            return dribble;
        };
        let off = (ball.position - to).norm();
        let still = ball.velocity.norm() < PLACEMENT_STATIONARY_SPEED;
        // A new position, or the ball knocked out of the tolerance: place it (again).
        if self.released_at != Some(to) || off > PLACEMENT_TOLERANCE {
            self.released_at = None;
        }
        if self.released_at.is_none() && off < RELEASE_AT && still {
            self.released_at = Some(to);
        }
        if self.released_at.is_none() {
            return dribble;
        }
        // Let go (the stop skill turns the dribbler off) and back away from the ball.
        let robot = ctx.robot.pose.position();
        let at = retreat_point(ctx.world, ball.position, robot);
        let facing = ball.position - at;
        SkillCommand::Stop(MoveParams::to(Pose {
            x: at.x,
            y: at.y,
            theta: facing.y.atan2(facing.x),
        }))
    }
}
