//! A team as an LCM node: reads `VISION`, `REFEREE` and `SKILL_REQUEST`, answers every frame on
//! `COMMANDS_<TEAM>` and reports on `TELEMETRY_<TEAM>`. `pump` handles what has arrived (for a
//! node stepped by someone else, e.g. on the simulator's thread); `run` dispatches its own LCM
//! instance until stopped.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use lcm_rs::{HandleOutcome, Lcm, LcmError, Received, Subscription};
use msgs::channels;
use msgs::stp::{PolicyAnnouncement, RefereeState, SkillRequest, VisionFrame};
use tracing::warn;

use vocab::log_gate::{shorten, LogGate};
use vocab::warn_limited;

use crate::role::RoleSpec;
use crate::skill::Command;
use crate::team::Team;
use crate::world::TeamColor;

#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Lcm(#[from] LcmError),
}

pub struct TeamNode<C: Command, R: RoleSpec> {
    lcm: Lcm,
    team: Team<C, R>,
    vision: Subscription<Received<VisionFrame>>,
    referee: Subscription<Received<RefereeState>>,
    requests: Subscription<Received<SkillRequest>>,
    commands_channel: &'static str,
    telemetry_channel: &'static str,
    frames: u64,
    /// Reload changed play files this often (wall clock: editing happens outside the game).
    watch: Option<(std::time::Duration, std::time::Instant)>,
    policies: Subscription<Received<PolicyAnnouncement>>,
    /// Told about every `POLICY` announcement (e.g. `gp_move`'s policy store).
    on_policy: Option<PolicyListener>,
    counts: NodeCounts,
    gates: Gates,
}

/// What the node refused or skipped, since it started.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NodeCounts {
    /// Vision frames that failed the frame checks.
    pub frames_refused: u64,
    /// Good frames not answered because a newer one was waiting.
    pub frames_dropped: u64,
    pub requests_refused: u64,
    pub policies_refused: u64,
}

/// Rate limits of the node's repeated warnings.
struct Gates {
    frames: LogGate,
    dropped: LogGate,
    requests: LogGate,
    policies: LogGate,
}

/// The most LCM messages one turn of `run` dispatches before the team answers (a flood must not
/// keep the team from answering).
const MAX_MESSAGES_PER_TURN: usize = 10_000;

/// What a team does with a `POLICY` announcement; an error is logged.
pub type PolicyListener = Box<dyn FnMut(&PolicyAnnouncement) -> Result<(), String> + Send>;

impl<C: Command, R: RoleSpec> TeamNode<C, R> {
    pub fn new(team: Team<C, R>, lcm: Lcm) -> Result<TeamNode<C, R>, NodeError> {
        let vision = lcm.subscribe_message::<VisionFrame>(channels::VISION)?;
        vision.set_queue_capacity(0);
        let referee = lcm.subscribe_message::<RefereeState>(channels::REFEREE)?;
        referee.set_queue_capacity(0);
        let requests = lcm.subscribe_message::<SkillRequest>(channels::SKILL_REQUEST)?;
        requests.set_queue_capacity(0);
        let policies = lcm.subscribe_message::<PolicyAnnouncement>(channels::POLICY)?;
        let (commands_channel, telemetry_channel) = match team.color() {
            TeamColor::Yellow => (channels::COMMANDS_YELLOW, channels::TELEMETRY_YELLOW),
            TeamColor::Blue => (channels::COMMANDS_BLUE, channels::TELEMETRY_BLUE),
        };
        Ok(TeamNode {
            lcm,
            team,
            vision,
            referee,
            requests,
            commands_channel,
            telemetry_channel,
            frames: 0,
            watch: None,
            policies,
            on_policy: None,
            counts: NodeCounts::default(),
            gates: Gates {
                frames: LogGate::every_few_seconds(),
                dropped: LogGate::every_few_seconds(),
                requests: LogGate::every_few_seconds(),
                policies: LogGate::every_few_seconds(),
            },
        })
    }

    /// Calls `listener` with every `POLICY` announcement.
    pub fn set_policy_listener(&mut self, listener: PolicyListener) {
        self.on_policy = Some(listener);
    }

    /// Reloads changed play files every `period` while running.
    pub fn set_watch(&mut self, period: std::time::Duration) {
        self.watch = Some((period, std::time::Instant::now()));
    }

    fn check_plays(&mut self) {
        let Some((period, last)) = self.watch else {
            return;
        };
        if last.elapsed() < period {
            return;
        }
        self.watch = Some((period, std::time::Instant::now()));
        if let Some(book) = self.team.playbook_mut() {
            for e in book.reload_changed() {
                warn!("{e}; the old version goes on");
            }
        }
    }

    pub fn team(&self) -> &Team<C, R> {
        &self.team
    }

    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// What was refused or skipped so far.
    pub fn counts(&self) -> NodeCounts {
        self.counts
    }

    /// Handles every queued message: referee states, policy announcements and requests first,
    /// then the vision frames: the newest good one is answered, older ones are dropped (a team
    /// that fell behind acts on the present, not on a backlog), refused ones counted. Returns
    /// the number of frames answered (0 or 1).
    pub fn pump(&mut self) -> Result<usize, NodeError> {
        for referee in self.referee.drain() {
            self.team.on_referee(&referee.message);
        }
        for announcement in self.policies.drain() {
            if let Some(listener) = self.on_policy.as_mut() {
                if let Err(e) = listener(&announcement.message) {
                    self.counts.policies_refused += 1;
                    warn_limited!(self.gates.policies, "POLICY: {}", shorten(&e));
                }
            }
        }
        for request in self.requests.drain() {
            if let Err(e) = self.team.on_skill_request(&request.message) {
                self.counts.requests_refused += 1;
                warn_limited!(self.gates.requests, "{}", shorten(&e.to_string()));
            }
        }
        let frames = self.vision.drain();
        let mut answered = 0;
        for (age, frame) in frames.iter().rev().enumerate() {
            match self.team.on_vision(&frame.message) {
                Ok(out) => {
                    self.lcm
                        .publish_message(self.commands_channel, &out.commands)?;
                    self.lcm
                        .publish_message(self.telemetry_channel, &out.telemetry)?;
                    answered = 1;
                    self.frames += 1;
                    let older = (frames.len() - 1 - age) as u64;
                    if older > 0 {
                        self.counts.frames_dropped += older;
                        warn_limited!(
                            self.gates.dropped,
                            "answered VISION frame {} and dropped {older} older frames \
                             (the team fell behind)",
                            frame.message.frame_number
                        );
                    }
                    break;
                }
                Err(e) => {
                    self.counts.frames_refused += 1;
                    warn_limited!(self.gates.frames, "{e}; refused");
                }
            }
        }
        Ok(answered)
    }

    /// Dispatches the LCM instance and answers frames until `stop` is set.
    pub fn run(&mut self, stop: &Arc<AtomicBool>) -> Result<(), NodeError> {
        while !stop.load(Ordering::Relaxed) {
            // Everything that has arrived, so that after a stall the newest frame is answered
            // at once instead of one frame per turn.
            if self.lcm.handle_timeout(Duration::from_millis(50))? == HandleOutcome::Handled {
                for _ in 0..MAX_MESSAGES_PER_TURN {
                    if self.lcm.handle_timeout(Duration::ZERO)? != HandleOutcome::Handled {
                        break;
                    }
                }
            }
            self.pump()?;
            self.check_plays();
        }
        Ok(())
    }
}
