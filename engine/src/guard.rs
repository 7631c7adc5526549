//! The last check on every command of ours: the speed at which a robot closes on another one
//! (ours or theirs) is held to what it can still brake from before they touch, and the speed
//! at which it closes on a defense area it may not enter to what it can brake from before its
//! hull reaches the line. Where the planner's detours are not enough (a fight for the ball,
//! where ball skills drive straight; a robot cutting in; STOP coming while a robot races for a
//! spot beside an area), robots meet slowly, below the speed at which a contact is a
//! collision, and stop short of the areas.

use vocab::rules::MAX_ROBOT_DIAMETER;

use crate::geometry::{to_field_frame, to_robot_frame, Vec2};
use crate::tracker::Estimate;
use crate::world::World;

/// The closing speed allowed at contact, m/s (the simulator and the match report count a
/// contact closing faster than 0.5 m/s as a collision).
pub const CONTACT_SPEED: f64 = 0.3;
/// The share of the robot's achievable braking the guard counts on (the rest is the robot's
/// tracking error and the command delay's spread).
const BRAKING_SHARE: f64 = 0.7;
/// The time from a command to the robot acting on it (a control period, the radio, the
/// firmware), s: the gap shrinks by this much at the closing speed before braking begins.
const REACTION_S: f64 = 0.06;
/// A robot whose hull is this close to a defense area is not pushed, m.
const PUSH_NEAR_AREA_M: f64 = 0.3;
/// Hulls closer than this are in contact, m.
const TOUCH_M: f64 = 0.005;
/// Robots further apart than this (hull to hull) are not looked at, m.
const LOOK_M: f64 = 1.5;
/// What the guard keeps between a robot's hull and a defense area it may not enter, m (4 cm
/// let a robot fighting for a ball at the line go 1 mm past: carried on beside the ball, it
/// did not follow the push back at once).
pub const AREA_GAP_M: f64 = 0.06;
/// Within this of a line the guard holds the turn rate, m.
const NEAR_AREA_M: f64 = 0.5;
/// The share of the firmware's acceleration a turn may take while the robot moves near a line.
const TURN_SHARE: f64 = 0.3;
/// The most the guard pushes back against a robot closing faster than told, m/s (a velocity
/// estimate can be far off for a moment: a robot just placed elsewhere).
const MAX_PUSH_BACK: f64 = 0.5;
/// How fast a robot whose hull is past a line of a defense area it may not enter is sent back
/// out, m/s, and faster by this per metre it is in, 1/s (an opponent in contact presses a robot
/// fighting for a ball along the line into the area; only holding still there kept it in for
/// seconds). Within the gap but short of the line it is not pushed: beside a ball in STOP, that
/// pushed it onto the ball.
const PUSH_OUT_SPEED: f64 = 0.15;
const PUSH_OUT_GAIN: f64 = 8.0;

/// `command` (robot frame) held to the speed the AI keeps in STOP when a referee said STOP,
/// whatever drove it (a skill request, a skill taking over a robot whose velocity estimate is
/// off): the rule is the team's, not each skill's.
pub fn within_stop_speed(world: &World, command: [f64; 3]) -> [f64; 3] {
    let stopped = world.game.from_referee && world.game.command == vocab::RefereeCommand::Stop;
    let speed = command[0].hypot(command[1]);
    if !stopped || speed <= vocab::rules::STOP_SPEED_KEPT {
        return command;
    }
    let k = vocab::rules::STOP_SPEED_KEPT / speed;
    [command[0] * k, command[1] * k, command[2]]
}

/// Whether a robot of `radius` at `p` has its hull within `PUSH_NEAR_AREA_M` of either defense
/// area.
fn near_an_area(world: &World, p: Vec2, radius: f64) -> bool {
    [1.0, -1.0].into_iter().any(|side| {
        let (x, y) = world.field.nearest_in_penalty_area(p.x, p.y, side);
        (Vec2::new(x, y) - p).norm() < radius + PUSH_NEAR_AREA_M
    })
}

/// Whether a referee's STOP or HALT keeps every robot of ours off the ball (no kick, no
/// dribbler).
pub fn ball_is_off_limits(world: &World) -> bool {
    world.game.from_referee
        && matches!(
            world.game.command,
            vocab::RefereeCommand::Stop | vocab::RefereeCommand::Halt
        )
}

/// The closing speed from which a robot closing at `closing` on something `gap` m away (after
/// `REACTION_S`) still brakes at `braking` to `at_contact` when it gets there.
fn brakeable(closing: f64, gap: f64, at_contact: f64, braking: f64) -> f64 {
    let room = (gap - closing * REACTION_S).max(0.0);
    (at_contact * at_contact + 2.0 * braking * room).sqrt()
}

