//! The cameras' frames merged into one view of the field. Each camera sends its own frames at
//! its own times and the cameras' views overlap, so a robot in an overlap is seen twice, at two
//! slightly different times and places. Every new moment (the frames captured within
//! `SAME_CAPTURE_S` of each other: cameras triggered together, or one camera alone) gives a view
//! at its time: an object is seen there when some camera saw it within `SAME_CAPTURE_S` of it
//! (its sightings then merged, weighted by the detections' confidence), and otherwise listed as
//! not seen, where it was last seen, for the tracker to predict. Stamping a sighting with
//! another camera's time would misplace a robot at 2 m/s by 2 cm (a camera period); merging only
//! what was seen at the same moment keeps that error under 4 mm. A camera whose newest frame is
//! `FRESH_S` older than the newest of all has stopped and is left out.

use std::collections::BTreeMap;

use vocab::{Pose, TeamColor};

/// A camera's frame older than the newest frame of any camera by this is not merged, s.
pub const FRESH_S: f64 = 0.1;
/// Sightings captured within this of a view's time are of that moment, s (cameras that are not
/// triggered together run at their own phase).
pub const SAME_CAPTURE_S: f64 = 0.002;
/// Ball detections this close together are one ball, m.
pub const SAME_BALL_M: f64 = 0.15;
/// Sightings of one robot further than this from its most confident one are not merged in (a
/// robot id another camera misread), m.
pub const SAME_ROBOT_M: f64 = 0.2;
/// A frame captured this long before the last view means the vision clock started again (a
/// simulator restarted): what was kept is dropped, s.
pub const RESTART_BACK_S: f64 = 0.5;
/// A frame captured this long after the last view is a jump of the clock: believed only when
/// `JUMP_FRAMES` frames in a row agree (one frame from the far future must not hold every later
/// one back), s.
pub const JUMP_AHEAD_S: f64 = 1.0;
pub const JUMP_FRAMES: u32 = 3;

/// What became of a frame given to [`CameraMerge::insert`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inserted {
    Kept,
    /// Older than its camera's last frame (packets reordered): dropped.
    Older,
    /// The clock went back: everything before was dropped, this frame kept.
    Restarted,
    /// Far ahead of the last view and not yet confirmed: dropped.
    Ahead,
    /// A capture time that is not finite: dropped.
    NotFinite,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenRobot {
    pub team: TeamColor,
    pub id: u32,
    /// Field frame, m and rad.
    pub pose: Pose,
    pub confidence: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeenBall {
    /// Field frame, m (z 0 when the camera gives no height).
    pub position: [f64; 3],
    pub confidence: f64,
}

/// One camera's detections, in metres and seconds of the vision clock.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraFrame {
    pub camera: u32,
    pub capture: f64,
    pub sent: f64,
    pub balls: Vec<SeenBall>,
    pub robots: Vec<SeenRobot>,
}

/// A robot in a view: where it was seen at the view's time, or (not `seen`) where it was last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MergedRobot {
    pub team: TeamColor,
    pub id: u32,
    pub pose: Pose,
    pub seen: bool,
}

/// The field at one capture time, as all fresh cameras see it.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The capture time of the camera frame that made this view, s.
    pub capture: f64,
    /// When that frame was sent, s.
    pub sent: f64,
    /// The ball, when a camera saw it at this time.
    pub ball: Option<[f64; 3]>,
    /// Every robot a fresh camera sees, sorted by team, then id.
    pub robots: Vec<MergedRobot>,
}

/// What the newest capture still waits for (`CameraMerge::moment_wait`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MomentWait {
    Complete,
    /// A camera triggered with its cameras last time has not sent yet.
    ForCameras,
    /// Which cameras are triggered with it is not known yet.
    Unknown,
}

/// The newest frame of every camera.
#[derive(Debug, Default, Clone)]
pub struct CameraMerge {
    frames: BTreeMap<u32, CameraFrame>,
    /// Each camera's capture before its newest: which cameras are triggered together.
    previous: BTreeMap<u32, f64>,
    /// The time of the last view given.
    last_view: Option<f64>,
    /// Frames in a row far ahead of the last view.
    ahead: u32,
}

/// A robot's sightings at a view's moment, and its newest sighting of all.
type RobotSightings = (Vec<Sighting<Pose>>, Sighting<Pose>);

