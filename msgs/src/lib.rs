//! The project's LCM message types, generated at build time from `lcmtypes/*.lcm` (package
//! `stp`), and the channel names they travel on.
//!
//! Every type implements [`lcm_rs::Message`]; [`ALL_TYPES`] lists them for tools that must
//! recognise a message by its fingerprint.

// Generated code is regular rather than pretty: parenthesised places, closures for error paths.
#[allow(unused_parens, clippy::all)]
mod generated {
    include!(concat!(env!("OUT_DIR"), "/lcmtypes.rs"));
}

pub use generated::stp;
pub use generated::ALL_TYPES;
pub use lcm_rs::{Message, TypeInfo};

/// The type whose fingerprint starts `bytes`, if it is one of ours.
pub fn type_of(bytes: &[u8]) -> Option<&'static TypeInfo> {
    let fingerprint = lcm_rs::fingerprint_of(bytes)?;
    ALL_TYPES.iter().find(|t| t.fingerprint == fingerprint)
}

/// The type with a package-qualified name such as `stp.vision_frame`.
pub fn type_named(name: &str) -> Option<&'static TypeInfo> {
    ALL_TYPES.iter().find(|t| t.name == name)
}

/// Channel names of the system (docs/design.md, "How data flows").
pub mod channels {
    pub const VISION: &str = "VISION";
    pub const REFEREE: &str = "REFEREE";
    pub const COMMANDS_YELLOW: &str = "COMMANDS_YELLOW";
    pub const COMMANDS_BLUE: &str = "COMMANDS_BLUE";
    pub const SIM_CONTROL: &str = "SIM_CONTROL";
    pub const SIM_CONTROL_RESULT: &str = "SIM_CONTROL_RESULT";
    pub const FIELD: &str = "FIELD";
    pub const FEEDBACK_YELLOW: &str = "FEEDBACK_YELLOW";
    pub const FEEDBACK_BLUE: &str = "FEEDBACK_BLUE";
    pub const SAMPLES: &str = "SAMPLES";
    pub const POLICY: &str = "POLICY";
    pub const SKILL_REQUEST: &str = "SKILL_REQUEST";
    pub const TELEMETRY_YELLOW: &str = "TELEMETRY_YELLOW";
    pub const TELEMETRY_BLUE: &str = "TELEMETRY_BLUE";
    /// Debug drawings (`stp.debug_shapes`) from teams and scripts, for `stp view`.
    pub const DEBUG: &str = "DEBUG";
}
