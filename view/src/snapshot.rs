//! The frame message the page draws: the view state as JSON (docs/viewer.md, "Messages").

use serde::Serialize;
use serde_json::Value;

use msgs::stp::DebugShape;
use vocab::{RefereeCommand, Stage, TeamColor};

use crate::state::ViewState;

/// What the page is told besides the game: where a replay stands, the rates, what it may do.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Meta {
    /// `live` or `replay`.
    pub mode: &'static str,
    /// Whether the page may teleport and pause (`--control`).
    pub control: bool,
    /// Whether a recording is running, and its file.
    pub recording: Option<String>,
    pub replay: Option<ReplayMeta>,
    /// Messages a second by channel, and frames a second sent to pages.
    pub rates: Vec<(String, f64)>,
    pub sent_fps: f64,
    /// The robots' and the ball's radius, m (from the configs the viewer was started with).
    pub robot_radius: f64,
    pub ball_radius: f64,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct ReplayMeta {
    /// The frame shown, from 0.
    pub index: usize,
    pub frames: usize,
    pub playing: bool,
    pub speed: f64,
    /// Seconds from the log's first frame.
    pub time: f64,
    pub duration: f64,
    /// The bookmark at or before the frame shown.
    pub bookmark: Option<usize>,
}

fn team_name(team: i8) -> &'static str {
    TeamColor::from_wire(team).map_or("none", TeamColor::name)
}

/// A referee command as the page shows it: `stop`, `direct_free blue`.
pub fn command_label(code: i8) -> String {
    match RefereeCommand::from_wire(code) {
        None => format!("unknown ({code})"),
        Some(c) => match serde_json::to_value(c) {
            Ok(Value::String(s)) => s,
            Ok(Value::Object(m)) => m
                .iter()
                .map(|(k, v)| format!("{k} {}", v.as_str().unwrap_or("?")))
                .collect::<Vec<_>>()
                .join(" "),
            _ => format!("{c:?}"),
        },
    }
}

fn stage_label(code: i8) -> String {
    Stage::from_wire(code)
        .and_then(|s| serde_json::to_value(s).ok())
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| format!("unknown ({code})"))
}

/// One shape as the page reads it, serialised straight from the store (a frame can carry
/// thousands: no intermediate JSON values). Its source and layer are its run's.
struct ShapeOut<'a>(&'a DebugShape);

/// A shape's points as `[x0, y0, x1, y1, ...]` in whole millimetres: a frame carries
/// thousands, and integers are written (and read by the page) far faster than floats, at a
/// precision beyond what a field view shows.
struct Millimetres<'a>(&'a [f32], &'a [f32]);

impl Serialize for Millimetres<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // The store keeps coordinates finite; a cast saturates anything else.
        let mm = |v: f32| (f64::from(v) * 1000.0).round() as i32;
        s.collect_seq(
            self.0
                .iter()
                .zip(self.1)
                .flat_map(|(x, y)| [mm(*x), mm(*y)]),
        )
    }
}

/// Points as `[[x, y], ...]`.
struct Points<'a>(&'a [f32], &'a [f32]);

impl Serialize for Points<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().zip(self.1).map(|(x, y)| [*x, *y]))
    }
}

impl Serialize for ShapeOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let d = self.0;
        let kind = match d.kind {
            DebugShape::LINE => "line",
            DebugShape::CIRCLE => "circle",
            DebugShape::POLYLINE => "polyline",
            DebugShape::POLYGON => "polygon",
            DebugShape::TEXT => "text",
            _ => "cells",
        };
        // Fields at their default are left out, and the colour is the wire's 0xRRGGBBAA as a
        // number: a frame can carry thousands of shapes, and strings cost most to write.
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("kind", kind)?;
        m.serialize_entry("rgba", &(d.colour as u32))?;
        if d.filled {
            m.serialize_entry("filled", &true)?;
        }
        if d.robot >= 0 {
            m.serialize_entry("team", team_name(d.team))?;
            m.serialize_entry("robot", &d.robot)?;
        }
        if d.size != 0.0 {
            m.serialize_entry("size", &d.size)?;
        }
        if d.radius != 0.0 {
            m.serialize_entry("radius", &d.radius)?;
        }
        m.serialize_entry("mm", &Millimetres(&d.x, &d.y))?;
        if !d.values.is_empty() {
            m.serialize_entry("values", &d.values)?;
        }
        if !d.text.is_empty() {
            m.serialize_entry("text", &d.text)?;
        }
        m.end()
    }
}

