//! The frame message the page draws: the view state as JSON (docs/viewer.md, "Messages").

use serde::Serialize;
use serde_json::{json, Value};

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
    match team {
        0 => TeamColor::Yellow.name(),
        1 => TeamColor::Blue.name(),
        _ => "none",
    }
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

/// A shape as the page reads it, serialised straight from the store (a frame can carry
/// thousands: no intermediate JSON values).
struct ShapeOut<'a> {
    source: &'a str,
    shape: &'a DebugShape,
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
        let d = self.shape;
        let kind = match d.kind {
            DebugShape::LINE => "line",
            DebugShape::CIRCLE => "circle",
            DebugShape::POLYLINE => "polyline",
            DebugShape::POLYGON => "polygon",
            DebugShape::TEXT => "text",
            _ => "cells",
        };
        let mut m = s.serialize_map(Some(12))?;
        m.serialize_entry("kind", kind)?;
        m.serialize_entry("source", self.source)?;
        m.serialize_entry("layer", &d.layer)?;
        m.serialize_entry("colour", &format!("#{:08x}", d.colour as u32))?;
        m.serialize_entry("filled", &d.filled)?;
        m.serialize_entry("team", team_name(d.team))?;
        m.serialize_entry("robot", &d.robot)?;
        m.serialize_entry("size", &d.size)?;
        m.serialize_entry("radius", &d.radius)?;
        m.serialize_entry("points", &Points(&d.x, &d.y))?;
        m.serialize_entry("values", &d.values)?;
        m.serialize_entry("text", &d.text)?;
        m.end()
    }
}

/// Every shape of the store.
struct ShapesOut<'a>(&'a crate::shapes::ShapeStore);

impl Serialize for ShapesOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            self.0
                .all()
                .map(|(source, shape)| ShapeOut { source, shape }),
        )
    }
}

#[derive(Serialize)]
struct FrameOut<'a> {
    #[serde(flatten)]
    game: Value,
    shapes: ShapesOut<'a>,
}

/// The frame message, as the text sent.
pub fn frame_text(state: &ViewState, meta: &Meta) -> String {
    let out = FrameOut {
        game: frame_json(state, meta),
        shapes: ShapesOut(&state.shapes),
    };
    serde_json::to_string(&out).unwrap_or_else(|e| {
        json!({ "type": "error", "message": format!("a frame that does not serialise: {e}") })
            .to_string()
    })
}

/// The frame message without its shapes.
fn frame_json(state: &ViewState, meta: &Meta) -> Value {
    let f = &state.field;
    let field = json!({
        "name": f.name, "length": f.length, "width": f.width,
        "boundary_width": f.boundary_width, "goal_width": f.goal_width,
        "goal_depth": f.goal_depth, "penalty_area_depth": f.penalty_area_depth,
        "penalty_area_width": f.penalty_area_width,
        "center_circle_radius": f.center_circle_radius,
    });
    let (ball, robots, time, frame) = match &state.vision {
        None => (Value::Null, Vec::new(), 0.0, 0),
        Some(v) => {
            let ball = json!({
                "visible": v.ball_visible,
                "x": v.ball_position[0], "y": v.ball_position[1], "z": v.ball_position[2],
                "vx": v.ball_velocity[0], "vy": v.ball_velocity[1],
            });
            let robots: Vec<Value> = v
                .robots
                .iter()
                .map(|r| {
                    json!({
                        "team": team_name(r.team), "id": r.id, "visible": r.visible,
                        "x": r.pose.x, "y": r.pose.y, "theta": r.pose.theta,
                        "vx": r.velocity.vx, "vy": r.velocity.vy, "omega": r.velocity.omega,
                    })
                })
                .collect();
            (ball, robots, v.send_time, v.frame_number)
        }
    };
    let telemetry: Vec<Value> = state
        .telemetry
        .iter()
        .flatten()
        .map(|t| {
            let robots: Vec<Value> = t
                .robots
                .iter()
                .map(|r| {
                    let path: Vec<[f32; 2]> =
                        r.path_x.iter().zip(&r.path_y).map(|(x, y)| [*x, *y]).collect();
                    json!({
                        "id": r.id, "role": r.role, "skill": r.skill, "status": r.status,
                        "target": r.has_target.then(|| json!({
                            "x": r.target.x, "y": r.target.y, "theta": r.target.theta,
                        })),
                        "path": path,
                    })
                })
                .collect();
            json!({ "team": team_name(t.team), "play": t.play, "frame": t.frame_number, "robots": robots })
        })
        .collect();
    let commands: Vec<Value> = state
        .commands
        .iter()
        .flatten()
        .map(|c| {
            let robots: Vec<Value> = c
                .commands
                .iter()
                .map(|r| json!({ "id": r.id, "vx": r.velocity.vx, "vy": r.velocity.vy, "omega": r.velocity.omega }))
                .collect();
            json!({ "team": team_name(c.team), "frame": c.frame_number, "robots": robots })
        })
        .collect();
    let referee = state.referee.as_ref().map(|r| {
        json!({
            "command": command_label(r.command),
            "counter": r.command_counter,
            "stage": stage_label(r.stage),
            "stage_time_left": r.stage_time_left,
            "score": { "yellow": r.score[0], "blue": r.score[1] },
            "designated": [r.designated_position[0], r.designated_position[1]],
            "blue_on_positive_half": r.blue_on_positive_half,
        })
    });
    let counts: Vec<Value> = state
        .counts
        .iter()
        .map(|(c, n)| json!({ "channel": c, "messages": n.messages, "refused": n.refused }))
        .collect();
    json!({
        "type": "frame",
        "frame": frame,
        "time": time,
        "field": field,
        "ball": ball,
        "robots": robots,
        "telemetry": telemetry,
        "commands": commands,
        "referee": referee,
        "counts": counts,
        "last_refusal": state.last_refusal,
        "meta": meta,
    })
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