/// A sighting: when, where, how sure.
#[derive(Clone, Copy)]
struct Sighting<T> {
    capture: f64,
    value: T,
    weight: f64,
}

impl CameraMerge {
    /// Keeps `frame` as its camera's newest, unless it is older than the one its camera sent
    /// last (packets reordered) or far ahead of the last view and not yet confirmed; a frame
    /// from well before the last view starts the merge again (the clock was reset).
    pub fn insert(&mut self, frame: CameraFrame) -> Inserted {
        if !frame.capture.is_finite() {
            return Inserted::NotFinite;
        }
        let mut outcome = Inserted::Kept;
        if let Some(last) = self.last_view {
            if frame.capture < last - RESTART_BACK_S {
                self.frames.clear();
                self.last_view = None;
                self.ahead = 0;
                outcome = Inserted::Restarted;
            } else if frame.capture > last + JUMP_AHEAD_S {
                self.ahead += 1;
                if self.ahead < JUMP_FRAMES {
                    return Inserted::Ahead;
                }
                self.frames.clear();
                self.last_view = None;
                outcome = Inserted::Restarted;
            }
        }
        if outcome == Inserted::Kept {
            self.ahead = 0;
        }
        let older = self
            .frames
            .get(&frame.camera)
            .is_some_and(|kept| kept.capture > frame.capture);
        if older {
            return Inserted::Older;
        }
        if outcome == Inserted::Restarted {
            self.previous.clear();
        }
        if let Some(kept) = self.frames.get(&frame.camera) {
            self.previous.insert(frame.camera, kept.capture);
        }
        self.frames.insert(frame.camera, frame);
        outcome
    }

    /// Whether the newest capture, not yet viewed, still lacks a camera that is likely on its
    /// way: one whose newest frame (fresh, but older than this moment) was captured with the
    /// previous frame of a camera already in this moment. Cameras triggered together (as
    /// simulators send them) are waited for; a camera at its own phase is not.
    pub fn moment_incomplete(&self) -> bool {
        self.moment_wait() == MomentWait::ForCameras
    }

    /// Whether the newest capture, not yet viewed, is complete, lacks a camera triggered with
    /// it (see `moment_incomplete`), or cannot tell yet: a camera in it has sent only this
    /// frame, so which cameras are triggered with it is not known (the first frames).
    pub fn moment_wait(&self) -> MomentWait {
        let Some(newest) = self
            .frames
            .values()
            .map(|f| f.capture)
            .max_by(f64::total_cmp)
        else {
            return MomentWait::Complete;
        };
        if self.last_view.is_some_and(|last| newest <= last) {
            return MomentWait::Complete;
        }
        let in_moment = |capture: f64| newest - capture <= SAME_CAPTURE_S;
        let in_it: Vec<u32> = self
            .frames
            .iter()
            .filter(|(_, f)| in_moment(f.capture))
            .map(|(camera, _)| *camera)
            .collect();
        let reported_before: Vec<f64> = in_it
            .iter()
            .filter_map(|camera| self.previous.get(camera).copied())
            .collect();
        if reported_before.len() < in_it.len() {
            return MomentWait::Unknown;
        }
        let lacking = self.frames.values().any(|f| {
            !in_moment(f.capture)
                && f.capture >= newest - FRESH_S
                && reported_before
                    .iter()
                    .any(|&p| (p - f.capture).abs() <= SAME_CAPTURE_S)
        });
        if lacking {
            MomentWait::ForCameras
        } else {
            MomentWait::Complete
        }
    }

    /// The views of the moments the cameras' frames show since the last views were taken,
    /// oldest first: frames captured within `SAME_CAPTURE_S` of each other are one moment, its
    /// time their newest capture. Take them after reading every frame that has arrived, so that
    /// cameras triggered together make one view.
    pub fn take_views(&mut self) -> Vec<Merged> {
        let mut captures: Vec<f64> = self
            .frames
            .values()
            .map(|f| f.capture)
            .filter(|&c| self.last_view.is_none_or(|last| c > last))
            .collect();
        captures.sort_by(f64::total_cmp);
        let mut moments: Vec<(f64, f64)> = Vec::new();
        for c in captures {
            match moments.last_mut() {
                Some((start, end)) if c <= *start + SAME_CAPTURE_S => *end = c,
                _ => moments.push((c, c)),
            }
        }
        let views: Vec<Merged> = moments.iter().map(|&(_, end)| self.view_at(end)).collect();
        if let Some(&(_, end)) = moments.last() {
            self.last_view = Some(end);
        }
        views
    }

