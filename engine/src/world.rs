//! The world as one team sees it: our robots and theirs from the tracker, predicted to the
//! frame's "now", the ball, the game state from the referee, our colour and side.

use std::collections::VecDeque;
use std::sync::Arc;

pub use vocab::{FieldConfig, RefereeCommand, RobotConfig, TeamColor};

use msgs::stp::{RefereeState, VisionFrame};

use crate::frame_check::{Clock, FrameClock, FrameRefused};
use crate::geometry::{Pose, Vec2};
use crate::tracker::{BallTracker, Estimate, Following, RobotTracker, SentCommand, TrackerConfig};

/// The referee's state from our side.
#[derive(Debug, Clone, PartialEq)]
pub struct GameState {
    /// The referee's command (a code no command has counts as HALT).
    pub command: RefereeCommand,
    pub command_counter: i32,
    pub stage: i8,
    pub our_score: i32,
    pub their_score: i32,
    pub our_goalie: u32,
    pub their_goalie: u32,
    pub designated_position: Vec2,
    pub stage_time_left: f64,
    /// The command before this one (HALT at first): a NORMAL_START continues the kickoff or
    /// penalty it follows.
    pub previous_command: RefereeCommand,
    /// The current kickoff, penalty or free kick, watched for the ball to move: a real game
    /// controller keeps its command until the next stoppage; the ball's moving is what ends the
    /// restart.
    pub kick: KickWatch,
    /// Whether a referee state has come at all. Before one, the command reads HALT (so plays
    /// stand still), but HALT is not enforced on skill requests: a field without a referee
    /// (a test bench, the training field) drives robots by request.
    pub from_referee: bool,
}

impl Default for GameState {
    fn default() -> GameState {
        GameState {
            command: RefereeCommand::Halt,
            command_counter: 0,
            stage: 0,
            our_score: 0,
            their_score: 0,
            our_goalie: 0,
            their_goalie: 0,
            designated_position: Vec2::zeros(),
            stage_time_left: 0.0,
            previous_command: RefereeCommand::Halt,
            kick: KickWatch::default(),
            from_referee: false,
        }
    }
}

/// A kick awaited: where the ball lay when it was allowed (`None`: not seen yet), whether it has
/// since moved `BALL_IN_PLAY_DISTANCE_SEEN` (the kick is taken, the ball in play), and where the
/// ball was seen last frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KickWatch {
    pub spot: Option<Vec2>,
    pub taken: bool,
    last_seen: Option<Vec2>,
}

impl KickWatch {
    /// The ball seen at `ball` this frame: the spot is where it first lay, the kick taken once
    /// it has moved `BALL_IN_PLAY_DISTANCE_SEEN` from there.
    fn watch(&mut self, ball: Vec2) {
        if self.taken {
            return;
        }
        // A ball that jumped from one frame to the next was put down (a simulator's teleport as
        // it gives the free kick, the tracker taking up a ball it had lost): where it lies now
        // is the spot.
        let jumped = self
            .last_seen
            .is_some_and(|last| (ball - last).norm() > crate::tracker::PUT_DOWN_JUMP_M);
        self.last_seen = Some(ball);
        match self.spot {
            Some(spot) if !jumped => {
                self.taken = (ball - spot).norm() > vocab::rules::BALL_IN_PLAY_DISTANCE_SEEN;
            }
            _ => self.spot = Some(ball),
        }
    }
}

impl GameState {
    /// The state of the game for team `us`: the command's, except that a NORMAL_START after
    /// their kickoff or penalty is still theirs, and a free kick is over, until the kick is
    /// taken (see `KickWatch`). Our own NORMAL_START is play: our kicker takes the kick.
    pub fn state(&self, us: TeamColor) -> vocab::GameState {
        let theirs = self.previous_command.team().is_some_and(|t| t != us);
        match self.command {
            RefereeCommand::NormalStart if self.awaits_kick() && !self.kick.taken && theirs => {
                self.previous_command.game_state(us)
            }
            RefereeCommand::DirectFree(_) if self.kick.taken => vocab::GameState::Running,
            command => command.game_state(us),
        }
    }

    /// Whether the current command is a kick that ends when the ball moves (see `KickWatch`).
    fn awaits_kick(&self) -> bool {
        match self.command {
            RefereeCommand::NormalStart => matches!(
                self.previous_command,
                RefereeCommand::PrepareKickoff(_) | RefereeCommand::PreparePenalty(_)
            ),
            RefereeCommand::DirectFree(_) => true,
            _ => false,
        }
    }

