//! Lanes for the ball: which opponents stand on the line from the ball to a target, whether a
//! pass or a chip gets through, and the team-mate ahead to pass to.

use engine::geometry::Vec2;
use engine::world::World;

/// An opponent within this of the ball's line blocks it, m.
const LANE_WIDTH: f64 = 0.15;
const GRAVITY: f64 = 9.81;
/// A chip pass lands this share of the way to the receiver and rolls the rest.
const CHIP_CARRY: f64 = 0.6;

/// Kick speed for a chip whose first bounce is `CHIP_CARRY` of `distance` away, m/s.
pub fn chip_speed(world: &World, distance: f64) -> f64 {
    // Our kicker's chip angle (the robot's spec).
    let chip_angle = world.robot.kicker.chip_angle_deg.to_radians();
    (CHIP_CARRY * distance * GRAVITY / (2.0 * chip_angle).sin())
        .sqrt()
        .clamp(1.0, 6.0)
}

/// Where the first bounce of a chip at `speed` lies, m (the spec's chip angle, no drag).
pub fn chip_carry(world: &World, speed: f64) -> f64 {
    let chip_angle = world.robot.kicker.chip_angle_deg.to_radians();
    speed * speed * (2.0 * chip_angle).sin() / GRAVITY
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
pub enum Lane {
    Free,
    /// Every opponent in the lane stands where a chip is above robot height (from 0.4 m to
    /// just short of the first bounce).
    ChipOver,
}

pub fn lane_to(world: &World, ball: Vec2, mate: Vec2) -> Option<Lane> {
    let distance = (mate - ball).norm();
    let mut blockers = blockers_along(world, ball, mate).peekable();
    if blockers.peek().is_none() {
        return Some(Lane::Free);
    }
    // Short of the first bounce of the chip actually kicked: a long chip's speed is capped,
    // and it lands short of `CHIP_CARRY` of the way.
    let carry = chip_carry(world, chip_speed(world, distance));
    let mut over = blockers.all(|along| along > 0.4 && along < 0.9 * carry);
    over &= distance >= 1.5;
    over.then_some(Lane::ChipOver)
}

/// A team-mate (not `me`, not the goalie) ahead of the ball towards their goal, 1-4 m away, that
/// a pass or a chip reaches: the nearest with a free lane, else the nearest to chip to.
pub fn team_mate_ahead(world: &World, me: u32, ball: Vec2) -> Option<(u32, Lane)> {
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
