//! Contacts between robots, walls and the ball. Overlaps are removed by moving the bodies apart
//! (repeated until none is left, so a robot squeezed between another and a wall ends touching
//! both, not inside either); approaching velocities are removed with an impulse and a
//! restitution below one, so contacts never add energy. Robot-robot collisions are kept for
//! the match report with what the rules judge them by (`RobotCollision`).

use std::cell::RefCell;

use vocab::rules::{CRASH_DRAW_SPEED_DIFFERENCE, CRASH_SPEED};

use crate::ball::Ball;
use crate::config::{BallConfig, TeamColor};
use crate::geometry::{Field, Vec2};
use crate::robot::Robot;

/// Restitution between two robots and between a robot and a wall.
const ROBOT_RESTITUTION: f64 = 0.2;
/// Passes over all contacts per step; each pass removes the overlaps it finds.
const MAX_PASSES: usize = 24;
/// Overlap that counts as none.
pub const TOLERANCE: f64 = 1e-9;

/// A robot-robot contact closing faster than this counts as a collision, m/s.
pub const COLLISION_SPEED: f64 = 0.5;

/// A robot-robot contact closing faster than `COLLISION_SPEED`, as the two robots came into it
/// (before the impulse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotCollision {
    pub teams: [TeamColor; 2],
    pub ids: [u32; 2],
    /// Each robot's speed towards the other, along the line through their centres, m/s.
    pub towards: [f64; 2],
    /// Each robot's speed, m/s.
    pub speeds: [f64; 2],
    /// Their velocity difference projected on that line (the closing speed), m/s.
    pub closing: f64,
}

/// Who the rules blame for a crash between robots of different teams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrashFoul {
    /// The faster robot's team.
    Of(TeamColor),
    /// Both: their speeds were about equal.
    Both,
}

impl RobotCollision {
    /// The team of the robot that drove into the other faster (speed along the line between
    /// the centres); the first robot's on a tie, so every collision has exactly one.
    pub fn at_fault(&self) -> TeamColor {
        if self.towards[1] > self.towards[0] {
            self.teams[1]
        } else {
            self.teams[0]
        }
    }

    /// The crash foul the rules see in it ("Crashing": the projected velocity difference above
    /// `CRASH_SPEED` is a foul of the faster robot; speeds within `CRASH_DRAW_SPEED_DIFFERENCE`
    /// of each other make it both robots'), if any. Robots of one team commit none.
    pub fn foul(&self) -> Option<CrashFoul> {
        if self.teams[0] == self.teams[1] || self.closing <= CRASH_SPEED {
            return None;
        }
        let [a, b] = self.speeds;
        Some(if (a - b).abs() < CRASH_DRAW_SPEED_DIFFERENCE {
            CrashFoul::Both
        } else if a > b {
            CrashFoul::Of(self.teams[0])
        } else {
            CrashFoul::Of(self.teams[1])
        })
    }
}

thread_local! {
    /// The collisions of the last `resolve_robots` on this thread. A side channel because the
    /// world (`world.rs`), which calls it, keeps only their count; the simulator reads it right
    /// after the world's step (`take_collisions`), on the same thread.
    static LAST_COLLISIONS: RefCell<Vec<RobotCollision>> = const { RefCell::new(Vec::new()) };
}

/// The collisions of the last `resolve_robots` call on this thread (then none).
pub fn take_collisions() -> Vec<RobotCollision> {
    LAST_COLLISIONS.with(|c| std::mem::take(&mut *c.borrow_mut()))
}

