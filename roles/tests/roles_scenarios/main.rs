//! The roles crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 12 saves most of their build time).

mod support;

mod epoch_time;
mod game;
mod halt;
mod match_rules;
mod placement;
mod planned_moves;
mod plays;
mod policy_announcements;
mod restarts;
mod robot_spec;
mod sampling;
mod waiters;
