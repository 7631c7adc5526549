//! The sim crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 9 saves most of their build time).

mod support;

mod bad_input;
mod config_values;
mod contacts_and_ball;
mod control;
mod node;
mod referee;
mod retransmission;
mod robot_models;
mod rules;