/// Separates overlapping robots (circles of `radius`) and keeps them inside the walls and out of
/// the goal frames. Returns how many contacts were resolved, and how many of them were
/// collisions (closing faster than `COLLISION_SPEED`).
pub fn resolve_robots(robots: &mut [Robot], field: &Field, radius: f64) -> (usize, usize) {
    let mut contacts = 0;
    let mut collisions = 0;
    let mut log = Vec::new();
    let reach_sq = (2.0 * radius) * (2.0 * radius);
    for _ in 0..MAX_PASSES {
        let mut found = false;
        for i in 0..robots.len() {
            for j in (i + 1)..robots.len() {
                let d = robots[j].position - robots[i].position;
                let dist_sq = d.norm_squared();
                if dist_sq >= reach_sq {
                    continue;
                }
                let dist = dist_sq.sqrt();
                let depth = 2.0 * radius - dist;
                if depth <= TOLERANCE {
                    continue;
                }
                found = true;
                contacts += 1;
                let n = if dist > 1e-12 {
                    d / dist
                } else {
                    Vec2::new(1.0, 0.0)
                };
                let push = n * (depth / 2.0 + TOLERANCE);
                robots[i].position -= push;
                robots[j].position += push;
                let approach = (robots[j].velocity - robots[i].velocity).dot(&n);
                if approach < -COLLISION_SPEED {
                    collisions += 1;
                    let (a, b) = (&robots[i], &robots[j]);
                    log.push(RobotCollision {
                        teams: [a.team, b.team],
                        ids: [a.id, b.id],
                        towards: [a.velocity.dot(&n), -b.velocity.dot(&n)],
                        speeds: [a.velocity.norm(), b.velocity.norm()],
                        closing: -approach,
                    });
                }
                if approach < 0.0 {
                    // Equal masses: each takes half the impulse.
                    let impulse = -(1.0 + ROBOT_RESTITUTION) * approach / 2.0;
                    robots[i].velocity -= n * impulse;
                    robots[j].velocity += n * impulse;
                }
            }
        }
        for robot in robots.iter_mut() {
            if keep_inside(
                &mut robot.position,
                &mut robot.velocity,
                field,
                radius,
                ROBOT_RESTITUTION,
            ) {
                found = true;
                contacts += 1;
            }
        }
        if !found {
            break;
        }
    }
    LAST_COLLISIONS.with(|c| *c.borrow_mut() = log);
    (contacts, collisions)
}

/// Pushes a round body back inside the walls and out of the goal frames; removes the velocity
/// into the wall, keeping `restitution` of it. True when it touched something.
fn keep_inside(
    position: &mut Vec2,
    velocity: &mut Vec2,
    field: &Field,
    radius: f64,
    restitution: f64,
) -> bool {
    let mut touched = false;
    let limits = [field.wall_x - radius, field.wall_y - radius];
    for axis in 0..2 {
        let limit = limits[axis];
        if position[axis].abs() > limit {
            let sign = position[axis].signum();
            position[axis] = sign * limit;
            if velocity[axis] * sign > 0.0 {
                velocity[axis] *= -restitution;
            }
            touched = true;
        }
    }
    // Goal frames stand behind the goal lines: far from them there is nothing to check.
    if position.x.abs() < field.half_length - radius {
        return touched;
    }
    for wall in &field.goal_walls {
        let nearest = wall.closest_point(*position);
        let d = *position - nearest;
        let dist_sq = d.norm_squared();
        if dist_sq >= radius * radius {
            continue;
        }
        let dist = dist_sq.sqrt();
        // A centre exactly on the wall leaves towards the field.
        let n = if dist > 1e-12 {
            d / dist
        } else {
            Vec2::new(-position.x.signum(), 0.0)
        };
        *position = nearest + n * (radius + TOLERANCE);
        let into = velocity.dot(&n);
        if into < 0.0 {
            *velocity -= n * ((1.0 + restitution) * into);
        }
        touched = true;
    }
    touched
}

/// The ball against the walls and goal frames. True when it touched one.
pub fn ball_walls(ball: &mut Ball, field: &Field, config: &BallConfig) -> bool {
    let before = ball.velocity;
    let touched = keep_inside(
        &mut ball.position,
        &mut ball.velocity,
        field,
        config.radius,
        config.restitution_wall,
    );
    if touched && ball.velocity != before {
        let v = ball.velocity;
        ball.hit(v, config);
    }
    touched
}

/// Resolves an overlap of the ball with a robot along `normal` (robot to ball). The impulse is
/// shared by mass; `contact_velocity` is the robot's velocity at the contact point. True when the
/// ball was approaching.
pub fn ball_robot_impulse(
    ball: &mut Ball,
    robot: &mut Robot,
    normal: Vec2,
    depth: f64,
    contact_velocity: Vec2,
    robot_mass: f64,
    config: &BallConfig,
) -> bool {
    if depth > 0.0 {
        ball.position += normal * (depth + TOLERANCE);
    }
    let approach = (ball.velocity - contact_velocity).dot(&normal);
    if approach >= 0.0 {
        return false;
    }
    let impulse =
        -(1.0 + config.restitution_robot) * approach / (1.0 / config.mass + 1.0 / robot_mass);
    let v = ball.velocity + normal * (impulse / config.mass);
    ball.hit(v, config);
    robot.velocity -= normal * (impulse / robot_mass);
    true
}
