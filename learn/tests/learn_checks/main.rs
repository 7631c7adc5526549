//! The learn crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 4 saves most of their build time).

mod support;

mod advantage;
mod anchor;
mod evaluation;
mod gp;
mod inputs;
mod noise_step;
mod periodic;
mod policy_file;
mod reps;
mod reps_limits;