/// Shapes drawn one after another with the same source and layer.
struct RunOut<'a>(&'a [(&'a str, &'a DebugShape)]);

impl Serialize for RunOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let (source, layer) = self.0.first().map_or(("", ""), |(s, d)| (*s, &d.layer));
        let mut m = s.serialize_map(Some(3))?;
        m.serialize_entry("source", source)?;
        m.serialize_entry("layer", layer)?;
        m.serialize_entry("shapes", &ShapesOfRun(self.0))?;
        m.end()
    }
}

struct ShapesOfRun<'a>(&'a [(&'a str, &'a DebugShape)]);

impl Serialize for ShapesOfRun<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|(_, d)| ShapeOut(d)))
    }
}

/// Every shape of the store in drawing order (sources in name order, kept shapes before the
/// frame's: see `ShapeStore::all`), as runs of one source and layer, which each shape would
/// otherwise repeat.
struct ShapesOut<'a>(Vec<(&'a str, &'a DebugShape)>);

impl Serialize for ShapesOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            self.0
                .chunk_by(|(a, x), (b, y)| a == b && x.layer == y.layer)
                .map(RunOut),
        )
    }
}

#[derive(Serialize)]
struct FieldOut<'a> {
    name: &'a str,
    length: f64,
    width: f64,
    boundary_width: f64,
    goal_width: f64,
    goal_depth: f64,
    penalty_area_depth: f64,
    penalty_area_width: f64,
    center_circle_radius: f64,
}

#[derive(Serialize)]
struct BallOut {
    visible: bool,
    x: f64,
    y: f64,
    z: f64,
    vx: f64,
    vy: f64,
}

#[derive(Serialize)]
struct RobotOut {
    team: &'static str,
    id: i32,
    visible: bool,
    x: f64,
    y: f64,
    theta: f64,
    vx: f64,
    vy: f64,
    omega: f64,
}

#[derive(Serialize)]
struct PoseOut {
    x: f64,
    y: f64,
    theta: f64,
}

#[derive(Serialize)]
struct TrackedOut {
    x: f64,
    y: f64,
    theta: f64,
    vx: f64,
    vy: f64,
}

#[derive(Serialize)]
struct RobotTelemetryOut<'a> {
    id: i32,
    role: &'a str,
    skill: &'a str,
    status: i8,
    tracked: TrackedOut,
    target: Option<PoseOut>,
    path: Points<'a>,
}

#[derive(Serialize)]
struct TelemetryOut<'a> {
    team: &'static str,
    play: &'a str,
    frame: i64,
    robots: Vec<RobotTelemetryOut<'a>>,
}

#[derive(Serialize)]
struct CommandOut {
    id: i32,
    vx: f64,
    vy: f64,
    omega: f64,
}

#[derive(Serialize)]
struct CommandsOut {
    team: &'static str,
    frame: i64,
    robots: Vec<CommandOut>,
}

#[derive(Serialize)]
struct ScoreOut {
    yellow: i32,
    blue: i32,
}

#[derive(Serialize)]
struct RefereeOut {
    command: String,
    counter: i32,
    stage: String,
    stage_time_left: f64,
    score: ScoreOut,
    designated: [f64; 2],
    blue_on_positive_half: bool,
}

#[derive(Serialize)]
struct CountOut<'a> {
    channel: &'a str,
    messages: u64,
    refused: u64,
}

#[derive(Serialize)]
struct FrameOut<'a> {
    #[serde(rename = "type")]
    kind: &'static str,
    frame: i64,
    time: f64,
    field: FieldOut<'a>,
    ball: Option<BallOut>,
    robots: Vec<RobotOut>,
    telemetry: Vec<TelemetryOut<'a>>,
    commands: Vec<CommandsOut>,
    referee: Option<RefereeOut>,
    shapes: ShapesOut<'a>,
    counts: Vec<CountOut<'a>>,
    last_refusal: Option<&'a str>,
    meta: &'a Meta,
}

/// The frame message, as the text sent.
pub fn frame_text(state: &ViewState, meta: &Meta) -> String {
    frame_text_sized(state, meta, 0)
}