    /// The ball seen at `ball` this frame, while a kick is awaited.
    fn watch_kick(&mut self, ball: Option<Vec2>) {
        if let (true, Some(ball)) = (self.awaits_kick(), ball) {
            self.kick.watch(ball);
        }
    }

    /// HALT: robots stand still.
    pub fn is_halted(&self) -> bool {
        self.command == RefereeCommand::Halt
    }

    /// HALT said by a referee: every robot must stand, whatever drives it.
    pub fn referee_halts(&self) -> bool {
        self.from_referee && self.is_halted()
    }
}

/// The ball estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub position: Vec2,
    pub velocity: Vec2,
    /// Capture time of the last sighting.
    pub seen_at: f64,
}

/// What skills, roles and plays read.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    /// Simulation (or wall) time of the frame: "now".
    pub time: f64,
    pub frame_number: i64,
    pub color: TeamColor,
    /// +1 when we defend the goal at positive x.
    pub our_side: f64,
    pub ours: Vec<Estimate>,
    pub theirs: Vec<Estimate>,
    pub ball: Option<Ball>,
    pub game: GameState,
    pub field: Arc<FieldConfig>,
    /// Our robots' spec: their size, kicker and limits (the team file's robot).
    pub robot: Arc<RobotConfig>,
    /// The ways our robots' move skills planned last frame, brought to now: each robot's
    /// planner keeps clear of its team-mates' (the team fills it in; empty elsewhere).
    pub planned: Vec<crate::planner::PlannedPath>,
    /// The robot of ours whose dribbler has the ball, by the robots' own recent reports
    /// (`FEEDBACK_<TEAM>`; `None`: no robot says so, or no reports).
    pub ball_at_dribbler: Option<u32>,
}

impl World {
    pub fn our_robot(&self, id: u32) -> Option<&Estimate> {
        self.ours.iter().find(|r| r.id == id)
    }

    /// The centre of the goal we defend.
    pub fn our_goal(&self) -> Vec2 {
        Vec2::new(self.our_side * self.field.half_length(), 0.0)
    }

    /// The sides (`+1`, `-1`) whose defense area robot `id` of ours may not enter: both, but
    /// our goalie may enter ours; none before a referee has spoken (the areas are a rule of
    /// the game, and a bench without a referee, such as move trials or training, drives
    /// anywhere).
    pub fn forbidden_areas(&self, id: u32) -> impl Iterator<Item = f64> + '_ {
        [1.0, -1.0].into_iter().filter(move |&side| {
            self.game.from_referee && !(side == self.our_side && id == self.game.our_goalie)
        })
    }

    /// The centre of the goal we attack.
    pub fn their_goal(&self) -> Vec2 {
        Vec2::new(-self.our_side * self.field.half_length(), 0.0)
    }
}

/// How long commands are kept for the prediction over the delay, s.
const COMMAND_MEMORY_S: f64 = 0.5;

/// Builds the world frame by frame.
#[derive(Debug, Clone)]
pub struct WorldModel {
    color: TeamColor,
    config: TrackerConfig,
    ours: RobotTracker,
    theirs: RobotTracker,
    ball: BallTracker,
    game: GameState,
    blue_on_positive_half: bool,
    sent: VecDeque<SentCommand>,
    last_capture: Option<f64>,
    /// The clock rule's state (the accepted frames' captures).
    clock: FrameClock,
    field: Arc<FieldConfig>,
    robot: Arc<RobotConfig>,
    /// The newest robot feedback: who has the ball at its dribbler, and after which frame.
    feedback: Option<(Option<u32>, i64)>,
}

/// Robot feedback older than this many frames is not believed (the reports stopped).
const FEEDBACK_FRAMES: i64 = 10;

impl WorldModel {
    /// The world of the `color` team, playing on `field` with robots of spec `robot`.
    pub fn new(
        color: TeamColor,
        config: TrackerConfig,
        field: FieldConfig,
        robot: RobotConfig,
    ) -> WorldModel {
        WorldModel {
            color,
            config,
            ours: RobotTracker::default(),
            theirs: RobotTracker::default(),
            ball: BallTracker::default(),
            game: GameState::default(),
            blue_on_positive_half: true,
            sent: VecDeque::new(),
            last_capture: None,
            clock: FrameClock::default(),
            field: Arc::new(field),
            robot: Arc::new(robot),
            feedback: None,
        }
    }

