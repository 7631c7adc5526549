//! The train crate's scenario and integration tests, one binary (each test binary links the whole
//! stack: one instead of 5 saves most of their build time).

mod base_law;
mod config_values;
mod epsilon_decay;
mod field_reset;
mod law_search;
mod learning_from_scratch;
mod safety_rectangle;
mod sampler_limit;
mod settling;