/// `command` (robot frame, `vx vy omega`) for `robot` with its closing speed on every other
/// robot and on the defense areas it may not enter limited, and its turn held near their
/// lines.
pub fn limit_closing(world: &World, robot: &Estimate, command: [f64; 3]) -> [f64; 3] {
    let braking = world.robot.achievable.deceleration * BRAKING_SHARE;
    let me = robot.pose.position();
    let commanded = to_field_frame(Vec2::new(command[0], command[1]), robot.pose.theta);
    let mut v = commanded;
    let others = world
        .ours
        .iter()
        .filter(|o| o.id != robot.id)
        .map(|o| (o, world.robot.radius))
        .chain(world.theirs.iter().map(|o| (o, MAX_ROBOT_DIAMETER / 2.0)));
    for (other, radius) in others {
        let d = other.pose.position() - me;
        let dist = d.norm();
        let gap = dist - world.robot.radius - radius;
        if gap > LOOK_M || dist < 1e-9 {
            continue;
        }
        let n = d / dist;
        let theirs = other.velocity.dot(&n);
        let closing = v.dot(&n) - theirs;
        // In contact, a robot does not push another one that stands by a defense area: pushed,
        // it goes where it must not.
        let touching = gap < TOUCH_M && near_an_area(world, other.pose.position(), radius);
        if closing <= if touching { 0.0 } else { CONTACT_SPEED } {
            continue;
        }
        let allowed = if touching {
            0.0
        } else {
            brakeable(closing, gap, CONTACT_SPEED, braking)
        };
        if closing > allowed {
            v -= n * (closing - allowed);
        }
    }
    let mut omega = command[2];
    let mut pushed_out: f64 = 0.0;
    for side in world.forbidden_areas(robot.id) {
        let (x, y) = world.field.nearest_in_penalty_area(me.x, me.y, side);
        let nearest = Vec2::new(x, y);
        let d = nearest - me;
        let dist = d.norm();
        // A centre inside the area: the way out is through its front.
        let (n, gap) = if dist < 1e-9 {
            (Vec2::new(side, 0.0), -world.robot.radius - AREA_GAP_M)
        } else {
            (d / dist, dist - world.robot.radius - AREA_GAP_M)
        };
        if gap > LOOK_M {
            continue;
        }
        // Near a line, the turn is held to what the firmware's ramp can follow while the
        // robot moves: its ramp works in the robot's frame, so a robot turning faster than
        // that carries its old course (towards the line) for a moment.
        if gap < NEAR_AREA_M {
            let speed = robot.velocity.norm().max(v.norm()).max(0.1);
            let follow = world.robot.limits.max_acceleration * TURN_SHARE / speed;
            omega = omega.clamp(-follow, follow);
        }
        // The robot may be closing faster than it was told (its firmware ramps in its own
        // frame, so a robot turning carries its old course): the command then pushes back by
        // as much as the robot is over.
        let measured = robot.velocity.dot(&n);
        let closing = v.dot(&n).max(measured);
        if closing <= 0.0 && gap >= 0.0 {
            continue;
        }
        let allowed = brakeable(closing.max(0.0), gap, 0.0, braking);
        let over = (measured - allowed).clamp(0.0, MAX_PUSH_BACK);
        let past_line = -(gap + AREA_GAP_M);
        let push_out = if past_line > 0.0 {
            (PUSH_OUT_SPEED + past_line * PUSH_OUT_GAIN).min(MAX_PUSH_BACK)
        } else {
            0.0
        };
        let wanted = if push_out > 0.0 {
            -push_out
        } else {
            allowed - over
        };
        if v.dot(&n) > wanted {
            v -= n * (v.dot(&n) - wanted);
            pushed_out = pushed_out.max(push_out);
        }
    }
    if v == commanded {
        // Untouched: the command as it was, to the bit (no round trip through the field frame).
        return [command[0], command[1], omega];
    }
    // The guard turns and slows a command, never speeds it up, but for the way out of an area
    // (the STOP speed is held after it).
    let speed = commanded.norm().hypot(pushed_out);
    if v.norm() > speed {
        v *= speed / v.norm();
    }
    let local = to_robot_frame(v, robot.pose.theta);
    [local.x, local.y, omega]
}

