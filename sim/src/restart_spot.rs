//! Where the rules put the ball for a restart, and where the robots may not fetch it from.

use vocab::rules::{FREE_KICK_AREA_DISTANCE, FREE_KICK_LINE_DISTANCE, PLACEMENT_CORNER_M};

use crate::geometry::{Field, Vec2};

/// A free kick's spot for a ball that left the field at `exit` (rules, "Direct Free Kick"):
/// at least `FREE_KICK_LINE_DISTANCE` inside every line and `FREE_KICK_AREA_DISTANCE` from
/// both defense areas, the closest such position.
pub fn free_kick_spot(field: &Field, exit: Vec2) -> Vec2 {
    let inside = |p: Vec2| inside_lines(field, p);
    let mut spot = inside(exit);
    for side in [1.0, -1.0] {
        let (x, y) = field.config.nearest_in_penalty_area(spot.x, spot.y, side);
        let nearest = Vec2::new(x, y);
        let off = spot - nearest;
        let distance = off.norm();
        if distance >= FREE_KICK_AREA_DISTANCE {
            continue;
        }
        spot = if distance > 1e-9 {
            nearest + off * (FREE_KICK_AREA_DISTANCE / distance)
        } else {
            // Inside the area: out through its front line or its side, whichever is nearer.
            let ((x0, x1), half_width) = field.config.penalty_area_bounds(side);
            let front = if side > 0.0 { x0 } else { x1 };
            let sign_y = if spot.y < 0.0 { -1.0 } else { 1.0 };
            let ahead = Vec2::new(front - side * FREE_KICK_AREA_DISTANCE, spot.y);
            let beside = Vec2::new(spot.x, sign_y * (half_width + FREE_KICK_AREA_DISTANCE));
            if (ahead - spot).norm() <= (beside - spot).norm() {
                ahead
            } else {
                beside
            }
        };
        spot = inside(spot);
    }
    spot
}

/// `p` moved inside the field lines by `FREE_KICK_LINE_DISTANCE`.
pub fn inside_lines(field: &Field, p: Vec2) -> Vec2 {
    let x_limit = field.half_length - FREE_KICK_LINE_DISTANCE;
    let y_limit = field.half_width - FREE_KICK_LINE_DISTANCE;
    Vec2::new(p.x.clamp(-x_limit, x_limit), p.y.clamp(-y_limit, y_limit))
}

/// Whether the robots may be asked to place a ball lying at `ball`: not in a field corner, a
/// goal corner or behind a goal (rules, "Ball Placement"), which the referee places by hand.
pub fn robots_may_fetch(field: &Field, ball: Vec2) -> bool {
    let beyond_goal_line = ball.x.abs() > field.half_length;
    let behind_goal =
        beyond_goal_line && ball.y.abs() < field.config.goal_width / 2.0 + PLACEMENT_CORNER_M;
    let in_corner = ball.x.abs() > field.half_length - PLACEMENT_CORNER_M
        && ball.y.abs() > field.half_width - PLACEMENT_CORNER_M;
    !(behind_goal || in_corner)
}

/// Whether a robot can carry the ball straight from `ball` to `spot` without its hull (radius
/// `robot_radius`) entering a defense area or running into a goal: a placement whose way goes
/// through them (a ball rolled along behind the goal line, to be placed on the goal's other
/// side) is left to the referee, as a human would carry the ball round.
pub fn placement_way_is_clear(field: &Field, ball: Vec2, spot: Vec2, robot_radius: f64) -> bool {
    const STEP_M: f64 = 0.02;
    let config = &field.config;
    let blocked = |p: Vec2| {
        [1.0, -1.0].into_iter().any(|side: f64| {
            let ((x0, x1), half) = config.penalty_area_bounds(side);
            let in_area = p.x > x0 - robot_radius
                && p.x < x1 + robot_radius
                && p.y.abs() < half + robot_radius;
            let line = side * field.half_length;
            let behind = (p.x - line) * side;
            let in_goal = behind > -robot_radius
                && behind < config.goal_depth + robot_radius
                && p.y.abs() < config.goal_width / 2.0 + robot_radius;
            in_area || in_goal
        })
    };
    let steps = ((spot - ball).norm() / STEP_M).ceil().max(1.0) as usize;
    !(0..=steps).any(|k| blocked(ball + (spot - ball) * (k as f64 / steps as f64)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use vocab::FieldConfig;

    fn distance_to_areas(field: &Field, p: Vec2) -> f64 {
        [1.0, -1.0]
            .map(|side| {
                let (x, y) = field.config.nearest_in_penalty_area(p.x, p.y, side);
                (p - Vec2::new(x, y)).norm()
            })
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn free_kick_spots_keep_off_the_lines_and_a_metre_off_the_defense_areas() {
        let field = Field::new(&FieldConfig::division_b());
        for exit in [
            Vec2::new(4.6, 0.2),
            Vec2::new(4.6, 0.9),
            Vec2::new(-4.7, -1.5),
            Vec2::new(3.9, 3.2),
            Vec2::new(1.0, -3.1),
            Vec2::new(-3.2, 0.0),
        ] {
            let spot = free_kick_spot(&field, exit);
            assert!(
                spot.x.abs() <= 4.3 + 1e-9 && spot.y.abs() <= 2.8 + 1e-9,
                "{spot:?}"
            );
            assert!(
                distance_to_areas(&field, spot) >= 1.0 - 1e-9,
                "{exit:?} -> {spot:?}"
            );
        }
        // Where nothing is in the way, the spot is the exit moved inside the lines.
        assert_eq!(
            free_kick_spot(&field, Vec2::new(1.0, -3.1)),
            Vec2::new(1.0, -2.8)
        );
        // Beside the area at the goal line: out through the side, the nearer way.
        let spot = free_kick_spot(&field, Vec2::new(4.6, 0.9));
        assert!((spot - Vec2::new(4.3, 2.0)).norm() < 1e-9, "{spot:?}");
    }

    #[test]
    fn a_placement_through_a_defense_area_or_a_goal_is_left_to_the_referee() {
        let field = Field::new(&FieldConfig::division_b());
        let r = 0.09;
        // Behind the goal line from beside the goal to the other side: through the goal.
        assert!(!placement_way_is_clear(
            &field,
            Vec2::new(-4.62, 1.9),
            Vec2::new(-4.3, -2.0),
            r
        ));
        // Across the front of the area.
        assert!(!placement_way_is_clear(
            &field,
            Vec2::new(3.2, 1.5),
            Vec2::new(4.3, -2.0),
            r
        ));
        // Beside the area, out over the goal line, to the spot beside it: clear.
        assert!(placement_way_is_clear(
            &field,
            Vec2::new(4.6, 1.57),
            Vec2::new(4.3, 2.0),
            r
        ));
        assert!(placement_way_is_clear(
            &field,
            Vec2::new(1.0, 3.2),
            Vec2::new(1.0, 2.8),
            r
        ));
    }

    #[test]
    fn corners_and_the_back_of_the_goals_are_left_to_the_referee() {
        let field = Field::new(&FieldConfig::division_b());
        assert!(!robots_may_fetch(&field, Vec2::new(-4.71, -0.52)));
        assert!(!robots_may_fetch(&field, Vec2::new(4.41, 2.95)));
        assert!(!robots_may_fetch(&field, Vec2::new(4.6, -3.1)));
        assert!(robots_may_fetch(&field, Vec2::new(1.0, 3.2)));
        assert!(robots_may_fetch(&field, Vec2::new(4.7, 1.7)));
        assert!(robots_may_fetch(&field, Vec2::new(0.0, 0.0)));
    }
}
