//! `attacker`: to the ball and a shot at their goal, a pass or a chip when the shot is blocked,
//! a clearing kick when the spot it must kick from is taken.

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use skills::kick::KickParams;
use skills::SkillCommand;

use crate::lanes::{chip_speed, lane_blocked, lane_to, team_mate_ahead, Lane};
use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// What the attacker does with the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    Shoot,
    Pass(u32),
    /// A pass over an opponent standing in the lane.
    Chip(u32),
    /// A shot chipped over the robots in its lane.
    ChipShot,
    /// The ball cannot be kicked where the others would send it (a robot stands where the
    /// kicker must, or a defense area does): into open space towards their goal instead.
    Clear(Vec2),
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
    /// Since when the spot the kick must be taken from has been taken (another robot on it, or
    /// a defense area).
    blocked_since: Option<f64>,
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

/// A shot's speed, m/s: under the rules' 6.5 by more than a kicker's spread.
const SHOT_SPEED: f64 = 6.0;
/// A shot aims this far inside a post, m (the ball's radius and the kick's spread).
const POST_MARGIN: f64 = 0.08;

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
            blocked_since: None,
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

    /// Where to shoot: the side of their goal farther from their nearest robot, unless another
    /// robot blocks that side's lane and not the other's; chosen afresh until the robot is at
    /// the ball (`near`), then kept while its lane stays open. Chosen every frame, a keeper in
    /// the middle (as at every kickoff), seen a millimetre left and then right, turned the
    /// kicker from corner to corner every few frames and it never lined up: an 11 s kickoff
    /// through the SSL bridge, where positions are rounded to float millimetres.
    fn aim(&mut self, world: &World, near: bool) -> Vec2 {
        let goal = world.their_goal();
        let half = world.field.goal_width / 2.0 - POST_MARGIN;
        let target = |side: f64| Vec2::new(goal.x - world.our_side * 0.1, side * half);
        let open = |side: f64| {
            world
                .ball
                .is_none_or(|b| !lane_blocked(world, b.position, target(side)))
        };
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
        let away = if keeper > 0.0 { -1.0 } else { 1.0 };
        let fresh = if !open(away) && open(-away) {
            -away
        } else {
            away
        };
        let side = match self.aim_side {
            Some(side) if near && (open(side) || !open(-side)) => side,
            _ => fresh,
        };
        self.aim_side = Some(side);
        target(side)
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
        let to_ball = ctx
            .world
            .ball
            .map(|b| (b.position - ctx.robot.pose.position()).norm());
        let near = to_ball.is_some_and(|d| d < COMMIT_DISTANCE);
        if !near {
            self.committed = None;
        }
        let near_enough = to_ball.is_some_and(|d| d < STUCK_DISTANCE);
        let aim = self.aim(ctx.world, near);
        let choice = self.committed.unwrap_or_else(|| match ctx.world.ball {
            // The shot is blocked: a pass to a team-mate open ahead, else a chip over the
            // robots in the way when they stand where it clears them. Shot along the ground
            // into a wall 0.5 m off at a free kick, the ball came back off it and out, and the
            // other team had the ball again.
            Some(ball) if lane_blocked(ctx.world, ball.position, aim) => {
                match team_mate_ahead(ctx.world, ctx.robot.id, ball.position) {
                    Some((mate, Lane::Free)) => Choice::Pass(mate),
                    Some((mate, Lane::ChipOver)) => Choice::Chip(mate),
                    None if lane_to(ctx.world, ball.position, aim) == Some(Lane::ChipOver) => {
                        Choice::ChipShot
                    }
                    None => Choice::Shoot,
                }
            }
            _ => Choice::Shoot,
        });
        let choice = match (choice, ctx.world.ball) {
            (Choice::Clear(_), _) | (_, None) => choice,
            (_, Some(ball)) => {
                let target = match choice {
                    Choice::Pass(id) | Choice::Chip(id) => {
                        ctx.world.our_robot(id).map_or(aim, |r| r.pose.position())
                    }
                    _ => aim,
                };
                let free =
                    skills::kick::approach_free(ctx.world, ctx.robot.id, ball.position, target);
                let now = ctx.world.time;
                let since = match self.blocked_since {
                    _ if free => None,
                    Some(t) => Some(t),
                    None => Some(now),
                };
                self.blocked_since = since;
                // A robot passing the spot is not a reason to give the ball away: only one
                // standing there while the attacker waits close by.
                let stuck = near_enough && since.is_some_and(|t| now - t >= BLOCKED_HOLD_S);
                if stuck {
                    clearing_kick(ctx.world, ctx.robot.id, ball.position).unwrap_or(choice)
                } else {
                    choice
                }
            }
        };
        if near {
            self.committed = Some(choice);
        }
        if let Choice::Clear(target) = choice {
            return SkillCommand::Kick(KickParams {
                target: (target.x, target.y),
                speed: CLEAR_SPEED,
                chip: false,
            });
        }
        let (mate, chip) = match choice {
            Choice::Pass(id) => (ctx.world.our_robot(id).map(|r| r.pose.position()), false),
            Choice::Chip(id) => (ctx.world.our_robot(id).map(|r| r.pose.position()), true),
            Choice::ChipShot => (Some(aim), true),
            Choice::Shoot | Choice::Clear(_) => (None, false),
        };
        let (target, speed) = match (mate, ctx.world.ball) {
            (Some(to), Some(ball)) if chip => {
                let distance = (to - ball.position).norm();
                (to, chip_speed(ctx.world, distance))
            }
            (Some(mate), Some(ball)) => {
                let distance = (mate - ball.position).norm();
                (mate, (1.5 + 0.6 * distance).clamp(2.0, 4.0))
            }
            _ => (aim, SHOT_SPEED),
        };
        SkillCommand::Kick(KickParams {
            target: (target.x, target.y),
            speed,
            chip,
        })
    }
}

