//! `defender` (between the ball and our goal, outside the penalty area) and `attacker` (to the
//! ball and a shot at their goal).

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use serde::{Deserialize, Serialize};
use skills::kick::KickParams;
use skills::{NoParams, SkillCommand};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DefenderParams {
    /// Sideways from the ball-goal line, m (two defenders: -0.25 and 0.25).
    #[serde(default)]
    pub offset: f64,
}

pub struct Defender {
    params: DefenderParams,
}

/// Distance of the defenders from our goal centre, m (beyond the penalty area).
const DEFENCE_RADIUS: f64 = 1.4;
/// Kept between a defender's hull and the field's lines, m.
const LINE_MARGIN: f64 = 0.05;

/// `p` moved inside the field's lines, the robot's hull and `LINE_MARGIN` with it: a ball in a
/// corner of our half puts the circle's point beside our goal line or past it, where a
/// defender guards nothing and stands in the way of a ball going out (which comes back off it
/// into the robot as STOP begins).
fn inside_lines(world: &World, p: Vec2) -> Vec2 {
    let keep = world.robot.radius + LINE_MARGIN;
    let x = world.field.half_length() - keep;
    let y = world.field.half_width() - keep;
    Vec2::new(p.x.clamp(-x, x), p.y.clamp(-y, y))
}

impl Defender {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Defender(params) = spec else {
            return Err(wrong("defender", spec));
        };
        Ok(Box::new(Defender {
            params: params.clone(),
        }))
    }

    fn spot(&self, world: &World) -> Pose {
        let goal = world.our_goal();
        let ball = world.ball.map(|b| b.position).unwrap_or(Vec2::zeros());
        let mut direction = ball - goal;
        if direction.norm() < 1e-6 {
            direction = Vec2::new(-world.our_side, 0.0);
        }
        let direction = direction.normalize();
        let side = Vec2::new(-direction.y, direction.x);
        let p = inside_lines(
            world,
            goal + direction * DEFENCE_RADIUS + side * self.params.offset,
        );
        let facing = ball - p;
        Pose {
            x: p.x,
            y: p.y,
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role<SkillCommand, RoleSpec> for Defender {
    fn name(&self) -> &'static str {
        "defender"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Defender(params) = spec else {
            return Err(wrong("defender", spec));
        };
        self.params = params.clone();
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(self.spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        ctx.move_skill.to(self.spot(ctx.world))
    }
}

/// What the attacker does with the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    Shoot,
    Pass(u32),
    /// A pass over an opponent standing in the lane.
    Chip(u32),
}

pub struct Attacker {
    /// Shot or pass (to whom), kept once the robot is at the ball, so noise does not make it
    /// change its mind every frame.
    committed: Option<Choice>,
    /// Waiting for a ball that leaves the field before the robot can get to it (see
    /// `leaving`): where it leaves, and since when the attacker has waited or chased.
    waiting: Option<Vec2>,
    decided_at: f64,
    /// The side of their goal the shot goes to (+1: +y), kept while the robot is at the ball.
    aim_side: Option<f64>,
}

/// The attacker waits for a leaving ball, or chases it again, for at least this long, s (a
/// ball's velocity estimate wobbles; a deflection changes it for real).
const LEAVING_HOLD_S: f64 = 0.3;

/// How much later (s) than the ball the robot may get to its way and still chase it; once it
/// waits, how much sooner it must get there to chase again (a ball on the edge does not flip
/// the attacker between the two every frame).
const LEAVING_MARGIN_S: f64 = 0.1;
/// How far inside the line, from where the ball leaves, the attacker waits for the restart, m:
/// the simulator and the referee put the ball down 0.2 m inside, and STOP keeps robots 0.5 m
/// off it.
const WAIT_INSIDE_M: f64 = 0.8;

/// Closer than this to the ball, the attacker keeps its choice of target, m.
const COMMIT_DISTANCE: f64 = 0.35;

impl Attacker {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Attacker(_) = spec else {
            return Err(wrong("attacker", spec));
        };
        Ok(Box::new(Attacker::new()))
    }

    fn new() -> Attacker {
        Attacker {
            committed: None,
            waiting: None,
            decided_at: f64::NEG_INFINITY,
            aim_side: None,
        }
    }

    /// A ball rolling out of the field before the robot can get to it is not chased (the robot
    /// would run up to it at speed as STOP comes): the attacker goes at the STOP speed to
    /// `WAIT_INSIDE_M` inside the line from where the ball leaves, facing it.
    fn leaving(&mut self, ctx: &RoleContext<'_>) -> Option<SkillCommand> {
        let margin = if self.waiting.is_some() {
            -LEAVING_MARGIN_S
        } else {
            LEAVING_MARGIN_S
        };
        let leaves = engine::ball_path::leaves_before(ctx.world, ctx.robot, margin);
        let now = ctx.world.time;
        if leaves.is_some() != self.waiting.is_some() && now - self.decided_at >= LEAVING_HOLD_S {
            self.decided_at = now;
            self.waiting = leaves;
        }
        let out = self.waiting?;
        let field = &ctx.world.field;
        let (hl, hw) = (field.half_length(), field.half_width());
        let on_line = Vec2::new(out.x.clamp(-hl, hl), out.y.clamp(-hw, hw));
        let inward = if out.x.abs() > hl {
            Vec2::new(-out.x.signum(), 0.0)
        } else {
            Vec2::new(0.0, -out.y.signum())
        };
        let spot = on_line + inward * WAIT_INSIDE_M;
        let facing = out - spot;
        Some(ctx.move_skill.command(MoveParams {
            target: Pose {
                x: spot.x,
                y: spot.y,
                theta: facing.y.atan2(facing.x),
            },
            max_speed: Some(vocab::rules::STOP_SPEED_KEPT),
        }))
    }

    /// Where to shoot: the side of their goal farther from their nearest robot, chosen afresh
    /// until the robot is at the ball (`near`), then kept. Chosen every frame, a keeper in the
    /// middle (as at every kickoff), seen a millimetre left and then right, turned the kicker
    /// from corner to corner every few frames and it never lined up: an 11 s kickoff through the
    /// SSL bridge, where positions are rounded to float millimetres.
    fn aim(&mut self, world: &World, near: bool) -> Vec2 {
        let goal = world.their_goal();
        let half = world.field.goal_width / 2.0 - 0.12;
        let keeper = world
            .theirs
            .iter()
            .min_by(|a, b| {
                let da = (a.pose.position() - goal).norm();
                let db = (b.pose.position() - goal).norm();
                da.total_cmp(&db)
            })
            .map(|r| r.pose.y)
            .unwrap_or(0.0);
        let fresh = if keeper > 0.0 { -1.0 } else { 1.0 };
        let side = match self.aim_side {
            Some(side) if near => side,
            _ => fresh,
        };
        self.aim_side = Some(side);
        Vec2::new(goal.x - world.our_side * 0.1, side * half)
    }
}

