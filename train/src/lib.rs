//! Learning to move (the paper's sections 3-5 in the framework): rollouts of one robot on the
//! simulated field (`field_robot`, `sampler`), REPS iterations into a multi-GP policy (`run`),
//! evaluation and move comparisons (`trials`, their path measures `path_quality`). In-process:
//! the fast path for the many trials; the LCM path (the `policy_trainer` role in a team)
//! produces the same samples.

pub mod arena;
pub mod checkpoint;
pub mod config;
pub mod evaluation;
pub mod external;
pub mod field_robot;
pub mod gym;
pub mod harness;
pub mod law_search;
pub mod path_quality;
pub mod run;
pub mod sampler;
pub mod trials;

pub use config::TrainConfig;

#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error("{path}: {detail}")]
    Config { path: String, detail: String },
    #[error("simulator: {0}")]
    Sim(String),
    #[error("skill: {0}")]
    Skill(String),
    #[error("sampling: {0}")]
    Sampling(String),
    #[error("learning: {0}")]
    Learn(#[from] learn::LearnError),
    #[error("policy file: {0}")]
    PolicyFile(#[from] learn::policy_file::PolicyFileError),
}
