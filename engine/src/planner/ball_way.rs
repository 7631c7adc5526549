//! What of the ball our robots keep off when the rules ask for it (STOP, the other team's
//! restarts and ball placement): the ball's circle, a rolling ball's way to rest, off the wall
//! and back when it rolls into it, and the way the other team carries it to its placement spot.

use vocab::rules::STOP_BALL_DISTANCE_KEPT;
use vocab::GameState;

use crate::geometry::Vec2;
use crate::world::{Ball, World};

use super::obstacles::Obstacle;

/// A ball faster than this rolls: robots keep off its way, not only off where it is, m/s.
const ROLLING_BALL_SPEED: f64 = 0.1;
/// How much of a rolling ball's way is kept off, at most (before a bounce), m.
const ROLLING_AHEAD_M: f64 = 1.5;

/// The obstacles for `ball` in `state` (one of the states that keep robots off the ball).
pub fn kept_off(world: &World, ball: &Ball, state: GameState) -> Vec<Obstacle> {
    let corridor = |from: Vec2, to: Vec2| Obstacle::Corridor {
        from,
        to,
        radius: STOP_BALL_DISTANCE_KEPT,
    };
    if state == GameState::BallPlacementTheirs {
        // The rules keep us as far from the whole way the ball is carried.
        return vec![corridor(ball.position, world.game.designated_position)];
    }
    let speed = ball.velocity.norm();
    if speed <= ROLLING_BALL_SPEED {
        return vec![Obstacle::Circle {
            centre: ball.position,
            radius: STOP_BALL_DISTANCE_KEPT,
        }];
    }
    // A rolling ball (a shot gone out, coming back off the wall into the robots): off the way
    // it rolls to rest, as far as `ROLLING_AHEAD_M`, and off the wall and back.
    let spec = vocab::ball::builtin();
    let rolls = (speed * speed / (2.0 * spec.rolling_deceleration)).min(ROLLING_AHEAD_M);
    let direction = ball.velocity / speed;
    let field = &world.field;
    let inside = Vec2::new(
        field.half_length() + field.boundary_width - spec.radius,
        field.half_width() + field.boundary_width - spec.radius,
    );
    match bounce(ball.position, direction, rolls, inside) {
        None => vec![corridor(ball.position, ball.position + direction * rolls)],
        Some((hit, back, left)) => {
            // Its speed is cut to the wall's restitution, the way left (which goes as the
            // square of the speed) by its square.
            let e = spec.restitution_wall;
            vec![
                corridor(ball.position, hit),
                corridor(hit, hit + back * (left * e * e)),
            ]
        }
    }
}

/// Where a ball rolling from `from` along `direction` for `length` m first meets the walls
/// (its centre within `inside`, half sizes about the centre of the field), the direction it
/// comes back along and the way it had left; `None` when it stops before.
fn bounce(from: Vec2, direction: Vec2, length: f64, inside: Vec2) -> Option<(Vec2, Vec2, f64)> {
    let to_wall = |p: f64, d: f64, half: f64| {
        if d > 1e-12 {
            (half - p) / d
        } else if d < -1e-12 {
            (-half - p) / d
        } else {
            f64::INFINITY
        }
    };
    let (sx, sy) = (
        to_wall(from.x, direction.x, inside.x),
        to_wall(from.y, direction.y, inside.y),
    );
    let s = sx.min(sy).max(0.0);
    if s >= length {
        return None;
    }
    let back = if sx <= sy {
        Vec2::new(-direction.x, direction.y)
    } else {
        Vec2::new(direction.x, -direction.y)
    };
    Some((from + direction * s, back, length - s))
}

/// Whether the rules keep our robots `STOP_BALL_DISTANCE` from the ball now.
pub(super) fn keeps_off_the_ball(state: GameState) -> bool {
    matches!(
        state,
        GameState::Stop
            | GameState::FreeKickTheirs
            | GameState::KickoffTheirs
            | GameState::BallPlacementTheirs
            | GameState::PenaltyTheirs
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ball_rolling_into_the_wall_comes_back_off_it() {
        let inside = Vec2::new(4.78, 3.28);
        // Out over the goal line at (4.5, 1.5), towards the wall behind it.
        let (hit, back, left) =
            bounce(Vec2::new(4.5, 1.5), Vec2::new(1.0, 0.0), 1.0, inside).expect("a bounce");
        assert!((hit - Vec2::new(4.78, 1.5)).norm() < 1e-12);
        assert_eq!(back, Vec2::new(-1.0, 0.0));
        assert!((left - 0.72).abs() < 1e-12);
        // Into the touch-line wall at an angle: the y component turns.
        let d = Vec2::new(1.0, 1.0) / 2f64.sqrt();
        let (hit, back, _) = bounce(Vec2::new(0.0, 3.0), d, 1.0, inside).expect("a bounce");
        assert!((hit.y - 3.28).abs() < 1e-12, "{hit:?}");
        assert!((back - Vec2::new(d.x, -d.y)).norm() < 1e-12);
        // Stopping short of the wall: no bounce.
        assert!(bounce(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), 1.5, inside).is_none());
    }
}
