//! Errors of the learning library, and the finiteness checks that name where a bad number is.

use faer::MatRef;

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

/// The first non-finite entry of `m` as "`name` row i column j is v". Checked before a fit:
/// afterwards the number only shows as a matrix that does not factorise.
pub(crate) fn finite_rows(
    what: &'static str,
    name: &str,
    m: MatRef<'_, f64>,
) -> Result<(), LearnError> {
    for i in 0..m.nrows() {
        if let Some(j) = (0..m.ncols()).find(|&j| !m[(i, j)].is_finite()) {
            return Err(LearnError::Invalid {
                what,
                detail: format!("{name} row {i} column {j} is {}", m[(i, j)]),
            });
        }
    }
    Ok(())
}

/// The first non-finite value as "`name` i is v".
pub(crate) fn finite_values(
    what: &'static str,
    name: &str,
    values: &[f64],
) -> Result<(), LearnError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(LearnError::Invalid {
            what,
            detail: format!("{name} {i} is {}", values[i]),
        }),
        None => Ok(()),
    }
}
