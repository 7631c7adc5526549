//! `trajectory_move`: the time-optimal bang-bang move (2-D with vector limits, axes
//! synchronised; the heading on its own) planned from the robot's estimated state, then followed:
//! the command is the plan's velocity a little ahead (the robot takes a few control periods to
//! follow a command) plus a proportional pull towards where the plan says the robot should be.
//! It replans when the target changes or the robot strays from the plan. The plan's duration is
//! the time-to-reach estimate used elsewhere.

use engine::geometry::{wrap_angle, Pose, Vec2};
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};
use engine::trajectory::{Profile1d, Profile2d};
use serde::{Deserialize, Serialize};

use crate::command::SkillCommand;
use crate::pd_move::wrong;

/// The limits the plan respects (from the robot's: `configs/robot.ron`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryLimits {
    pub max_speed: f64,
    pub max_acceleration: f64,
    pub max_angular_speed: f64,
    pub max_angular_acceleration: f64,
    pub position_tolerance: f64,
    pub angle_tolerance: f64,
    pub settle_speed: f64,
}

/// The share of the firmware's turn rate a plan uses: the heading plan keeps a reserve for the
/// tracking term, which corrects the heading on top of it (10 rad/s give 8). Its angular
/// acceleration is the robot spec's achievable one (what it can stop a turn at while it
/// accelerates), not the firmware's.
const TURN_RATE_SHARE: f64 = 0.8;

impl TrajectoryLimits {
    /// The limits a plan for `robot` keeps to (its firmware's speed, the acceleration it really
    /// reaches in its weakest direction, a share of its turn limits), with the settling
    /// tolerances every move skill uses. Planned at the firmware's 3 m/s^2, the wheeled robot
    /// fell behind its plan and overshot by 148 mm at the 95th percentile; at its achievable
    /// 2 m/s^2 it does not overshoot and arrives sooner (docs/measurements.md).
    pub fn of(robot: &vocab::RobotConfig) -> TrajectoryLimits {
        let l = &robot.limits;
        TrajectoryLimits {
            max_speed: l.max_speed,
            max_acceleration: robot
                .achievable
                .acceleration
                .min(robot.achievable.deceleration),
            max_angular_speed: l.max_angular_speed * TURN_RATE_SHARE,
            max_angular_acceleration: robot.achievable.angular_acceleration,
            position_tolerance: 0.02,
            angle_tolerance: 0.035,
            settle_speed: 0.1,
        }
    }
}

/// `trajectory_move`'s parameters: the common move parameters and, optionally, other limits
/// than the robot's (for tuning and for measuring what a plan within them achieves).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryMoveParams {
    pub target: Pose,
    #[serde(default)]
    pub max_speed: Option<f64>,
    #[serde(default)]
    pub limits: Option<TrajectoryLimits>,
}

fn split(p: &TrajectoryMoveParams) -> (MoveParams, Option<TrajectoryLimits>) {
    (
        MoveParams {
            target: p.target,
            max_speed: p.max_speed,
        },
        p.limits,
    )
}

/// How far ahead on the plan the command looks, s (the robot's response time).
const LOOKAHEAD_S: f64 = 0.04;
/// The pull towards the plan's position, (m/s) per m and (rad/s) per rad.
const TRACKING_GAIN: f64 = 4.0;
/// Straying farther than this from the plan starts a new one, m.
const REPLAN_DISTANCE: f64 = 0.1;

/// A target this far from the planned one starts a new plan, m and rad.
const REPLAN_TARGET_M: f64 = 0.02;
const REPLAN_TARGET_RAD: f64 = 0.05;

fn moved_target(planned: Pose, wanted: Pose) -> bool {
    (planned.position() - wanted.position()).norm() > REPLAN_TARGET_M
        || wrap_angle(planned.theta - wanted.theta).abs() > REPLAN_TARGET_RAD
}

/// A plan in progress.
struct Plan {
    start_time: f64,
    moves: Profile2d,
    /// Heading plan as an offset from the heading at the start.
    turn: Profile1d,
    start_heading: f64,
    target: Pose,
}

/// Where a move's limits come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitsFrom {
    /// The spec of the robot it drives (the world's), as [`TrajectoryLimits::of`] makes them.
    Robot,
    /// The robot's, with a lower top speed and acceleration (dribble carries the ball slowly).
    Carrying {
        max_speed: f64,
        max_acceleration: f64,
    },
    /// Exactly these (a command that names its limits).
    Given(TrajectoryLimits),
}

impl LimitsFrom {
    fn resolve(&self, robot: &vocab::RobotConfig) -> TrajectoryLimits {
        match *self {
            LimitsFrom::Robot => TrajectoryLimits::of(robot),
            LimitsFrom::Carrying {
                max_speed,
                max_acceleration,
            } => TrajectoryLimits {
                max_speed,
                max_acceleration,
                ..TrajectoryLimits::of(robot)
            },
            LimitsFrom::Given(limits) => limits,
        }
    }
}

pub struct TrajectoryMove {
    params: MoveParams,
    limits: LimitsFrom,
    plan: Option<Plan>,
    planner: engine::planner::Planner,
    /// The last tick's plan.
    route: Option<engine::planner::Plan>,
    /// The last command, field frame (`vx vy omega`); the measured velocity before the first.
    last: Option<[f64; 3]>,
}

