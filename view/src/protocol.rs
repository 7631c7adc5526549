//! What a page may send (docs/viewer.md, "Messages"): JSON objects with a `type`, each checked
//! here before anything acts on it. A message that does not parse, has an unknown type or
//! field, or a value out of range is refused with a reason.

use serde::Deserialize;
use vocab::TeamColor;

/// The longest message a page may send, bytes.
pub const MAX_MESSAGE: usize = 4096;
/// Replay speeds a page may ask for.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.05..=20.0;

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Request {
    /// Replay: play, pause, speed.
    Play {},
    Pause {},
    Speed {
        value: f64,
    },
    /// Replay: show frame `index` (from 0).
    Seek {
        index: usize,
    },
    /// Replay: one frame on (`delta` 1) or back (-1).
    Step {
        delta: i32,
    },
    /// Replay: jump to bookmark `index`.
    Bookmark {
        index: usize,
    },
    /// Live: start or stop writing an LCM log.
    Record {
        on: bool,
    },
    /// Live, with `--control`: place a robot or the ball (field frame, m, rad).
    TeleportRobot {
        team: TeamColor,
        id: u32,
        x: f64,
        y: f64,
        theta: f64,
    },
    TeleportBall {
        x: f64,
        y: f64,
    },
    /// Live, with `--control`: pause or resume the simulator.
    SimPause {},
    SimResume {},
}

impl Request {
    /// The request a page's text is, or why it is refused.
    pub fn parse(text: &str) -> Result<Request, String> {
        if text.len() > MAX_MESSAGE {
            return Err(format!(
                "a {}-byte message, more than the {MAX_MESSAGE} allowed",
                text.len()
            ));
        }
        let request: Request = serde_json::from_str(text).map_err(|e| e.to_string())?;
        request.check()?;
        Ok(request)
    }

    fn check(&self) -> Result<(), String> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() && v.abs() < 100.0 {
                Ok(())
            } else {
                Err(format!(
                    "{name} must be a finite number of metres or radians, is {v}"
                ))
            }
        };
        match *self {
            Request::Speed { value } if !SPEED_RANGE.contains(&value) => Err(format!(
                "speed must lie in [{}, {}], is {value}",
                SPEED_RANGE.start(),
                SPEED_RANGE.end()
            )),
            Request::Step { delta } if delta != 1 && delta != -1 => {
                Err(format!("step delta must be 1 or -1, is {delta}"))
            }
            Request::TeleportRobot {
                id, x, y, theta, ..
            } => {
                if id > 15 {
                    return Err(format!("robot id must lie in 0..=15, is {id}"));
                }
                finite("x", x)?;
                finite("y", y)?;
                finite("theta", theta)
            }
            Request::TeleportBall { x, y } => {
                finite("x", x)?;
                finite("y", y)
            }
            _ => Ok(()),
        }
    }

    /// Whether the request changes the simulated world (needs `--control`).
    pub fn is_control(&self) -> bool {
        matches!(
            self,
            Request::TeleportRobot { .. }
                | Request::TeleportBall { .. }
                | Request::SimPause {}
                | Request::SimResume {}
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requests_parse() {
        assert_eq!(Request::parse(r#"{"type":"play"}"#), Ok(Request::Play {}));
        assert_eq!(
            Request::parse(r#"{"type":"step","delta":-1}"#),
            Ok(Request::Step { delta: -1 })
        );
        assert_eq!(
            Request::parse(
                r#"{"type":"teleport_robot","team":"blue","id":3,"x":1,"y":-1,"theta":0.5}"#
            ),
            Ok(Request::TeleportRobot {
                team: TeamColor::Blue,
                id: 3,
                x: 1.0,
                y: -1.0,
                theta: 0.5
            })
        );
        assert!(Request::parse(r#"{"type":"sim_pause"}"#)
            .unwrap()
            .is_control());
    }

    #[test]
    fn bad_requests_are_refused_with_a_reason() {
        for (text, words) in [
            ("", "EOF"),
            ("not json", "expected"),
            (r#"{"type":"explode"}"#, "unknown variant"),
            (r#"{"type":"play","extra":1}"#, "unknown field"),
            (r#"{"type":"speed","value":1000}"#, "speed must lie"),
            (r#"{"type":"speed","value":"fast"}"#, "invalid type"),
            (r#"{"type":"step","delta":5}"#, "step delta"),
            (r#"{"type":"seek","index":-1}"#, "invalid value"),
            (
                r#"{"type":"teleport_robot","team":"red","id":1,"x":0,"y":0,"theta":0}"#,
                "unknown variant",
            ),
            (
                r#"{"type":"teleport_robot","team":"blue","id":16,"x":0,"y":0,"theta":0}"#,
                "robot id",
            ),
            (r#"{"type":"teleport_ball","x":1e300,"y":0}"#, "finite"),
            (r#"[1,2]"#, "invalid type"),
        ] {
            let e = Request::parse(text).unwrap_err();
            assert!(e.contains(words), "{text}: {e}");
        }
        let long = format!(r#"{{"type":"play","x":"{}"}}"#, "a".repeat(MAX_MESSAGE));
        assert!(Request::parse(&long).unwrap_err().contains("allowed"));
    }
}