/// The way out of a defense area robot `id` may not enter, when its hull at `p` would come
/// within `AREA_GAP_M` of that area (where the guard stops it short): the unit vector from the
/// area's nearest point out through `p` (out of its front when `p` is inside). `None`: `p` is
/// clear of every such area. A skill asks this before it sends a robot to stand somewhere (behind
/// a ball at an area's line, say), which the guard would never let it reach.
pub fn area_blocks(world: &World, id: u32, p: Vec2) -> Option<Vec2> {
    world.forbidden_areas(id).find_map(|side| {
        let (x, y) = world.field.nearest_in_penalty_area(p.x, p.y, side);
        let away = p - Vec2::new(x, y);
        let dist = away.norm();
        if dist >= world.robot.radius + AREA_GAP_M {
            return None;
        }
        Some(if dist > 1e-9 {
            away / dist
        } else {
            Vec2::new(-side, 0.0)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose;

    fn robot(id: u32, x: f64, vx: f64) -> Estimate {
        Estimate {
            id,
            pose: Pose::new(x, 0.0, 0.0),
            velocity: Vec2::new(vx, 0.0),
            angular: 0.0,
            visible: true,
        }
    }

    #[test]
    fn closing_is_held_to_what_can_be_braked_and_moving_away_is_free() {
        let me = robot(0, 0.0, 2.0);
        // Far away: untouched.
        let world = crate::test_world::with_opponents(vec![robot(1, 3.0, 0.0)]);
        assert_eq!(limit_closing(&world, &me, [2.0, 0.5, 1.0]), [2.0, 0.5, 1.0]);
        // Hulls 2 cm apart: the contact speed at most, the sideways part and the turn kept.
        let world = crate::test_world::with_opponents(vec![robot(1, 0.2, 0.0)]);
        let [vx, vy, w] = limit_closing(&world, &me, [2.0, 0.5, 1.0]);
        assert!(vx <= 0.35 && vx > CONTACT_SPEED - 1e-9, "{vx}");
        assert_eq!((vy, w), (0.5, 1.0));
        // Moving away, or following one that drives away as fast: free.
        assert_eq!(
            limit_closing(&world, &me, [-2.0, 0.0, 0.0]),
            [-2.0, 0.0, 0.0]
        );
        let world = crate::test_world::with_opponents(vec![robot(1, 0.2, 2.0)]);
        assert_eq!(limit_closing(&world, &me, [2.0, 0.0, 0.0]), [2.0, 0.0, 0.0]);
        // Half a metre between hulls: what 70 % of the robot's achievable braking stops in that room.
        let world = crate::test_world::with_opponents(vec![robot(1, 0.68, 0.0)]);
        let [vx, _, _] = limit_closing(&world, &me, [3.0, 0.0, 0.0]);
        assert!(vx > 1.0 && vx < 2.0, "{vx}");
    }

    #[test]
    fn a_robot_in_contact_does_not_push_one_that_stands_by_a_defense_area() {
        let world = crate::test_world::with_opponents(Vec::new());
        let ((front, _), _) = world.field.penalty_area_bounds(1.0);
        let touching = MAX_ROBOT_DIAMETER / 2.0 + world.robot.radius + 0.002;
        let pushed_at = |x: f64| {
            let world = crate::test_world::with_opponents(vec![robot(1, x, 0.0)]);
            let me = robot(0, x - touching, 0.3);
            limit_closing(&world, &me, [0.3, 0.0, 0.0])[0]
        };
        // In midfield a robot in contact may go on at the contact speed (a fight for the ball).
        assert!((pushed_at(0.0) - 0.3).abs() < 1e-9);
        // Against one 10 cm short of an area's front line it stops pushing.
        let by_the_area = front - MAX_ROBOT_DIAMETER / 2.0 - 0.1;
        assert!(
            pushed_at(by_the_area).abs() < 1e-9,
            "{}",
            pushed_at(by_the_area)
        );
    }

    #[test]
    fn stop_and_halt_keep_the_ball_off_limits_and_play_does_not() {
        let mut world = crate::test_world::with_opponents(Vec::new());
        assert!(!ball_is_off_limits(&world), "no referee: no rules");
        world.game.from_referee = true;
        for (command, off) in [
            (vocab::RefereeCommand::Stop, true),
            (vocab::RefereeCommand::Halt, true),
            (vocab::RefereeCommand::ForceStart, false),
        ] {
            world.game.command = command;
            assert_eq!(ball_is_off_limits(&world), off, "{command:?}");
        }
    }

    #[test]
    fn a_hull_past_an_area_line_is_sent_out_and_one_short_of_it_is_not_pushed() {
        let mut world = crate::test_world::with_opponents(Vec::new());
        world.game.from_referee = true;
        let ((front, _), _) = world.field.penalty_area_bounds(1.0);
        let at = |x: f64| Estimate {
            pose: Pose::new(x, 0.3, 0.0),
            ..robot(3, x, 0.0)
        };
        // The hull 1 cm past the front line, told to stand or to slide along the line: sent out
        // (towards negative x) at the push-out speed at least, the slide kept.
        let past = at(front - world.robot.radius + 0.01);
        let [vx, vy, _] = limit_closing(&world, &past, [0.0, 0.0, 0.0]);
        assert!((-MAX_PUSH_BACK..=-PUSH_OUT_SPEED).contains(&vx), "{vx}");
        assert_eq!(vy, 0.0);
        let [vx, vy, _] = limit_closing(&world, &past, [0.0, -0.3, 0.0]);
        assert!(vx <= -PUSH_OUT_SPEED, "{vx}");
        assert!((vy + 0.3).abs() < 1e-9, "{vy}");
        // The hull 2 cm short of the line (inside the gap the guard keeps): not pushed, but
        // not let closer either.
        let short = at(front - world.robot.radius - 0.02);
        assert_eq!(
            limit_closing(&world, &short, [0.0, 0.0, 0.0]),
            [0.0, 0.0, 0.0]
        );
        let [vx, _, _] = limit_closing(&world, &short, [0.5, 0.0, 0.0]);
        assert!(vx.abs() < 1e-9, "{vx}");
        // Our goalie in our own area is left alone.
        let goalie = Estimate {
            id: world.game.our_goalie,
            ..at(world.our_side * (front - world.robot.radius + 0.01))
        };
        let [vx, _, _] = limit_closing(&world, &goalie, [0.0, 0.0, 0.0]);
        assert_eq!(vx, 0.0);
    }
}
