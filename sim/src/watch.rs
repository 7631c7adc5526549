//! What a match report counts on the simulator's truth every frame, in one place for the
//! embedded match and `stp sim --json`: robot-frames faster than the STOP speed once the
//! braking grace has passed, and possession (frames since each team last touched the ball).

use serde::{Deserialize, Serialize};
use vocab::rules::{STOP_BRAKING_GRACE_S, STOP_MAX_SPEED};
use vocab::RefereeCommand;

use crate::Simulator;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MatchWatch {
    /// Per team (yellow, blue): robot-frames above `STOP_MAX_SPEED` more than
    /// `STOP_BRAKING_GRACE_S` into a STOP.
    pub stop_speed_violations: [u64; 2],
    /// Per team: frames in which it was the last to touch the ball.
    pub possession_frames: [u64; 2],
    #[serde(skip)]
    stop_since: Option<f64>,
}

impl MatchWatch {
    /// After every frame.
    pub fn observe(&mut self, sim: &Simulator) {
        if sim.referee.command == RefereeCommand::Stop {
            let since = *self.stop_since.get_or_insert(sim.time());
            if sim.time() - since > STOP_BRAKING_GRACE_S {
                for r in &sim.world.robots {
                    if r.velocity.norm() > STOP_MAX_SPEED {
                        self.stop_speed_violations[r.team.index()] += 1;
                    }
                }
            }
        } else {
            self.stop_since = None;
        }
        if let Some(team) = sim.world.events.last_team() {
            self.possession_frames[team.index()] += 1;
        }
    }

    /// A team's share of the frames in which someone had touched the ball.
    pub fn possession_share(&self, team: usize) -> f64 {
        let touched = (self.possession_frames[0] + self.possession_frames[1]).max(1) as f64;
        self.possession_frames[team] as f64 / touched
    }
}
