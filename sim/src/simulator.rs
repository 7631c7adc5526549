//! The simulator as a library: world, referee and realism advanced one control period at a time,
//! fed with team commands and control requests, read as vision frames and referee states. The
//! LCM node (`node`) wraps exactly this type; in-process users (tests, training) drive it directly.

use std::collections::VecDeque;

use msgs::stp::{RefereeState, TeamCommands, VisionFrame};
use tracing::info;

use crate::config::{StepMode, TeamColor};
use crate::contacts::CrashFoul;
use crate::geometry::Vec2;
use crate::load::SimConfig;
use crate::realism::Realism;
use crate::referee::{GameEvent, Referee};
use crate::robot::Command;
use crate::world::World;
use vocab::log_gate::LogGate;

/// Counters of what happened, for reports and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SimStats {
    pub frames: u64,
    pub physics_steps: u64,
    pub commands_applied: u64,
    /// Dropped on purpose by the realism profile.
    pub commands_lost: u64,
    /// Refused as invalid (unknown robot, NaN, wrong team).
    pub commands_rejected: u64,
    pub controls_applied: u64,
    pub controls_rejected: u64,
    pub lockstep_timeouts: u64,
    pub goals: u64,
    pub balls_out: u64,
    /// Open play stopped for no progress (the ball still for 10 s) and resumed.
    pub no_progress: u64,
    /// Per team (yellow, blue): robot-robot collisions (`World::collisions`) whose faster robot,
    /// along the line between the centres, was the team's.
    pub collisions_at_fault: [u64; 2],
    /// Per team: crash fouls as the rules judge them (`contacts::RobotCollision::foul`); a
    /// drawn crash counts for both.
    pub collision_fouls: [u64; 2],
}

/// A command on its way to a robot (the command delay).
#[derive(Debug, Clone, Copy)]
struct PendingCommand {
    apply_at: f64,
    team: TeamColor,
    id: u32,
    command: Command,
}

/// The most game events kept for `take_events` between two reads.
const MAX_EVENTS: usize = 256;

/// Real-time speeds the simulator runs at (vocab's).
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = vocab::SIM_SPEED_RANGE;

#[derive(Debug, Clone)]
pub struct Simulator {
    config: SimConfig,
    pub world: World,
    pub referee: Referee,
    realism: Realism,
    time: f64,
    frame_number: i64,
    seed: u64,
    paused: bool,
    resets: u64,
    /// Periods left to run before pausing again (`run_then_pause`).
    run_periods_left: Option<u64>,
    mode: StepMode,
    /// Real time: simulated seconds per wall second.
    speed: f64,
    /// Wall clock (µs since the epoch) at simulation time 0, for `capture_time_us`; 0 in lockstep
    /// so frames depend on nothing but config, seed and commands.
    pub wall_epoch_us: i64,
    pending: VecDeque<PendingCommand>,
    events: VecDeque<(f64, GameEvent)>,
    stats: SimStats,
    /// Rate limits of the refusal warnings (a team sending NaN every frame is one line every
    /// few seconds, not one per robot and frame).
    pub(crate) gates: Gates,
}

#[derive(Debug, Clone)]
pub(crate) struct Gates {
    pub(crate) commands: LogGate,
    pub(crate) controls: LogGate,
}

impl Default for Gates {
    fn default() -> Self {
        Gates {
            commands: LogGate::every_few_seconds(),
            controls: LogGate::every_few_seconds(),
        }
    }
}

