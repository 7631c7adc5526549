//! `halt` (stand still), `velocity` (a given robot-frame command, e.g. a role's own controller)
//! and `stop` (the STOP rules: at most 1.5 m/s and 0.5 m from the ball, moving to a target
//! pushed out of that circle).

use engine::geometry::{Pose, Vec2};
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};

use crate::command::SkillCommand;
use crate::pd_move::wrong;
use crate::trajectory_move::{LimitsFrom, TrajectoryMove};

pub struct Halt;

impl Halt {
    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::Halt(_) = command else {
            return Err(wrong("halt", command));
        };
        Ok(Box::new(Halt))
    }
}

impl Skill<SkillCommand> for Halt {
    fn name(&self) -> &'static str {
        "halt"
    }
    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::Halt(_) = command else {
            return Err(wrong("halt", command));
        };
        Ok(())
    }
    fn tick(&mut self, _ctx: &SkillContext<'_>) -> SkillOutput {
        SkillOutput::drive([0.0; 3], SkillStatus::Running)
    }
}

/// `velocity`'s parameters: the command, robot frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityParams {
    pub vx: f64,
    pub vy: f64,
    pub omega: f64,
}

pub struct Velocity {
    command: [f64; 3],
}

impl Velocity {
    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::Velocity(p) = command else {
            return Err(wrong("velocity", command));
        };
        Ok(Box::new(Velocity {
            command: [p.vx, p.vy, p.omega],
        }))
    }
}

impl Skill<SkillCommand> for Velocity {
    fn name(&self) -> &'static str {
        "velocity"
    }
    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::Velocity(p) = command else {
            return Err(wrong("velocity", command));
        };
        self.command = [p.vx, p.vy, p.omega];
        Ok(())
    }
    fn tick(&mut self, _ctx: &SkillContext<'_>) -> SkillOutput {
        SkillOutput::drive(self.command, SkillStatus::Running)
    }
}

use vocab::rules::{STOP_BALL_DISTANCE_KEPT, STOP_SPEED_KEPT};

pub struct Stop {
    params: MoveParams,
    inner: TrajectoryMove,
}

impl Stop {
    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::Stop(params) = command else {
            return Err(wrong("stop", command));
        };
        Ok(Box::new(Stop {
            inner: TrajectoryMove::new(*params, LimitsFrom::Robot),
            params: *params,
        }))
    }
}

/// `target` moved out of the circle of `radius` around `ball` (straight away from the ball).
pub fn outside_circle(target: Pose, ball: Vec2, radius: f64) -> Pose {
    let offset = Vec2::new(target.x, target.y) - ball;
    let distance = offset.norm();
    if distance >= radius {
        return target;
    }
    let direction = if distance > 1e-6 {
        offset / distance
    } else {
        Vec2::new(-1.0, 0.0)
    };
    let p = ball + direction * radius;
    Pose {
        x: p.x,
        y: p.y,
        theta: target.theta,
    }
}

impl Skill<SkillCommand> for Stop {
    fn name(&self) -> &'static str {
        "stop"
    }
    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::Stop(params) = command else {
            return Err(wrong("stop", command));
        };
        self.params = *params;
        Ok(())
    }
    fn plan(&self) -> Option<&engine::planner::Plan> {
        self.inner.plan()
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let mut target = self.params.target;
        if let Some(ball) = ctx.world.ball {
            target = outside_circle(target, ball.position, STOP_BALL_DISTANCE_KEPT);
        }
        let speed = self
            .params
            .max_speed
            .map_or(STOP_SPEED_KEPT, |m| m.min(STOP_SPEED_KEPT));
        self.inner.set_move(MoveParams {
            target,
            max_speed: Some(speed),
        });
        self.inner.tick(ctx)
    }
}