impl Role<SkillCommand, RoleSpec> for Attacker {
    fn name(&self) -> &'static str {
        "attacker"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Attacker(_) = spec else {
            return Err(wrong("attacker", spec));
        };
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        world.ball.map(|b| b.position)
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        if let Some(wait) = self.leaving(ctx) {
            return wait;
        }
        let near = ctx
            .world
            .ball
            .is_some_and(|b| (b.position - ctx.robot.pose.position()).norm() < COMMIT_DISTANCE);
        if !near {
            self.committed = None;
        }
        let aim = self.aim(ctx.world, near);
        let choice = self.committed.unwrap_or_else(|| match ctx.world.ball {
            // The shot is blocked and a team-mate is open ahead: pass to it.
            Some(ball) if lane_blocked(ctx.world, ball.position, aim) => {
                match team_mate_ahead(ctx.world, ctx.robot.id, ball.position) {
                    Some((mate, Lane::Free)) => Choice::Pass(mate),
                    Some((mate, Lane::ChipOver)) => Choice::Chip(mate),
                    None => Choice::Shoot,
                }
            }
            _ => Choice::Shoot,
        });
        if near {
            self.committed = Some(choice);
        }
        let (mate, chip) = match choice {
            Choice::Pass(id) => (ctx.world.our_robot(id).map(|r| r.pose.position()), false),
            Choice::Chip(id) => (ctx.world.our_robot(id).map(|r| r.pose.position()), true),
            Choice::Shoot => (None, false),
        };
        let (target, speed) = match (mate, ctx.world.ball) {
            (Some(mate), Some(ball)) if chip => {
                let distance = (mate - ball.position).norm();
                (mate, chip_speed(ctx.world, distance))
            }
            (Some(mate), Some(ball)) => {
                let distance = (mate - ball.position).norm();
                (mate, (1.5 + 0.6 * distance).clamp(2.0, 4.0))
            }
            _ => (aim, 5.5),
        };
        SkillCommand::Kick(KickParams {
            target: (target.x, target.y),
            speed,
            chip,
        })
    }
}

/// An opponent within this of the ball's line blocks it, m.
const LANE_WIDTH: f64 = 0.15;
const GRAVITY: f64 = 9.81;
/// A chip pass lands this share of the way to the receiver and rolls the rest.
const CHIP_CARRY: f64 = 0.6;

