//! How long our robots take to get where their roles send them. A "move" starts when a robot's
//! move target appears or jumps: moves more than `NEW_TARGET` from one frame to the next (a new
//! position, not a target that drifts with the ball, however far it drifts). It is *completed*
//! when the robot is within `REACHED` of its current target, and *abandoned* when the target
//! jumps again before that (a robot given something other than a move, such as a kick, has
//! neither). A target that jumps in a frame in which the play or the referee's command changed
//! *interrupts* the move instead: the game asked for something else, the role did not change
//! its mind. The count is kept this way so that figures from different
//! versions compare.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::geometry::Vec2;

/// A target further than this from last frame's starts a new move, m (a ball at full kick speed
/// moves 6.5 cm a frame: a target following it drifts).
const NEW_TARGET: f64 = 0.3;
/// Within this of the target counts as there, m.
const REACHED: f64 = 0.1;

#[derive(Debug, Clone, Copy)]
struct Move {
    /// When the move began; `None` once the robot got there (it stays "there" until the target
    /// jumps again).
    started_at: Option<f64>,
    /// Last frame's target.
    last_target: Vec2,
}

#[derive(Debug, Clone, Default)]
pub struct Arrivals {
    open: BTreeMap<u32, Move>,
    durations: Vec<f64>,
    /// Moves whose target jumped before the robot got there.
    abandoned: u64,
    /// Moves whose target jumped, before the robot got there, as the play or the referee's
    /// command changed.
    interrupted: u64,
}

/// What a match report shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArrivalSummary {
    pub moves_completed: usize,
    pub moves_abandoned: u64,
    #[serde(default)]
    pub moves_interrupted: u64,
    pub mean_time_to_position_s: Option<f64>,
    pub median_time_to_position_s: Option<f64>,
}

impl Arrivals {
    /// One robot's frame: its position and its move target (None when it has no move target);
    /// `game_changed`: the play or the referee's command changed this frame.
    pub fn observe(
        &mut self,
        time: f64,
        robot: u32,
        position: Vec2,
        target: Option<Vec2>,
        game_changed: bool,
    ) {
        let current = self.open.get(&robot).copied();
        let Some(target) = target else {
            // Something other than a move now (a kick, a dribble): neither done nor abandoned.
            self.open.remove(&robot);
            return;
        };
        let there = (position - target).norm() <= REACHED;
        let started_at = match current {
            Some(m) if (target - m.last_target).norm() <= NEW_TARGET => m.started_at,
            jumped => {
                if jumped.is_some_and(|m| m.started_at.is_some()) {
                    if game_changed {
                        self.interrupted += 1;
                    } else {
                        self.abandoned += 1;
                    }
                }
                // Already there: not a move.
                (!there).then_some(time)
            }
        };
        let started_at = match started_at {
            Some(t0) if there => {
                self.durations.push(time - t0);
                None
            }
            other => other,
        };
        self.open.insert(
            robot,
            Move {
                started_at,
                last_target: target,
            },
        );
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
            moves_interrupted: self.interrupted,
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
        a.observe(0.0, 1, Vec2::zeros(), Some(target), false);
        a.observe(
            0.5,
            1,
            Vec2::new(1.0, 0.0),
            Some(target + Vec2::new(0.0, 0.2)),
            false,
        );
        a.observe(
            1.2,
            1,
            Vec2::new(1.95, 0.15),
            Some(target + Vec2::new(0.0, 0.2)),
            false,
        );
        // Still there: no second arrival.
        a.observe(
            1.3,
            1,
            Vec2::new(1.95, 0.15),
            Some(target + Vec2::new(0.0, 0.2)),
            false,
        );
        let s = a.summary();
        assert_eq!(s.moves_completed, 1);
        assert!((s.mean_time_to_position_s.unwrap() - 1.2).abs() < 1e-12);
        // A jump starts a new move; another jump before arrival abandons it.
        a.observe(
            2.0,
            1,
            Vec2::new(1.95, 0.15),
            Some(Vec2::new(-1.0, 0.0)),
            false,
        );
        a.observe(
            2.5,
            1,
            Vec2::new(1.0, 0.0),
            Some(Vec2::new(3.0, 0.0)),
            false,
        );
        assert_eq!(a.summary().moves_abandoned, 1);
        a.observe(
            4.0,
            1,
            Vec2::new(2.95, 0.0),
            Some(Vec2::new(3.0, 0.0)),
            false,
        );
        let s = a.summary();
        assert_eq!(s.moves_completed, 2);
        assert!((s.median_time_to_position_s.unwrap() - 1.5).abs() < 1e-12);
    }

    #[test]
    fn a_target_drifting_far_frame_by_frame_is_one_move_and_a_kick_in_between_is_no_move() {
        let mut a = Arrivals::default();
        // The target drifts 5 cm a frame, 2 m in all, the robot following behind.
        for k in 0..=40 {
            let t = k as f64 * 0.01;
            let target = Vec2::new(1.0 + 0.05 * k as f64, 0.0);
            a.observe(t, 1, Vec2::new(0.04 * k as f64, 0.0), Some(target), false);
        }
        let s = a.summary();
        assert_eq!((s.moves_completed, s.moves_abandoned), (0, 0));
        a.observe(
            0.41,
            1,
            Vec2::new(2.95, 0.0),
            Some(Vec2::new(3.0, 0.0)),
            false,
        );
        let s = a.summary();
        assert_eq!(s.moves_completed, 1);
        assert!((s.mean_time_to_position_s.unwrap() - 0.41).abs() < 1e-12);
        // A new move, then a kick (no move target), then a move again: one abandoned, the
        // one whose target jumped.
        a.observe(
            0.5,
            1,
            Vec2::new(2.95, 0.0),
            Some(Vec2::new(0.0, 0.0)),
            false,
        );
        a.observe(0.6, 1, Vec2::new(2.5, 0.0), None, false);
        a.observe(
            0.7,
            1,
            Vec2::new(2.4, 0.0),
            Some(Vec2::new(0.0, 1.0)),
            false,
        );
        a.observe(
            0.8,
            1,
            Vec2::new(2.3, 0.0),
            Some(Vec2::new(-1.0, 1.0)),
            false,
        );
        assert_eq!(a.summary().moves_abandoned, 1);
    }
}
