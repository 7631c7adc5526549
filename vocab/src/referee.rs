//! The referee's commands (`referee_state.command` on the wire) and what each means for each
//! team: the one table the simulator's referee, the AI's world model and the plays read.

use serde::{Deserialize, Serialize};

use crate::team::TeamColor;

/// A referee command; the team-specific ones name the team they favour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RefereeCommand {
    Halt,
    Stop,
    NormalStart,
    ForceStart,
    PrepareKickoff(TeamColor),
    PreparePenalty(TeamColor),
    DirectFree(TeamColor),
    Timeout(TeamColor),
    BallPlacement(TeamColor),
}

/// The game as one team's plays see it (`world.game.state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GameState {
    Halt,
    Stop,
    Running,
    KickoffOurs,
    KickoffTheirs,
    PenaltyOurs,
    PenaltyTheirs,
    FreeKickOurs,
    FreeKickTheirs,
    Timeout,
    BallPlacementOurs,
    BallPlacementTheirs,
}

impl GameState {
    pub const ALL: [GameState; 12] = [
        GameState::Halt,
        GameState::Stop,
        GameState::Running,
        GameState::KickoffOurs,
        GameState::KickoffTheirs,
        GameState::PenaltyOurs,
        GameState::PenaltyTheirs,
        GameState::FreeKickOurs,
        GameState::FreeKickTheirs,
        GameState::Timeout,
        GameState::BallPlacementOurs,
        GameState::BallPlacementTheirs,
    ];

    /// The name plays compare with.
    pub fn name(self) -> &'static str {
        match self {
            GameState::Halt => "halt",
            GameState::Stop => "stop",
            GameState::Running => "running",
            GameState::KickoffOurs => "kickoff_ours",
            GameState::KickoffTheirs => "kickoff_theirs",
            GameState::PenaltyOurs => "penalty_ours",
            GameState::PenaltyTheirs => "penalty_theirs",
            GameState::FreeKickOurs => "free_kick_ours",
            GameState::FreeKickTheirs => "free_kick_theirs",
            GameState::Timeout => "timeout",
            GameState::BallPlacementOurs => "ball_placement_ours",
            GameState::BallPlacementTheirs => "ball_placement_theirs",
        }
    }
}

use RefereeCommand as C;
use TeamColor::{Blue, Yellow};

/// Every command with its wire code (`referee_state.lcm`): the one table of the codes.
const WIRE: [(i8, RefereeCommand); 14] = [
    (0, C::Halt),
    (1, C::Stop),
    (2, C::NormalStart),
    (3, C::ForceStart),
    (4, C::PrepareKickoff(Yellow)),
    (5, C::PrepareKickoff(Blue)),
    (6, C::PreparePenalty(Yellow)),
    (7, C::PreparePenalty(Blue)),
    (8, C::DirectFree(Yellow)),
    (9, C::DirectFree(Blue)),
    (10, C::Timeout(Yellow)),
    (11, C::Timeout(Blue)),
    (12, C::BallPlacement(Yellow)),
    (13, C::BallPlacement(Blue)),
];

impl RefereeCommand {
    /// Every command, in wire order.
    pub fn all() -> impl Iterator<Item = RefereeCommand> {
        WIRE.iter().map(|(_, c)| *c)
    }

    pub fn wire(self) -> i8 {
        WIRE.iter()
            .find(|(_, c)| *c == self)
            .map_or(0, |(code, _)| *code)
    }

    /// The command of a wire code; `None` for a code no command has.
    pub fn from_wire(code: i8) -> Option<RefereeCommand> {
        WIRE.iter().find(|(w, _)| *w == code).map(|(_, c)| *c)
    }

    /// The team a team-specific command favours.
    pub fn team(self) -> Option<TeamColor> {
        match self {
            C::PrepareKickoff(t)
            | C::PreparePenalty(t)
            | C::DirectFree(t)
            | C::Timeout(t)
            | C::BallPlacement(t) => Some(t),
            C::Halt | C::Stop | C::NormalStart | C::ForceStart => None,
        }
    }

