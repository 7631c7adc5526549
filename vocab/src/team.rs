//! The two teams by colour.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeamColor {
    Yellow,
    Blue,
}

impl TeamColor {
    pub const BOTH: [TeamColor; 2] = [TeamColor::Yellow, TeamColor::Blue];

    /// `vision_frame.TEAM_YELLOW` / `TEAM_BLUE` on the wire.
    pub fn wire(self) -> i8 {
        match self {
            TeamColor::Yellow => 0,
            TeamColor::Blue => 1,
        }
    }

    /// The index of per-team arrays (the wire value).
    pub fn index(self) -> usize {
        self.wire() as usize
    }

    pub fn from_wire(team: i8) -> Option<TeamColor> {
        match team {
            0 => Some(TeamColor::Yellow),
            1 => Some(TeamColor::Blue),
            _ => None,
        }
    }

    pub fn other(self) -> TeamColor {
        match self {
            TeamColor::Yellow => TeamColor::Blue,
            TeamColor::Blue => TeamColor::Yellow,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            TeamColor::Yellow => "yellow",
            TeamColor::Blue => "blue",
        }
    }
}

impl std::fmt::Display for TeamColor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TeamColor {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "yellow" => Ok(TeamColor::Yellow),
            "blue" => Ok(TeamColor::Blue),
            other => Err(format!("unknown team {other:?} (yellow or blue)")),
        }
    }
}
