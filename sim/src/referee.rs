//! The simulator's automatic game controller: kickoff at the start and after every goal, a free
//! kick for the other team when the ball leaves the field, ball placement by the simulator
//! itself, halves, score and time.
//!
//! The sequence for a restart is STOP (robots keep their distance; at its end the simulator puts
//! the ball on the restart spot), then PREPARE_KICKOFF_x and NORMAL_START, or DIRECT_FREE_x.
//! Once the kick is taken (the ball has moved 5 cm) the command becomes FORCE_START, which the
//! teams read as "the ball is in play": so an AI needs no ball-moved detection of its own.

use msgs::stp::RefereeState;

use crate::config::{RefereeConfig, TeamColor};
use crate::geometry::Vec2;
use crate::world::World;

pub use command::*;

/// The referee's commands by their wire names (the values and their codes are
/// `vocab::RefereeCommand`'s), and the wire values of `referee_state.stage`.
pub mod command {
    use vocab::RefereeCommand as C;
    use vocab::TeamColor::{Blue, Yellow};

    pub const HALT: C = C::Halt;
    pub const STOP: C = C::Stop;
    pub const NORMAL_START: C = C::NormalStart;
    pub const FORCE_START: C = C::ForceStart;
    pub const PREPARE_KICKOFF_YELLOW: C = C::PrepareKickoff(Yellow);
    pub const PREPARE_KICKOFF_BLUE: C = C::PrepareKickoff(Blue);
    pub const PREPARE_PENALTY_YELLOW: C = C::PreparePenalty(Yellow);
    pub const PREPARE_PENALTY_BLUE: C = C::PreparePenalty(Blue);
    pub const DIRECT_FREE_YELLOW: C = C::DirectFree(Yellow);
    pub const DIRECT_FREE_BLUE: C = C::DirectFree(Blue);
    pub const BALL_PLACEMENT_YELLOW: C = C::BallPlacement(Yellow);
    pub const BALL_PLACEMENT_BLUE: C = C::BallPlacement(Blue);
    pub const STAGE_FIRST_HALF: i8 = 1;
    pub const STAGE_HALF_TIME: i8 = 2;
    pub const STAGE_SECOND_HALF: i8 = 3;
    pub const STAGE_POST_GAME: i8 = 4;
}

/// How far the ball must move for a kick to count as taken, m.
const KICK_TAKEN_DISTANCE: f64 = 0.05;
/// Restart spots keep this distance from the field lines, m.
const RESTART_MARGIN: f64 = 0.2;

/// What the referee saw in a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GameEvent {
    Goal {
        scored_by: TeamColor,
    },
    BallOut {
        free_kick_for: TeamColor,
    },
    /// The ball did not move for `vocab::rules::NO_PROGRESS_S` in open play (a ball stuck
    /// between robots or lying in a defense area nobody fetches): STOP, the ball placed away
    /// from the defense areas, then FORCE_START.
    NoProgress,
    HalfTime,
    FullTime,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Restart {
    Kickoff(TeamColor),
    FreeKick(TeamColor),
    ForceStart,
}

#[derive(Debug, Clone)]
pub struct Referee {
    config: RefereeConfig,
    pub command: vocab::RefereeCommand,
    pub command_counter: i32,
    pub stage: i8,
    pub stage_time_left: f64,
    pub score: [i32; 2],
    pub goalie_id: [i32; 2],
    pub blue_on_positive_half: bool,
    pub designated_position: Vec2,
    /// Simulation time of the last command change.
    since: f64,
    pending: Restart,
    kick_spot: Vec2,
    /// Kickoff of the second half goes to the team that did not kick off the first.
    second_half_kickoff: TeamColor,
    /// Where the ball was when it last moved in open play, and when.
    progress: (Vec2, f64),
}