/// The kick's spot taken this long (s) while the attacker is within `STUCK_DISTANCE` (m) of the
/// ball: it clears the ball elsewhere.
const BLOCKED_HOLD_S: f64 = 1.0;
const STUCK_DISTANCE: f64 = 0.6;
/// A clearing kick's speed, m/s, and how far out its target lies, m.
const CLEAR_SPEED: f64 = 3.0;
const CLEAR_REACH: f64 = 2.0;
/// Directions a clearing kick may take: this many round the ball.
const CLEAR_DIRECTIONS: usize = 24;

/// The clearing kick from `ball` whose approach is free, whose first metre no opponent stands
/// in and whose target lies in the field, the most towards their goal; none pointing back at
/// our goal's half of the compass.
fn clearing_kick(world: &World, me: u32, ball: Vec2) -> Option<Choice> {
    let forward = Vec2::new(-world.our_side, 0.0);
    (0..CLEAR_DIRECTIONS)
        .map(|k| {
            let angle = k as f64 * std::f64::consts::TAU / CLEAR_DIRECTIONS as f64;
            Vec2::new(angle.cos(), angle.sin())
        })
        .filter(|d| d.dot(&forward) > -0.5)
        .map(|d| (d, ball + d * CLEAR_REACH))
        .filter(|(_, target)| world.field.in_playing_area(target.x, target.y, 0.2))
        .filter(|(d, _)| !lane_blocked(world, ball, ball + d * 1.0))
        .filter(|(_, target)| skills::kick::approach_free(world, me, ball, *target))
        .max_by(|(a, _), (b, _)| a.dot(&forward).total_cmp(&b.dot(&forward)))
        .map(|(_, target)| Choice::Clear(target))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Yellow's world on a Division B field with the ball lying at `ball`.
    fn world_with_ball(ball: Vec2) -> World {
        engine::test_world::with_ball(ball, Vec2::zeros())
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
        decide(&mut Attacker::new(), world, at)
    }

    fn decide(attacker: &mut Attacker, world: &World, at: Vec2) -> SkillCommand {
        let robot = standing(1, at);
        attacker.decide(&RoleContext {
            world,
            robot: &robot,
            move_skill: skills::MoveSkill::PdMove,
            last: None,
            dt: 0.01,
        })
    }

    fn standing(id: u32, at: Vec2) -> engine::tracker::Estimate {
        engine::tracker::Estimate {
            id,
            pose: Pose {
                x: at.x,
                y: at.y,
                theta: 0.0,
            },
            velocity: Vec2::zeros(),
            angular: 0.0,
            visible: true,
        }
    }

    /// The ball lying at `ball` among these opponents.
    fn among(ball: Vec2, theirs: Vec<engine::tracker::Estimate>) -> World {
        let mut world = engine::test_world::with_opponents(theirs);
        world.ball = world_with_ball(ball).ball;
        world
    }

    fn kick(command: SkillCommand) -> KickParams {
        match command {
            SkillCommand::Kick(k) => k,
            other => panic!("not a kick: {other:?}"),
        }
    }

    #[test]
    fn a_ball_pressed_against_a_robot_that_stands_still_is_cleared_where_the_kicker_can_stand() {
        let ball = Vec2::new(1.0, 0.0);
        let goal = world_with_ball(ball).their_goal();
        let to_goal = (goal - ball).normalize();
        // Touching the ball on the side the shot must be taken from.
        let mut world = among(ball, vec![standing(7, ball - to_goal * 0.112)]);
        let at = ball + Vec2::new(0.0, 0.3);
        let mut attacker = Attacker::new();
        let first = kick(decide(&mut attacker, &world, at));
        assert!(
            !skills::kick::approach_free(
                &world,
                1,
                ball,
                Vec2::new(first.target.0, first.target.1)
            ),
            "the shot's spot is taken: {first:?}"
        );
        // Waiting beside it for a second: the ball goes elsewhere, from a spot it can stand on.
        world.time += BLOCKED_HOLD_S + 0.01;
        let cleared = kick(decide(&mut attacker, &world, at));
        let target = Vec2::new(cleared.target.0, cleared.target.1);
        assert!(
            skills::kick::approach_free(&world, 1, ball, target),
            "{cleared:?}"
        );
        assert!(
            (target - ball).dot(&to_goal) > 0.0,
            "not towards their goal: {cleared:?}"
        );
        assert!(!cleared.chip);
    }

    #[test]
    fn the_shot_goes_to_the_side_of_the_goal_whose_lane_is_open() {
        let ball = Vec2::new(1.0, 0.0);
        let goal = world_with_ball(ball).their_goal();
        // The keeper a little to +y: the shot would go to -y, but a robot stands in that lane.
        let keeper = standing(0, Vec2::new(goal.x, 0.05));
        let side = Vec2::new(goal.x, -0.4);
        let blocker = standing(3, ball + (side - ball) * 0.5);
        let mut attacker = Attacker::new();
        assert!(attacker.aim(&among(ball, vec![keeper]), false).y < 0.0);
        let aim = attacker.aim(&among(ball, vec![keeper, blocker]), false);
        assert!(aim.y > 0.0, "{aim:?}");
    }

    #[test]
    fn a_shot_into_a_wall_close_by_with_nobody_to_pass_to_is_chipped_over_it() {
        let ball = Vec2::new(2.0, 0.0);
        let goal = world_with_ball(ball).their_goal();
        let to_goal = (goal - ball).normalize();
        let across = Vec2::new(-to_goal.y, to_goal.x);
        // A wall of three 0.7 m off, across the line to the goal.
        let wall = [-1.0, 0.0, 1.0]
            .iter()
            .zip(2..)
            .map(|(k, id)| standing(id, ball + to_goal * 0.7 + across * (0.18 * k)))
            .collect();
        let shot = kick(attacker_command(&among(ball, wall), ball - to_goal * 0.5));
        assert!(shot.chip, "{shot:?}");
        assert!((Vec2::new(shot.target.0, shot.target.1) - goal).norm() < 0.6);
        // Open: along the ground at the shot's speed.
        let open = kick(attacker_command(
            &among(ball, Vec::new()),
            ball - to_goal * 0.5,
        ));
        assert!(!open.chip && open.speed == SHOT_SPEED, "{open:?}");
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
