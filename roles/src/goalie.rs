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
/// The ball towards our goal faster than this counts as a shot, m/s; a shot ends when the ball
/// is slower than `SHOT_OVER_SPEED` (a ball near the threshold, its estimate noisy, would
/// switch the goalie between its two spots every few frames).
const SHOT_SPEED: f64 = 0.5;
const SHOT_OVER_SPEED: f64 = 0.3;
/// How far beside a post a ball may pass and still count as a shot, m, and how soon it must
/// reach our goal line, s.
const WIDE_OF_GOAL: f64 = 0.2;
const SHOT_HORIZON_S: f64 = 2.0;
/// A ball in our defense area slower than this is the goalie's to clear, m/s.
const CLEAR_BELOW: f64 = 0.3;
/// How far up the field a clearance aims (from the goal centre) and how hard, m and m/s.
const CLEAR_DISTANCE: f64 = 3.0;
const CLEAR_SPEED: f64 = 4.0;

pub struct Goalie {
    /// Whether a shot is on (with hysteresis, see `SHOT_SPEED`).
    shot: bool,
}

impl Goalie {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Goalie(_) = spec else {
            return Err(wrong("goalie", spec));
        };
        Ok(Box::new(Goalie { shot: false }))
    }

    /// Whether a shot is on: the ball coming at our goal faster than `SHOT_SPEED`, until it is
    /// slower than `SHOT_OVER_SPEED` (after `was`, last frame's answer).
    /// A ball that will pass wider than `WIDE_OF_GOAL` beside a post, or that takes longer
    /// than `SHOT_HORIZON_S` to reach our line, is no shot (a slow ball far away: its crossing
    /// point is a guess that swings with every frame's estimate). Each test is looser for a
    /// shot already on.
    fn shot_on(world: &World, was: bool) -> bool {
        let (speed, wide, horizon) = if was {
            (SHOT_OVER_SPEED, 2.0 * WIDE_OF_GOAL, 1.5 * SHOT_HORIZON_S)
        } else {
            (SHOT_SPEED, WIDE_OF_GOAL, SHOT_HORIZON_S)
        };
        let line = world.our_side * world.field.half_length();
        world.ball.is_some_and(|b| {
            let towards = b.velocity.x * world.our_side;
            towards > speed && {
                let time = (line - b.position.x) / b.velocity.x;
                let crossing = b.position.y + b.velocity.y * time;
                time < horizon && crossing.abs() <= world.field.goal_width / 2.0 + wide
            }
        })
    }

    /// Where to stand; `shot`: against a shot, where it crosses our line.
    pub fn spot(world: &World, shot: bool) -> Pose {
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
        let y =
            if shot && ball.velocity.x.abs() > 1e-6 && (x - ball.position.x) * world.our_side > 0.0
            {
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
        Some(Goalie::spot(world, self.shot).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let world = ctx.world;
        // A ball lying in our area in open play: nobody else may take it (the rules), so the
        // goalie chips it up the field, away from the middle of the goal. So too a ball just
        // outside, where a field player's hull would cross the line to touch it: left there, it
        // lay still for 10 s until the referee restarted the game (plus 1 cm for the ball's
        // estimate wobbling across the edge).
        let running = world.game.state(world.color) == vocab::GameState::Running;
        let band = skills::ball_skills::area_unreachable_band(world) + 0.01;
        if let Some(ball) = world.ball.filter(|b| {
            running
                && b.velocity.norm() < CLEAR_BELOW
                && world
                    .field
                    .in_penalty_area(b.position.x, b.position.y, world.our_side, band)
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
        self.shot = Goalie::shot_on(world, self.shot);
        let shot = self.shot;
        // In STOP everyone keeps to 1.5 m/s, the goalie too.
        let stopped = ctx.world.game.command == vocab::RefereeCommand::Stop;
        let skill = if shot {
            MoveSkill::TrajectoryMove
        } else {
            ctx.move_skill
        };
        skill.command(MoveParams {
            target: Goalie::spot(ctx.world, shot),
            max_speed: stopped.then_some(vocab::rules::STOP_SPEED_KEPT),
        })
    }
    fn is_goalie(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Yellow's world (defending the goal at negative x) with the ball at `at` moving at `v`.
    fn world_with_ball(at: (f64, f64), v: (f64, f64)) -> World {
        let mut world = engine::test_world::with_ball(Vec2::new(at.0, at.1), Vec2::new(v.0, v.1));
        world.our_side = -1.0;
        world
    }

    #[test]
    fn the_goalie_clears_a_still_ball_just_outside_its_area_where_no_field_player_reaches() {
        let decide = |outside: f64| {
            let line = -(4.5 - 1.0);
            let mut world = world_with_ball((line + outside, 0.3), (0.0, 0.0));
            world.game.command = vocab::RefereeCommand::ForceStart;
            let robot = engine::tracker::Estimate {
                id: 0,
                pose: engine::geometry::Pose::new(-4.3, 0.0, 0.0),
                velocity: Vec2::zeros(),
                angular: 0.0,
                visible: true,
            };
            let mut goalie = Goalie { shot: false };
            goalie.decide(&RoleContext {
                world: &world,
                robot: &robot,
                move_skill: skills::MoveSkill::PdMove,
                last: None,
                dt: 0.01,
            })
        };
        assert!(matches!(decide(-0.2), SkillCommand::Kick(_)), "inside");
        assert!(matches!(decide(0.03), SkillCommand::Kick(_)), "on the line");
        // Far enough out for a field player to take: the goalie stays in goal.
        assert!(!matches!(decide(0.2), SkillCommand::Kick(_)));
    }

    #[test]
    fn a_shot_needs_speed_aim_and_nearness_and_ends_later_than_it_begins() {
        // 1 m/s at the goal's middle from 1.5 m: a shot.
        let shot = world_with_ball((-3.0, 0.0), (-1.0, 0.0));
        assert!(Goalie::shot_on(&shot, false));
        // 0.4 m/s: not fast enough to begin a shot, fast enough to keep one on.
        let slow = world_with_ball((-4.0, 0.0), (-0.4, 0.0));
        assert!(!Goalie::shot_on(&slow, false));
        assert!(Goalie::shot_on(&slow, true));
        // Aimed 0.4 m beside the post (the goal is 1 m wide): a miss, not a shot.
        let wide = world_with_ball((-3.0, 0.9), (-1.0, 0.0));
        assert!(!Goalie::shot_on(&wide, false));
        // 1 m/s from 4.5 m away reaches the line in 4.5 s: a rolling ball, not a shot.
        let far = world_with_ball((0.0, 0.0), (-1.0, 0.0));
        assert!(!Goalie::shot_on(&far, false));
        // Away from our goal: never.
        let away = world_with_ball((-3.0, 0.0), (1.0, 0.0));
        assert!(!Goalie::shot_on(&away, true));
        // Against the shot the goalie stands where it crosses the line, else on the line to
        // the ball.
        let towards_post = world_with_ball((-3.0, 0.0), (-1.5, -0.4));
        let x = -(4.5 - IN_FRONT);
        let crossing = -0.4 * (x + 3.0) / -1.5;
        assert!((Goalie::spot(&towards_post, true).y - crossing).abs() < 1e-9);
        assert!(Goalie::spot(&towards_post, false).y.abs() < 1e-9);
    }
}
