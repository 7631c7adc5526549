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

mod controls;
mod lockstep;
mod realtime;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use lcm_rs::{Lcm, LcmError, Message, Received, Subscription};
use msgs::channels;
use msgs::stp::{SimControl, TeamCommands};
use tracing::{info, warn};

use lockstep::{AnswerLog, SentFrame};
pub use lockstep::{LockstepCounts, DEFAULT_RETRANSMIT_AFTER};
use realtime::RealtimeClock;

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
        let mut realtime_clock: Option<RealtimeClock> = None;
        let frames_at_start = self.sim.stats().frames;
        while !self.finished(frames_at_start) {
            self.take_controls()?;
            // A reset took simulation time back: the wall clock starts again from it.
            if matches!(realtime_clock,
                Some(c) if self.sim.time() + 1e-9 < c.sim_origin || c.resets != self.sim.resets())
            {
                realtime_clock = None;
            }
            // A new speed: the wall clock starts again from here, at the new pace.
            if matches!(realtime_clock, Some(c) if c.speed != self.sim.speed()) {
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
                        realtime_clock.get_or_insert_with(|| RealtimeClock::start(&self.sim));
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