impl Simulator {
    pub fn new(config: SimConfig) -> Simulator {
        let seed = config.seed;
        let world = World::new(&config, config.referee.blue_on_positive_half);
        let referee = Referee::new(&config.referee);
        let realism = Realism::new(config.realism.clone(), &config.realism_name, seed);
        let mode = config.mode;
        let mut sim = Simulator {
            config,
            world,
            referee,
            realism,
            time: 0.0,
            frame_number: 0,
            seed,
            paused: false,
            resets: 0,
            run_periods_left: None,
            mode,
            speed: 1.0,
            wall_epoch_us: 0,
            pending: VecDeque::new(),
            events: VecDeque::new(),
            stats: SimStats::default(),
            gates: Gates::default(),
        };
        sim.realism.clear(0.0);
        sim
    }

    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn seed(&self) -> u64 {
        self.seed
    }
    pub fn stats(&self) -> SimStats {
        self.stats
    }
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// How many times the simulator was reset since it was made.
    pub fn resets(&self) -> u64 {
        self.resets
    }
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
        self.run_periods_left = None;
    }
    pub fn mode(&self) -> StepMode {
        self.mode
    }
    /// Real time: simulated seconds per wall second (1: real time).
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Sets the real-time speed; one outside `SPEED_RANGE` (or not finite) is clamped into it.
    pub fn set_speed(&mut self, speed: f64) {
        self.speed = if speed.is_finite() {
            speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end())
        } else {
            1.0
        };
    }
    pub fn set_mode(&mut self, mode: StepMode) {
        self.mode = mode;
    }
    pub fn realism_name(&self) -> &str {
        &self.realism.name
    }
    /// The number the next vision frame will carry.
    pub fn next_frame_number(&self) -> i64 {
        self.frame_number
    }
    pub(crate) fn count_lockstep_timeout(&mut self) {
        self.stats.lockstep_timeouts += 1;
    }
    pub(crate) fn count_rejected_control(&mut self) {
        self.stats.controls_rejected += 1;
    }
    pub(crate) fn count_applied_control(&mut self) {
        self.stats.controls_applied += 1;
    }
    pub(crate) fn realism_mut(&mut self) -> &mut Realism {
        &mut self.realism
    }

    /// Back to the initial state of the config, with `seed` (or the current one).
    pub fn reset(&mut self, seed: Option<u64>) {
        if let Some(seed) = seed {
            self.seed = seed;
        }
        self.resets += 1;
        let realism = self.realism.profile.clone();
        let name = self.realism.name.clone();
        self.world = World::new(&self.config, self.config.referee.blue_on_positive_half);
        self.referee = Referee::new(&self.config.referee);
        self.realism = Realism::new(realism, &name, self.seed);
        self.time = 0.0;
        self.pending.clear();
        self.realism.clear(0.0);
    }

    /// Game events since the last call (goals, balls out, half time), with their times.
    pub fn take_events(&mut self) -> Vec<(f64, GameEvent)> {
        self.events.drain(..).collect()
    }

    /// Accepts a team's commands, as received on its channel. Invalid robot commands are refused
    /// one by one with a logged reason; the rest go to their robots after the command delay (or
    /// are lost, as the realism profile says). Returns how many were accepted.
    pub fn receive_commands(&mut self, channel_team: TeamColor, message: &TeamCommands) -> usize {
        if TeamColor::from_wire(message.team) != Some(channel_team) {
            vocab::warn_limited!(
                self.gates.commands,
                "COMMANDS_{}: team field is {}, not {}: message refused",
                channel_team.name().to_uppercase(),
                message.team,
                channel_team.index()
            );
            self.stats.commands_rejected += message.commands.len().max(1) as u64;
            return 0;
        }
        let mut accepted = 0;
        for c in &message.commands {
            let reason = self.command_problem(channel_team, c);
            if let Some(reason) = reason {
                vocab::warn_limited!(
                    self.gates.commands,
                    "COMMANDS_{}: frame {}: robot {}: {reason}: command refused",
                    channel_team.name().to_uppercase(),
                    message.frame_number,
                    c.id
                );
                self.stats.commands_rejected += 1;
                continue;
            }
            accepted += 1;
            if self.realism.command_lost(channel_team) {
                self.stats.commands_lost += 1;
                continue;
            }
            let v = &c.velocity;
            self.pending.push_back(PendingCommand {
                apply_at: self.time + self.realism.profile.command_delay_s,
                team: channel_team,
                id: c.id as u32,
                command: Command {
                    velocity: [v.vx, v.vy, v.omega],
                    kick_speed: c.kick_speed as f64,
                    chip: c.chip,
                    dribbler: c.dribbler as f64,
                },
            });
        }
        accepted
    }

    fn command_problem(&self, team: TeamColor, c: &msgs::stp::RobotCommand) -> Option<String> {
        if c.id < 0 || self.world.robot_index(team, c.id as u32).is_none() {
            return Some(format!("no {} robot {} on the field", team.name(), c.id));
        }
        let v = &c.velocity;
        for (name, value) in [
            ("velocity.vx", v.vx),
            ("velocity.vy", v.vy),
            ("velocity.omega", v.omega),
            ("kick_speed", c.kick_speed as f64),
            ("dribbler", c.dribbler as f64),
        ] {
            if !value.is_finite() {
                return Some(format!("{name} is {value}"));
            }
        }
        if c.kick_speed < 0.0 {
            return Some(format!("kick_speed is negative ({})", c.kick_speed));
        }
        if !(0.0..=1.0).contains(&c.dribbler) {
            return Some(format!("dribbler is {} (0..1)", c.dribbler));
        }
        None
    }

    fn deliver_commands(&mut self) {
        let now = self.time + 1e-12;
        while let Some(p) = self.pending.front().copied() {
            if p.apply_at > now {
                break;
            }
            self.pending.pop_front();
            if let Some(i) = self.world.robot_index(p.team, p.id) {
                let robot = &mut self.world.robots[i];
                robot.command = p.command;
                robot.command_time = self.time;
                self.stats.commands_applied += 1;
            }
        }
    }

    /// Sets one robot's command directly (in-process users), effective at once.
    pub fn set_command(&mut self, team: TeamColor, id: u32, command: Command) -> bool {
        match self.world.robot_index(team, id) {
            Some(i) => {
                let robot = &mut self.world.robots[i];
                robot.command = command;
                robot.command_time = self.time;
                true
            }
            None => false,
        }
    }

    /// One physics step.
    pub fn step_physics(&mut self) {
        let dt = self.config.physics_step_s;
        self.deliver_commands();
        self.world
            .step(self.time, dt, self.config.command_timeout_s);
        self.judge_collisions();
        self.time += dt;
        self.stats.physics_steps += 1;
        self.realism.after_step(&self.world, self.time);
        if let Some(event) = self.referee.update(&mut self.world, self.time, dt) {
            match event {
                GameEvent::Goal { scored_by } => {
                    self.stats.goals += 1;
                    info!(
                        "t={:.2}: goal for {}, {}:{}",
                        self.time,
                        scored_by.name(),
                        self.referee.score[0],
                        self.referee.score[1]
                    );
                }
                GameEvent::BallOut { free_kick_for } => {
                    self.stats.balls_out += 1;
                    info!(
                        "t={:.2}: ball out, free kick for {}",
                        self.time,
                        free_kick_for.name()
                    );
                }
                GameEvent::NoProgress => {
                    self.stats.no_progress += 1;
                    info!("t={:.2}: no progress; the ball is placed again", self.time);
                }
                GameEvent::PlacementSucceeded { team } => {
                    let counts = &self.referee.placements[team.index()];
                    let taken = counts.times_s.last().copied().unwrap_or_default();
                    info!(
                        "t={:.2}: {} placed the ball in {taken:.1} s",
                        self.time,
                        team.name()
                    );
                }
                GameEvent::PlacementFailed { team } => info!(
                    "t={:.2}: {} did not place the ball in time; the simulator placed it",
                    self.time,
                    team.name()
                ),
                GameEvent::HalfTime | GameEvent::FullTime => info!("t={:.2}: {event:?}", self.time),
            }
            if self.events.len() >= MAX_EVENTS {
                self.events.pop_front();
            }
            self.events.push_back((self.time, event));
        }
    }

    /// Counts the collisions of the world's last step for the team at fault and as crash fouls.
    fn judge_collisions(&mut self) {
        for collision in crate::contacts::take_collisions() {
            self.stats.collisions_at_fault[collision.at_fault().index()] += 1;
            match collision.foul() {
                Some(CrashFoul::Of(team)) => self.stats.collision_fouls[team.index()] += 1,
                Some(CrashFoul::Both) => {
                    for fouls in &mut self.stats.collision_fouls {
                        *fouls += 1;
                    }
                }
                None => {}
            }
        }
    }

    /// One control period (a whole number of physics steps); nothing while paused.
    pub fn advance(&mut self) {
        if self.paused {
            return;
        }
        for _ in 0..self.config.steps_per_period() {
            self.step_physics();
        }
        if let Some(left) = self.run_periods_left {
            if left <= 1 {
                self.run_periods_left = None;
                self.paused = true;
            } else {
                self.run_periods_left = Some(left - 1);
            }
        }
    }

    /// Runs `periods` control periods from now, then pauses.
    pub fn run_then_pause(&mut self, periods: u32) {
        self.paused = false;
        self.run_periods_left = Some(u64::from(periods));
    }

    /// The vision frame to send now; every call is a new frame number.
    pub fn vision_frame(&mut self) -> VisionFrame {
        if !self.realism.has_camera_rate() {
            let world = &self.world;
            self.realism.capture(world, self.time);
        }
        let number = self.frame_number;
        self.frame_number += 1;
        self.stats.frames += 1;
        let time = self.time;
        let epoch = self.wall_epoch_us;
        match self.realism.delivered(time) {
            Some(c) => VisionFrame {
                frame_number: number,
                sim_time: c.time,
                send_time: time,
                capture_time_us: epoch + (c.time * 1e6).round() as i64,
                ball_visible: c.ball_visible,
                ball_position: c.ball_position,
                ball_velocity: c.ball_velocity,
                num_robots: c.robots.len() as i32,
                robots: c.robots.clone(),
                // Named by the node that sends the frame with its referee state.
                referee_frame: 0,
            },
            None => VisionFrame {
                frame_number: number,
                sim_time: time,
                send_time: time,
                capture_time_us: epoch + (time * 1e6).round() as i64,
                ..VisionFrame::default()
            },
        }
    }

    /// The referee's state for the frame just sent.
    pub fn referee_state(&self) -> RefereeState {
        self.referee.message(self.frame_number - 1, self.time)
    }

    /// Puts robot `id` of `team` at `pose` at rest, as a `SIM_CONTROL` teleport would (checked
    /// the same way: a pose off the field or a robot that is not there is refused).
    pub fn teleport(
        &mut self,
        team: crate::config::TeamColor,
        id: u32,
        pose: vocab::Pose,
    ) -> Result<(), crate::control::ControlError> {
        let teleport = msgs::stp::RobotTeleport {
            team: team.wire(),
            id: id as i32,
            present: true,
            pose: msgs::stp::Pose2d {
                x: pose.x,
                y: pose.y,
                theta: pose.theta,
            },
            velocity: msgs::stp::Twist2d::default(),
        };
        self.apply_control(&msgs::stp::SimControl {
            num_teleports: 1,
            teleports: vec![teleport],
            ..Default::default()
        })
    }

    /// Moves the ball (in-process users; `SIM_CONTROL` goes through `apply_control`).
    pub fn place_ball(&mut self, position: Vec2, velocity: Vec2) {
        self.world.place_ball(position);
        let config = self.world.ball_config.clone();
        if velocity != Vec2::zeros() {
            self.world.ball.hit(velocity, &config);
        }
        self.world.events.reset_touch();
    }
}
