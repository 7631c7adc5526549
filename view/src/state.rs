//! What a viewer knows of the game: the newest message of every kind it draws, from a live LCM
//! network or a log, each decoded where it arrives and refused (and counted) when bad.

use std::collections::BTreeMap;

use lcm_rs::Message;
use msgs::channels;
use msgs::stp::{DebugShapes, FieldGeometry, RefereeState, TeamCommands, Telemetry, VisionFrame};
use vocab::{FieldConfig, TeamColor};

use crate::shapes::ShapeStore;

/// Counts of one channel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ChannelCount {
    pub messages: u64,
    pub refused: u64,
}

/// The newest of everything.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewState {
    pub field: FieldConfig,
    pub vision: Option<VisionFrame>,
    pub referee: Option<RefereeState>,
    /// Indexed by team.
    pub telemetry: [Option<Telemetry>; 2],
    pub commands: [Option<TeamCommands>; 2],
    pub shapes: ShapeStore,
    pub counts: BTreeMap<String, ChannelCount>,
    /// The last refusal, for the page's status line.
    pub last_refusal: Option<String>,
}

/// Channels a viewer reads; every other one is counted and ignored.
pub const CHANNELS: [&str; 8] = [
    channels::VISION,
    channels::REFEREE,
    channels::FIELD,
    channels::TELEMETRY_YELLOW,
    channels::TELEMETRY_BLUE,
    channels::COMMANDS_YELLOW,
    channels::COMMANDS_BLUE,
    channels::DEBUG,
];

/// The most channels counted: names past it share one count.
const MAX_COUNTED_CHANNELS: usize = 64;

impl ViewState {
    /// Nothing seen yet, on `field` (the team's field config until a FIELD message comes).
    pub fn new(field: FieldConfig) -> ViewState {
        ViewState {
            field,
            vision: None,
            referee: None,
            telemetry: [None, None],
            commands: [None, None],
            shapes: ShapeStore::default(),
            counts: BTreeMap::new(),
            last_refusal: None,
        }
    }

    /// Takes one message. A message that does not decode or is not sane is refused with an
    /// error naming the channel, counted, and changes nothing.
    pub fn apply(&mut self, channel: &str, data: &[u8]) -> Result<bool, String> {
        let result = self.apply_inner(channel, data);
        let key = if self.counts.contains_key(channel) || self.counts.len() < MAX_COUNTED_CHANNELS {
            channel.to_string()
        } else {
            "(others)".to_string()
        };
        let count = self.counts.entry(key).or_default();
        count.messages += 1;
        if let Err(e) = &result {
            count.refused += 1;
            self.last_refusal = Some(e.clone());
        }
        result
    }

    /// Ok(true): the message is one the viewer draws.
    fn apply_inner(&mut self, channel: &str, data: &[u8]) -> Result<bool, String> {
        let refuse = |e: &dyn std::fmt::Display| format!("channel {channel}: {e}");
        let team_of = |yellow: &str| {
            if channel == yellow {
                TeamColor::Yellow
            } else {
                TeamColor::Blue
            }
        };
        match channel {
            channels::VISION => {
                let frame = VisionFrame::decode(data).map_err(|e| refuse(&e))?;
                self.vision = Some(frame);
            }
            channels::REFEREE => {
                let referee = RefereeState::decode(data).map_err(|e| refuse(&e))?;
                self.referee = Some(referee);
            }
            channels::FIELD => {
                let message = FieldGeometry::decode(data).map_err(|e| refuse(&e))?;
                self.field = engine::field_message::field_of(&message, &self.field)
                    .map_err(|e| refuse(&e))?;
            }
            channels::TELEMETRY_YELLOW | channels::TELEMETRY_BLUE => {
                let telemetry = Telemetry::decode(data).map_err(|e| refuse(&e))?;
                let team = team_of(channels::TELEMETRY_YELLOW);
                self.telemetry[team.index()] = Some(telemetry);
            }
            channels::COMMANDS_YELLOW | channels::COMMANDS_BLUE => {
                let commands = TeamCommands::decode(data).map_err(|e| refuse(&e))?;
                let team = team_of(channels::COMMANDS_YELLOW);
                self.commands[team.index()] = Some(commands);
            }
            channels::DEBUG => {
                let drawing = DebugShapes::decode(data).map_err(|e| refuse(&e))?;
                self.shapes.apply(drawing).map_err(|e| refuse(&e))?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The newest vision frame's number (0 before the first).
    pub fn frame_number(&self) -> i64 {
        self.vision.as_ref().map_or(0, |v| v.frame_number)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_taken_and_bad_ones_refused_naming_the_channel() {
        let mut state = ViewState::new(FieldConfig::division_b());
        let frame = VisionFrame {
            frame_number: 7,
            ..Default::default()
        };
        assert_eq!(
            state.apply(channels::VISION, &frame.encode().unwrap()),
            Ok(true)
        );
        assert_eq!(state.frame_number(), 7);
        let e = state.apply(channels::REFEREE, b"garbage").unwrap_err();
        assert!(e.starts_with("channel REFEREE:"), "{e}");
        assert_eq!(state.apply("SAMPLES", b"whatever"), Ok(false));
        let count = state.counts[channels::REFEREE];
        assert_eq!((count.messages, count.refused), (1, 1));
        assert!(state.referee.is_none());
        // A field message that is not sane leaves the field as it was.
        let mut field = engine::field_message::message_of(&state.field);
        field.length = -3.0;
        let before = state.field.clone();
        assert!(state
            .apply(channels::FIELD, &field.encode().unwrap())
            .is_err());
        assert_eq!(state.field, before);
    }

    #[test]
    fn channel_counts_are_bounded() {
        let mut state = ViewState::new(FieldConfig::division_b());
        for i in 0..200 {
            let _ = state.apply(&format!("X{i}"), b"");
        }
        assert!(state.counts.len() <= MAX_COUNTED_CHANNELS + 1);
        assert_eq!(state.counts["(others)"].messages, 200 - 64);
    }
}
