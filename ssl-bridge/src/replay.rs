//! A league log played back as if it arrived on the sockets: each record is due when its
//! receive time, counted from the first record's and divided by the speed, has passed on the
//! wall clock. The records of one moment (within `SAME_MOMENT_NS` of the first one due) come
//! out together, so the cameras of one capture make one view as they do live, and one moment
//! a turn: a replay that fell behind catches up turn by turn without losing a capture.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::log_file::{LogReader, MessageType, Record};
use crate::refusals::Refusals;

/// Records this close to the first one due belong to the same moment.
const SAME_MOMENT_NS: i64 = 2_000_000;
/// Records handed out in one turn at most (a log whose times jump back comes out at once).
const RECORDS_PER_TURN: usize = 512;

/// The packets due now, vision and referee apart (as they arrive on two sockets).
#[derive(Debug, Default)]
pub struct Due {
    pub vision: Vec<Vec<u8>>,
    pub referee: Vec<Vec<u8>>,
}

pub struct Replay {
    reader: LogReader,
    speed: f64,
    /// The wall instant the first record was due, and its receive time.
    origin: Option<(Instant, i64)>,
    next: Option<Record>,
    finished: bool,
    pub records: u64,
}

impl Replay {
    /// `speed` 1: the recorded pace; 10: ten times faster.
    pub fn open(path: &Path, speed: f64) -> Result<Replay, String> {
        if !(speed > 0.0 && speed.is_finite()) {
            return Err(format!("a replay speed must be above 0, is {speed}"));
        }
        Ok(Replay {
            reader: LogReader::open(path)?,
            speed,
            origin: None,
            next: None,
            finished: false,
            records: 0,
        })
    }

    /// True once the last record was handed out (or the file ended in a broken record).
    pub fn finished(&self) -> bool {
        self.finished && self.next.is_none()
    }

    fn peek(&mut self, refusals: &mut Refusals) -> Option<&Record> {
        if self.next.is_none() && !self.finished {
            match self.reader.next() {
                Some(Ok(record)) => self.next = Some(record),
                Some(Err(e)) => {
                    tracing::warn!("replay: {e}");
                    refusals.count("replay: a broken record ends the log");
                    self.finished = true;
                }
                None => self.finished = true,
            }
        }
        self.next.as_ref()
    }

    fn due_at(&self, origin: (Instant, i64), time_ns: i64) -> Instant {
        let after_ns = time_ns.saturating_sub(origin.1).max(0) as f64 / self.speed;
        origin.0 + Duration::from_nanos(after_ns as u64)
    }

    /// The packets due by `now`.
    pub fn due(&mut self, now: Instant, refusals: &mut Refusals) -> Due {
        let mut due = Due::default();
        let mut moment: Option<i64> = None;
        for _ in 0..RECORDS_PER_TURN {
            let Some(record) = self.peek(refusals) else {
                break;
            };
            let time = record.receive_time_ns;
            let origin = *self.origin.get_or_insert((now, time));
            // One moment a turn, even when more are due (a late turn): the merge keeps each
            // camera's newest frame only, so two moments in one turn would lose the older.
            match moment {
                Some(m) if (time - m).abs() > SAME_MOMENT_NS => break,
                None if self.due_at(origin, time) > now => break,
                _ => {}
            }
            moment.get_or_insert(time);
            let Some(record) = self.next.take() else {
                break;
            };
            self.records += 1;
            match record.message_type {
                MessageType::Vision2014 => due.vision.push(record.payload),
                MessageType::Referee2013 => due.referee.push(record.payload),
                _ => refusals.count("replay: a record of a type the bridge does not read"),
            }
        }
        due
    }

    /// How long until the next record is due (`None`: nothing left, or not started).
    pub fn until_next(&mut self, now: Instant, refusals: &mut Refusals) -> Option<Duration> {
        let origin = self.origin?;
        let time = self.peek(refusals)?.receive_time_ns;
        Some(self.due_at(origin, time).saturating_duration_since(now))
    }
}
