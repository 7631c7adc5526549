//! `goalie`: on a line just in front of our goal, between the ball and the goal (or where a shot
//! would cross the line), facing the ball; a ball come to rest in our defense area, where no
//! one else may fetch it, it clears (chipped up the field). Always the goalie's robot.

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use skills::{MoveSkill, SkillCommand};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// How far in front of the goal line the goalie stands, m.
const IN_FRONT: f64 = 0.15;
/// The ball towards our goal faster than this counts as a shot, m/s.
const SHOT_SPEED: f64 = 0.5;
/// A ball in our defense area slower than this is the goalie's to clear, m/s.
const CLEAR_BELOW: f64 = 0.3;
/// How far up the field a clearance aims (from the goal centre) and how hard, m and m/s.
const CLEAR_DISTANCE: f64 = 3.0;
const CLEAR_SPEED: f64 = 4.0;

pub struct Goalie;

impl Goalie {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Goalie(_) = spec else {
            return Err(wrong("goalie", spec));
        };
        Ok(Box::new(Goalie))
    }

    /// Where to stand.
    pub fn spot(world: &World) -> Pose {
        let field = &world.field;
        let x = world.our_side * (field.half_length() - IN_FRONT);
        let reach = field.goal_width / 2.0 - 0.05;
        let Some(ball) = world.ball else {
            return Pose {
                x,
                y: 0.0,
                theta: if world.our_side > 0.0 {
                    std::f64::consts::PI
                } else {
                    0.0
                },
            };
        };
        let towards_goal = ball.velocity.x * world.our_side;
        let y = if towards_goal > SHOT_SPEED && (x - ball.position.x) * world.our_side > 0.0 {
            // Where the shot crosses our line.
            ball.position.y + ball.velocity.y * (x - ball.position.x) / ball.velocity.x
        } else {
            // On the line from the goal centre to the ball.
            let goal = world.our_goal();
            let dx = ball.position.x - goal.x;
            if dx.abs() < 1e-6 || (x - goal.x) / dx < 0.0 {
                ball.position.y
            } else {
                goal.y + (ball.position.y - goal.y) * ((x - goal.x) / dx).min(1.0)
            }
        };
        let facing = ball.position - Vec2::new(x, y);
        Pose {
            x,
            y: y.clamp(-reach, reach),
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role<SkillCommand, RoleSpec> for Goalie {
    fn name(&self) -> &'static str {
        "goalie"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Goalie(_) = spec else {
            return Err(wrong("goalie", spec));
        };
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(Goalie::spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let world = ctx.world;
        // A ball lying in our area in open play: nobody else may take it (the rules), so the
        // goalie chips it up the field, away from the middle of the goal.
        let running = world.game.command.game_state(world.color) == vocab::GameState::Running;
        if let Some(ball) = world.ball.filter(|b| {
            running
                && b.velocity.norm() < CLEAR_BELOW
                && world
                    .field
                    .in_penalty_area(b.position.x, b.position.y, world.our_side, 0.0)
        }) {
            let side = if ball.position.y >= 0.0 { 1.0 } else { -1.0 };
            let goal = world.our_goal();
            return SkillCommand::Kick(skills::kick::KickParams {
                target: (
                    goal.x - world.our_side * CLEAR_DISTANCE,
                    side * world.field.half_width() * 0.6,
                ),
                speed: CLEAR_SPEED,
                chip: true,
            });
        }
        // Against a shot the fastest move there is, whatever the team's move skill.
        let shot = ctx
            .world
            .ball
            .is_some_and(|b| b.velocity.x * ctx.world.our_side > SHOT_SPEED);
        // In STOP everyone keeps to 1.5 m/s, the goalie too.
        let stopped = ctx.world.game.command == vocab::RefereeCommand::Stop;
        let skill = if shot {
            MoveSkill::TrajectoryMove
        } else {
            ctx.move_skill
        };
        skill.command(MoveParams {
            target: Goalie::spot(ctx.world),
            max_speed: stopped.then_some(vocab::rules::STOP_SPEED_KEPT),
        })
    }
    fn is_goalie(&self) -> bool {
        true
    }
}
