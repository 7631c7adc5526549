//! The engine crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 6 saves most of their build time).

mod support;

mod field_updates;
mod hostile_input;
mod lost_referee;
mod playbook;
mod repeated_frames;
mod team;
