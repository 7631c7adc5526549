//! `get_ball` (behind the ball facing a point, dribbler on, until the ball sits on the front) and
//! `intercept` (to the first point of the ball's path the robot can reach before the ball,
//! facing the ball).

use engine::geometry::{wrap_angle, Pose, Vec2};
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};
use engine::trajectory::time_to_reach;
use engine::world::World;
use serde::{Deserialize, Serialize};

use crate::command::SkillCommand;
use crate::pd_move::wrong;

use crate::trajectory_move::{LimitsFrom, TrajectoryMove};

/// Centre of our robot (the world's spec) to the ball's centre when it touches the front, m.
pub(crate) fn front_to_ball(world: &World) -> f64 {
    world.robot.front_to_ball(vocab::ball::builtin().radius)
}

/// How far outside a defense area's line a ball still lies beyond a field player's reach, m: its
/// front would touch the ball only with the hull within the guard's gap of the area, so `kick`
/// waits outside. The goalie takes such a ball (it may leave its area), or nobody would.
pub fn area_unreachable_band(world: &World) -> f64 {
    (world.robot.radius + engine::guard::AREA_GAP_M - front_to_ball(world)).max(0.0)
}

/// Within this of the ball a ball skill drives straight at other robots and the walls (the
/// planner keeps it out of the defense areas and the ball's circle only): the others near the
/// ball are what it fights for the ball with, and a ball at the wall must be fetched, m.
pub(crate) const STRAIGHT_NEAR_BALL_M: f64 = 0.6;

/// Whether our robot is far enough from the ball to plan round robots.
pub(crate) fn plans_here(ctx: &SkillContext<'_>) -> bool {
    ctx.world
        .ball
        .as_ref()
        .is_none_or(|b| (b.position - ctx.robot.pose.position()).norm() > STRAIGHT_NEAR_BALL_M)
}

pub(crate) fn mover() -> TrajectoryMove {
    TrajectoryMove::new(MoveParams::to(Pose::default()), LimitsFrom::Robot)
}

fn steer(
    mover: &mut TrajectoryMove,
    ctx: &SkillContext<'_>,
    at: Vec2,
    theta: f64,
    max_speed: Option<f64>,
) -> SkillOutput {
    mover.set_move(MoveParams {
        target: Pose {
            x: at.x,
            y: at.y,
            theta,
        },
        max_speed,
    });
    mover.set_avoid_robots(plans_here(ctx));
    mover.tick(ctx)
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GetBallParams {
    /// The point to face with the ball on the front (e.g. their goal), field frame.
    pub facing: (f64, f64),
}

pub struct GetBall {
    params: GetBallParams,
    mover: TrajectoryMove,
    /// Frames in a row the ball has sat on the front.
    holding_for: u32,
}

/// How far into the ball `get_ball` aims its front, m: a move settles within its 2 cm, and one
/// aimed 5 mm in settled 3 mm short of the ball (the wheeled robot never held it); 2 cm in
/// pushed the ball away before the dribbler caught it (ball placements failed).
const PRESS_M: f64 = 0.01;

/// The ball on the front this many frames in a row counts as held (estimates wobble by
/// millimetres; contact lasts).
const HELD_FRAMES: u32 = 10;

impl GetBall {
    pub fn new(params: GetBallParams) -> GetBall {
        GetBall {
            params,
            mover: mover(),
            holding_for: 0,
        }
    }

    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::GetBall(params) = command else {
            return Err(wrong("get_ball", command));
        };
        Ok(Box::new(GetBall::new(params.clone())))
    }
}

