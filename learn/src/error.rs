//! Errors of the learning library.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LearnError {
    #[error("{what}: the matrix is not positive definite (add regularisation: {hint})")]
    NotPositiveDefinite {
        what: &'static str,
        hint: &'static str,
    },
    #[error("{what}: sizes disagree: {detail}")]
    Shape { what: &'static str, detail: String },
    #[error("{what}: {detail}")]
    Invalid { what: &'static str, detail: String },
    #[error("{what} did not converge: {detail}")]
    NotConverged { what: &'static str, detail: String },
}
