//! The model learner of section 3.2 (eq. 14): kernel ridge regression from a state-action pair
//! to the kernel embedding of the next state, so that for any centres `c`
//! `E[k(c, s') | s, a] = sum_l beta_l(s, a) k(c, s'_l)` with
//! `beta(s, a) = (K_sa + lambda I)^-1 k_sa(., (s, a))`.

use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, MatRef, Side};

use crate::error::{finite_rows, LearnError};
use crate::kernel::Kernel;

/// A fitted conditional embedding of the next state.
pub struct TransitionModel {
    kernel: Kernel,
    features: Mat<f64>,
    gram: Mat<f64>,
    llt: Llt<f64>,
    lambda: f64,
}

impl TransitionModel {
    /// Fits on the rows of `inputs` (each a state followed by its action, as `kernel` reads
    /// them) with ridge `lambda`.
    pub fn fit(
        kernel: &Kernel,
        inputs: MatRef<'_, f64>,
        lambda: f64,
    ) -> Result<TransitionModel, LearnError> {
        kernel.check().map_err(|detail| LearnError::Invalid {
            what: "model learner kernel",
            detail,
        })?;
        if !(lambda.is_finite() && lambda > 0.0) {
            return Err(LearnError::Invalid {
                what: "model learner",
                detail: format!("lambda must be positive, is {lambda}"),
            });
        }
        if kernel.input_len() > inputs.ncols() {
            return Err(LearnError::Shape {
                what: "model learner",
                detail: format!(
                    "kernel reads column {} of {}-column inputs",
                    kernel.input_len() - 1,
                    inputs.ncols()
                ),
            });
        }
        finite_rows("model learner", "input", inputs)?;
        let features = kernel.features(inputs);
        let gram = kernel.cross_features(features.as_ref(), features.as_ref());
        let mut regularised = gram.clone();
        for i in 0..regularised.nrows() {
            regularised[(i, i)] += lambda;
        }
        let llt = regularised
            .llt(Side::Lower)
            .map_err(|_| LearnError::NotPositiveDefinite {
                what: "model learner",
                hint: "a larger lambda",
            })?;
        Ok(TransitionModel {
            kernel: kernel.clone(),
            features,
            gram,
            llt,
            lambda,
        })
    }

    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    pub fn len(&self) -> usize {
        self.gram.nrows()
    }

    pub fn is_empty(&self) -> bool {
        self.gram.nrows() == 0
    }

    /// `E[k(c_j, s') | x_i]` at the training inputs themselves, given `next[l][j] = k(c_j, s'_l)`:
    /// `K (K + lambda I)^-1 next`.
    pub fn expected_at_samples(&self, next: MatRef<'_, f64>) -> Result<Mat<f64>, LearnError> {
        self.check_next(next)?;
        let solved = self.llt.solve(next);
        Ok(&self.gram * &solved)
    }

    /// `E[k(c_j, s') | x]` for every row `x` of `queries` (at least as many columns as the
    /// kernel reads, all finite).
    pub fn expected(
        &self,
        queries: MatRef<'_, f64>,
        next: MatRef<'_, f64>,
    ) -> Result<Mat<f64>, LearnError> {
        self.check_next(next)?;
        if self.kernel.input_len() > queries.ncols() {
            return Err(LearnError::Shape {
                what: "model learner",
                detail: format!(
                    "kernel reads column {} of {}-column queries",
                    self.kernel.input_len() - 1,
                    queries.ncols()
                ),
            });
        }
        finite_rows("model learner", "query", queries)?;
        let q = self.kernel.features(queries);
        let cross = self
            .kernel
            .cross_features(q.as_ref(), self.features.as_ref());
        let solved = self.llt.solve(next);
        Ok(&cross * &solved)
    }

    fn check_next(&self, next: MatRef<'_, f64>) -> Result<(), LearnError> {
        if next.nrows() != self.len() {
            return Err(LearnError::Shape {
                what: "model learner",
                detail: format!(
                    "{} next-state rows for {} samples",
                    next.nrows(),
                    self.len()
                ),
            });
        }
        Ok(())
    }
}
