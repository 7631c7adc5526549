//! Role assignment: every frame, robots to the play's roles by the Hungarian method (pathfinding's
//! `kuhn_munkres`) on the estimated time to reach each role's position, with a bonus for keeping
//! last frame's assignment (so near-ties do not flip), and the goalie fixed.
//!
//! Roles come in priority order: with fewer robots than roles the last roles stay empty; robots
//! beyond the roles get none.

use pathfinding::kuhn_munkres::kuhn_munkres;
use pathfinding::matrix::Matrix;

use crate::geometry::Vec2;
use crate::tracker::Estimate;
use crate::trajectory::time_to_reach;

/// A role as the assignment sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct RoleSlot {
    pub name: &'static str,
    /// Where the role wants its robot; `None`: anywhere (cost zero).
    pub position: Option<Vec2>,
    /// The goalie role: always the goalie's robot.
    pub goalie: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssignConfig {
    /// Limits of the time estimate.
    pub max_speed: f64,
    pub max_acceleration: f64,
    /// Seconds of advantage for the robot that held the role last frame.
    pub stickiness_s: f64,
}

impl AssignConfig {
    /// The time estimate within `robot`'s limits, 0.3 s of stickiness.
    pub fn of(robot: &vocab::RobotConfig) -> AssignConfig {
        AssignConfig {
            max_speed: robot.limits.max_speed,
            max_acceleration: robot.limits.max_acceleration,
            stickiness_s: 0.3,
        }
    }
}

/// Costs are integer microseconds for the integer Hungarian method.
const SCALE: f64 = 1e6;

/// `result[r]` is the robot id given role `r` (in `roles` order), if any. `previous[r]` is last
/// frame's holder of role `r` (see [`previous_holders`]), who gets the stickiness bonus.
pub fn assign(
    robots: &[Estimate],
    roles: &[RoleSlot],
    goalie: Option<u32>,
    previous: &[Option<u32>],
    config: &AssignConfig,
) -> Vec<Option<u32>> {
    let mut result = vec![None; roles.len()];
    let mut free: Vec<&Estimate> = robots.iter().collect();
    // The goalie role takes the goalie, whoever is closer.
    for (r, role) in roles.iter().enumerate() {
        if role.goalie {
            if let Some(g) = goalie {
                if let Some(i) = free.iter().position(|e| e.id == g) {
                    result[r] = Some(g);
                    free.remove(i);
                }
            }
        }
    }
    let open: Vec<usize> = (0..roles.len())
        .filter(|&r| result[r].is_none() && !roles[r].goalie)
        .take(free.len())
        .collect();
    if open.is_empty() || free.is_empty() {
        return result;
    }
    // Rows: open roles (no more than robots); columns: robots.
    let weights = Matrix::from_fn(open.len(), free.len(), |(row, column)| {
        let role = &roles[open[row]];
        let robot = free[column];
        let seconds = match role.position {
            Some(p) => time_to_reach(
                robot.pose.position(),
                robot.velocity,
                p,
                config.max_speed,
                config.max_acceleration,
            ),
            None => 0.0,
        };
        let held = previous.get(open[row]).copied().flatten() == Some(robot.id);
        let cost = seconds - if held { config.stickiness_s } else { 0.0 };
        // kuhn_munkres maximises.
        -(cost * SCALE).round() as i64
    });
    let (_, columns) = kuhn_munkres(&weights);
    for (row, column) in columns.into_iter().enumerate() {
        result[open[row]] = Some(free[column].id);
    }
    result
}