    /// What our robots report (`FEEDBACK_<TEAM>`): refused when it is another team's.
    pub fn on_feedback(&mut self, feedback: &msgs::stp::RobotFeedback) -> Result<(), String> {
        if feedback.team != self.color.wire() {
            return Err(format!(
                "feedback of team {} on {}'s channel",
                feedback.team,
                self.color.name()
            ));
        }
        let holder = feedback
            .ids
            .iter()
            .zip(&feedback.dribbler_ball_contact)
            .find(|(_, &contact)| contact)
            .and_then(|(&id, _)| u32::try_from(id).ok());
        self.feedback = Some((holder, feedback.frame_number));
        Ok(())
    }

    /// The field played on; a new one (from `FIELD`) takes effect with the next frame.
    pub fn field(&self) -> &FieldConfig {
        &self.field
    }

    pub fn set_field(&mut self, field: FieldConfig) {
        self.field = Arc::new(field);
    }

    pub fn color(&self) -> TeamColor {
        self.color
    }

    pub fn on_referee(&mut self, referee: &RefereeState) {
        let (us, them) = (
            self.color.wire() as usize,
            self.color.other().wire() as usize,
        );
        let command = RefereeCommand::from_wire(referee.command).unwrap_or(RefereeCommand::Halt);
        // A new command (its counter moved): what came before, and a new kick to watch.
        let (previous_command, kick) =
            if referee.command_counter != self.game.command_counter || !self.game.from_referee {
                (self.game.command, KickWatch::default())
            } else {
                (self.game.previous_command, self.game.kick)
            };
        self.game = GameState {
            command,
            command_counter: referee.command_counter,
            stage: referee.stage,
            our_score: referee.score[us],
            their_score: referee.score[them],
            our_goalie: goalie_from(referee.goalie_id[us], self.game.our_goalie),
            their_goalie: goalie_from(referee.goalie_id[them], self.game.their_goalie),
            designated_position: Vec2::new(
                referee.designated_position[0],
                referee.designated_position[1],
            ),
            stage_time_left: referee.stage_time_left,
            previous_command,
            kick,
            from_referee: true,
        };
        self.blue_on_positive_half = referee.blue_on_positive_half;
    }

    /// Remembers a command sent to one of our robots at `time` (robot-frame velocity).
    pub fn record_command(&mut self, time: f64, id: u32, velocity: [f64; 3]) {
        self.sent.push_back(SentCommand { time, id, velocity });
        while self
            .sent
            .front()
            .is_some_and(|c| c.time < time - COMMAND_MEMORY_S)
        {
            self.sent.pop_front();
        }
    }

    /// The receiver was away this long since the last frame it took (see
    /// [`FrameClock::vouch`]).
    pub fn vouch_away(&mut self, seconds: f64) {
        self.clock.vouch(seconds);
    }

    /// Folds in a vision frame and returns the world at the frame's send time; a frame that
    /// fails the checks of [`crate::frame_check`] (its contents, its clock) changes nothing.
    pub fn on_vision(&mut self, frame: &VisionFrame) -> Result<World, FrameRefused> {
        let capture = frame.sim_time;
        // A new clock (the field was reset, or the clock jumped and three frames agree): what
        // we knew is stale.
        if self.clock.admit(frame)? == Clock::Restarts {
            self.ours.clear();
            self.theirs.clear();
            self.ball.clear();
            self.sent.clear();
            self.last_capture = None;
        }
        if self.last_capture != Some(capture) {
            let (mut ours, mut theirs) = (Vec::new(), Vec::new());
            for r in &frame.robots {
                let seen = (
                    r.id.max(0) as u32,
                    Pose {
                        x: r.pose.x,
                        y: r.pose.y,
                        theta: r.pose.theta,
                    },
                    r.visible,
                );
                if r.team == self.color.wire() {
                    ours.push(seen);
                } else {
                    theirs.push(seen);
                }
            }
            self.ours.update(&ours, capture, &self.config);
            self.theirs.update(&theirs, capture, &self.config);
            self.ball.update(
                frame.ball_visible,
                Vec2::new(frame.ball_position[0], frame.ball_position[1]),
                capture,
                &self.config,
            );
            self.last_capture = Some(capture);
        }
        let now = frame.send_time.max(capture);
        let ball = self
            .ball
            .estimate(now)
            .map(|(position, velocity, seen_at)| Ball {
                position,
                velocity,
                seen_at,
            });
        let awaited = !self.game.kick.taken;
        self.game.watch_kick(ball.map(|b| b.position));
        if awaited && self.game.kick.taken {
            tracing::debug!(
                "t={now:.2}: {}: {} taken, the ball at {:?}, kick spot {:?}",
                self.color.name(),
                self.game.command,
                ball.map(|b| b.position),
                self.game.kick.spot
            );
        }
        let sent: &[SentCommand] = self.sent.make_contiguous();
        let our_positive = (self.color == TeamColor::Blue) == self.blue_on_positive_half;
        Ok(World {
            time: now,
            frame_number: frame.frame_number,
            color: self.color,
            our_side: if our_positive { 1.0 } else { -1.0 },
            ours: self.ours.estimates(
                now,
                Some(Following {
                    sent,
                    max_acceleration: self.robot.limits.max_acceleration,
                }),
            ),
            theirs: self.theirs.estimates(now, None),
            ball,
            game: self.game.clone(),
            field: self.field.clone(),
            robot: self.robot.clone(),
            planned: Vec::new(),
            ball_at_dribbler: self
                .feedback
                .filter(|(_, after)| frame.frame_number - after <= FEEDBACK_FRAMES)
                .and_then(|(holder, _)| holder),
        })
    }
}

