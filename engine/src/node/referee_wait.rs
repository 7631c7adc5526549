//! A frame that names a referee state the team has not received waits a little for it.
//!
//! The simulator names, in every vision frame, the frame number of the newest referee state it
//! sent with or before that frame. Over a network all copies of a state can be lost; a team
//! acting on the older state it still has would play a different game. Instead the frame is
//! held: in lockstep the simulator sends the frame again with its referee state within a few
//! milliseconds; in real time the next keep-alive comes within 0.1 s. A frame is held at most
//! `REFEREE_WAIT` (wall clock, from the first frame held), then answered with the state the team
//! has, so a referee that never comes (or a frame naming a state that does not exist) costs at
//! most that delay.

use std::time::{Duration, Instant};

use msgs::stp::VisionFrame;

/// The longest a frame waits for its referee state: several lockstep retransmissions.
pub const REFEREE_WAIT: Duration = Duration::from_millis(100);

/// What to do with a frame about to be answered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The team has the referee state the frame names (or the frame names none).
    Answer,
    /// Keep it for the next turn: its referee state may still come.
    Hold,
    /// It waited long enough: answer it with the referee state the team has.
    AnswerWithout,
}

#[derive(Debug, Default)]
pub struct RefereeWait {
    /// The frame number of the last referee state received.
    known: Option<i64>,
    held: Option<VisionFrame>,
    /// When the first frame of the current wait was held.
    since: Option<Instant>,
    /// The newest state waited for in vain: frames naming it (or older) wait no more.
    given_up: Option<i64>,
}

impl RefereeWait {
    /// A referee state arrived (the last one received is the one the team acts on, so a
    /// restarted simulator's lower numbers count too).
    pub fn received(&mut self, frame_number: i64) {
        self.known = Some(frame_number);
        self.given_up = None;
    }

    /// Whether `frame` names a referee state newer than the last one received. Zero names
    /// none: other producers of frames leave the field at its default.
    pub fn lacks(&self, frame: &VisionFrame) -> bool {
        let newer = |than: Option<i64>| than.is_none_or(|n| frame.referee_frame > n);
        frame.referee_frame > 0 && newer(self.known) && newer(self.given_up)
    }

    /// Decides about `frame`, the newest new frame, at `now`; a held frame is kept.
    pub fn verdict(&mut self, frame: &VisionFrame, now: Instant) -> Verdict {
        if !self.lacks(frame) {
            return Verdict::Answer;
        }
        let since = *self.since.get_or_insert(now);
        if now.saturating_duration_since(since) < REFEREE_WAIT {
            self.held = Some(frame.clone());
            Verdict::Hold
        } else {
            self.given_up = Some(frame.referee_frame);
            Verdict::AnswerWithout
        }
    }

    /// The frame held last turn, to be considered again (before the frames that came since).
    pub fn take_held(&mut self) -> Option<VisionFrame> {
        self.held.take()
    }

    /// A frame was answered: the wait, if any, is over.
    pub fn answered(&mut self) {
        self.since = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naming(referee_frame: i64) -> VisionFrame {
        VisionFrame {
            frame_number: referee_frame + 3,
            referee_frame,
            ..VisionFrame::default()
        }
    }

    #[test]
    fn a_frame_waits_for_its_referee_state_at_most_the_wait() {
        let t0 = Instant::now();
        let mut wait = RefereeWait::default();
        assert_eq!(wait.verdict(&naming(0), t0), Verdict::Answer, "names none");
        wait.received(40);
        assert_eq!(wait.verdict(&naming(40), t0), Verdict::Answer);
        assert_eq!(wait.verdict(&naming(12), t0), Verdict::Answer, "older");
        assert_eq!(wait.verdict(&naming(50), t0), Verdict::Hold);
        assert_eq!(wait.take_held().map(|f| f.referee_frame), Some(50));
        assert!(wait.take_held().is_none());
        // A newer frame naming a state still missing waits on the same clock.
        let later = t0 + Duration::from_millis(60);
        assert_eq!(wait.verdict(&naming(51), later), Verdict::Hold);
        assert_eq!(
            wait.verdict(&naming(51), t0 + REFEREE_WAIT),
            Verdict::AnswerWithout
        );
        wait.answered();
        assert_eq!(
            wait.verdict(&naming(51), later),
            Verdict::Answer,
            "given up"
        );
        assert_eq!(
            wait.verdict(&naming(52), later),
            Verdict::Hold,
            "a newer one"
        );
        wait.answered();
        // The state came: no waiting; a new wait starts its own clock.
        wait.received(51);
        assert_eq!(wait.verdict(&naming(51), later), Verdict::Answer);
        let t1 = t0 + Duration::from_secs(5);
        assert_eq!(wait.verdict(&naming(60), t1), Verdict::Hold);
    }

    #[test]
    fn a_team_without_any_referee_state_waits_only_for_a_named_one() {
        let mut wait = RefereeWait::default();
        let t0 = Instant::now();
        assert_eq!(wait.verdict(&naming(0), t0), Verdict::Answer);
        assert_eq!(wait.verdict(&naming(7), t0), Verdict::Hold);
    }
}