/// Kick speed for a chip whose first bounce is `CHIP_CARRY` of `distance` away, m/s.
fn chip_speed(world: &World, distance: f64) -> f64 {
    // Our kicker's chip angle (the robot's spec).
    let chip_angle = world.robot.kicker.chip_angle_deg.to_radians();
    (CHIP_CARRY * distance * GRAVITY / (2.0 * chip_angle).sin())
        .sqrt()
        .clamp(1.0, 6.0)
}

/// How far along the line from `from` to `to` each opponent on it stands, m.
fn blockers_along(world: &World, from: Vec2, to: Vec2) -> impl Iterator<Item = f64> + '_ {
    let line = to - from;
    let length = line.norm();
    let direction = if length > 1e-6 {
        line / length
    } else {
        Vec2::zeros()
    };
    world.theirs.iter().filter_map(move |r| {
        let rel = r.pose.position() - from;
        let along = rel.dot(&direction);
        let on_line = length > 1e-6
            && along > 0.1
            && along < length - 0.05
            && (rel - direction * along).norm() < LANE_WIDTH;
        on_line.then_some(along)
    })
}

/// Whether an opponent stands on the line from `from` to `to` (between them).
pub fn lane_blocked(world: &World, from: Vec2, to: Vec2) -> bool {
    blockers_along(world, from, to).next().is_some()
}

/// How a pass gets to a team-mate.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Lane {
    Free,
    /// Every opponent in the lane stands where a chip is above robot height (from 0.4 m to
    /// just short of the first bounce).
    ChipOver,
}

fn lane_to(world: &World, ball: Vec2, mate: Vec2) -> Option<Lane> {
    let distance = (mate - ball).norm();
    let mut blockers = blockers_along(world, ball, mate).peekable();
    if blockers.peek().is_none() {
        return Some(Lane::Free);
    }
    let mut over = blockers.all(|along| along > 0.4 && along < 0.9 * CHIP_CARRY * distance);
    over &= distance >= 1.5;
    over.then_some(Lane::ChipOver)
}

/// A team-mate (not `me`, not the goalie) ahead of the ball towards their goal, 1-4 m away, that
/// a pass or a chip reaches: the nearest with a free lane, else the nearest to chip to.
fn team_mate_ahead(world: &World, me: u32, ball: Vec2) -> Option<(u32, Lane)> {
    let forward = -world.our_side;
    let mut best: Option<(f64, u32, Lane)> = None;
    for r in &world.ours {
        if r.id == me || r.id == world.game.our_goalie {
            continue;
        }
        let p = r.pose.position();
        let distance = (p - ball).norm();
        if (p.x - ball.x) * forward <= 0.3 || !(1.0..=4.0).contains(&distance) {
            continue;
        }
        let Some(lane) = lane_to(world, ball, p) else {
            continue;
        };
        // A free lane beats any chip; then the nearer.
        let key = distance + if lane == Lane::Free { 0.0 } else { 100.0 };
        if best.is_none_or(|(k, _, _)| key < k) {
            best = Some((key, r.id, lane));
        }
    }
    best.map(|(_, id, lane)| (id, lane))
}

/// `supporter`: open for a pass ahead of the ball on the other side of the field; when a pass
/// comes its way, it goes to meet the ball.
pub struct Supporter {
    /// +1 or -1: the side of the field it waits on, opposite the ball, with hysteresis so a ball
    /// near the middle does not make it run back and forth.
    side: f64,
}

/// The ball must be this far over the middle for the supporter to change sides, m.
const SIDE_HYSTERESIS: f64 = 0.4;

impl Supporter {
    pub fn factory(spec: &RoleSpec) -> Result<Box<crate::Role>, RoleError> {
        let RoleSpec::Supporter(_) = spec else {
            return Err(wrong("supporter", spec));
        };
        Ok(Box::new(Supporter { side: 1.0 }))
    }

    fn spot(&self, world: &World) -> Pose {
        let ball = world.ball.map(|b| b.position).unwrap_or(Vec2::zeros());
        let forward = -world.our_side;
        let limit = world.field.half_length() - world.field.penalty_area_depth - 0.4;
        let x = (ball.x + forward * 1.8).clamp(-limit, limit);
        let y = self.side * 1.2;
        let facing = ball - Vec2::new(x, y);
        Pose {
            x,
            y,
            theta: facing.y.atan2(facing.x),
        }
    }
}

impl Role<SkillCommand, RoleSpec> for Supporter {
    fn name(&self) -> &'static str {
        "supporter"
    }
    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::Supporter(_) = spec else {
            return Err(wrong("supporter", spec));
        };
        Ok(())
    }
    fn position(&self, world: &World) -> Option<Vec2> {
        Some(self.spot(world).position())
    }
    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        if let Some(ball) = ctx.world.ball {
            if ball.position.y * self.side > SIDE_HYSTERESIS {
                self.side = -self.side;
            }
            if ball_coming(ctx.robot.pose.position(), &ball) {
                return SkillCommand::Intercept(NoParams {});
            }
        }
        ctx.move_skill.to(self.spot(ctx.world))
    }
}

