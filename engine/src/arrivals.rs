//! How long our robots take to get where their roles send them: a "move" starts when a robot's
//! move target appears or jumps (a new position, not a target that drifts with the ball), and
//! ends when the robot is within `REACHED` of its current target.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::geometry::Vec2;

/// A target further than this from the one a move started with starts a new move, m.
const NEW_TARGET: f64 = 0.3;
/// Within this of the target counts as there, m.
const REACHED: f64 = 0.1;

#[derive(Debug, Clone, Copy)]
struct Move {
    started_at: f64,
    first_target: Vec2,
}

#[derive(Debug, Clone, Default)]
pub struct Arrivals {
    open: BTreeMap<u32, Move>,
    durations: Vec<f64>,
    /// Moves replaced by a new target before the robot got there.
    abandoned: u64,
}

/// What a match report shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArrivalSummary {
    pub moves_completed: usize,
    pub moves_abandoned: u64,
    pub mean_time_to_position_s: Option<f64>,
    pub median_time_to_position_s: Option<f64>,
}

impl Arrivals {
    /// One robot's frame: its position and its move target (None when it has no move target).
    pub fn observe(&mut self, time: f64, robot: u32, position: Vec2, target: Option<Vec2>) {
        let Some(target) = target else {
            self.open.remove(&robot);
            return;
        };
        let current = self.open.get(&robot).copied();
        let fresh = match current {
            None => true,
            Some(m) => (target - m.first_target).norm() > NEW_TARGET,
        };
        if fresh {
            if current.is_some_and(|m| m.started_at.is_finite()) {
                self.abandoned += 1;
            }
            if (position - target).norm() <= REACHED {
                // Already there: not a move.
                self.open.remove(&robot);
                return;
            }
            self.open.insert(
                robot,
                Move {
                    started_at: time,
                    first_target: target,
                },
            );
        }
        if let Some(m) = self.open.get(&robot).copied() {
            if m.started_at.is_finite() && (position - target).norm() <= REACHED {
                self.durations.push(time - m.started_at);
                // Stays "there" until the target jumps again.
                self.open.insert(
                    robot,
                    Move {
                        started_at: f64::INFINITY,
                        first_target: m.first_target,
                    },
                );
            }
        }
    }

    pub fn summary(&self) -> ArrivalSummary {
        let done = &self.durations;
        let mean = (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64);
        let median = (!done.is_empty()).then(|| {
            let mut sorted = done.to_vec();
            sorted.sort_by(f64::total_cmp);
            sorted[sorted.len() / 2]
        });
        ArrivalSummary {
            moves_completed: done.len(),
            moves_abandoned: self.abandoned,
            mean_time_to_position_s: mean,
            median_time_to_position_s: median,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_is_timed_from_its_target_to_arrival_and_drift_does_not_restart_it() {
        let mut a = Arrivals::default();
        let target = Vec2::new(2.0, 0.0);
        a.observe(0.0, 1, Vec2::zeros(), Some(target));
        a.observe(
            0.5,
            1,
            Vec2::new(1.0, 0.0),
            Some(target + Vec2::new(0.0, 0.2)),
        );
        a.observe(
            1.2,
            1,
            Vec2::new(1.95, 0.15),
            Some(target + Vec2::new(0.0, 0.2)),
        );
        // Still there: no second arrival.
        a.observe(
            1.3,
            1,
            Vec2::new(1.95, 0.15),
            Some(target + Vec2::new(0.0, 0.2)),
        );
        let s = a.summary();
        assert_eq!(s.moves_completed, 1);
        assert!((s.mean_time_to_position_s.unwrap() - 1.2).abs() < 1e-12);
        // A jump starts a new move; another jump before arrival abandons it.
        a.observe(2.0, 1, Vec2::new(1.95, 0.15), Some(Vec2::new(-1.0, 0.0)));
        a.observe(2.5, 1, Vec2::new(1.0, 0.0), Some(Vec2::new(3.0, 0.0)));
        assert_eq!(a.summary().moves_abandoned, 1);
        a.observe(4.0, 1, Vec2::new(2.95, 0.0), Some(Vec2::new(3.0, 0.0)));
        let s = a.summary();
        assert_eq!(s.moves_completed, 2);
        assert!((s.median_time_to_position_s.unwrap() - 1.5).abs() < 1e-12);
    }
}