/// Last frame's holder of each of this frame's roles, matched by name: the k-th role named N
/// now was held by whoever held the k-th role named N last frame, wherever the two stand in
/// their lists. So after a play change the bonus follows the role, not its place in the list.
pub fn previous_holders(last: &[(&str, Option<u32>)], now: &[RoleSlot]) -> Vec<Option<u32>> {
    now.iter()
        .enumerate()
        .map(|(r, role)| {
            let occurrence = now[..r].iter().filter(|o| o.name == role.name).count();
            last.iter()
                .filter(|(name, _)| *name == role.name)
                .nth(occurrence)
                .and_then(|(_, holder)| *holder)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose;

    fn robot(id: u32, x: f64, y: f64) -> Estimate {
        Estimate {
            id,
            pose: Pose { x, y, theta: 0.0 },
            velocity: Vec2::zeros(),
            angular: 0.0,
            visible: true,
        }
    }

    fn role(name: &'static str, x: f64, y: f64) -> RoleSlot {
        RoleSlot {
            name,
            position: Some(Vec2::new(x, y)),
            goalie: false,
        }
    }

    #[test]
    fn the_assignment_minimises_the_total_time() {
        let robots = [robot(0, 0.0, 0.0), robot(1, 3.0, 0.0), robot(2, -3.0, 0.0)];
        let roles = [
            role("a", 2.5, 0.0),
            role("b", -2.5, 0.0),
            role("c", 0.5, 0.0),
        ];
        let got = assign(
            &robots,
            &roles,
            None,
            &[],
            &AssignConfig::of(vocab::robot::builtin()),
        );
        assert_eq!(got, vec![Some(1), Some(2), Some(0)]);
    }

    #[test]
    fn a_near_tie_keeps_last_frames_holder() {
        let robots = [robot(0, 0.0, 0.0), robot(1, 0.0, 0.1)];
        let roles = [role("a", 2.0, 0.05), role("b", -2.0, 0.0)];
        // Robot 1 is a hair closer to "a" ... but robot 0 held it.
        let got = assign(
            &robots,
            &roles,
            None,
            &[Some(0), Some(1)],
            &AssignConfig::of(vocab::robot::builtin()),
        );
        assert_eq!(got, vec![Some(0), Some(1)]);
        // Without the history the nearer robot... either is fine; a clear win flips it.
        let far = [robot(0, -3.0, 0.0), robot(1, 1.9, 0.0)];
        let got = assign(
            &far,
            &roles,
            None,
            &[Some(0), Some(1)],
            &AssignConfig::of(vocab::robot::builtin()),
        );
        assert_eq!(got, vec![Some(1), Some(0)]);
    }

    #[test]
    fn last_frames_holders_are_matched_by_role_name_and_occurrence() {
        let now = [
            role("attacker", 0.0, 0.0),
            role("defender", 0.0, 0.0),
            role("supporter", 0.0, 0.0),
            role("defender", 0.0, 0.0),
        ];
        let last = [
            ("defender", Some(4)),
            ("wall", Some(2)),
            ("defender", Some(5)),
            ("attacker", Some(1)),
            ("defender", Some(3)),
        ];
        // The supporter is new: nobody keeps a bonus for it, although robot 2 stood at its
        // place... in a role of another name.
        assert_eq!(
            previous_holders(&last, &now),
            vec![Some(1), Some(4), None, Some(5)]
        );
        assert_eq!(previous_holders(&[], &now), vec![None; 4]);
    }

    #[test]
    fn the_goalie_is_fixed_and_extra_roles_or_robots_are_left_over() {
        let robots = [robot(0, 4.0, 0.0), robot(3, -4.0, 0.0), robot(5, 0.0, 0.0)];
        let mut goal = role("goalie", -4.2, 0.0);
        goal.goalie = true;
        // Robot 3 stands in goal, but robot 0 is the goalie.
        let roles = [
            goal,
            role("a", -4.0, 0.5),
            role("b", 0.2, 0.0),
            role("c", 1.0, 1.0),
        ];
        let got = assign(
            &robots,
            &roles,
            Some(0),
            &[],
            &AssignConfig::of(vocab::robot::builtin()),
        );
        assert_eq!(got, vec![Some(0), Some(3), Some(5), None]);
        let many = [robot(0, 0.0, 0.0), robot(1, 1.0, 0.0), robot(2, 2.0, 0.0)];
        let got = assign(
            &many,
            &[role("a", 2.0, 0.1)],
            None,
            &[],
            &AssignConfig::of(vocab::robot::builtin()),
        );
        assert_eq!(got, vec![Some(2)]);
    }
}
