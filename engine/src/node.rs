//! A team as an LCM node: reads `VISION`, `REFEREE` and `SKILL_REQUEST`, answers every frame on
//! `COMMANDS_<TEAM>` and reports on `TELEMETRY_<TEAM>`. `pump` handles what has arrived (for a
//! node stepped by someone else, e.g. on the simulator's thread); `run` dispatches its own LCM
//! instance until stopped.
//!
//! Over a lossy network the simulator sends a frame again when its answer does not come (see
//! `sim::node`): the node remembers its last answer and sends it again, unchanged, for a copy of
//! the frame it answered, without running the team a second time (that would change the team's
//! state); a copy of an older frame arriving late is dropped. A frame naming a referee state
//! the team has not received waits a little for it (see `referee_wait`).

mod node_team;
mod referee_wait;
mod reports;

pub use node_team::NodeTeam;

pub use referee_wait::REFEREE_WAIT;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use lcm_rs::{HandleOutcome, Lcm, LcmError, Received, Subscription};
use msgs::channels;
use msgs::stp::{
    FieldGeometry, PolicyAnnouncement, RefereeState, RobotFeedback, SkillRequest, TeamCommands,
    Telemetry, VisionFrame,
};
use tracing::warn;

use vocab::log_gate::{shorten, LogGate};
use vocab::warn_limited;

use crate::frame_check::RESET_BACK_S;
use crate::world::TeamColor;
use referee_wait::{RefereeWait, Verdict};

#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Lcm(#[from] LcmError),
}

pub struct TeamNode<T: NodeTeam> {
    lcm: Lcm,
    team: T,
    vision: Subscription<Received<VisionFrame>>,
    referee: Subscription<Received<RefereeState>>,
    requests: Subscription<Received<SkillRequest>>,
    commands_channel: &'static str,
    telemetry_channel: &'static str,
    frames: u64,
    /// Reload changed play files this often (wall clock: editing happens outside the game).
    watch: Option<(std::time::Duration, std::time::Instant)>,
    policies: Subscription<Received<PolicyAnnouncement>>,
    fields: Subscription<Received<FieldGeometry>>,
    feedback: Subscription<Received<RobotFeedback>>,
    /// Told about every `POLICY` announcement (e.g. `gp_move`'s policy store).
    on_policy: Option<PolicyListener>,
    counts: NodeCounts,
    gates: Gates,
    /// The last frame answered and the answer sent, to send again for a copy of that frame.
    last_answer: Option<LastAnswer>,
    /// The last frame refused: a copy of it is refused without checking it again (a
    /// retransmitted frame from far ahead must not confirm its own clock jump).
    last_refused: Option<VisionFrame>,
    referee_wait: RefereeWait,
    /// When the team last took a frame: after a stall the team is told how long it was away.
    last_taken_at: Option<Instant>,
    /// Whether the last answer carried debug shapes (the next one is sent even without).
    drew_last: bool,
}

/// A frame and what the node answered to it.
struct LastAnswer {
    frame: VisionFrame,
    commands: TeamCommands,
    telemetry: Telemetry,
}

/// What a received frame is, against the frames already handled.
enum Seen {
    /// Not seen before: run the team on it.
    New,
    /// A copy of the frame answered last: send the same answer again.
    Answered,
    /// A copy of the frame refused last.
    Refused,
    /// Older than the frame answered last, on the same clock (a late copy, not a reset).
    Late,
}

/// What the node refused or skipped, since it started.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NodeCounts {
    /// Vision frames that failed the frame checks.
    pub frames_refused: u64,
    /// Good frames not answered because a newer one was waiting, or because they came after
    /// a newer one was answered (late copies).
    pub frames_dropped: u64,
    /// Copies of the frame answered last, answered again with the same commands.
    pub answers_resent: u64,
    pub requests_refused: u64,
    pub policies_refused: u64,
    /// Frames answered after waiting in vain for the referee state they name.
    pub frames_without_referee: u64,
    /// `FIELD` messages whose sizes are not a field.
    pub fields_refused: u64,
    /// `FEEDBACK_<TEAM>` messages of another team.
    pub feedback_refused: u64,
}