/// A goalkeeper id from the referee: -1 (the bridge's "not known") or an id no robot can have
/// keeps the one before, which starts as robot 0. Read as robot 0, a goalkeeper id of 16 made
/// robot 0 the goalie of the other team.
fn goalie_from(wire: i32, before: u32) -> u32 {
    u32::try_from(wire)
        .ok()
        .filter(|id| *id <= vocab::rules::MAX_ROBOT_ID)
        .unwrap_or(before)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vocab::GameState as S;

    /// Yellow's world model on Division B with the built-in robot.
    fn yellow_model() -> WorldModel {
        WorldModel::new(
            TeamColor::Yellow,
            Default::default(),
            vocab::FieldConfig::division_b(),
            vocab::robot::builtin().clone(),
        )
    }

    /// The game after `previous` then `command` (a new command), the ball first seen at `at`.
    fn after(previous: RefereeCommand, command: RefereeCommand, at: Vec2) -> GameState {
        let mut game = GameState {
            command,
            previous_command: previous,
            from_referee: true,
            ..GameState::default()
        };
        game.watch_kick(Some(at));
        game
    }

    #[test]
    fn their_kickoff_lasts_past_normal_start_until_the_ball_moves_and_a_free_kick_ends_so() {
        let (y, b) = (TeamColor::Yellow, TeamColor::Blue);
        let spot = Vec2::new(0.0, 0.0);
        let mut kickoff = after(
            RefereeCommand::PrepareKickoff(b),
            RefereeCommand::NormalStart,
            spot,
        );
        // Blue kicks: for yellow the kickoff goes on, for blue it is play.
        assert_eq!(kickoff.state(y), S::KickoffTheirs);
        assert_eq!(kickoff.state(b), S::Running);
        // A ball jittering by less than the rules' distance is not in play, nor one seen just
        // past it (the tracker's noise); moved further, it is.
        kickoff.watch_kick(Some(Vec2::new(0.03, 0.0)));
        assert_eq!(kickoff.state(y), S::KickoffTheirs);
        kickoff.watch_kick(Some(Vec2::new(0.06, 0.0)));
        assert_eq!(kickoff.state(y), S::KickoffTheirs);
        kickoff.watch_kick(Some(Vec2::new(0.08, 0.0)));
        assert_eq!(kickoff.state(y), S::Running);
        // Their penalty likewise.
        let penalty = after(
            RefereeCommand::PreparePenalty(b),
            RefereeCommand::NormalStart,
            spot,
        );
        assert_eq!(penalty.state(y), S::PenaltyTheirs);
        // A free kick is over for both once the ball has moved.
        let mut free = after(RefereeCommand::Stop, RefereeCommand::DirectFree(y), spot);
        assert_eq!(
            (free.state(y), free.state(b)),
            (S::FreeKickOurs, S::FreeKickTheirs)
        );
        // The ball put down elsewhere as the command comes (a teleport): that is its spot.
        free.watch_kick(Some(Vec2::new(0.0, 0.3)));
        assert_eq!(free.state(b), S::FreeKickTheirs);
        free.watch_kick(Some(Vec2::new(0.0, 0.33)));
        assert_eq!(free.state(b), S::FreeKickTheirs);
        // Kicked: a few centimetres a frame.
        free.watch_kick(Some(Vec2::new(0.0, 0.38)));
        assert_eq!((free.state(y), free.state(b)), (S::Running, S::Running));
        // A NORMAL_START after anything else is play.
        let resumed = after(RefereeCommand::Stop, RefereeCommand::NormalStart, spot);
        assert_eq!(resumed.state(y), S::Running);
    }

    #[test]
    fn a_new_command_remembers_the_one_before_and_a_repeated_state_keeps_the_kick() {
        let mut model = yellow_model();
        let state = |command: RefereeCommand, counter: i32| msgs::stp::RefereeState {
            command: command.wire(),
            command_counter: counter,
            ..Default::default()
        };
        model.on_referee(&state(RefereeCommand::PrepareKickoff(TeamColor::Blue), 1));
        model.on_referee(&state(RefereeCommand::NormalStart, 2));
        assert_eq!(
            model.game.previous_command,
            RefereeCommand::PrepareKickoff(TeamColor::Blue)
        );
        model.game.watch_kick(Some(Vec2::zeros()));
        // The same state again (a retransmission): still the same kick.
        model.on_referee(&state(RefereeCommand::NormalStart, 2));
        assert_eq!(model.game.kick.spot, Some(Vec2::zeros()));
        assert_eq!(model.game.state(TeamColor::Yellow), S::KickoffTheirs);
    }

    #[test]
    fn a_goalkeeper_id_no_robot_can_have_keeps_the_one_before() {
        let mut model = yellow_model();
        let goalies = |ids: [i32; 2]| msgs::stp::RefereeState {
            goalie_id: ids,
            ..Default::default()
        };
        model.on_referee(&goalies([3, 5]));
        assert_eq!((model.game.our_goalie, model.game.their_goalie), (3, 5));
        for bad in [[-1, 16], [99, i32::MIN], [16, -1]] {
            model.on_referee(&goalies(bad));
            assert_eq!(
                (model.game.our_goalie, model.game.their_goalie),
                (3, 5),
                "{bad:?}"
            );
        }
        model.on_referee(&goalies([15, 0]));
        assert_eq!((model.game.our_goalie, model.game.their_goalie), (15, 0));
    }

    #[test]
    fn the_robots_own_reports_name_the_robot_with_the_ball_while_they_are_fresh() {
        let mut model = yellow_model();
        let frame = |n: i64| VisionFrame {
            frame_number: n,
            sim_time: 0.01 * n as f64,
            send_time: 0.01 * n as f64,
            ..Default::default()
        };
        let report = |team: TeamColor, contact: [bool; 2], after: i64| msgs::stp::RobotFeedback {
            team: team.wire(),
            frame_number: after,
            num_robots: 2,
            ids: vec![2, 3],
            dribbler_ball_contact: contact.to_vec(),
        };
        assert_eq!(
            model
                .on_vision(&frame(1))
                .expect("a frame")
                .ball_at_dribbler,
            None
        );
        model
            .on_feedback(&report(TeamColor::Yellow, [false, true], 1))
            .expect("ours");
        assert_eq!(
            model
                .on_vision(&frame(2))
                .expect("a frame")
                .ball_at_dribbler,
            Some(3)
        );
        assert!(model
            .on_feedback(&report(TeamColor::Blue, [true, false], 2))
            .is_err());
        assert_eq!(
            model
                .on_vision(&frame(3))
                .expect("a frame")
                .ball_at_dribbler,
            Some(3)
        );
        // The reports stopped: after ten frames they are not believed.
        assert_eq!(
            model
                .on_vision(&frame(12))
                .expect("a frame")
                .ball_at_dribbler,
            None
        );
        model
            .on_feedback(&report(TeamColor::Yellow, [true, false], 12))
            .expect("ours");
        assert_eq!(
            model
                .on_vision(&frame(13))
                .expect("a frame")
                .ball_at_dribbler,
            Some(2)
        );
        model
            .on_feedback(&report(TeamColor::Yellow, [false, false], 13))
            .expect("ours");
        assert_eq!(
            model
                .on_vision(&frame(14))
                .expect("a frame")
                .ball_at_dribbler,
            None
        );
    }
}
