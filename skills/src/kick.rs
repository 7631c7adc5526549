//! `kick`: get behind the ball on the line to the target, face the target, drive into the ball
//! with the kicker armed. The simulator's (and a robot's) kicker fires when the ball touches the
//! flat front. A ball at the line of a defense area the robot may not enter, where it could not
//! stand behind it, is first pulled out (`dribble`, taken facing the area).

use engine::geometry::{to_robot_frame, wrap_angle, Pose, Vec2};
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};
use engine::world::World;
use serde::{Deserialize, Serialize};

use crate::command::SkillCommand;
use crate::pd_move::wrong;

use crate::ball_skills::front_to_ball;
use crate::dribble::{Dribble, DribbleParams};
use crate::trajectory_move::{LimitsFrom, TrajectoryMove};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KickParams {
    /// Where the ball should go, field frame.
    pub target: (f64, f64),
    /// m/s (capped at the rules' `MAX_KICK_SPEED` and the kicker's own).
    #[serde(default = "default_speed")]
    pub speed: f64,
    #[serde(default)]
    pub chip: bool,
}

fn default_speed() -> f64 {
    5.0
}

/// Where the approach waits behind the ball, beyond touching, m.
const BEHIND: f64 = 0.08;
/// Aligned enough to go for the ball: across the line, m, and heading, rad.
const ALIGNED_M: f64 = 0.025;
const ALIGNED_RAD: f64 = 0.08;
/// Speed into the ball, m/s.
const PUSH_SPEED: f64 = 0.6;

pub struct Kick {
    params: KickParams,
    approach: TrajectoryMove,
    kicked: bool,
    /// Pulling the ball out from a defense area's line first.
    pull: Option<Dribble>,
}

/// How far out from a defense area's line a ball is pulled before it is kicked, m: then the spot
/// behind it is clear of the area whichever way it is kicked.
const PULL_OUT_M: f64 = 0.4;
/// How far beyond touching a ball it cannot reach (in a defense area or on its line) the robot
/// waits outside, m.
const WAIT_OUTSIDE_M: f64 = 0.15;

/// Where the robot stands to kick the ball at `ball` towards `target`: behind it on the line.
pub fn approach_spot(world: &World, ball: Vec2, target: Vec2) -> Vec2 {
    let line = target - ball;
    let direction = if line.norm() > 1e-6 {
        line.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    ball - direction * (front_to_ball(world) + BEHIND)
}

/// Whether robot `me` can stand at the approach spot for a kick from `ball` to `target`: no
/// other robot's hull on it, its hull inside the walls, outside the defense areas `me` may not
/// enter. A ball pressed against a robot that stands still cannot be kicked away from it: the
/// attacker waited behind it until the referee restarted the game 10 s later.
pub fn approach_free(world: &World, me: u32, ball: Vec2, target: Vec2) -> bool {
    let spot = approach_spot(world, ball, target);
    let clear = 2.0 * world.robot.radius + 0.01;
    let taken = world
        .ours
        .iter()
        .filter(|r| r.id != me)
        .chain(world.theirs.iter())
        .any(|r| (r.pose.position() - spot).norm() < clear);
    !taken
        && world.field.in_playing_area(
            spot.x,
            spot.y,
            world.robot.radius - world.field.boundary_width,
        )
        && engine::guard::area_blocks(world, me, spot).is_none()
}

impl Kick {
    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::Kick(params) = command else {
            return Err(wrong("kick", command));
        };
        Ok(Box::new(Kick {
            params: params.clone(),
            approach: TrajectoryMove::new(MoveParams::to(Pose::default()), LimitsFrom::Robot),
            kicked: false,
            pull: None,
        }))
    }
}