/// Rate limits of the node's repeated warnings.
struct Gates {
    frames: LogGate,
    dropped: LogGate,
    requests: LogGate,
    policies: LogGate,
    referee: LogGate,
    fields: LogGate,
    feedback: LogGate,
}

/// The most LCM messages one turn of `run` dispatches before the team answers (a flood must not
/// keep the team from answering).
const MAX_MESSAGES_PER_TURN: usize = 10_000;
/// Vision frames kept waiting (the newest); referee states and skill requests.
const VISION_QUEUE: usize = 64;
const OTHER_QUEUE: usize = 1024;
/// Frames dropped at once that are worth a warning (a stall, not jitter).
const STALL_FRAMES: u64 = 5;

/// What a team does with a `POLICY` announcement; an error is logged.
pub type PolicyListener = Box<dyn FnMut(&PolicyAnnouncement) -> Result<(), String> + Send>;

impl<T: NodeTeam> TeamNode<T> {
    pub fn new(team: T, lcm: Lcm) -> Result<TeamNode<T>, NodeError> {
        let vision = lcm.subscribe_message::<VisionFrame>(channels::VISION)?;
        // Bounded: a flood keeps the newest frames, which are the only ones answered.
        vision.keep_newest(VISION_QUEUE);
        let referee = lcm.subscribe_message::<RefereeState>(channels::REFEREE)?;
        referee.keep_newest(OTHER_QUEUE);
        let requests = lcm.subscribe_message::<SkillRequest>(channels::SKILL_REQUEST)?;
        requests.set_queue_capacity(OTHER_QUEUE);
        let policies = lcm.subscribe_message::<PolicyAnnouncement>(channels::POLICY)?;
        let fields = lcm.subscribe_message::<FieldGeometry>(channels::FIELD)?;
        fields.keep_newest(OTHER_QUEUE);
        let (commands_channel, telemetry_channel, feedback_channel) = match team.color() {
            TeamColor::Yellow => (
                channels::COMMANDS_YELLOW,
                channels::TELEMETRY_YELLOW,
                channels::FEEDBACK_YELLOW,
            ),
            TeamColor::Blue => (
                channels::COMMANDS_BLUE,
                channels::TELEMETRY_BLUE,
                channels::FEEDBACK_BLUE,
            ),
        };
        let feedback = lcm.subscribe_message::<RobotFeedback>(feedback_channel)?;
        feedback.keep_newest(OTHER_QUEUE);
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
            fields,
            feedback,
            on_policy: None,
            counts: NodeCounts::default(),
            gates: Gates {
                frames: LogGate::every_few_seconds(),
                dropped: LogGate::every_few_seconds(),
                requests: LogGate::every_few_seconds(),
                policies: LogGate::every_few_seconds(),
                referee: LogGate::every_few_seconds(),
                fields: LogGate::every_few_seconds(),
                feedback: LogGate::every_few_seconds(),
            },
            last_answer: None,
            last_refused: None,
            referee_wait: RefereeWait::default(),
            last_taken_at: None,
            drew_last: false,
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
        for e in self.team.reload_changed_plays() {
            warn!("{e}; the old version goes on");
        }
    }

    pub fn team(&self) -> &T {
        &self.team
    }

