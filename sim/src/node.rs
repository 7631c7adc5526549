//! The simulator as an LCM node: vision frames on `VISION` every control period and the referee
//! on `REFEREE` when it changes (and ten times a second), team commands from `COMMANDS_YELLOW` /
//! `COMMANDS_BLUE`, requests from `SIM_CONTROL`. The node dispatches its own LCM instance.
//!
//! Peers sharing that instance (`memq://`) come in two kinds. Threaded ones only read their
//! subscription queues, woken by the node's dispatch. [`Peer`]s run on the node's own thread:
//! after each frame is dispatched the node calls their `pump`, they read their queues and publish
//! their answers, and the node dispatches those at once. The messages still go through LCM, but
//! no thread has to wake up per frame, which on this machine is what a frame costs.
//!
//! In lockstep a frame a waited-for team has not answered is sent again, byte for byte, every
//! `retransmit_after` (see [`lockstep`]): a lost packet costs a few milliseconds, not the
//! lockstep timeout. Repeated answers are recognised and applied once.

mod lockstep;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use lcm_rs::{Lcm, LcmError, Message, Received, Subscription};
use msgs::channels;
use msgs::stp::{SimControl, SimControlResult, TeamCommands};
use tracing::{info, warn};

use lockstep::{AnswerLog, ResendClock, SentFrame};
pub use lockstep::{LockstepCounts, DEFAULT_RETRANSMIT_AFTER};

use crate::config::{StepMode, TeamColor};
use crate::simulator::{SimStats, Simulator};

/// A participant stepped on the node's thread (an embedded team, a recorder): `pump` is called
/// after every frame has been dispatched, and whatever it publishes is dispatched before the
/// node decides whether the frame was answered.
pub trait Peer: Send {
    /// Reads what arrived on the peer's subscriptions and publishes its answers.
    fn pump(&mut self) -> Result<(), String>;
    /// Named in errors.
    fn name(&self) -> String;
}

/// Whom lockstep waits for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WaitFor {
    /// A team counts once it has sent commands, and stops counting after three timeouts in a row.
    /// With no team counting, frames follow the wall clock.
    Auto,
    /// Always these teams (matches and tests: deterministic from the first frame).
    Teams(Vec<TeamColor>),
}

/// Timeouts in a row after which an automatically detected team is no longer waited for.
const INACTIVE_AFTER_TIMEOUTS: u32 = 3;
/// Command queue length per team: a whole second of frames.
const COMMAND_QUEUE: usize = 128;
/// The referee state is sent when it changes and at least this often, s.
const REFEREE_PERIOD_S: f64 = 0.1;

/// What identifies a referee state for "has it changed": command, counter, stage, score, sides.
type RefereeKey = (i8, i32, i8, [i32; 2], bool);

#[derive(Debug, Clone)]
pub struct NodeOptions {
    pub wait_for: WaitFor,
    /// Stop when simulation time reaches this.
    pub max_sim_time: Option<f64>,
    /// Stop after this many frames (of this node's run: a simulator handed on from an earlier
    /// node starts counting again).
    pub max_frames: Option<u64>,
}

