//! The viewer's loop: takes what pages ask, moves the source on (live messages, or the replay's
//! playhead), and sends pages the newest frame, at most [`FRAME_HZ`] times a second.

use std::collections::BTreeMap;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver};
use std::time::{Duration, Instant};

use lcm_rs::{Lcm, RawMessage, Subscription};
use serde_json::json;
use tracing::{info, warn};
use vocab::FieldConfig;

use crate::control::Control;
use crate::protocol::Request;
use crate::record::Recorder;
use crate::replay::{Replay, ReplayError};
use crate::server::{Incoming, Server};
use crate::snapshot::{frame_text_sized, Meta, ReplayMeta};
use crate::state::ViewState;

/// Frames a second sent to pages.
pub const FRAME_HZ: f64 = 60.0;
/// The work one tick spends on pages' requests; the rest wait for the next.
const REQUEST_BUDGET: Duration = Duration::from_millis(20);
/// Messages a live viewer's subscription holds between two of its ticks.
const LIVE_QUEUE: usize = 8192;

/// How a viewer runs.
#[derive(Debug, Clone)]
pub struct ViewOptions {
    pub addr: SocketAddr,
    /// Pages may teleport and pause (`--control`).
    pub control: bool,
    /// Where the record button writes its logs.
    pub record_dir: PathBuf,
    /// The robots' and the ball's radius, m (the robot and ball configs).
    pub robot_radius: f64,
    pub ball_radius: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    #[error("listening on {addr}: {source}")]
    Bind {
        addr: SocketAddr,
        source: std::io::Error,
    },
    #[error(transparent)]
    Replay(#[from] ReplayError),
    #[error(transparent)]
    Lcm(#[from] lcm_rs::LcmError),
}

struct Live {
    lcm: Lcm,
    subscription: Subscription<RawMessage>,
    /// Whether this viewer dispatches the instance (no other thread of the process does).
    dispatch: bool,
    state: ViewState,
    recorder: Option<Recorder>,
    control: Control,
}

struct Playback {
    replay: Replay,
    playing: bool,
    speed: f64,
    /// Log seconds of the playhead.
    playhead: f64,
}

enum Source {
    Live(Box<Live>),
    Replay(Box<Playback>),
}

/// A viewer: its server, its source, its loop.
pub struct Viewer {
    server: Server,
    inbox: Receiver<Incoming>,
    source: Source,
    options: ViewOptions,
    changed: bool,
    /// The size of the last frame sent, to size the next one's buffer.
    last_frame_bytes: usize,
    /// Requests left over from the last tick.
    pending: Vec<Incoming>,
    last_tick: Instant,
    rates: Rates,
}

/// Messages and frames a second, over windows of a second of wall time.
struct Rates {
    since: Instant,
    counts: BTreeMap<String, u64>,
    frames_sent: u64,
    shown: Vec<(String, f64)>,
    sent_fps: f64,
    /// The replay's time at the last renewal.
    clock: Option<f64>,
}

impl Viewer {
    /// A viewer of a live LCM network. `dispatch`: whether the viewer handles `lcm` itself
    /// (false when another thread of the process does, as in an embedded match).
    pub fn live(
        lcm: Lcm,
        dispatch: bool,
        field: FieldConfig,
        options: ViewOptions,
    ) -> Result<Viewer, ViewError> {
        let subscription = lcm.subscribe(".*")?;
        subscription.set_queue_capacity(LIVE_QUEUE);
        let control = Control::new(lcm.clone(), options.control);
        let source = Source::Live(Box::new(Live {
            lcm,
            subscription,
            dispatch,
            state: ViewState::new(field),
            recorder: None,
            control,
        }));
        Viewer::start(source, options)
    }

    /// A viewer of a log file.
    pub fn replay(
        path: &Path,
        field: FieldConfig,
        options: ViewOptions,
    ) -> Result<Viewer, ViewError> {
        let started = Instant::now();
        let replay = Replay::open(path, field)?;
        info!(
            "stp view: {}: {} frames, {} events, {} bookmarks, indexed in {:.2} s",
            path.display(),
            replay.frames(),
            replay.events,
            replay.bookmarks().len(),
            started.elapsed().as_secs_f64()
        );
        if let Some(damage) = &replay.damage {
            warn!(
                "stp view: {}: shown up to the damage: {damage}",
                path.display()
            );
        }
        let source = Source::Replay(Box::new(Playback {
            replay,
            playing: false,
            speed: 1.0,
            playhead: 0.0,
        }));
        Viewer::start(source, options)
    }

    fn start(source: Source, options: ViewOptions) -> Result<Viewer, ViewError> {
        let (tx, inbox) = sync_channel(crate::server::INBOX);
        let server = Server::start(options.addr, tx).map_err(|source| ViewError::Bind {
            addr: options.addr,
            source,
        })?;
        let viewer = Viewer {
            server,
            inbox,
            source,
            options,
            changed: true,
            last_frame_bytes: 0,
            pending: Vec::new(),
            last_tick: Instant::now(),
            rates: Rates {
                since: Instant::now(),
                counts: BTreeMap::new(),
                frames_sent: 0,
                shown: Vec::new(),
                sent_fps: 0.0,
                clock: None,
            },
        };
        viewer.server.hub.set_hello(viewer.hello());
        Ok(viewer)
    }

    /// The address pages connect to.
    pub fn addr(&self) -> SocketAddr {
        self.server.addr()
    }

    /// Runs until `stop` is set (or `until` has passed).
    pub fn run(mut self, stop: &AtomicBool, until: Option<Duration>) {
        let started = Instant::now();
        let period = Duration::from_secs_f64(1.0 / FRAME_HZ);
        let mut next = Instant::now();
        while !stop.load(Ordering::Relaxed) && until.is_none_or(|u| started.elapsed() < u) {
            self.tick();
            next += period;
            let now = Instant::now();
            if next > now {
                self.wait(next - now);
            } else {
                next = now;
            }
        }
        if let Source::Live(live) = &mut self.source {
            if let Some(recorder) = live.recorder.take() {
                recorder.finish();
            }
        }
    }

    /// Waits `time`, dispatching a live instance meanwhile when it is ours to dispatch.
    fn wait(&mut self, time: Duration) {
        match &self.source {
            Source::Live(live) if live.dispatch => {
                let deadline = Instant::now() + time;
                loop {
                    let left = deadline.saturating_duration_since(Instant::now());
                    if left.is_zero() || live.lcm.handle_timeout(left).is_err() {
                        break;
                    }
                }
            }
            _ => std::thread::sleep(time),
        }
    }

    /// One turn: requests, the source, a frame to the pages when something changed.
    pub fn tick(&mut self) {
        self.take_requests();
        let now = Instant::now();
        let dt = now.duration_since(self.last_tick).as_secs_f64();
        self.last_tick = now;
        match &mut self.source {
            Source::Live(live) => {
                for message in live.subscription.drain() {
                    if let Some(recorder) = &mut live.recorder {
                        recorder.write(&message);
                    }
                    if let Err(e) = live.state.apply(&message.channel, &message.data) {
                        tracing::debug!("stp view: {e}");
                    }
                    self.changed = true;
                }
            }
            Source::Replay(p) => {
                if p.playing {
                    p.playhead += dt * p.speed;
                    let target = p.replay.index_at(p.playhead);
                    while p.replay.index() < target {
                        if let Err(e) = p.replay.step_forward() {
                            warn!("stp view: {}: {e}", p.replay.path().display());
                            p.playing = false;
                            break;
                        }
                        self.changed = true;
                    }
                    if p.replay.index() + 1 >= p.replay.frames() {
                        p.playing = false;
                        self.changed = true;
                    }
                }
            }
        }
        if self.rates.update(&self.source) {
            self.changed = true;
        }
        if self.changed && self.server.hub.clients() > 0 {
            let text = frame_text_sized(self.state(), &self.meta(), self.last_frame_bytes + 1024);
            self.last_frame_bytes = text.len();
            self.server.hub.publish(text);
            self.rates.frames_sent += 1;
            self.changed = false;
        }
    }

    /// What pages asked since the last tick, in order, within [`REQUEST_BUDGET`] of work: a
    /// seek that a later seek in the same batch replaces is skipped, and what is left over
    /// waits for the next tick (the inbox is bounded: a page that floods it is refused).
    fn take_requests(&mut self) {
        let started = Instant::now();
        let mut batch: Vec<Incoming> = self.pending.drain(..).collect();
        while batch.len() < crate::server::INBOX {
            match self.inbox.try_recv() {
                Ok(incoming) => batch.push(incoming),
                Err(_) => break,
            }
        }
        let jumps = |r: &Request| matches!(r, Request::Seek { .. } | Request::Bookmark { .. });
        let last_jump = batch.iter().rposition(|i| jumps(&i.request));
        let mut rest = batch.into_iter().enumerate();
        for (k, incoming) in rest.by_ref() {
            if jumps(&incoming.request) && Some(k) != last_jump {
                continue;
            }
            if let Err(e) = self.handle(&incoming.request) {
                warn!("stp view: page {}: {e}", incoming.client);
                self.server.hub.reply(
                    incoming.client,
                    json!({ "type": "error", "message": e }).to_string(),
                );
                self.server
                    .hub
                    .stats
                    .refused_requests
                    .fetch_add(1, Ordering::Relaxed);
            }
            if started.elapsed() > REQUEST_BUDGET {
                break;
            }
        }
        self.pending = rest.map(|(_, i)| i).collect();
    }

    fn state(&self) -> &ViewState {
        match &self.source {
            Source::Live(live) => &live.state,
            Source::Replay(p) => p.replay.state(),
        }
    }

    fn meta(&self) -> Meta {
        let mut meta = Meta {
            mode: "live",
            control: self.options.control,
            rates: self.rates.shown.clone(),
            sent_fps: self.rates.sent_fps,
            robot_radius: self.options.robot_radius,
            ball_radius: self.options.ball_radius,
            ..Default::default()
        };
        match &self.source {
            Source::Live(live) => {
                meta.recording = live
                    .recorder
                    .as_ref()
                    .map(|r| r.path().display().to_string());
            }
            Source::Replay(p) => {
                meta.mode = "replay";
                meta.control = false;
                let r = &p.replay;
                meta.replay = Some(ReplayMeta {
                    index: r.index(),
                    frames: r.frames(),
                    playing: p.playing,
                    speed: p.speed,
                    time: r.time_of(r.index()),
                    duration: r.duration(),
                    bookmark: r.current_bookmark(),
                });
            }
        }
        meta
    }

    fn hello(&self) -> String {
        let (mode, bookmarks, log) = match &self.source {
            Source::Live(_) => ("live", json!([]), None),
            Source::Replay(p) => (
                "replay",
                json!(p.replay.bookmarks()),
                Some(p.replay.path().display().to_string()),
            ),
        };
        json!({
            "type": "hello",
            "version": env!("CARGO_PKG_VERSION"),
            "mode": mode,
            "control": self.options.control && mode == "live",
            "bookmarks": bookmarks,
            "log": log,
        })
        .to_string()
    }

    fn handle(&mut self, request: &Request) -> Result<(), String> {
        self.changed = true;
        match (&mut self.source, request) {
            (Source::Replay(p), r) => p.handle(r),
            (Source::Live(_), Request::Record { .. }) if !self.options.control => {
                Err("recording is off: start stp view with --control to write logs".into())
            }
            (Source::Live(live), Request::Record { on }) => {
                live.record(*on, &self.options.record_dir)
            }
            (Source::Live(live), r) if r.is_control() => live.control.send(r),
            (Source::Live(_), _) => Err("a live view has no replay controls".into()),
        }
    }
}

impl Live {
    fn record(&mut self, on: bool, dir: &Path) -> Result<(), String> {
        match (on, self.recorder.take()) {
            (true, Some(r)) => {
                self.recorder = Some(r);
                Ok(())
            }
            (true, None) => {
                self.recorder = Some(Recorder::start(dir)?);
                Ok(())
            }
            (false, Some(r)) => {
                r.finish();
                Ok(())
            }
            (false, None) => Ok(()),
        }
    }
}

impl Playback {
    fn handle(&mut self, request: &Request) -> Result<(), String> {
        let frames = self.replay.frames();
        let result = match *request {
            Request::Play {} => {
                if self.replay.index() + 1 >= frames {
                    self.replay.seek(0).map_err(|e| e.to_string())?;
                }
                self.playing = true;
                Ok(())
            }
            Request::Pause {} => {
                self.playing = false;
                Ok(())
            }
            Request::Speed { value } => {
                self.speed = value;
                Ok(())
            }
            Request::Seek { index } => self.replay.seek(index).map_err(|e| e.to_string()),
            Request::Step { delta } => {
                self.playing = false;
                if delta > 0 {
                    self.replay.step_forward()
                } else {
                    self.replay.step_back()
                }
                .map_err(|e| e.to_string())
            }
            Request::Bookmark { index } => {
                self.playing = false;
                match self.replay.seek_bookmark(index) {
                    None => Err(format!(
                        "no bookmark {index}: the log has {}",
                        self.replay.bookmarks().len()
                    )),
                    Some(result) => result.map_err(|e| e.to_string()),
                }
            }
            _ => Err("a replay cannot record or control a simulator".into()),
        };
        self.playhead = self.replay.time_of(self.replay.index());
        result
    }
}

impl Rates {
    /// Once a second of wall time: the message rates since the last renewal, per second of the
    /// source's clock (the wall clock live, the log's time in a replay, so a replay at 4x shows
    /// the game's rates), and the frames sent per wall second. True when they were renewed.
    fn update(&mut self, source: &Source) -> bool {
        let wall = self.since.elapsed().as_secs_f64();
        if wall < 1.0 {
            return false;
        }
        let (counts, clock) = match source {
            Source::Live(live) => (&live.state.counts, None),
            Source::Replay(p) => (
                &p.replay.state().counts,
                Some(p.replay.time_of(p.replay.index())),
            ),
        };
        let elapsed = match (clock, self.clock) {
            (None, _) => Some(wall),
            // A seek or a pause: no rate over the jump.
            (Some(now), Some(before)) if now > before && now - before < 60.0 => Some(now - before),
            _ => None,
        };
        self.shown = counts
            .iter()
            .map(|(channel, c)| {
                let before = self.counts.get(channel).copied().unwrap_or(0);
                let rate = match elapsed {
                    Some(dt) if c.messages >= before => (c.messages - before) as f64 / dt,
                    _ => 0.0,
                };
                (channel.clone(), rate)
            })
            .collect();
        self.counts = counts
            .iter()
            .map(|(k, c)| (k.clone(), c.messages))
            .collect();
        self.clock = clock;
        self.sent_fps = self.frames_sent as f64 / wall;
        self.frames_sent = 0;
        self.since = Instant::now();
        true
    }
}
