//! The edge of the world model: a vision frame from outside is checked before the tracker sees
//! it, and its clock is held to a written rule. A refused frame changes nothing; the team goes on
//! with the next good one.
//!
//! The clock rule (`sim_time`, the capture, against the last accepted frame's):
//! - not finite, or beyond +-1e10 s (unix time fits; 1e300 does not): refused;
//! - `send_time` (the frame's "now") not within 1 s after the capture: refused;
//! - back by more than 50 ms: the field was reset (a simulator reset, a new field): the tracker
//!   starts again and the frame is taken;
//! - ahead by more than 1 s: refused, unless it is the third frame in a row on that new clock
//!   (each within 1 s of the one before): then the clock did jump (a long network outage, a new
//!   vision source) and the tracker starts again on it. One frame from far in the future
//!   neither freezes nor resets the team. A receiver that knows it was away (a node that
//!   stalled: its wall clock moved on by that much since the last frame it took) vouches for
//!   the time it was away, and a jump ahead by no more than that (plus 1 s) is taken at once:
//!   a stalled AI acts on the first frame after the stall.

use msgs::stp::VisionFrame;

/// A capture further back than this means the field was reset, s.
pub const RESET_BACK_S: f64 = 0.05;
/// A capture further ahead than this is a jump to be confirmed, s.
pub const MAX_STEP_AHEAD_S: f64 = 1.0;
/// Frames in a row on a new clock that confirm a jump ahead.
pub const JUMP_CONFIRMATIONS: u32 = 3;
/// The largest time a frame may carry, s.
pub const MAX_TIME_S: f64 = 1e10;
/// The latest a frame may be sent after its capture, s.
pub const MAX_SEND_DELAY_S: f64 = 1.0;
/// Farthest a robot or the ball may be from the centre, m (the largest field is 13.4 x 10.4 m).
pub const MAX_COORDINATE_M: f64 = 100.0;
/// Fastest a robot may be seen moving, m/s and rad/s (far above any robot; below, a value from
/// outside could overflow the tracker's arithmetic).
pub const MAX_SPEED: f64 = 1e3;

/// Why a frame was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameRefused {
    #[error("VISION frame {frame}: {field} is {value}, not a time (finite, within 1e10 s)")]
    BadTime {
        frame: i64,
        field: &'static str,
        value: f64,
    },
    #[error(
        "VISION frame {frame}: send_time {send} is not within 1 s after the capture {capture}"
    )]
    SendTime { frame: i64, send: f64, capture: f64 },
    #[error("VISION frame {frame}: {count} robots; a frame holds at most {max}")]
    TooManyRobots {
        frame: i64,
        count: usize,
        max: usize,
    },
    #[error("VISION frame {frame}: robot {index}: {detail}")]
    BadRobot {
        frame: i64,
        index: usize,
        detail: String,
    },
    #[error("VISION frame {frame}: ball: {detail}")]
    BadBall { frame: i64, detail: String },
    #[error(
        "VISION frame {frame}: capture {capture} s is {ahead:.3} s ahead of the last ({last} s); \
         taken only when {JUMP_CONFIRMATIONS} frames in a row agree"
    )]
    JumpAhead {
        frame: i64,
        capture: f64,
        last: f64,
        ahead: f64,
    },
}

/// What the clock rule says of a frame that passed the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Clock {
    /// On the clock: take it.
    Continues,
    /// A new clock: start the tracker again, then take it.
    Restarts,
}

/// The clock of the accepted frames, and a jump ahead waiting for confirmation.
#[derive(Debug, Clone, Default)]
pub struct FrameClock {
    last: Option<f64>,
    /// The latest capture on a new clock ahead, and how many frames in a row were on it.
    candidate: Option<(f64, u32)>,
    /// Time the receiver vouches passed since the last accepted frame, s (see `vouch`).
    vouched: f64,
}

impl FrameClock {
    /// The receiver was away `seconds` (wall clock) since the last frame it took: a jump ahead
    /// by up to that much more than `MAX_STEP_AHEAD_S` needs no confirmation. Holds until the
    /// next accepted frame; not finite or negative counts as zero.
    pub fn vouch(&mut self, seconds: f64) {
        self.vouched = if seconds.is_finite() {
            seconds.max(0.0)
        } else {
            0.0
        };
    }