impl Referee {
    pub fn new(config: &RefereeConfig) -> Referee {
        let mut referee = Referee {
            config: config.clone(),
            command: STOP,
            command_counter: 0,
            stage: STAGE_FIRST_HALF,
            stage_time_left: config.half_duration_s,
            score: [0; 2],
            goalie_id: [0; 2],
            blue_on_positive_half: config.blue_on_positive_half,
            designated_position: Vec2::zeros(),
            since: 0.0,
            pending: Restart::Kickoff(config.first_kickoff),
            kick_spot: Vec2::zeros(),
            second_half_kickoff: config.first_kickoff.other(),
            progress: (Vec2::zeros(), 0.0),
        };
        if !config.enabled {
            referee.command = FORCE_START;
        }
        referee
    }

    pub fn config(&self) -> &RefereeConfig {
        &self.config
    }

    fn set(&mut self, command: vocab::RefereeCommand, time: f64) {
        self.command = command;
        self.command_counter += 1;
        self.since = time;
    }

    /// The sign of the x side that `team` defends.
    pub fn own_side(&self, team: TeamColor) -> f64 {
        if (team == TeamColor::Blue) == self.blue_on_positive_half {
            1.0
        } else {
            -1.0
        }
    }

    /// Called after every physics step; `time` is the simulation time after it.
    pub fn update(&mut self, world: &mut World, time: f64, dt: f64) -> Option<GameEvent> {
        if !self.config.enabled {
            return None;
        }
        if self.command != HALT {
            self.stage_time_left = (self.stage_time_left - dt).max(0.0);
        }
        let elapsed = time - self.since;
        match self.command {
            HALT => {
                if self.stage == STAGE_HALF_TIME && elapsed >= self.config.half_time_s {
                    self.stage = STAGE_SECOND_HALF;
                    self.stage_time_left = self.config.half_duration_s;
                    self.blue_on_positive_half = !self.blue_on_positive_half;
                    world.line_up(self.blue_on_positive_half);
                    self.restart(
                        Restart::Kickoff(self.second_half_kickoff),
                        Vec2::zeros(),
                        time,
                    );
                }
                return None;
            }
            STOP => {
                if elapsed >= self.config.stop_s {
                    // Ball placement by the simulator.
                    world.place_ball(self.designated_position);
                    self.kick_spot = self.designated_position;
                    match self.pending {
                        Restart::Kickoff(team) => self.set(
                            match team {
                                TeamColor::Yellow => PREPARE_KICKOFF_YELLOW,
                                TeamColor::Blue => PREPARE_KICKOFF_BLUE,
                            },
                            time,
                        ),
                        Restart::FreeKick(team) => self.set(
                            match team {
                                TeamColor::Yellow => DIRECT_FREE_YELLOW,
                                TeamColor::Blue => DIRECT_FREE_BLUE,
                            },
                            time,
                        ),
                        Restart::ForceStart => self.set(FORCE_START, time),
                    }
                }
                return None;
            }
            PREPARE_KICKOFF_YELLOW | PREPARE_KICKOFF_BLUE
                if elapsed >= self.config.prepare_kickoff_s =>
            {
                self.kick_spot = world.ball.position;
                self.set(NORMAL_START, time);
            }
            NORMAL_START | DIRECT_FREE_YELLOW | DIRECT_FREE_BLUE => {
                let taken = (world.ball.position - self.kick_spot).norm() > KICK_TAKEN_DISTANCE;
                if taken || elapsed >= self.config.free_kick_timeout_s {
                    self.set(FORCE_START, time);
                }
            }
            _ => {}
        }
        if self.stage_time_left <= 0.0 {
            return Some(self.end_of_half(time));
        }
        if let Some(event) = self.watch_ball(world, time) {
            return Some(event);
        }
        self.watch_progress(world, time)
    }

