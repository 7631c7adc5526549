//! The path planner every move skill follows: it turns a move's target into the next
//! sub-target to drive to, so that the robot keeps clear of robots, the defense areas, the
//! walls and, when the rules ask, the ball.
//!
//! Each frame it tries the direct time-optimal trajectory first (the robot's limits from the
//! team's robot spec). When that runs into an obstacle within the planning horizon it scores
//! sub-destinations around the robot (directions times distances): drive towards one, and at a
//! branch time turn to the target; arrival time plus a penalty for every collision, minus a
//! bonus for last frame's choice so the robot does not dither between near-equal detours. The
//! winner's sub-destination is what the move skill drives to. Everything is a fixed grid: the
//! same world gives the same plan.

pub mod obstacles;
mod search;

use crate::geometry::{Pose, Vec2};
use crate::trajectory::Profile2d;
use crate::world::World;
use obstacles::Obstacles;

pub use search::{Candidate, SearchGrid};

/// Robot limits the planner's trajectories use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanLimits {
    pub max_speed: f64,
    pub max_acceleration: f64,
}

impl PlanLimits {
    /// The team's robot spec: its speed, and what it really reaches (the lower of its
    /// achievable acceleration and braking: a plan brakes as hard as it accelerates).
    pub fn of(world: &World) -> PlanLimits {
        let a = &world.robot.achievable;
        PlanLimits {
            max_speed: world.robot.limits.max_speed,
            max_acceleration: a.acceleration.min(a.deceleration),
        }
    }
}

/// One frame's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Where to drive now (the target itself when the direct way is clear), with the
    /// target's heading.
    pub sub_target: Pose,
    /// The target as the rules allow it (moved out of a forbidden area).
    pub target: Pose,
    /// The chosen way, a few points from the robot to the target (for telemetry and drawing).
    pub path: Vec<Vec2>,
    /// Whether the chosen way is free of collisions within the horizon.
    pub clear: bool,
}

/// A planner for one robot: it remembers last frame's choice.
#[derive(Debug, Clone, Default)]
pub struct Planner {
    last: Option<Candidate>,
    grid: SearchGrid,
    /// Plan round the defense areas and the ball's circle only, not round robots or off the
    /// walls (a ball skill's last stretch to the ball, where the others are what it fights for
    /// the ball with, and a ball at the wall must still be fetched; the guard still holds the
    /// closing speed on robots).
    pub ignore_robots: bool,
}

impl Planner {
    /// The plan for the robot a skill drives (`ctx`) to `target`.
    pub fn plan_for(&mut self, ctx: &crate::skill::SkillContext<'_>, target: Pose) -> Plan {
        let robot = ctx.robot;
        self.plan(ctx.world, robot.id, robot.pose, robot.velocity, target)
    }

    /// The plan for robot `id` of ours (at `pose`, moving at `velocity`) to `target`.
    pub fn plan(
        &mut self,
        world: &World,
        id: u32,
        pose: Pose,
        velocity: Vec2,
        target: Pose,
    ) -> Plan {
        let limits = PlanLimits::of(world);
        let start = pose.position();
        let reach = limits.max_speed * search::HORIZON_S;
        let mut obstacles = Obstacles::for_robot(world, id).near(start, reach);
        if self.ignore_robots {
            obstacles.list.retain(|o| {
                !matches!(
                    o,
                    obstacles::Obstacle::Robot { .. } | obstacles::Obstacle::Outside { .. }
                )
            });
        }
        let goal = legal_target(&obstacles, target);
        obstacles.release(start);
        obstacles.release_goal(goal.position(), search::HORIZON_S);
        let best = self.grid.best(
            &obstacles,
            start,
            velocity,
            goal.position(),
            limits,
            self.last,
        );
        let (sub, path) = match &best {
            Some(c) if !c.direct => (c.sub, c.path(start, velocity, goal.position(), limits)),
            _ => (
                goal.position(),
                direct_path(start, velocity, goal.position(), limits),
            ),
        };
        let clear = best.as_ref().is_none_or(|c| c.collisions == 0);
        self.last = best.filter(|c| !c.direct);
        Plan {
            sub_target: Pose::new(sub.x, sub.y, goal.theta),
            target: goal,
            path,
            clear,
        }
    }
}

/// The target moved out of what the robot may not stand in: the walls, a defense area it may
/// not enter, the ball's circle in STOP. Robots are not moved from: they move themselves.
pub fn legal_target(obstacles: &Obstacles, target: Pose) -> Pose {
    let mut p = target.position();
    for o in &obstacles.list {
        p = obstacles::push_out(o, p);
    }
    Pose::new(p.x, p.y, target.theta)
}

fn direct_path(start: Vec2, velocity: Vec2, goal: Vec2, limits: PlanLimits) -> Vec<Vec2> {
    let profile = Profile2d::new(
        start,
        velocity,
        goal,
        limits.max_speed,
        limits.max_acceleration,
    );
    search::sample_path(&profile, 0.0, profile.duration())
}