/// The frame message, written into a buffer of `size_hint` bytes to start with (the last
/// frame's size: a frame of thousands of shapes would otherwise grow its buffer a dozen times).
pub fn frame_text_sized(state: &ViewState, meta: &Meta, size_hint: usize) -> String {
    let f = &state.field;
    let vision = state.vision.as_ref();
    let out = FrameOut {
        kind: "frame",
        frame: vision.map_or(0, |v| v.frame_number),
        time: vision.map_or(0.0, |v| v.send_time),
        field: FieldOut {
            name: &f.name,
            length: f.length,
            width: f.width,
            boundary_width: f.boundary_width,
            goal_width: f.goal_width,
            goal_depth: f.goal_depth,
            penalty_area_depth: f.penalty_area_depth,
            penalty_area_width: f.penalty_area_width,
            center_circle_radius: f.center_circle_radius,
        },
        ball: vision.map(|v| BallOut {
            visible: v.ball_visible,
            x: v.ball_position[0],
            y: v.ball_position[1],
            z: v.ball_position[2],
            vx: v.ball_velocity[0],
            vy: v.ball_velocity[1],
        }),
        robots: vision.map_or_else(Vec::new, |v| {
            v.robots
                .iter()
                .map(|r| RobotOut {
                    team: team_name(r.team),
                    id: r.id,
                    visible: r.visible,
                    x: r.pose.x,
                    y: r.pose.y,
                    theta: r.pose.theta,
                    vx: r.velocity.vx,
                    vy: r.velocity.vy,
                    omega: r.velocity.omega,
                })
                .collect()
        }),
        telemetry: state
            .telemetry
            .iter()
            .flatten()
            .map(|t| TelemetryOut {
                team: team_name(t.team),
                play: &t.play,
                frame: t.frame_number,
                robots: t
                    .robots
                    .iter()
                    .map(|r| RobotTelemetryOut {
                        id: r.id,
                        role: &r.role,
                        skill: &r.skill,
                        status: r.status,
                        tracked: TrackedOut {
                            x: r.pose.x,
                            y: r.pose.y,
                            theta: r.pose.theta,
                            vx: r.velocity.vx,
                            vy: r.velocity.vy,
                        },
                        target: r.has_target.then_some(PoseOut {
                            x: r.target.x,
                            y: r.target.y,
                            theta: r.target.theta,
                        }),
                        path: Points(&r.path_x, &r.path_y),
                    })
                    .collect(),
            })
            .collect(),
        commands: state
            .commands
            .iter()
            .flatten()
            .map(|c| CommandsOut {
                team: team_name(c.team),
                frame: c.frame_number,
                robots: c
                    .commands
                    .iter()
                    .map(|r| CommandOut {
                        id: r.id,
                        vx: r.velocity.vx,
                        vy: r.velocity.vy,
                        omega: r.velocity.omega,
                    })
                    .collect(),
            })
            .collect(),
        referee: state.referee.as_ref().map(|r| RefereeOut {
            command: command_label(r.command),
            counter: r.command_counter,
            stage: stage_label(r.stage),
            stage_time_left: r.stage_time_left,
            score: ScoreOut {
                yellow: r.score[0],
                blue: r.score[1],
            },
            designated: [r.designated_position[0], r.designated_position[1]],
            blue_on_positive_half: r.blue_on_positive_half,
        }),
        shapes: ShapesOut(state.shapes.all().collect()),
        counts: state
            .counts
            .iter()
            .map(|(c, n)| CountOut {
                channel: c,
                messages: n.messages,
                refused: n.refused,
            })
            .collect(),
        last_refusal: state.last_refusal.as_deref(),
        meta,
    };
    let mut buffer = Vec::with_capacity(size_hint);
    match serde_json::to_writer(&mut buffer, &out) {
        // serde_json writes only valid UTF-8.
        Ok(()) => String::from_utf8(buffer).unwrap_or_default(),
        Err(e) => serde_json::json!({ "type": "error", "message": format!("a frame that does not serialise: {e}") })
            .to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn referee_commands_and_stages_are_named_from_the_vocabulary() {
        assert_eq!(command_label(1), "stop");
        assert_eq!(command_label(9), "direct_free blue");
        assert_eq!(command_label(99), "unknown (99)");
        assert_eq!(stage_label(1), "first_half");
        assert_eq!(stage_label(-4), "unknown (-4)");
    }
}