/// Whether `ball` is rolling at `at` (a pass on its way): faster than 0.5 m/s, more than 0.2 m
/// off, within about 25 degrees of the line to it.
pub fn ball_coming(at: Vec2, ball: &engine::world::Ball) -> bool {
    let to_me = at - ball.position;
    let speed = ball.velocity.norm();
    speed > 0.5 && to_me.norm() > 0.2 && ball.velocity.dot(&to_me) / (speed * to_me.norm()) > 0.9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Yellow's world on a Division B field with the ball lying at `ball`.
    fn world_with_ball(ball: Vec2) -> World {
        engine::test_world::with_ball(ball, Vec2::zeros())
    }

    #[test]
    fn defenders_stand_inside_the_lines_with_the_ball_in_a_corner_of_our_half() {
        for y in [-2.9, -2.0, -1.2, 1.2, 2.0, 2.9] {
            let probe = world_with_ball(Vec2::zeros());
            let ours = probe.our_side;
            let world = world_with_ball(Vec2::new(ours * (probe.field.half_length() - 0.2), y));
            let keep = world.robot.radius + LINE_MARGIN;
            for offset in [-0.3, 0.3] {
                let spot = Defender {
                    params: DefenderParams { offset },
                }
                .spot(&world);
                assert!(
                    spot.x.abs() <= world.field.half_length() - keep + 1e-12
                        && spot.y.abs() <= world.field.half_width() - keep + 1e-12,
                    "ball at y {y}, offset {offset}: spot ({:.3}, {:.3}) past the lines",
                    spot.x,
                    spot.y
                );
            }
        }
    }

    #[test]
    fn the_shot_keeps_its_side_while_the_robot_is_at_the_ball() {
        let keeper = |y: f64| {
            let goal = world_with_ball(Vec2::zeros()).their_goal();
            engine::test_world::with_opponents(vec![engine::tracker::Estimate {
                id: 0,
                pose: Pose {
                    x: goal.x,
                    y,
                    theta: 0.0,
                },
                velocity: Vec2::zeros(),
                angular: 0.0,
                visible: true,
            }])
        };
        let mut attacker = Attacker::new();
        let first = attacker.aim(&keeper(0.001), true).y;
        assert!(first < 0.0, "away from the keeper");
        // At the ball, a keeper seen a millimetre either side of the middle in turn, or even
        // moving across: the shot stays where it was.
        for k in 0..20 {
            let y = if k % 2 == 0 { -0.001 } else { 0.2 };
            assert_eq!(attacker.aim(&keeper(y), true).y, first, "keeper at {y}");
        }
        // Away from the ball, the side is chosen afresh.
        assert_eq!(attacker.aim(&keeper(-0.001), false).y, -first);
        assert_eq!(attacker.aim(&keeper(0.001), false).y, first);
    }

    fn attacker_command(world: &World, at: Vec2) -> SkillCommand {
        let robot = engine::tracker::Estimate {
            id: 1,
            pose: Pose {
                x: at.x,
                y: at.y,
                theta: 0.0,
            },
            velocity: Vec2::zeros(),
            angular: 0.0,
            visible: true,
        };
        Attacker::new().decide(&RoleContext {
            world,
            robot: &robot,
            move_skill: skills::MoveSkill::PdMove,
            last: None,
            dt: 0.01,
        })
    }

    #[test]
    fn the_attacker_waits_inside_the_line_for_a_ball_it_cannot_stop_from_leaving() {
        let mut world = world_with_ball(Vec2::new(1.0, 2.4));
        let rolling = |world: &mut World, velocity: Vec2| {
            if let Some(ball) = world.ball.as_mut() {
                ball.velocity = velocity;
            }
        };
        // Out over the touch line at 1.5 m/s, the attacker 2.4 m behind it.
        rolling(&mut world, Vec2::new(0.0, 1.5));
        match attacker_command(&world, Vec2::new(1.0, 0.0)) {
            SkillCommand::PdMove(p) => {
                let inside = world.field.half_width() - WAIT_INSIDE_M;
                assert!((p.target.y - inside).abs() < 1e-9, "{p:?}");
                assert!((p.target.x - 1.0).abs() < 1e-9, "{p:?}");
                assert_eq!(p.max_speed, Some(vocab::rules::STOP_SPEED_KEPT));
            }
            other => panic!("{other:?}"),
        }
        // The same ball rolling along the field: chased (a shot or a pass).
        rolling(&mut world, Vec2::new(1.5, 0.0));
        assert!(matches!(
            attacker_command(&world, Vec2::new(1.0, 0.0)),
            SkillCommand::Kick(_)
        ));
    }
}
