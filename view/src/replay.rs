//! Replay of an LCM log: an index built in one pass (each vision frame's byte offset and time,
//! a copy of the view state every [`KEYFRAME_EVERY`] frames, bookmarks at every referee
//! command change and goal), then seeks that start from the nearest copy and read on from its
//! offset, and steps of one frame either way.

use std::fs::File;
use std::io::{BufReader, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use lcm_rs::log_file::{LogError, LogEvent, LogReader};
use msgs::channels;
use msgs::stp::{RefereeState, VisionFrame};
use serde::Serialize;
use vocab::FieldConfig;

use crate::snapshot::command_label;
use crate::state::ViewState;

/// Frames between two stored copies of the view state: a seek reads at most this many frames.
pub const KEYFRAME_EVERY: usize = 250;

#[derive(Debug, Clone, Copy, PartialEq)]
struct FrameEntry {
    /// Byte offset of the frame's VISION event.
    offset: u64,
    time_us: i64,
    frame_number: i64,
}

/// A point of interest in a log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bookmark {
    /// The frame index it points at.
    pub index: usize,
    /// `command` or `goal`.
    pub kind: &'static str,
    pub label: String,
    /// Seconds from the first frame.
    pub time: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error("{path}: {source}")]
    Open {
        path: String,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Log { path: String, source: LogError },
    #[error("{path}: no VISION frame in the log, nothing to show")]
    Empty { path: String },
}

/// A log, indexed.
pub struct Replay {
    path: PathBuf,
    reader: LogReader<BufReader<File>>,
    frames: Vec<FrameEntry>,
    keyframes: Vec<ViewState>,
    bookmarks: Vec<Bookmark>,
    /// Where the log's readable part ends (a damaged tail is left out).
    end: u64,
    /// The state shown: everything up to the start of frame `index + 1`.
    state: ViewState,
    index: usize,
    /// The bookmark last jumped to, while the frame shown is its frame (several can share one:
    /// a goal and the STOP after it).
    jumped_to: Option<usize>,
    /// Events seen in the index pass, and the damage that ended it, if any.
    pub events: u64,
    pub damage: Option<String>,
}

