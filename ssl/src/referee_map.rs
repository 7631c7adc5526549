//! The one table between the game controller's commands and stages and the project's. The
//! numbers differ from 10 up (the league keeps its deprecated indirect free kicks and goals at
//! 10, 11, 14 and 15; the project has neither), so a cast would turn a ball placement into a
//! timeout: every conversion goes through these matches.

use vocab::{RefereeCommand, Stage, TeamColor};

use crate::referee::referee::{Command as SslCommand, Stage as SslStage};

/// The project's command for a game controller's command. The deprecated ones a current game
/// controller no longer sends are read as what they ask robots to do now: an indirect free kick
/// as a direct one for the same team (the rules have only direct free kicks), a goal as STOP
/// (after a goal the game is stopped).
#[allow(deprecated)] // reading the deprecated commands is the point
pub fn command_from_ssl(command: SslCommand) -> RefereeCommand {
    use TeamColor::{Blue, Yellow};
    match command {
        SslCommand::Halt => RefereeCommand::Halt,
        SslCommand::Stop => RefereeCommand::Stop,
        SslCommand::NormalStart => RefereeCommand::NormalStart,
        SslCommand::ForceStart => RefereeCommand::ForceStart,
        SslCommand::PrepareKickoffYellow => RefereeCommand::PrepareKickoff(Yellow),
        SslCommand::PrepareKickoffBlue => RefereeCommand::PrepareKickoff(Blue),
        SslCommand::PreparePenaltyYellow => RefereeCommand::PreparePenalty(Yellow),
        SslCommand::PreparePenaltyBlue => RefereeCommand::PreparePenalty(Blue),
        SslCommand::DirectFreeYellow | SslCommand::IndirectFreeYellow => {
            RefereeCommand::DirectFree(Yellow)
        }
        SslCommand::DirectFreeBlue | SslCommand::IndirectFreeBlue => {
            RefereeCommand::DirectFree(Blue)
        }
        SslCommand::TimeoutYellow => RefereeCommand::Timeout(Yellow),
        SslCommand::TimeoutBlue => RefereeCommand::Timeout(Blue),
        SslCommand::GoalYellow | SslCommand::GoalBlue => RefereeCommand::Stop,
        SslCommand::BallPlacementYellow => RefereeCommand::BallPlacement(Yellow),
        SslCommand::BallPlacementBlue => RefereeCommand::BallPlacement(Blue),
    }
}

/// The game controller's command for one of the project's.
pub fn command_to_ssl(command: RefereeCommand) -> SslCommand {
    use TeamColor::{Blue, Yellow};
    match command {
        RefereeCommand::Halt => SslCommand::Halt,
        RefereeCommand::Stop => SslCommand::Stop,
        RefereeCommand::NormalStart => SslCommand::NormalStart,
        RefereeCommand::ForceStart => SslCommand::ForceStart,
        RefereeCommand::PrepareKickoff(Yellow) => SslCommand::PrepareKickoffYellow,
        RefereeCommand::PrepareKickoff(Blue) => SslCommand::PrepareKickoffBlue,
        RefereeCommand::PreparePenalty(Yellow) => SslCommand::PreparePenaltyYellow,
        RefereeCommand::PreparePenalty(Blue) => SslCommand::PreparePenaltyBlue,
        RefereeCommand::DirectFree(Yellow) => SslCommand::DirectFreeYellow,
        RefereeCommand::DirectFree(Blue) => SslCommand::DirectFreeBlue,
        RefereeCommand::Timeout(Yellow) => SslCommand::TimeoutYellow,
        RefereeCommand::Timeout(Blue) => SslCommand::TimeoutBlue,
        RefereeCommand::BallPlacement(Yellow) => SslCommand::BallPlacementYellow,
        RefereeCommand::BallPlacement(Blue) => SslCommand::BallPlacementBlue,
    }
}

/// The project's stage for a game controller's stage. The project plays two halves: a stage
/// before a half is that half (its kickoff is being prepared), extra time is played as the
/// halves it repeats, every break as half time, and the penalty shoot-out as a second half.
pub fn stage_from_ssl(stage: SslStage) -> Stage {
    match stage {
        SslStage::NormalFirstHalfPre => Stage::PreGame,
        SslStage::NormalFirstHalf | SslStage::ExtraFirstHalfPre | SslStage::ExtraFirstHalf => {
            Stage::FirstHalf
        }
        SslStage::NormalHalfTime
        | SslStage::ExtraTimeBreak
        | SslStage::ExtraHalfTime
        | SslStage::PenaltyShootoutBreak => Stage::HalfTime,
        SslStage::NormalSecondHalfPre
        | SslStage::NormalSecondHalf
        | SslStage::ExtraSecondHalfPre
        | SslStage::ExtraSecondHalf
        | SslStage::PenaltyShootout => Stage::SecondHalf,
        SslStage::PostGame => Stage::PostGame,
    }
}