impl Skill<SkillCommand> for GetBall {
    fn name(&self) -> &'static str {
        "get_ball"
    }
    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::GetBall(params) = command else {
            return Err(wrong("get_ball", command));
        };
        self.params = params.clone();
        Ok(())
    }
    fn plan(&self) -> Option<&engine::planner::Plan> {
        self.mover.plan()
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let Some(ball) = ctx.world.ball else {
            return SkillOutput::drive([0.0; 3], SkillStatus::Failed("no ball in sight".into()));
        };
        let facing = Vec2::new(self.params.facing.0, self.params.facing.1) - ball.position;
        let direction = if facing.norm() > 1e-6 {
            facing.normalize()
        } else {
            Vec2::new(1.0, 0.0)
        };
        let heading = direction.y.atan2(direction.x);
        let position = ctx.robot.pose.position();
        let relative = ball.position - position;
        let local_ahead = relative.dot(&Vec2::new(
            ctx.robot.pose.theta.cos(),
            ctx.robot.pose.theta.sin(),
        ));
        let on_front = relative.norm() < front_to_ball(ctx.world) + 0.003
            && local_ahead > front_to_ball(ctx.world) - 0.01
            && (ball.velocity - ctx.robot.velocity).norm() < 0.2;
        self.holding_for = if on_front { self.holding_for + 1 } else { 0 };
        let held = self.holding_for >= HELD_FRAMES;
        let aligned = wrap_angle(heading - ctx.robot.pose.theta).abs() < 0.1;
        // Behind the ball, then slowly onto it.
        let close = (position - (ball.position - direction * front_to_ball(ctx.world))).norm()
            < 0.12
            && aligned;
        // Onto it: the target `PRESS_M` inside the ball, so a move that settles short of it
        // still has the front on the ball.
        let at = if close {
            ball.position - direction * (front_to_ball(ctx.world) - PRESS_M)
        } else {
            ball.position - direction * (front_to_ball(ctx.world) + 0.1)
        };
        let mut out = steer(&mut self.mover, ctx, at, heading, close.then_some(0.5));
        out.dribbler = if close || on_front { 1.0 } else { 0.0 };
        out.status = if held && aligned {
            SkillStatus::Succeeded
        } else {
            SkillStatus::Running
        };
        out
    }
}

pub struct Intercept {
    mover: TrajectoryMove,
}

impl Intercept {
    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::Intercept(_) = command else {
            return Err(wrong("intercept", command));
        };
        Ok(Box::new(Intercept { mover: mover() }))
    }
}

/// The ball's speed falls by about this much per second while it rolls, m/s^2 (a conservative
/// middle between sliding and rolling).
const BALL_DECELERATION: f64 = 0.5;

impl Skill<SkillCommand> for Intercept {
    fn name(&self) -> &'static str {
        "intercept"
    }
    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::Intercept(_) = command else {
            return Err(wrong("intercept", command));
        };
        Ok(())
    }
    fn plan(&self) -> Option<&engine::planner::Plan> {
        self.mover.plan()
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let Some(ball) = ctx.world.ball else {
            return SkillOutput::drive([0.0; 3], SkillStatus::Failed("no ball in sight".into()));
        };
        let position = ctx.robot.pose.position();
        let speed = ball.velocity.norm();
        // The first point along the ball's path (sampled every 50 ms for 3 s) the robot gets to
        // before the ball does; the ball's resting point otherwise.
        let mut target = ball.position;
        if speed > 0.05 {
            let direction = ball.velocity / speed;
            let stop_time = speed / BALL_DECELERATION;
            for k in 1..=60 {
                let t = (k as f64 * 0.05).min(stop_time);
                let travelled = speed * t - 0.5 * BALL_DECELERATION * t * t;
                let point = ball.position + direction * travelled;
                target = point;
                let limits = &ctx.world.robot.limits;
                let robot_time = time_to_reach(
                    position,
                    ctx.robot.velocity,
                    point,
                    limits.max_speed,
                    limits.max_acceleration,
                );
                if robot_time <= t || t >= stop_time {
                    break;
                }
            }
        }
        let facing = ball.position - target;
        let theta = if facing.norm() > 1e-3 {
            facing.y.atan2(facing.x)
        } else {
            ctx.robot.pose.theta
        };
        let mut out = steer(&mut self.mover, ctx, target, theta, None);
        let touching = (ball.position - position).norm() < front_to_ball(ctx.world) + 0.03;
        out.status = if touching || (speed < 0.05 && (target - position).norm() < 0.1) {
            SkillStatus::Succeeded
        } else {
            SkillStatus::Running
        };
        out
    }
}