    fn view_at(&self, time: f64) -> Merged {
        let fresh: Vec<&CameraFrame> = self
            .frames
            .values()
            .filter(|f| f.capture >= time - FRESH_S && f.capture <= time)
            .collect();
        let now = |f: &CameraFrame| f.capture >= time - SAME_CAPTURE_S;
        let at_time: Vec<&CameraFrame> = fresh.iter().copied().filter(|f| now(f)).collect();
        let sent = at_time.iter().map(|f| f.sent).fold(time, f64::max);
        let mut robots: BTreeMap<(TeamColor, u32), RobotSightings> = BTreeMap::new();
        for frame in &fresh {
            for r in &frame.robots {
                let sighting = || Sighting {
                    capture: frame.capture,
                    value: r.pose,
                    weight: r.confidence,
                };
                let entry = robots
                    .entry((r.team, r.id))
                    .or_insert_with(|| (Vec::new(), sighting()));
                if frame.capture > entry.1.capture {
                    entry.1 = sighting();
                }
                if now(frame) {
                    entry.0.push(sighting());
                }
            }
        }
        let robots = robots
            .into_iter()
            .map(|((team, id), (now, last))| MergedRobot {
                team,
                id,
                seen: !now.is_empty(),
                pose: if now.is_empty() {
                    last.value
                } else {
                    merge_poses(&now)
                },
            })
            .collect();
        Merged {
            capture: time,
            sent,
            ball: merge_ball(&at_time),
            robots,
        }
    }
}

/// Confidence weights, or equal ones when every confidence is zero.
fn weights<T>(sightings: &[Sighting<T>]) -> Vec<f64> {
    let total: f64 = sightings.iter().map(|s| s.weight.max(0.0)).sum();
    sightings
        .iter()
        .map(|s| {
            if total > 0.0 {
                s.weight.max(0.0) / total
            } else {
                1.0 / sightings.len() as f64
            }
        })
        .collect()
}

/// The most confident of `sightings` and every other within `radius` of it (on the field's
/// plane, `xy` giving a sighting's place): one object, where less confident detections elsewhere
/// are another (a misread robot id, a reflection of the ball).
fn around_most_confident<T: Copy>(
    sightings: &[Sighting<T>],
    radius: f64,
    xy: impl Fn(&T) -> (f64, f64),
) -> Vec<Sighting<T>> {
    let Some(best) = sightings
        .iter()
        .max_by(|a, b| a.weight.total_cmp(&b.weight))
    else {
        return Vec::new();
    };
    let (bx, by) = xy(&best.value);
    sightings
        .iter()
        .copied()
        .filter(|s| {
            let (x, y) = xy(&s.value);
            (x - bx).hypot(y - by) < radius
        })
        .collect()
}

fn merge_poses(sightings: &[Sighting<Pose>]) -> Pose {
    let near = around_most_confident(sightings, SAME_ROBOT_M, |p| (p.x, p.y));
    let w = weights(&near);
    let (mut x, mut y, mut sin, mut cos) = (0.0, 0.0, 0.0, 0.0);
    for (s, w) in near.iter().zip(&w) {
        x += w * s.value.x;
        y += w * s.value.y;
        sin += w * s.value.theta.sin();
        cos += w * s.value.theta.cos();
    }
    Pose {
        x,
        y,
        theta: sin.atan2(cos),
    }
}

/// The ball: the most confident detection of the cameras that saw the view's moment and every
/// other detection within `SAME_BALL_M` of it, merged as robots are (a second, less confident
/// blob elsewhere is a reflection or a ball beside the field).
fn merge_ball(frames: &[&CameraFrame]) -> Option<[f64; 3]> {
    let all: Vec<Sighting<[f64; 3]>> = frames
        .iter()
        .flat_map(|f| {
            f.balls.iter().map(|b| Sighting {
                capture: f.capture,
                value: b.position,
                weight: b.confidence,
            })
        })
        .collect();
    let near = around_most_confident(&all, SAME_BALL_M, |p| (p[0], p[1]));
    if near.is_empty() {
        return None;
    }
    let w = weights(&near);
    let mut p = [0.0; 3];
    for (s, w) in near.iter().zip(&w) {
        for (p, v) in p.iter_mut().zip(s.value) {
            *p += w * v;
        }
    }
    Some(p)
}