/// The game controller's stage for one of the project's.
pub fn stage_to_ssl(stage: Stage) -> SslStage {
    match stage {
        Stage::PreGame => SslStage::NormalFirstHalfPre,
        Stage::FirstHalf => SslStage::NormalFirstHalf,
        Stage::HalfTime => SslStage::NormalHalfTime,
        Stage::SecondHalf => SslStage::NormalSecondHalf,
        Stage::PostGame => SslStage::PostGame,
    }
}

/// A command as it comes off the wire (an `i32` a packet may set to anything): `None` for a
/// number the game controller's protocol has no command for (refused and counted by the caller).
pub fn command_from_wire(code: i32) -> Option<RefereeCommand> {
    SslCommand::try_from(code).ok().map(command_from_ssl)
}

/// A stage as it comes off the wire; `None` for a number the protocol has no stage for.
pub fn stage_from_wire(code: i32) -> Option<Stage> {
    SslStage::try_from(code).ok().map(stage_from_ssl)
}

/// The project's team for the game controller's team number (`ssl_gc_common.proto`'s `Team`:
/// 1 yellow, 2 blue); `None` for unknown.
pub fn team_from_wire(code: i32) -> Option<TeamColor> {
    use crate::simulation::Team;
    match Team::try_from(code).ok()? {
        Team::Yellow => Some(TeamColor::Yellow),
        Team::Blue => Some(TeamColor::Blue),
        Team::Unknown => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every command number of the game controller's protocol, 0-17, with the project's
    /// command it is read as and the project's wire code of that command.
    const TABLE: [(i32, RefereeCommand, i8); 18] = {
        use RefereeCommand as C;
        use TeamColor::{Blue, Yellow};
        [
            (0, C::Halt, 0),
            (1, C::Stop, 1),
            (2, C::NormalStart, 2),
            (3, C::ForceStart, 3),
            (4, C::PrepareKickoff(Yellow), 4),
            (5, C::PrepareKickoff(Blue), 5),
            (6, C::PreparePenalty(Yellow), 6),
            (7, C::PreparePenalty(Blue), 7),
            (8, C::DirectFree(Yellow), 8),
            (9, C::DirectFree(Blue), 9),
            (10, C::DirectFree(Yellow), 8),
            (11, C::DirectFree(Blue), 9),
            (12, C::Timeout(Yellow), 10),
            (13, C::Timeout(Blue), 11),
            (14, C::Stop, 1),
            (15, C::Stop, 1),
            (16, C::BallPlacement(Yellow), 12),
            (17, C::BallPlacement(Blue), 13),
        ]
    };

    #[test]
    fn every_ssl_command_of_both_colours_maps_to_the_right_command_and_project_code() {
        for (ssl, ours, code) in TABLE {
            assert_eq!(command_from_wire(ssl), Some(ours), "SSL command {ssl}");
            assert_eq!(ours.wire(), code, "SSL command {ssl}");
        }
        // Numbers past the protocol's are refused, not cast.
        for bad in [-1, 18, 255, i32::MAX] {
            assert_eq!(command_from_wire(bad), None, "{bad}");
        }
    }

    #[test]
    fn every_project_command_goes_to_the_ssl_command_it_came_from() {
        for ours in RefereeCommand::all() {
            let ssl = command_to_ssl(ours);
            assert_eq!(command_from_ssl(ssl), ours);
            // Never to a deprecated number.
            assert!(![10, 11, 14, 15].contains(&(ssl as i32)), "{ours:?}");
        }
    }

    #[test]
    fn every_ssl_stage_maps_to_a_stage_and_every_project_stage_round_trips() {
        let expected = [
            Stage::PreGame,
            Stage::FirstHalf,
            Stage::HalfTime,
            Stage::SecondHalf,
            Stage::SecondHalf,
            Stage::HalfTime,
            Stage::FirstHalf,
            Stage::FirstHalf,
            Stage::HalfTime,
            Stage::SecondHalf,
            Stage::SecondHalf,
            Stage::HalfTime,
            Stage::SecondHalf,
            Stage::PostGame,
        ];
        for (code, stage) in expected.into_iter().enumerate() {
            assert_eq!(
                stage_from_wire(code as i32),
                Some(stage),
                "SSL stage {code}"
            );
        }
        assert_eq!(stage_from_wire(14), None);
        for stage in Stage::ALL {
            assert_eq!(stage_from_ssl(stage_to_ssl(stage)), stage);
        }
    }

    #[test]
    fn teams_by_the_common_number() {
        assert_eq!(team_from_wire(1), Some(TeamColor::Yellow));
        assert_eq!(team_from_wire(2), Some(TeamColor::Blue));
        assert_eq!(team_from_wire(0), None);
        assert_eq!(team_from_wire(3), None);
        assert_eq!(team_from_wire(-1), None);
    }
}