    pub fn team_mut(&mut self) -> &mut T {
        &mut self.team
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
    /// that fell behind acts on the present, not on a backlog), refused ones counted. A copy of
    /// the frame answered last is answered again with the same commands (when no new frame
    /// came), a copy of an older frame dropped. Returns the number of frames answered (0 or 1).
    pub fn pump(&mut self) -> Result<usize, NodeError> {
        self.take_reports();
        for referee in self.referee.drain() {
            self.referee_wait.received(referee.message.frame_number);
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
                warn_limited!(self.gates.requests, "{}", shorten(&e));
            }
        }
        let frames: Vec<VisionFrame> = (self.referee_wait.take_held().into_iter())
            .chain(self.vision.drain().into_iter().map(|r| r.message))
            .collect();
        let mut answered = 0;
        let mut resend = false;
        for (age, frame) in frames.iter().rev().enumerate() {
            match self.seen(frame) {
                Seen::New => {}
                Seen::Answered => {
                    resend = true;
                    continue;
                }
                Seen::Refused => {
                    self.counts.frames_refused += 1;
                    continue;
                }
                Seen::Late => {
                    self.counts.frames_dropped += 1;
                    continue;
                }
            }
            match self.referee_wait.verdict(frame, Instant::now()) {
                Verdict::Answer => {}
                Verdict::Hold => {
                    // Kept for the next turn; the older ones will not be answered.
                    self.counts.frames_dropped += (frames.len() - 1 - age) as u64;
                    break;
                }
                Verdict::AnswerWithout => {
                    self.counts.frames_without_referee += 1;
                    warn_limited!(
                        self.gates.referee,
                        "VISION frame {} names REFEREE state {}, which did not come in {} ms; \
                         answered with the referee state the team has",
                        frame.frame_number,
                        frame.referee_frame,
                        referee_wait::REFEREE_WAIT.as_millis()
                    );
                }
            }
            if let Some(at) = self.last_taken_at {
                self.team.vouch_away(at.elapsed().as_secs_f64());
            }
            match self.team.on_vision(frame) {
                Ok(out) => {
                    self.last_taken_at = Some(Instant::now());
                    self.lcm
                        .publish_message(self.commands_channel, &out.commands)?;
                    self.lcm
                        .publish_message(self.telemetry_channel, &out.telemetry)?;
                    // A frame without shapes is sent only to end the last frame's.
                    if out.drawing.num_shapes > 0 || out.drawing.clear_kept || self.drew_last {
                        self.lcm.publish_message(channels::DEBUG, &out.drawing)?;
                    }
                    self.drew_last = out.drawing.num_shapes > 0;
                    self.referee_wait.answered();
                    self.last_answer = Some(LastAnswer {
                        frame: frame.clone(),
                        commands: out.commands,
                        telemetry: out.telemetry,
                    });
                    answered = 1;
                    self.frames += 1;
                    let older = (frames.len() - 1 - age) as u64;
                    self.counts.frames_dropped += older;
                    // A frame or two behind is the jitter of a busy machine; more is a stall.
                    if older >= STALL_FRAMES {
                        warn_limited!(
                            self.gates.dropped,
                            "answered VISION frame {} and dropped {older} older frames \
                             (the team fell behind)",
                            frame.frame_number
                        );
                    }
                    break;
                }
                Err(e) => {
                    self.counts.frames_refused += 1;
                    self.last_refused = Some(frame.clone());
                    warn_limited!(self.gates.frames, "{e}; refused");
                }
            }
        }
        if answered == 0 && resend {
            if let Some(last) = &self.last_answer {
                self.lcm
                    .publish_message(self.commands_channel, &last.commands)?;
                self.lcm
                    .publish_message(self.telemetry_channel, &last.telemetry)?;
                self.counts.answers_resent += 1;
                answered = 1;
            }
        }
        Ok(answered)
    }

    /// Whether `frame` is new, a copy of the frame answered or refused last, or a late one.
    fn seen(&self, frame: &VisionFrame) -> Seen {
        if self.last_refused.as_ref() == Some(frame) {
            return Seen::Refused;
        }
        let Some(last) = &self.last_answer else {
            return Seen::New;
        };
        if &last.frame == frame {
            return Seen::Answered;
        }
        // An older frame whose capture is no newer than the last answered one and not from
        // before a reset (time back by more than the clock rule's reset step): a copy that came
        // late. A lower number with a newer capture is a new frame: a frame number from outside
        // (one forged far ahead, say) must not make every later frame look late.
        if frame.frame_number < last.frame.frame_number
            && frame.sim_time <= last.frame.sim_time
            && frame.sim_time >= last.frame.sim_time - RESET_BACK_S
        {
            return Seen::Late;
        }
        Seen::New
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