    /// Checks `frame` (contents and clock); on success the frame counts as accepted.
    pub fn admit(&mut self, frame: &VisionFrame) -> Result<Clock, FrameRefused> {
        check_contents(frame)?;
        let capture = frame.sim_time;
        let Some(last) = self.last else {
            self.last = Some(capture);
            return Ok(Clock::Continues);
        };
        let step = capture - last;
        if step < -RESET_BACK_S {
            self.accept(capture);
            return Ok(Clock::Restarts);
        }
        if step <= MAX_STEP_AHEAD_S {
            self.accept(capture);
            return Ok(Clock::Continues);
        }
        let count = match self.candidate {
            Some((previous, n))
                if capture - previous >= -RESET_BACK_S
                    && capture - previous <= MAX_STEP_AHEAD_S =>
            {
                n + 1
            }
            _ => 1,
        };
        if count >= JUMP_CONFIRMATIONS || step <= MAX_STEP_AHEAD_S + self.vouched {
            self.accept(capture);
            return Ok(Clock::Restarts);
        }
        self.candidate = Some((capture, count));
        Err(FrameRefused::JumpAhead {
            frame: frame.frame_number,
            capture,
            last,
            ahead: step,
        })
    }

    fn accept(&mut self, capture: f64) {
        self.last = Some(capture);
        self.candidate = None;
        self.vouched = 0.0;
    }
}

fn time_ok(t: f64) -> bool {
    t.is_finite() && t.abs() <= MAX_TIME_S
}