    /// What the command means for team `us`.
    pub fn game_state(self, us: TeamColor) -> GameState {
        let ours = self.team() == Some(us);
        let side = |o, t| if ours { o } else { t };
        match self {
            C::Halt => GameState::Halt,
            C::Stop => GameState::Stop,
            C::NormalStart | C::ForceStart => GameState::Running,
            C::PrepareKickoff(_) => side(GameState::KickoffOurs, GameState::KickoffTheirs),
            C::PreparePenalty(_) => side(GameState::PenaltyOurs, GameState::PenaltyTheirs),
            C::DirectFree(_) => side(GameState::FreeKickOurs, GameState::FreeKickTheirs),
            C::Timeout(_) => GameState::Timeout,
            C::BallPlacement(_) => {
                side(GameState::BallPlacementOurs, GameState::BallPlacementTheirs)
            }
        }
    }
}

impl std::fmt::Display for RefereeCommand {
    /// The wire constant's name (`referee_state.lcm`), e.g. `PREPARE_KICKOFF_BLUE`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let base = match self {
            C::Halt => "HALT",
            C::Stop => "STOP",
            C::NormalStart => "NORMAL_START",
            C::ForceStart => "FORCE_START",
            C::PrepareKickoff(_) => "PREPARE_KICKOFF",
            C::PreparePenalty(_) => "PREPARE_PENALTY",
            C::DirectFree(_) => "DIRECT_FREE",
            C::Timeout(_) => "TIMEOUT",
            C::BallPlacement(_) => "BALL_PLACEMENT",
        };
        match self.team() {
            Some(t) => write!(f, "{base}_{}", t.name().to_uppercase()),
            None => f.write_str(base),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_code_is_one_command_and_back() {
        for code in 0..14 {
            let c = RefereeCommand::from_wire(code).expect("a command");
            assert_eq!(c.wire(), code);
        }
        assert_eq!(RefereeCommand::from_wire(14), None);
        assert_eq!(RefereeCommand::from_wire(-1), None);
        assert_eq!(RefereeCommand::all().count(), 14);
    }

    #[test]
    fn every_command_means_its_game_state_for_both_colours() {
        use GameState as S;
        // (command, yellow sees, blue sees): the whole table, written out.
        let table = [
            (C::Halt, S::Halt, S::Halt),
            (C::Stop, S::Stop, S::Stop),
            (C::NormalStart, S::Running, S::Running),
            (C::ForceStart, S::Running, S::Running),
            (C::PrepareKickoff(Yellow), S::KickoffOurs, S::KickoffTheirs),
            (C::PrepareKickoff(Blue), S::KickoffTheirs, S::KickoffOurs),
            (C::PreparePenalty(Yellow), S::PenaltyOurs, S::PenaltyTheirs),
            (C::PreparePenalty(Blue), S::PenaltyTheirs, S::PenaltyOurs),
            (C::DirectFree(Yellow), S::FreeKickOurs, S::FreeKickTheirs),
            (C::DirectFree(Blue), S::FreeKickTheirs, S::FreeKickOurs),
            (C::Timeout(Yellow), S::Timeout, S::Timeout),
            (C::Timeout(Blue), S::Timeout, S::Timeout),
            (
                C::BallPlacement(Yellow),
                S::BallPlacementOurs,
                S::BallPlacementTheirs,
            ),
            (
                C::BallPlacement(Blue),
                S::BallPlacementTheirs,
                S::BallPlacementOurs,
            ),
        ];
        assert_eq!(table.len(), RefereeCommand::all().count());
        for (command, yellow, blue) in table {
            assert_eq!(command.game_state(Yellow), yellow, "{command:?} for yellow");
            assert_eq!(command.game_state(Blue), blue, "{command:?} for blue");
        }
        // Every state a play can be written for is reachable.
        for state in GameState::ALL {
            assert!(
                RefereeCommand::all()
                    .any(|c| c.game_state(Yellow) == state || c.game_state(Blue) == state),
                "{state:?}"
            );
        }
    }
}