impl Kick {
    /// While the spot `behind` the ball is in a defense area the robot may not enter (or the
    /// guard would stop it short of it), the ball is pulled `PULL_OUT_M` out from that area's
    /// line, or, when the robot cannot put its front on it from outside either (the ball lies in
    /// the area or on its line), the robot waits outside facing it; `None` once the spot is clear
    /// and the kick goes on.
    fn pull_out(
        &mut self,
        ctx: &SkillContext<'_>,
        ball: Vec2,
        behind: Vec2,
    ) -> Option<SkillOutput> {
        let blocked = engine::guard::area_blocks(ctx.world, ctx.robot.id, behind);
        let Some(outward) = blocked.filter(|_| !self.kicked) else {
            self.pull = None;
            return None;
        };
        let front = front_to_ball(ctx.world);
        let contact = ball + outward * front;
        if engine::guard::area_blocks(ctx.world, ctx.robot.id, contact).is_some() {
            self.pull = None;
            let wait = ball + outward * (front + WAIT_OUTSIDE_M);
            self.approach.set_move(MoveParams::to(Pose {
                x: wait.x,
                y: wait.y,
                theta: (-outward.y).atan2(-outward.x),
            }));
            self.approach
                .set_avoid_robots(crate::ball_skills::plans_here(ctx));
            let mut out = self.approach.tick(ctx);
            out.status = SkillStatus::Running;
            return Some(out);
        }
        let pull = self.pull.get_or_insert_with(|| {
            let to = ball + outward * PULL_OUT_M;
            Dribble::new(DribbleParams {
                to: (to.x, to.y),
                max_speed: 0.5,
            })
        });
        let mut out = pull.tick(ctx);
        if out.status != SkillStatus::Running {
            // Out (or lost): the next frame looks again.
            self.pull = None;
        }
        out.status = SkillStatus::Running;
        Some(out)
    }
}

impl Skill<SkillCommand> for Kick {
    fn name(&self) -> &'static str {
        "kick"
    }

    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::Kick(params) = command else {
            return Err(wrong("kick", command));
        };
        self.params = params.clone();
        Ok(())
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let Some(ball) = ctx.world.ball else {
            return SkillOutput::drive([0.0; 3], SkillStatus::Failed("no ball in sight".into()));
        };
        let target = Vec2::new(self.params.target.0, self.params.target.1);
        let to_target = target - ball.position;
        if to_target.norm() < 1e-6 {
            return SkillOutput::drive([0.0; 3], SkillStatus::Failed("target on the ball".into()));
        }
        let direction = to_target.normalize();
        // The ball leaving fast along the line: done.
        if self.kicked && ball.velocity.dot(&direction) > 1.0 {
            return SkillOutput::drive([0.0; 3], SkillStatus::Succeeded);
        }
        let behind = ball.position - direction * (front_to_ball(ctx.world) + BEHIND);
        if let Some(out) = self.pull_out(ctx, ball.position, behind) {
            return out;
        }
        let heading = direction.y.atan2(direction.x);
        let position = ctx.robot.pose.position();
        let relative = position - ball.position;
        let along = relative.dot(&direction);
        let across = (relative - direction * along).norm();
        let heading_error = wrap_angle(heading - ctx.robot.pose.theta);
        let lined_up = along < -front_to_ball(ctx.world) + 0.02
            && along > -(front_to_ball(ctx.world) + BEHIND + 0.1)
            && across < ALIGNED_M
            && heading_error.abs() < ALIGNED_RAD;
        if lined_up {
            // Into the ball with the kicker armed, steering onto the line.
            let normal = Vec2::new(-direction.y, direction.x);
            let side = relative.dot(&normal);
            let field = direction * PUSH_SPEED - normal * (side * 4.0);
            let local = to_robot_frame(field, ctx.robot.pose.theta);
            self.kicked = true;
            return SkillOutput {
                velocity: [local.x, local.y, heading_error * 4.0],
                kick_speed: self.params.speed.clamp(
                    0.0,
                    vocab::rules::MAX_KICK_SPEED.min(ctx.world.robot.kicker.max_speed),
                ),
                chip: self.params.chip,
                dribbler: 0.0,
                status: SkillStatus::Running,
            };
        }
        // Behind the ball; from in front of it, first out to the side so as not to push it.
        let waypoint = if along > -front_to_ball(ctx.world) && across < 0.25 {
            let normal = Vec2::new(-direction.y, direction.x);
            let side = if relative.dot(&normal) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            ball.position + normal * (side * 0.3) - direction * 0.1
        } else {
            behind
        };
        self.approach.set_move(MoveParams::to(Pose {
            x: waypoint.x,
            y: waypoint.y,
            theta: heading,
        }));
        self.approach
            .set_avoid_robots(crate::ball_skills::plans_here(ctx));
        let mut out = self.approach.tick(ctx);
        out.status = SkillStatus::Running;
        out
    }
}