    /// No progress: in open play the ball still for `NO_PROGRESS_S`.
    fn watch_progress(&mut self, world: &World, time: f64) -> Option<GameEvent> {
        use vocab::rules::{NO_PROGRESS_DISTANCE, NO_PROGRESS_S, PLACEMENT_AREA_DISTANCE};
        let ball = world.ball.position;
        let (at, since) = self.progress;
        if self.command != FORCE_START || (ball - at).norm() > NO_PROGRESS_DISTANCE || since > time
        {
            self.progress = (ball, time);
            return None;
        }
        if time - since < NO_PROGRESS_S {
            return None;
        }
        self.progress = (ball, time);
        let field = &world.field;
        let mut spot = self.restart_spot(world, ball, TeamColor::Yellow);
        for side in [1.0, -1.0] {
            if field.in_penalty_area(spot, side, PLACEMENT_AREA_DISTANCE) {
                spot.x = side
                    * (field.half_length
                        - field.config.penalty_area_depth
                        - PLACEMENT_AREA_DISTANCE
                        - 0.01);
            }
        }
        self.restart(Restart::ForceStart, spot, time);
        Some(GameEvent::NoProgress)
    }

    fn end_of_half(&mut self, time: f64) -> GameEvent {
        self.set(HALT, time);
        if self.stage == STAGE_FIRST_HALF {
            self.stage = STAGE_HALF_TIME;
            GameEvent::HalfTime
        } else {
            self.stage = STAGE_POST_GAME;
            GameEvent::FullTime
        }
    }

    fn restart(&mut self, restart: Restart, spot: Vec2, time: f64) {
        self.pending = restart;
        self.designated_position = spot;
        self.set(STOP, time);
    }

    /// Goals and the ball leaving the field, while the ball is in play or being kicked.
    fn watch_ball(&mut self, world: &World, time: f64) -> Option<GameEvent> {
        if matches!(self.command, PREPARE_KICKOFF_YELLOW | PREPARE_KICKOFF_BLUE) {
            return None;
        }
        let field = &world.field;
        let ball = &world.ball;
        let low = ball.z < field.config.goal_height;
        for side in [1.0, -1.0] {
            if low && field.in_goal(ball.position, side) {
                let defender = if self.own_side(TeamColor::Blue) == side {
                    TeamColor::Blue
                } else {
                    TeamColor::Yellow
                };
                let scored_by = defender.other();
                self.score[scored_by.index()] += 1;
                self.restart(Restart::Kickoff(defender), Vec2::zeros(), time);
                return Some(GameEvent::Goal { scored_by });
            }
        }
        let radius = world.ball_config.radius;
        if !field.in_playing_area(ball.position, -radius) {
            let free_kick_for = world
                .events
                .last_team()
                .map(TeamColor::other)
                .unwrap_or(TeamColor::Yellow);
            let spot = self.restart_spot(world, ball.position, free_kick_for);
            self.restart(Restart::FreeKick(free_kick_for), spot, time);
            return Some(GameEvent::BallOut { free_kick_for });
        }
        None
    }

    /// Where the free kick is taken: inside the field near where the ball left, out of both
    /// penalty areas.
    fn restart_spot(&self, world: &World, exit: Vec2, _team: TeamColor) -> Vec2 {
        let field = &world.field;
        let x_limit = field.half_length - RESTART_MARGIN;
        let y_limit = field.half_width - RESTART_MARGIN;
        let mut spot = Vec2::new(
            exit.x.clamp(-x_limit, x_limit),
            exit.y.clamp(-y_limit, y_limit),
        );
        for side in [1.0, -1.0] {
            if field.in_penalty_area(spot, side, RESTART_MARGIN) {
                spot.x = side
                    * (field.half_length - field.config.penalty_area_depth - 2.0 * RESTART_MARGIN);
            }
        }
        spot
    }

    /// The message for `REFEREE`.
    pub fn message(&self, frame_number: i64, time: f64) -> RefereeState {
        RefereeState {
            frame_number,
            sim_time: time,
            command: self.command.wire(),
            command_counter: self.command_counter,
            stage: self.stage,
            stage_time_left: self.stage_time_left,
            score: self.score,
            goalie_id: self.goalie_id,
            blue_on_positive_half: self.blue_on_positive_half,
            designated_position: [self.designated_position.x, self.designated_position.y],
        }
    }
}
