//! Lockstep: one period (the frame out, the answers waited for, the step), and lockstep over a
//! network that loses packets: the frame as it went out (to send it again, byte for byte) and
//! the answers already taken (so that a team's repeated answer is applied once).
//!
//! A lost `VISION` frame or a lost answer would otherwise hold the game for the whole lockstep
//! timeout. Instead, while a waited-for team has not answered, the node sends the same frame
//! again every `retransmit_after`; a team that had answered it sends its cached answer again
//! (see `engine::node::TeamNode`), which the node recognises as a repeat and ignores. Over a
//! network each referee state goes out in a few copies, and a retransmission sends the newest
//! one again: every frame names the referee state it goes with, and a team that lacks it waits
//! for it (see `engine::node`), so even a state whose copies were all lost keeps the game the
//! same.

use std::time::{Duration, Instant};

use msgs::channels;
use tracing::{debug, warn};

use super::{wait_of, NodeError, SimNode, WaitFor, INACTIVE_AFTER_TIMEOUTS};
use crate::config::TeamColor;

/// How long the node waits for an answer before sending the frame again: a few round trips of
/// a local network, far below the lockstep timeout.
pub const DEFAULT_RETRANSMIT_AFTER: Duration = Duration::from_millis(20);

/// Frames a team answered whose repeats are still recognised.
const REMEMBERED_ANSWERS: usize = 8;
/// Copies of each referee state sent over a network (`memq://` loses nothing: one). A frame
/// whose state was lost waits for a retransmission; three copies make that rare (one state in
/// 8000 at 5 % packet loss). Teams take a repeated state as the same state.
const REFEREE_COPIES: usize = 3;

/// What the node did to get frames across a lossy network, since it was made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LockstepCounts {
    /// Frames sent again because a waited-for team had not answered in `retransmit_after`.
    pub retransmissions: u64,
    /// Answers ignored because the team's answer to that frame had already been taken.
    pub repeated_answers: u64,
}

impl SimNode {
    /// Lockstep: how long to wait for a team's answer before sending the same frame again
    /// (and again, as often, until every answer came or the lockstep timeout passed); `None` or
    /// zero never sends a frame twice. [`DEFAULT_RETRANSMIT_AFTER`] unless set.
    pub fn set_retransmit_after(&mut self, after: Option<Duration>) {
        self.retransmit_after = after.filter(|d| !d.is_zero());
    }

    /// Retransmissions and ignored repeated answers so far.
    pub fn lockstep_counts(&self) -> LockstepCounts {
        self.lockstep_counts
    }

    /// Publishes already encoded bytes.
    pub(super) fn publish_bytes(
        &self,
        channel: &'static str,
        bytes: &[u8],
    ) -> Result<(), NodeError> {
        self.lcm
            .publish(channel, bytes)
            .map_err(|source| NodeError::Publish { channel, source })
    }

    /// A referee state, in `REFEREE_COPIES` over a network.
    pub(super) fn publish_referee(&self, bytes: &[u8]) -> Result<(), NodeError> {
        let copies = if self.lcm.url().starts_with("memq") {
            1
        } else {
            REFEREE_COPIES
        };
        for _ in 0..copies {
            self.publish_bytes(channels::REFEREE, bytes)?;
        }
        Ok(())
    }

    /// Sends `sent` again, identical, preceded by the referee state the frame names, and lets
    /// the peers answer.
    pub(super) fn retransmit(&mut self, sent: &SentFrame) -> Result<(), NodeError> {
        if let Some(referee) = &sent.referee {
            self.publish_referee(referee)?;
        }
        self.publish_bytes(channels::VISION, &sent.vision)?;
        self.lockstep_counts.retransmissions += 1;
        debug!(
            "lockstep: frame {} sent again",
            self.sim.next_frame_number() - 1
        );
        self.pump_peers()
    }
}

/// One frame as published: what a retransmission sends again.
#[derive(Debug, Clone, Default)]
pub(super) struct SentFrame {
    /// The newest referee state sent with or before the frame (the one the frame names).
    pub referee: Option<Vec<u8>>,
    pub vision: Vec<u8>,
}

/// The frame numbers a team's answers were taken for, the most recent few.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct AnswerLog {
    frames: [Option<i64>; REMEMBERED_ANSWERS],
    next: usize,
}

impl AnswerLog {
    pub fn remember(&mut self, frame: i64) {
        self.frames[self.next] = Some(frame);
        self.next = (self.next + 1) % REMEMBERED_ANSWERS;
    }

    /// Whether an answer for `frame` was already taken (this one is a repeat).
    pub fn has(&self, frame: i64) -> bool {
        self.frames.contains(&Some(frame))
    }
}

/// When the frame being waited for is sent again.
#[derive(Debug, Clone, Copy)]
pub(super) struct ResendClock {
    every: Option<Duration>,
    next: Option<Instant>,
}

impl ResendClock {
    /// `every` of `None` (or zero): never.
    pub fn new(started: Instant, every: Option<Duration>) -> ResendClock {
        let every = every.filter(|d| !d.is_zero());
        ResendClock {
            every,
            next: every.and_then(|d| started.checked_add(d)),
        }
    }

    /// Whether a resend is due at `now`; if so, the next one is `every` from now.
    pub fn due(&mut self, now: Instant) -> bool {
        match (self.next, self.every) {
            (Some(at), Some(every)) if now >= at => {
                self.next = now.checked_add(every);
                true
            }
            _ => false,
        }
    }

    /// How long from `now` until the next resend (`None`: never).
    pub fn until_next(&self, now: Instant) -> Option<Duration> {
        self.next.map(|at| at.saturating_duration_since(now))
    }
}

/// One lockstep period: the frame out, the answers waited for, the step.
impl SimNode {
    pub(super) fn waiting_for_someone(&self) -> bool {
        self.links.iter().any(|l| l.active && !l.answered)
    }

    pub(super) fn lockstep_frame(&mut self) -> Result<(), NodeError> {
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

    pub(super) fn note_timeout(&mut self) {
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeat_is_known_for_the_last_few_answers_only() {
        let mut log = AnswerLog::default();
        assert!(!log.has(0), "nothing answered yet, not even frame 0");
        for n in 10..20 {
            log.remember(n);
        }
        assert!(log.has(19) && log.has(12));
        assert!(!log.has(11) && !log.has(20));
    }

    #[test]
    fn resends_come_every_period_and_never_when_off() {
        let t0 = Instant::now();
        let ms = Duration::from_millis;
        let mut clock = ResendClock::new(t0, Some(ms(20)));
        assert!(!clock.due(t0 + ms(19)));
        assert_eq!(clock.until_next(t0 + ms(5)), Some(ms(15)));
        assert!(clock.due(t0 + ms(25)));
        assert!(!clock.due(t0 + ms(44)));
        assert!(clock.due(t0 + ms(45)));
        for off in [None, Some(Duration::ZERO)] {
            let mut clock = ResendClock::new(t0, off);
            assert!(!clock.due(t0 + ms(10_000)));
            assert_eq!(clock.until_next(t0), None);
        }
    }
}
