//! Who touched and kicked the ball, counted from the simulator's truth: the touches that decide
//! free kicks and possession, and the shots and passes a match report shows.

use crate::config::TeamColor;
use crate::geometry::Vec2;

/// A kick whose first touch afterwards is by a team-mate of the kicker (not the kicker) is a pass.
#[derive(Debug, Clone, Default)]
pub struct BallEvents {
    /// The team and robot id that touched the ball last.
    pub last_touch: Option<(TeamColor, u32)>,
    /// The last kick, while nobody has touched the ball since.
    pending_kick: Option<(TeamColor, u32)>,
    pub kicks_by_team: [u64; 2],
    /// Kicks aimed into the mouth of the goal the kicker's team attacks.
    pub shots_by_team: [u64; 2],
    pub passes_by_team: [u64; 2],
}

impl BallEvents {
    pub fn last_team(&self) -> Option<TeamColor> {
        self.last_touch.map(|(team, _)| team)
    }

    /// A touch that is not a kick (push, dribbler).
    pub fn touched(&mut self, team: TeamColor, id: u32) {
        if let Some((kicker_team, kicker)) = self.pending_kick {
            if !(kicker_team == team && kicker == id) {
                if kicker_team == team {
                    self.passes_by_team[team.index()] += 1;
                }
                self.pending_kick = None;
            }
        }
        self.last_touch = Some((team, id));
    }

    /// A kick from `from` with ground velocity `velocity`; `attacked_goal_x` is the x of the goal
    /// line the kicker's team attacks, `goal_half_width` half the goal mouth.
    pub fn kicked(
        &mut self,
        team: TeamColor,
        id: u32,
        from: Vec2,
        velocity: Vec2,
        attacked_goal_x: f64,
        goal_half_width: f64,
    ) {
        self.touched(team, id);
        self.kicks_by_team[team.index()] += 1;
        if is_shot(from, velocity, attacked_goal_x, goal_half_width) {
            self.shots_by_team[team.index()] += 1;
        }
        self.pending_kick = Some((team, id));
    }

    /// The ball was put somewhere by hand (placement, a restart): nobody touched it.
    pub fn reset_touch(&mut self) {
        self.last_touch = None;
        self.pending_kick = None;
    }
}

/// Whether a ball from `from` moving along `velocity` crosses the line x = `goal_x` within
/// `half_width` of the centre.
fn is_shot(from: Vec2, velocity: Vec2, goal_x: f64, half_width: f64) -> bool {
    let towards = (goal_x - from.x) * velocity.x;
    if towards <= 0.0 || velocity.x.abs() < 1e-9 {
        return false;
    }
    let t = (goal_x - from.x) / velocity.x;
    (from.y + velocity.y * t).abs() <= half_width
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kick_received_by_a_team_mate_is_a_pass_and_by_an_opponent_is_not() {
        let mut events = BallEvents::default();
        let v = Vec2::new(0.0, 2.0);
        events.kicked(TeamColor::Yellow, 1, Vec2::zeros(), v, 4.5, 0.5);
        events.touched(TeamColor::Yellow, 1); // the kicker itself, still pending
        events.touched(TeamColor::Yellow, 2);
        assert_eq!(events.passes_by_team, [1, 0]);
        events.kicked(TeamColor::Yellow, 2, Vec2::zeros(), v, 4.5, 0.5);
        events.touched(TeamColor::Blue, 3);
        events.touched(TeamColor::Yellow, 4);
        assert_eq!(events.passes_by_team, [1, 0]);
        assert_eq!(events.kicks_by_team, [2, 0]);
        assert_eq!(events.last_team(), Some(TeamColor::Yellow));
    }

    #[test]
    fn only_kicks_into_the_attacked_goal_mouth_are_shots() {
        let mut events = BallEvents::default();
        let at = Vec2::new(2.0, 0.3);
        events.kicked(TeamColor::Blue, 1, at, Vec2::new(5.0, -0.2), 4.5, 0.5);
        events.kicked(TeamColor::Blue, 1, at, Vec2::new(5.0, 3.0), 4.5, 0.5); // wide
        events.kicked(TeamColor::Blue, 1, at, Vec2::new(-5.0, 0.0), 4.5, 0.5); // backwards
        assert_eq!(events.shots_by_team, [0, 1]);
    }
}