impl Default for NodeOptions {
    fn default() -> Self {
        NodeOptions {
            wait_for: WaitFor::Auto,
            max_sim_time: None,
            max_frames: None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Lcm(#[from] LcmError),
    #[error("publishing on {channel}: {source}")]
    Publish {
        channel: &'static str,
        source: LcmError,
    },
}

/// The longest the node waits for anything (the bound `SimConfig::check` puts on the lockstep
/// timeout).
const MAX_WAIT: Duration = Duration::from_secs(3600);

/// A configured number of seconds as a wait: the checks keep it in (0, 3600] s; a value they
/// did not see (NaN, negative, huge) is no panic but at most `MAX_WAIT`.
fn wait_of(seconds: f64) -> Duration {
    Duration::try_from_secs_f64(seconds)
        .unwrap_or(if seconds > 0.0 {
            MAX_WAIT
        } else {
            Duration::ZERO
        })
        .min(MAX_WAIT)
}

/// How often peers are pumped while a real-time period runs.
const PEER_POLL: Duration = Duration::from_millis(1);

/// Per-team lockstep bookkeeping.
#[derive(Debug, Clone, Copy, Default)]
struct TeamLink {
    active: bool,
    timeouts_in_a_row: u32,
    answered: bool,
    /// Rate limit of its timeout warnings.
    timeouts_logged: vocab::log_gate::LogGate,
    /// The frames its recent answers were taken for (lockstep: a repeat is ignored).
    answers: AnswerLog,
}

pub struct SimNode {
    lcm: Lcm,
    sim: Simulator,
    commands: [Subscription<Received<TeamCommands>>; 2],
    control: Subscription<Received<SimControl>>,
    options: NodeOptions,
    links: [TeamLink; 2],
    stop: Arc<AtomicBool>,
    last_referee: Option<(RefereeKey, f64)>,
    /// The referee state sent last, as sent: its frame number is named in every vision frame,
    /// and a retransmission sends it again.
    referee_sent: Option<(i64, Vec<u8>)>,
    peers: Vec<Box<dyn Peer>>,
    /// Lockstep: send an unanswered frame again this often (`None`: never).
    retransmit_after: Option<Duration>,
    lockstep_counts: LockstepCounts,
    /// Lockstep with no team to wait for: step at once instead of on the wall clock.
    unpaced: bool,
}

impl SimNode {
    /// Subscribes on `lcm`; nothing is published before `run`.
    pub fn new(sim: Simulator, lcm: Lcm, options: NodeOptions) -> Result<SimNode, NodeError> {
        let yellow = lcm.subscribe_message::<TeamCommands>(channels::COMMANDS_YELLOW)?;
        let blue = lcm.subscribe_message::<TeamCommands>(channels::COMMANDS_BLUE)?;
        yellow.set_queue_capacity(COMMAND_QUEUE);
        blue.set_queue_capacity(COMMAND_QUEUE);
        let control = lcm.subscribe_message::<SimControl>(channels::SIM_CONTROL)?;
        control.set_queue_capacity(COMMAND_QUEUE);
        let mut links = [TeamLink::default(); 2];
        if let WaitFor::Teams(teams) = &options.wait_for {
            for team in teams {
                links[team.index()].active = true;
            }
        }
        Ok(SimNode {
            lcm,
            sim,
            commands: [yellow, blue],
            control,
            options,
            links,
            stop: Arc::new(AtomicBool::new(false)),
            last_referee: None,
            referee_sent: None,
            peers: Vec::new(),
            retransmit_after: Some(DEFAULT_RETRANSMIT_AFTER),
            lockstep_counts: LockstepCounts::default(),
            unpaced: false,
        })
    }

    /// Lockstep with no team to wait for: step as fast as the simulator goes (the synchronous
    /// protocol, whose requests pace it), not one period per period of wall clock.
    pub fn set_unpaced(&mut self, unpaced: bool) {
        self.unpaced = unpaced;
    }

    /// Adds a peer stepped on the node's thread after every frame.
    pub fn add_peer(&mut self, peer: Box<dyn Peer>) {
        self.peers.push(peer);
    }

    /// Dispatches what is waiting, lets every peer answer, and dispatches the answers.
    fn pump_peers(&mut self) -> Result<(), NodeError> {
        if self.peers.is_empty() {
            return Ok(());
        }
        self.lcm.handle_pending()?;
        for peer in &mut self.peers {
            if let Err(e) = peer.pump() {
                warn!("peer {}: {e}", peer.name());
            }
        }
        self.lcm.handle_pending()?;
        Ok(())
    }

    /// Setting this flag ends `run` after the current frame.
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        self.stop.clone()
    }

    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    pub fn into_simulator(self) -> Simulator {
        self.sim
    }

    /// Subscription counters of the command channels (received, dropped, rejected).
    pub fn command_stats(&self) -> [lcm_rs::StatsSnapshot; 2] {
        [self.commands[0].stats(), self.commands[1].stats()]
    }

    fn finished(&self, frames_at_start: u64) -> bool {
        if self.stop.load(Ordering::Relaxed) {
            return true;
        }
        let stats = self.sim.stats();
        if let Some(max) = self.options.max_frames {
            if stats.frames - frames_at_start >= max {
                return true;
            }
        }
        if let Some(max) = self.options.max_sim_time {
            if self.sim.time() >= max - 1e-9 {
                return true;
            }
        }
        false
    }

    /// Runs until a limit of the options is reached or the stop flag is set.
    pub fn run(&mut self) -> Result<SimStats, NodeError> {
        self.run_with(|_| {})
    }

    /// As `run`, calling `each_frame` with the simulator after every frame (progress bars).
    pub fn run_with(
        &mut self,
        mut each_frame: impl FnMut(&Simulator),
    ) -> Result<SimStats, NodeError> {
        let mut realtime_clock: Option<(Instant, f64)> = None;
        let frames_at_start = self.sim.stats().frames;
        while !self.finished(frames_at_start) {
            self.take_controls()?;
            // A reset took simulation time back: the wall clock starts again from it.
            if matches!(realtime_clock, Some((_, t0)) if self.sim.time() + 1e-9 < t0) {
                realtime_clock = None;
            }
            if self.sim.paused() {
                // Peers hear their own sockets only when pumped: poll them often.
                let wait = if self.peers.is_empty() {
                    Duration::from_millis(20)
                } else {
                    PEER_POLL
                };
                self.lcm.handle_timeout(wait)?;
                // Peers may carry the request that resumes.
                self.pump_peers()?;
                self.take_commands();
                realtime_clock = None;
                continue;
            }
            match self.sim.mode() {
                StepMode::Lockstep => {
                    realtime_clock = None;
                    self.lockstep_frame()?;
                    each_frame(&self.sim);
                }
                StepMode::Realtime => {
                    let clock =
                        realtime_clock.get_or_insert_with(|| (Instant::now(), self.sim.time()));
                    let clock = *clock;
                    self.realtime_frame(clock)?;
                    each_frame(&self.sim);
                }
            }
        }
        let counts = self.lockstep_counts;
        if counts.retransmissions > 0 || counts.repeated_answers > 0 {
            info!(
                "lockstep: {} frames sent again, {} repeated answers ignored",
                counts.retransmissions, counts.repeated_answers
            );
        }
        Ok(self.sim.stats())
    }

    /// The vision frame, preceded by the referee state when it changed or `REFEREE_PERIOD_S`
    /// passed (a game controller's keep-alive), so a team always has the referee of the frame.
    /// The frame names that state's frame number: a team that lost it waits for the copy a
    /// retransmission brings. Returns what was sent, for a retransmission.
    fn publish_frame(&mut self) -> Result<SentFrame, NodeError> {
        let mut frame = self.sim.vision_frame();
        let referee = self.sim.referee_state();
        let key = (
            referee.command,
            referee.command_counter,
            referee.stage,
            referee.score,
            referee.blue_on_positive_half,
        );
        let due = match self.last_referee {
            Some((last_key, last_time)) => {
                last_key != key
                    || referee.sim_time - last_time >= REFEREE_PERIOD_S - 1e-9
                    || referee.sim_time < last_time
            }
            None => true,
        };
        let encode = |channel: &'static str, result: Result<Vec<u8>, lcm_rs::EncodeError>| {
            result.map_err(|source| NodeError::Publish {
                channel,
                source: LcmError::Encode {
                    channel: channel.to_string(),
                    source,
                },
            })
        };
        let mut sent = SentFrame::default();
        if due {
            self.last_referee = Some((key, referee.sim_time));
            let bytes = encode(channels::REFEREE, referee.encode())?;
            self.publish_referee(&bytes)?;
            self.referee_sent = Some((referee.frame_number, bytes));
        }
        if let Some((number, bytes)) = &self.referee_sent {
            frame.referee_frame = *number;
            sent.referee = Some(bytes.clone());
        }
        sent.vision = encode(channels::VISION, frame.encode())?;
        self.publish_bytes(channels::VISION, &sent.vision)?;
        Ok(sent)
    }

    /// Applies the waiting `SIM_CONTROL` requests in order and answers each on
    /// `SIM_CONTROL_RESULT`.
    fn take_controls(&mut self) -> Result<(), NodeError> {
        for request in self.control.drain() {
            let request_id = request.message.request_id;
            let result = match self.sim.apply_control(&request.message) {
                Ok(()) => {
                    info!("SIM_CONTROL request {request_id} applied");
                    SimControlResult {
                        request_id,
                        applied: true,
                        field: String::new(),
                        message: String::new(),
                    }
                }
                Err(e) => SimControlResult {
                    request_id,
                    applied: false,
                    field: e.field,
                    message: e.message,
                },
            };
            self.lcm
                .publish_message(channels::SIM_CONTROL_RESULT, &result)
                .map_err(|source| NodeError::Publish {
                    channel: channels::SIM_CONTROL_RESULT,
                    source,
                })?;
        }
        Ok(())
    }

    /// Hands received commands to the simulator; marks teams that answered the current frame.
    /// In lockstep an answer to a frame whose answer was already taken (a team answering a
    /// retransmitted frame again, a duplicated packet) is ignored: commands apply once.
    fn take_commands(&mut self) -> usize {
        let mut taken = 0;
        let lockstep = self.sim.mode() == StepMode::Lockstep;
        let current = self.sim.next_frame_number() - 1;
        for team in TeamColor::BOTH {
            let i = team.index();
            while let Some(received) = self.commands[i].try_recv() {
                let frame = received.message.frame_number;
                if lockstep && self.links[i].answers.has(frame) {
                    self.lockstep_counts.repeated_answers += 1;
                    continue;
                }
                taken += 1;
                self.sim.receive_commands(team, &received.message);
                let link = &mut self.links[i];
                if frame == current {
                    link.answered = true;
                    if lockstep {
                        link.answers.remember(frame);
                    }
                }
                if !link.active && self.options.wait_for == WaitFor::Auto {
                    info!("{} team is answering: lockstep waits for it", team.name());
                    link.active = true;
                    link.timeouts_in_a_row = 0;
                }
            }
        }
        taken
    }

    fn waiting_for_someone(&self) -> bool {
        self.links.iter().any(|l| l.active && !l.answered)
    }

    fn lockstep_frame(&mut self) -> Result<(), NodeError> {
        for link in &mut self.links {
            link.answered = false;
        }
        let sent = self.publish_frame()?;
        self.pump_peers()?;
        let started = Instant::now();
        let timeout = wait_of(self.sim.config().lockstep_timeout_s);
        let any_active = self.links.iter().any(|l| l.active);
        // No team to wait for: pace frames on the wall clock instead of racing.
        let budget = if any_active {
            timeout
        } else if self.unpaced {
            Duration::ZERO
        } else {
            wait_of(self.sim.config().control_period_s)
        };
        // Only a frame someone is waited for is sent again.
        let mut resend = ResendClock::new(
            started,
            if any_active {
                self.retransmit_after
            } else {
                None
            },
        );
        loop {
            self.take_commands();
            if any_active && !self.waiting_for_someone() {
                break;
            }
            let now = Instant::now();
            let elapsed = now.saturating_duration_since(started);
            if elapsed >= budget {
                if any_active {
                    self.note_timeout();
                }
                break;
            }
            if resend.due(now) {
                self.retransmit(&sent)?;
                continue;
            }
            let wait = (budget - elapsed).min(resend.until_next(now).unwrap_or(Duration::MAX));
            self.lcm.handle_timeout(wait)?;
        }
        self.take_controls()?;
        self.sim.advance();
        if self.sim.paused() {
            // Paused after the periods a request asked for: the state it ran to goes out.
            self.publish_frame()?;
            self.pump_peers()?;
        }
        Ok(())
    }

    fn note_timeout(&mut self) {
        self.sim.count_lockstep_timeout();
        for team in TeamColor::BOTH {
            let link = &mut self.links[team.index()];
            if link.active && !link.answered {
                link.timeouts_in_a_row += 1;
                vocab::warn_limited!(
                    link.timeouts_logged,
                    "lockstep: {} team did not answer frame {} in time",
                    team.name(),
                    self.sim.next_frame_number() - 1
                );
                if self.options.wait_for == WaitFor::Auto
                    && link.timeouts_in_a_row >= INACTIVE_AFTER_TIMEOUTS
                {
                    warn!("lockstep: no longer waiting for the {} team", team.name());
                    link.active = false;
                }
            } else {
                link.timeouts_in_a_row = 0;
            }
        }
    }

    /// One control period on the wall clock: `clock` pairs a wall instant with the simulation
    /// time it stands for.
    fn realtime_frame(&mut self, clock: (Instant, f64)) -> Result<(), NodeError> {
        let (origin, sim_origin) = clock;
        let now_us = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_micros() as i64)
            .unwrap_or(0);
        let elapsed = origin.elapsed().as_secs_f64();
        self.sim.wall_epoch_us = now_us - ((sim_origin + elapsed) * 1e6) as i64;
        let period = self.sim.config().control_period_s;
        let next = sim_origin + ((self.sim.time() - sim_origin) / period).round() * period + period;
        let due = origin
            .checked_add(Duration::try_from_secs_f64(next - sim_origin).unwrap_or(Duration::ZERO))
            .unwrap_or(origin);
        loop {
            // A peer with sockets of its own (the SSL server) hears its commands only when
            // pumped: pumped while the period runs, what arrives in it is applied with it, not
            // one period later.
            self.pump_peers()?;
            self.take_commands();
            let now = Instant::now();
            if now >= due {
                break;
            }
            let wait = if self.peers.is_empty() {
                due - now
            } else {
                (due - now).min(PEER_POLL)
            };
            self.lcm.handle_timeout(wait)?;
        }
        self.take_controls()?;
        self.sim.advance();
        self.publish_frame()?;
        self.pump_peers()
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    #[test]
    fn a_wait_of_any_number_of_seconds_is_no_panic() {
        assert_eq!(super::wait_of(0.25), Duration::from_millis(250));
        for s in [f64::NAN, -1.0, 0.0, f64::NEG_INFINITY] {
            assert_eq!(super::wait_of(s), Duration::ZERO, "{s}");
        }
        for s in [1e300, f64::INFINITY, 1e6] {
            assert_eq!(super::wait_of(s), super::MAX_WAIT, "{s}");
        }
    }
}