impl Replay {
    /// Reads the whole log once. A damaged tail ends the log where the damage starts (and is
    /// reported in `damage`); a log without a single vision frame is refused.
    pub fn open(path: &Path, field: FieldConfig) -> Result<Replay, ReplayError> {
        let name = path.display().to_string();
        let file = File::open(path).map_err(|source| ReplayError::Open {
            path: name.clone(),
            source,
        })?;
        let mut reader = LogReader::new(BufReader::with_capacity(1 << 16, file));
        let mut state = ViewState::new(field);
        let mut frames = Vec::new();
        let mut keyframes = Vec::new();
        let mut bookmarks = Vec::new();
        let mut last_referee: Option<(i32, [i32; 2])> = None;
        let mut events = 0;
        let mut damage = None;
        let mut end = 0;
        loop {
            let offset = reader.offset();
            let event = match reader.next() {
                None => break,
                Some(Ok(e)) => e,
                Some(Err(e)) => {
                    damage = Some(e.to_string());
                    break;
                }
            };
            events += 1;
            end = reader.offset();
            if event.channel == channels::VISION {
                if let Ok(v) = <VisionFrame as lcm_rs::Message>::decode(&event.data) {
                    // The state up to here is the previous frame's: keep a copy of it every
                    // KEYFRAME_EVERY frames.
                    if !frames.is_empty() && frames.len() % KEYFRAME_EVERY == 0 {
                        keyframes.push(state.clone());
                    }
                    frames.push(FrameEntry {
                        offset,
                        time_us: event.timestamp_us,
                        frame_number: v.frame_number,
                    });
                }
            }
            if event.channel == channels::REFEREE {
                if let Ok(r) = <RefereeState as lcm_rs::Message>::decode(&event.data) {
                    bookmark(&mut bookmarks, &mut last_referee, &r, frames.len());
                }
            }
            let _ = state.apply(&event.channel, &event.data);
        }
        if frames.is_empty() {
            return Err(ReplayError::Empty { path: name });
        }
        let first = frames[0].time_us;
        for b in &mut bookmarks {
            b.index = b.index.min(frames.len() - 1);
            b.time = (frames[b.index].time_us - first) as f64 / 1e6;
        }
        let file = File::open(path).map_err(|source| ReplayError::Open {
            path: name.clone(),
            source,
        })?;
        let mut replay = Replay {
            path: path.to_path_buf(),
            reader: LogReader::new(BufReader::with_capacity(1 << 16, file)),
            frames,
            keyframes,
            bookmarks,
            end,
            state: ViewState::new(state.field.clone()),
            index: 0,
            jumped_to: None,
            events,
            damage,
        };
        replay
            .seek(0)
            .map_err(|source| ReplayError::Log { path: name, source })?;
        Ok(replay)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn frames(&self) -> usize {
        self.frames.len()
    }

    pub fn index(&self) -> usize {
        self.index
    }

    pub fn state(&self) -> &ViewState {
        &self.state
    }

    pub fn bookmarks(&self) -> &[Bookmark] {
        &self.bookmarks
    }

    /// The vision frame number at `index`.
    pub fn frame_number(&self, index: usize) -> Option<i64> {
        self.frames.get(index).map(|f| f.frame_number)
    }

    /// Seconds from the first frame to frame `index`.
    pub fn time_of(&self, index: usize) -> f64 {
        let i = index.min(self.frames.len() - 1);
        (self.frames[i].time_us - self.frames[0].time_us) as f64 / 1e6
    }

    pub fn duration(&self) -> f64 {
        self.time_of(self.frames.len() - 1)
    }

    /// The last frame at or before `seconds` from the first.
    pub fn index_at(&self, seconds: f64) -> usize {
        let t = self.frames[0].time_us + (seconds.max(0.0) * 1e6) as i64;
        self.frames
            .partition_point(|f| f.time_us <= t)
            .saturating_sub(1)
    }

    /// The bookmark jumped to while its frame is shown, else the last at or before the frame.
    pub fn current_bookmark(&self) -> Option<usize> {
        match self.jumped_to {
            Some(k) if self.bookmarks.get(k).is_some_and(|b| b.index == self.index) => Some(k),
            _ => self.bookmarks.iter().rposition(|b| b.index <= self.index),
        }
    }

    /// Shows bookmark `k`'s frame; `None` when there is no such bookmark.
    pub fn seek_bookmark(&mut self, k: usize) -> Option<Result<(), LogError>> {
        let index = self.bookmarks.get(k)?.index;
        let result = self.seek(index);
        self.jumped_to = Some(k);
        Some(result)
    }

    /// Shows frame `index` (clamped to the log).
    pub fn seek(&mut self, index: usize) -> Result<(), LogError> {
        let index = index.min(self.frames.len() - 1);
        if index == self.index + 1 && index != 0 {
            return self.step_forward();
        }
        let key = (index / KEYFRAME_EVERY).min(self.keyframes.len());
        let (start_offset, state) = if key == 0 {
            (0, ViewState::new(self.state.field.clone()))
        } else {
            (
                self.frames[key * KEYFRAME_EVERY].offset,
                self.keyframes[key - 1].clone(),
            )
        };
        self.state = state;
        let mut input = BufReader::with_capacity(1 << 16, File::open(&self.path)?);
        input.seek(SeekFrom::Start(start_offset))?;
        self.reader = LogReader::starting_at(input, start_offset);
        self.read_until(self.frame_end(index))?;
        self.index = index;
        Ok(())
    }

    /// One frame on (nothing at the last).
    pub fn step_forward(&mut self) -> Result<(), LogError> {
        if self.index + 1 >= self.frames.len() {
            return Ok(());
        }
        let end = self.frame_end(self.index + 1);
        self.read_until(end)?;
        self.index += 1;
        Ok(())
    }

    /// One frame back (nothing at the first).
    pub fn step_back(&mut self) -> Result<(), LogError> {
        if self.index == 0 {
            return Ok(());
        }
        self.seek(self.index - 1)
    }

    /// Where frame `index`'s events end: the next frame's VISION event, or the log's end.
    fn frame_end(&self, index: usize) -> u64 {
        self.frames.get(index + 1).map_or(self.end, |f| f.offset)
    }

    fn read_until(&mut self, end: u64) -> Result<(), LogError> {
        while self.reader.offset() < end {
            let Some(event) = self.reader.next() else {
                break;
            };
            let event: LogEvent = event?;
            let _ = self.state.apply(&event.channel, &event.data);
        }
        Ok(())
    }
}

/// Adds the bookmarks a referee state makes: a new command, a goal.
fn bookmark(
    bookmarks: &mut Vec<Bookmark>,
    last: &mut Option<(i32, [i32; 2])>,
    r: &RefereeState,
    frames_so_far: usize,
) {
    // A frame's state holds everything up to the next frame's VISION event: a referee state
    // read after `frames_so_far` frames first shows in the last of them.
    let index = frames_so_far.saturating_sub(1);
    let (counter, score) = (r.command_counter, r.score);
    match *last {
        Some((c, s)) => {
            for team in vocab::TeamColor::BOTH {
                let (i, name) = (team.index(), team.name());
                if score[i] > s[i] {
                    bookmarks.push(Bookmark {
                        index,
                        kind: "goal",
                        label: format!("goal {name} ({}:{})", score[0], score[1]),
                        time: 0.0,
                    });
                }
            }
            if counter != c {
                bookmarks.push(Bookmark {
                    index,
                    kind: "command",
                    label: command_label(r.command),
                    time: 0.0,
                });
            }
        }
        None => bookmarks.push(Bookmark {
            index,
            kind: "command",
            label: command_label(r.command),
            time: 0.0,
        }),
    }
    *last = Some((counter, score));
}