impl TrajectoryMove {
    pub fn new(params: MoveParams, limits: LimitsFrom) -> TrajectoryMove {
        TrajectoryMove {
            params,
            limits,
            last: None,
            plan: None,
            planner: engine::planner::Planner::default(),
            route: None,
        }
    }

    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::TrajectoryMove(p) = command else {
            return Err(wrong("trajectory_move", command));
        };
        let (params, limits) = split(p);
        Ok(Box::new(TrajectoryMove::new(
            params,
            limits.map_or(LimitsFrom::Robot, LimitsFrom::Given),
        )))
    }

    /// A new move within the limits the skill was made with (how composites drive it: dribble
    /// carries slowly).
    pub fn set_move(&mut self, params: MoveParams) {
        self.params = params;
    }
}

impl TrajectoryMove {
    /// Whether the move goes round robots too, or round the areas, walls and the ball's circle
    /// only: ball skills go straight at the others in the last stretch to the ball, where a
    /// fight for it is no collision to avoid (the team's guard still holds the closing speed).
    pub fn set_avoid_robots(&mut self, on: bool) {
        self.planner.ignore_robots = !on;
    }
}

impl Skill<SkillCommand> for TrajectoryMove {
    fn name(&self) -> &'static str {
        "trajectory_move"
    }

    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::TrajectoryMove(p) = command else {
            return Err(wrong("trajectory_move", command));
        };
        // Limits not given keep the ones the skill was made with.
        let (params, limits) = split(p);
        if let Some(limits) = limits.map(LimitsFrom::Given).filter(|l| *l != self.limits) {
            self.limits = limits;
            self.plan = None;
        }
        self.params = params;
        Ok(())
    }

    fn plan(&self) -> Option<&engine::planner::Plan> {
        self.route.as_ref()
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let l = self.limits.resolve(&ctx.world.robot);
        let pose = ctx.robot.pose;
        // The time-optimal move goes to the planner's sub-target; settling is judged at the
        // (legal) target.
        let route = self.planner.plan_for(ctx, self.params.target);
        let (target, settle_at) = (route.sub_target, route.target);
        self.route = Some(route);
        let speed = self
            .params
            .max_speed
            .map_or(l.max_speed, |m| m.min(l.max_speed));
        let position = Vec2::new(pose.x, pose.y);
        let goal = Vec2::new(target.x, target.y);
        let now = ctx.world.time;
        let stale = match &self.plan {
            None => true,
            Some(plan) => {
                let (expected, _) = plan.moves.at(now - plan.start_time);
                moved_target(plan.target, target) || (expected - position).norm() > REPLAN_DISTANCE
            }
        };
        if stale {
            self.plan = Some(Plan {
                start_time: now,
                moves: Profile2d::new(
                    position,
                    ctx.robot.velocity,
                    goal,
                    speed,
                    l.max_acceleration,
                ),
                turn: Profile1d::new(
                    0.0,
                    ctx.robot.angular,
                    wrap_angle(target.theta - pose.theta),
                    l.max_angular_speed,
                    l.max_angular_acceleration,
                ),
                start_heading: pose.theta,
                target,
            });
        }
        let Some(plan) = &self.plan else {
            return SkillOutput::drive([0.0; 3], SkillStatus::Running);
        };
        let t = now - plan.start_time;
        // A target that moved less than the replanning threshold (noise in a ball estimate, say)
        // shifts the plan instead of restarting it.
        let shift = goal - plan.target.position();
        let (here, _) = plan.moves.at(t);
        let here = here + shift;
        let (_, ahead) = plan.moves.at(t + LOOKAHEAD_S);
        let mut v = ahead + (here - position) * TRACKING_GAIN;
        if v.norm() > speed {
            v *= speed / v.norm();
        }
        let (turned, _) = plan.turn.at(t);
        let (_, omega_ahead) = plan.turn.at(t + LOOKAHEAD_S);
        let turn_shift = wrap_angle(target.theta - plan.target.theta);
        let heading_error = wrap_angle(plan.start_heading + turned + turn_shift - pose.theta);
        let omega = (omega_ahead + heading_error * TRACKING_GAIN)
            .clamp(-l.max_angular_speed, l.max_angular_speed);
        // Speeding up no faster than the robot spec's achievable acceleration (the plan keeps
        // to it, its tracking term need not: a command that outruns the robot leaves the turn
        // without torque), braking unlimited; the turn within what the firmware's ramp leaves,
        // turned into the robot frame where it takes effect.
        let last = self
            .last
            .unwrap_or_else(|| crate::settle::measured_command(ctx.robot, speed));
        let linear = crate::settle::change_rate(last, v, &ctx.world.robot, f64::INFINITY);
        let sent = crate::settle::sent_command(
            ctx.robot,
            last,
            [v.x, v.y, omega],
            linear * ctx.dt,
            f64::INFINITY,
            &*ctx.world.robot,
            ctx.dt,
        );
        self.last = Some(sent.field_frame);
        let settled = crate::settle::Tolerances {
            position: l.position_tolerance,
            angle: l.angle_tolerance,
            speed: l.settle_speed,
        }
        .settled(ctx.robot, settle_at);
        SkillOutput::drive(
            sent.robot_frame,
            if settled {
                SkillStatus::Succeeded
            } else {
                SkillStatus::Running
            },
        )
    }
}