fn check_contents(frame: &VisionFrame) -> Result<(), FrameRefused> {
    let id = frame.frame_number;
    for (field, value) in [("sim_time", frame.sim_time), ("send_time", frame.send_time)] {
        if !time_ok(value) {
            return Err(FrameRefused::BadTime {
                frame: id,
                field,
                value,
            });
        }
    }
    let delay = frame.send_time - frame.sim_time;
    if !(-1e-6..=MAX_SEND_DELAY_S).contains(&delay) {
        return Err(FrameRefused::SendTime {
            frame: id,
            send: frame.send_time,
            capture: frame.sim_time,
        });
    }
    let max = 2 * (vocab::rules::MAX_ROBOT_ID as usize + 1);
    if frame.robots.len() > max {
        return Err(FrameRefused::TooManyRobots {
            frame: id,
            count: frame.robots.len(),
            max,
        });
    }
    let place = |v: f64| v.is_finite() && v.abs() <= MAX_COORDINATE_M;
    let speed = |v: f64| v.is_finite() && v.abs() <= MAX_SPEED;
    for (index, r) in frame.robots.iter().enumerate() {
        let bad = |detail: String| FrameRefused::BadRobot {
            frame: id,
            index,
            detail,
        };
        if !(0..=1).contains(&r.team) {
            return Err(bad(format!("team {} (0 yellow, 1 blue)", r.team)));
        }
        if !(0..=vocab::rules::MAX_ROBOT_ID as i32).contains(&r.id) {
            return Err(bad(format!(
                "id {} (0..={})",
                r.id,
                vocab::rules::MAX_ROBOT_ID
            )));
        }
        let (p, v) = (&r.pose, &r.velocity);
        if !(place(p.x) && place(p.y) && speed(p.theta)) {
            return Err(bad(format!(
                "pose ({}, {}, {}) is not on the field",
                p.x, p.y, p.theta
            )));
        }
        if !(speed(v.vx) && speed(v.vy) && speed(v.omega)) {
            return Err(bad(format!(
                "velocity ({}, {}, {}) is not finite or far too fast",
                v.vx, v.vy, v.omega
            )));
        }
    }
    if frame.ball_visible {
        let (p, v) = (frame.ball_position, frame.ball_velocity);
        if !(p.iter().all(|&c| place(c)) && v.iter().all(|&c| speed(c))) {
            return Err(FrameRefused::BadBall {
                frame: id,
                detail: format!("position {p:?}, velocity {v:?}"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use msgs::stp::VisionRobot;

    fn frame(n: i64, t: f64) -> VisionFrame {
        VisionFrame {
            frame_number: n,
            sim_time: t,
            send_time: t + 0.01,
            ..Default::default()
        }
    }

    #[test]
    fn the_clock_rule_takes_small_steps_resets_back_and_confirms_jumps_ahead() {
        let mut clock = FrameClock::default();
        assert_eq!(clock.admit(&frame(1, 10.0)), Ok(Clock::Continues));
        assert_eq!(clock.admit(&frame(2, 10.5)), Ok(Clock::Continues));
        // Back: a reset, at once.
        assert_eq!(clock.admit(&frame(3, 0.0)), Ok(Clock::Restarts));
        assert_eq!(clock.admit(&frame(4, 0.01)), Ok(Clock::Continues));
        // One frame far ahead is refused and changes nothing.
        assert!(matches!(
            clock.admit(&frame(5, 1e6)),
            Err(FrameRefused::JumpAhead { .. })
        ));
        assert_eq!(clock.admit(&frame(6, 0.02)), Ok(Clock::Continues));
        // Three frames in a row on a new clock ahead: it jumped.
        assert!(clock.admit(&frame(7, 500.0)).is_err());
        assert!(clock.admit(&frame(8, 500.01)).is_err());
        assert_eq!(clock.admit(&frame(9, 500.02)), Ok(Clock::Restarts));
        assert_eq!(clock.admit(&frame(10, 500.03)), Ok(Clock::Continues));
    }

    #[test]
    fn a_receiver_that_was_away_takes_a_jump_as_long_as_its_absence_at_once() {
        let mut clock = FrameClock::default();
        assert_eq!(clock.admit(&frame(1, 10.0)), Ok(Clock::Continues));
        // Away 2 s (stopped): the first frame after, 2.5 s on, is taken.
        clock.vouch(2.0);
        assert_eq!(clock.admit(&frame(250, 12.5)), Ok(Clock::Restarts));
        // The vouch is spent: a jump beyond the time away still needs confirmation.
        clock.vouch(0.01);
        assert!(clock.admit(&frame(251, 20.0)).is_err());
        clock.vouch(f64::INFINITY);
        assert!(clock.admit(&frame(252, 1e6)).is_err(), "no vouch for ever");
        clock.vouch(f64::NAN);
        assert!(clock.admit(&frame(253, 1e6)).is_err());
        assert_eq!(clock.admit(&frame(254, 12.51)), Ok(Clock::Continues));
    }

    #[test]
    fn bad_times_counts_ids_and_places_are_refused() {
        let mut clock = FrameClock::default();
        let mut bad = vec![];
        for (sim, send) in [
            (1.0, f64::INFINITY),
            (1.0, 1e300),
            (1.0, 1.0 + 1e6),
            (f64::NAN, 1.0),
            (f64::INFINITY, 1.0),
            (1.0, 0.5),
        ] {
            let mut f = frame(1, sim);
            f.send_time = send;
            bad.push(f);
        }
        let robot = |team: i8, id: i32, x: f64| VisionRobot {
            team,
            id,
            visible: true,
            pose: msgs::stp::Pose2d {
                x,
                y: 0.0,
                theta: 0.0,
            },
            velocity: Default::default(),
        };
        for r in [
            robot(2, 0, 0.0),
            robot(0, 16, 0.0),
            robot(1, -1, 0.0),
            robot(0, 1, f64::NAN),
        ] {
            let mut f = frame(1, 1.0);
            f.robots = vec![r];
            f.num_robots = 1;
            bad.push(f);
        }
        let mut crowd = frame(1, 1.0);
        crowd.robots = (0..5000).map(|i| robot(0, i % 16, 0.0)).collect();
        crowd.num_robots = 5000;
        bad.push(crowd);
        let mut ball = frame(1, 1.0);
        ball.ball_visible = true;
        ball.ball_position = [0.0, f64::INFINITY, 0.0];
        bad.push(ball);
        for f in &bad {
            assert!(clock.admit(f).is_err(), "{f:?}");
        }
        // None of them counted: the clock has not started.
        assert_eq!(clock.admit(&frame(2, 50.0)), Ok(Clock::Continues));
        let mut ok = frame(3, 50.01);
        ok.robots = vec![robot(0, 15, 4.5), robot(1, 0, -4.5)];
        ok.num_robots = 2;
        assert_eq!(clock.admit(&ok), Ok(Clock::Continues));
    }
}
