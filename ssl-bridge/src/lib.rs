//! The bridge between the project's LCM world and an SSL field (SSL-Vision and the game
//! controller on a real field; grSim, the ER-Force simulator or `stp sim --ssl` in simulation).
//!
//! - [`vision_in`] reads one camera's detection frame (millimetres, the camera's own ids) into
//!   a [`camera_merge::CameraFrame`] in metres, refusing what cannot be true.
//! - [`camera_merge`] merges the newest frames of all cameras into one view of the field.
//! - [`referee_in`] turns the game controller's referee message into the project's
//!   `referee_state`.
//! - [`refusals`] counts what was refused, by reason.

pub mod bridge;
pub mod camera_merge;
pub mod commands_out;
pub mod log_file;
pub mod net;
pub mod referee_in;
pub mod refusals;
pub mod replay;
pub mod serve;
pub mod units;
pub mod vision_in;
pub mod vision_out;

/// The channel a team's commands go on.
pub fn commands_channel(team: vocab::TeamColor) -> &'static str {
    match team {
        vocab::TeamColor::Yellow => msgs::channels::COMMANDS_YELLOW,
        vocab::TeamColor::Blue => msgs::channels::COMMANDS_BLUE,
    }
}

/// The channel a team's robots' own reports go on.
pub fn feedback_channel(team: vocab::TeamColor) -> &'static str {
    match team {
        vocab::TeamColor::Yellow => msgs::channels::FEEDBACK_YELLOW,
        vocab::TeamColor::Blue => msgs::channels::FEEDBACK_BLUE,
    }
}
