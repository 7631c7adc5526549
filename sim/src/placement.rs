//! Ball placement by the teams, judged as the SSL rules judge it ("Ball Placement"): the team
//! that will take a free kick is sent BALL_PLACEMENT with the designated position; the ball is
//! placed when it lies still within `PLACEMENT_TOLERANCE` of it with no robot within
//! `PLACEMENT_ROBOT_CLEARANCE`, within `PLACEMENT_TIME_S`. The referee (`referee.rs`) runs the
//! sequence; this module holds the judgement and the counts.

use serde::{Deserialize, Serialize};
use vocab::rules::{
    PLACEMENT_FAILURES_IN_A_ROW, PLACEMENT_ROBOT_CLEARANCE, PLACEMENT_STATIONARY_SPEED,
    PLACEMENT_TIME_S, PLACEMENT_TOLERANCE,
};

use crate::config::TeamColor;
use crate::geometry::Vec2;
use crate::world::World;

/// A placement under way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub team: TeamColor,
    /// Simulation time of the BALL_PLACEMENT command.
    pub since: f64,
}

/// How a placement stands after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    Running,
    /// Placed, after this many seconds.
    Succeeded(f64),
    /// Not placed within the rules' time.
    Failed,
}

/// One team's placements.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlacementCounts {
    pub succeeded: u64,
    pub failed: u64,
    /// How long each successful placement took, s.
    pub times_s: Vec<f64>,
    /// Failures since the last success (the rules bar a team after `PLACEMENT_FAILURES_IN_A_ROW`
    /// for the rest of the half).
    pub failed_in_a_row: u32,
}

/// What a match report shows of one team's placements.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlacementReport {
    pub succeeded: u64,
    pub failed: u64,
    /// The median time of the successful ones; none without a success.
    pub median_time_s: Option<f64>,
}

impl PlacementCounts {
    pub fn record(&mut self, verdict: Verdict) {
        match verdict {
            Verdict::Running => {}
            Verdict::Succeeded(t) => {
                self.succeeded += 1;
                self.times_s.push(t);
                self.failed_in_a_row = 0;
            }
            Verdict::Failed => {
                self.failed += 1;
                self.failed_in_a_row += 1;
            }
        }
    }

    /// Whether the rules still let this team place the ball in this half.
    pub fn may_place(&self) -> bool {
        self.failed_in_a_row < PLACEMENT_FAILURES_IN_A_ROW
    }

    pub fn report(&self) -> PlacementReport {
        let mut times = self.times_s.clone();
        times.sort_by(f64::total_cmp);
        let n = times.len();
        let median_time_s = match n {
            0 => None,
            _ if n % 2 == 1 => Some(times[n / 2]),
            _ => Some((times[n / 2 - 1] + times[n / 2]) / 2.0),
        };
        PlacementReport {
            succeeded: self.succeeded,
            failed: self.failed,
            // To the millisecond: the simulation clock is a sum of steps, its last digits noise.
            median_time_s: median_time_s.map(|t| (t * 1e3).round() / 1e3),
        }
    }
}

/// Whether the ball lies still within the tolerance of `spot` (a ball that needs no placing).
pub fn ball_at(world: &World, spot: Vec2) -> bool {
    (world.ball.position - spot).norm() <= PLACEMENT_TOLERANCE
        && world.ball.velocity.norm() < PLACEMENT_STATIONARY_SPEED
        && world.held.is_none()
}

/// Whether `team` can be asked to place the ball: it has a robot on the field and has not
/// failed too often in a row.
pub fn can_place(world: &World, team: TeamColor, counts: &PlacementCounts) -> bool {
    counts.may_place() && world.robots.iter().any(|r| r.team == team)
}

/// The placement's state at `time`, the designated position `spot`.
pub fn judge(world: &World, placement: &Placement, spot: Vec2, time: f64) -> Verdict {
    let taken = time - placement.since;
    let clear = PLACEMENT_ROBOT_CLEARANCE + world.robot_config.radius + world.ball_config.radius;
    let robots_clear = world
        .robots
        .iter()
        .all(|r| (r.position - world.ball.position).norm() >= clear);
    if ball_at(world, spot) && robots_clear {
        Verdict::Succeeded(taken)
    } else if taken >= PLACEMENT_TIME_S {
        Verdict::Failed
    } else {
        Verdict::Running
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_is_of_the_successes_and_five_failures_in_a_row_bar_a_team() {
        let mut counts = PlacementCounts::default();
        assert_eq!(counts.report().median_time_s, None);
        for t in [3.0, 1.0, 2.0, 10.0] {
            counts.record(Verdict::Succeeded(t));
        }
        assert_eq!(counts.report().median_time_s, Some(2.5));
        for _ in 0..PLACEMENT_FAILURES_IN_A_ROW {
            assert!(counts.may_place());
            counts.record(Verdict::Failed);
        }
        assert!(!counts.may_place());
        let report = counts.report();
        assert_eq!((report.succeeded, report.failed), (4, 5));
    }
}
