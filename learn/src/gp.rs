//! The weighted GP of section 3.3: one output, cost-regularised weights (sample `i` has noise
//! `lambda / w_i`), an optional linear part (eqs. 19-20) under it.
//!
//! `mean(s) = plane(s) + k(s)^T A^-1 (y - plane)`, `var(s) = k(s, s) + lambda - k(s)^T A^-1 k(s)`
//! with `A = K + lambda W^-1`. The weights are scaled so the largest is 1: `lambda` is then the
//! noise of the best sample. Samples whose weight is below `MIN_RELATIVE_WEIGHT` of the largest
//! are left out (their noise would be infinite in the limit, and they only cost time).
//! Evaluation is in `gp_eval`.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};

use crate::error::{finite_rows, finite_values, LearnError};
use crate::kernel::Kernel;
use crate::linear::LinearPart;

/// Weights below this share of the largest count as zero.
pub const MIN_RELATIVE_WEIGHT: f64 = 1e-10;

/// Priors of the linear part (eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearPrior {
    pub sigma_v: f64,
    pub sigma_b: f64,
}

/// A fitted weighted GP, with what evaluation needs and nothing else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightedGp {
    pub kernel: Kernel,
    pub lambda: f64,
    pub linear: Option<LinearPart>,
    /// Support points in feature space (`Kernel::features_into`), feature after feature: the
    /// first feature of every point, then the second, ... (so evaluation loops over points run
    /// over contiguous memory and vectorise).
    pub support_features: Vec<f64>,
    pub support_len: usize,
    /// `A^-1 (y - plane(x))`.
    pub coefficients: Vec<f64>,
    /// The noise of each support point, `lambda / w_i`: the diagonal added to the kernel matrix
    /// in `A`.
    pub noise: Vec<f64>,
    /// The lower Cholesky factor of `A`, row `i` holding columns `0..=i`, rows one after another.
    /// Not written to policy files (three quarters of a policy's numbers, and it follows from
    /// the support and the noise): `restore_factor` rebuilds it after reading.
    #[serde(skip)]
    pub cholesky: Vec<f64>,
}

/// The most support points a GP read from a file may have.
pub const MAX_SUPPORT: usize = 5000;

/// The lower triangle of the factor, row after row.
fn packed_lower(l: MatRef<'_, f64>) -> Vec<f64> {
    let n = l.nrows();
    let mut packed = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        for j in 0..=i {
            packed.push(l[(i, j)]);
        }
    }
    packed
}

/// The inputs of one fit, kept together.
#[derive(Debug, Clone, Copy)]
pub struct GpData<'a> {
    /// n x input rows.
    pub inputs: MatRef<'a, f64>,
    pub targets: &'a [f64],
    pub weights: &'a [f64],
}

impl GpData<'_> {
    fn check(&self) -> Result<(), LearnError> {
        let n = self.inputs.nrows();
        if self.targets.len() != n || self.weights.len() != n {
            return Err(LearnError::Shape {
                what: "weighted GP",
                detail: format!(
                    "{n} inputs, {} targets, {} weights",
                    self.targets.len(),
                    self.weights.len()
                ),
            });
        }
        finite_rows("weighted GP", "input", self.inputs)?;
        finite_values("weighted GP", "target", self.targets)?;
        finite_values("weighted GP", "weight", self.weights)?;
        if let Some(i) = self.weights.iter().position(|w| *w < 0.0) {
            return Err(LearnError::Invalid {
                what: "weighted GP",
                detail: format!(
                    "weight {i} is {} (weights may not be negative)",
                    self.weights[i]
                ),
            });
        }
        Ok(())
    }

    /// Indices kept and their weights scaled to a maximum of 1.
    fn kept(&self) -> Result<(Vec<usize>, Vec<f64>), LearnError> {
        let largest = self.weights.iter().cloned().fold(0.0, f64::max);
        if largest <= 0.0 {
            return Err(LearnError::Invalid {
                what: "weighted GP",
                detail: "every weight is zero".into(),
            });
        }
        let kept: Vec<usize> = (0..self.weights.len())
            .filter(|&i| self.weights[i] >= MIN_RELATIVE_WEIGHT * largest)
            .collect();
        let scaled = kept.iter().map(|&i| self.weights[i] / largest).collect();
        Ok((kept, scaled))
    }
}

/// The factorised system of one fit, shared by the fit and the marginal likelihood.
struct Factorised {
    kept: Vec<usize>,
    noise: Vec<f64>,
    features: Mat<f64>,
    llt: faer::linalg::solvers::Llt<f64>,
    residual: Mat<f64>,
    linear: Option<LinearPart>,
}

fn factorise(
    kernel: &Kernel,
    data: GpData<'_>,
    lambda: f64,
    prior: Option<LinearPrior>,
) -> Result<Factorised, LearnError> {
    data.check()?;
    kernel.check().map_err(|detail| LearnError::Invalid {
        what: "weighted GP kernel",
        detail,
    })?;
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(LearnError::Invalid {
            what: "weighted GP",
            detail: format!("lambda must be positive, is {lambda}"),
        });
    }
    let (kept, w) = data.kept()?;
    let d = data.inputs.ncols();
    let x = Mat::from_fn(kept.len(), d, |i, j| data.inputs[(kept[i], j)]);
    let y: Vec<f64> = kept.iter().map(|&i| data.targets[i]).collect();
    let linear = match prior {
        Some(p) => Some(LinearPart::fit(
            x.as_ref(),
            &y,
            &w,
            lambda,
            p.sigma_v,
            p.sigma_b,
            &kernel.periodic_indices(),
        )?),
        None => None,
    };
    let features = kernel.features(x.as_ref());
    let mut a = kernel.cross_features(features.as_ref(), features.as_ref());
    let noise: Vec<f64> = w.iter().map(|wi| lambda / wi).collect();
    for (i, ni) in noise.iter().enumerate() {
        a[(i, i)] += ni;
    }
    let llt = a
        .llt(Side::Lower)
        .map_err(|_| LearnError::NotPositiveDefinite {
            what: "weighted GP",
            hint: "a larger lambda",
        })?;
    let residual = Mat::from_fn(kept.len(), 1, |i, _| {
        let row: Vec<f64> = (0..d).map(|j| x[(i, j)]).collect();
        y[i] - linear.as_ref().map(|l| l.value(&row)).unwrap_or(0.0)
    });
    Ok(Factorised {
        kept,
        noise,
        features,
        llt,
        residual,
        linear,
    })
}

impl WeightedGp {
    /// Fits the GP to the data with noise `lambda` and, if given, a linear part first.
    pub fn fit(
        kernel: &Kernel,
        data: GpData<'_>,
        lambda: f64,
        prior: Option<LinearPrior>,
    ) -> Result<WeightedGp, LearnError> {
        let f = factorise(kernel, data, lambda, prior)?;
        let n = f.kept.len();
        let coefficients = f.llt.solve(&f.residual);
        let cholesky = packed_lower(f.llt.L());
        Ok(WeightedGp {
            kernel: kernel.clone(),
            lambda,
            linear: f.linear,
            support_features: column_major(f.features.as_ref()),
            support_len: n,
            coefficients: (0..n).map(|i| coefficients[(i, 0)]).collect(),
            noise: f.noise,
            cholesky,
        })
    }

    /// Rebuilds the Cholesky factor of `A` from the support features and the noise, exactly
    /// as the fit made it (the same kernel evaluations in the same order).
    pub fn restore_factor(&mut self) -> Result<(), String> {
        self.check_support()?;
        let (n, f) = (self.support_len, self.kernel.feature_len());
        let features = Mat::from_fn(n, f, |i, j| self.support_features[j * n + i]);
        let mut a = self
            .kernel
            .cross_features(features.as_ref(), features.as_ref());
        for (i, ni) in self.noise.iter().enumerate() {
            a[(i, i)] += ni;
        }
        let llt = a
            .llt(Side::Lower)
            .map_err(|_| "the support's kernel matrix with its noise is not positive definite")?;
        self.cholesky = packed_lower(llt.L());
        Ok(())
    }

    /// The weighted log marginal likelihood `-1/2 r^T A^-1 r - 1/2 log|A| - n/2 log(2 pi)` of the
    /// residual `r` after the linear part.
    pub fn log_marginal_likelihood(
        kernel: &Kernel,
        data: GpData<'_>,
        lambda: f64,
        prior: Option<LinearPrior>,
    ) -> Result<f64, LearnError> {
        let f = factorise(kernel, data, lambda, prior)?;
        let n = f.kept.len();
        let alpha = f.llt.solve(&f.residual);
        let fit: f64 = (0..n).map(|i| f.residual[(i, 0)] * alpha[(i, 0)]).sum();
        let l = f.llt.L();
        let log_det: f64 = (0..n).map(|i| l[(i, i)].ln()).sum::<f64>() * 2.0;
        Ok(-0.5 * fit - 0.5 * log_det - 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln())
    }

    /// The kernel, the support's size (at most `MAX_SUPPORT`), its features and noise: what
    /// the factor is built from.
    fn check_support(&self) -> Result<(), String> {
        self.kernel.check()?;
        let (n, f) = (self.support_len, self.kernel.feature_len());
        if n > MAX_SUPPORT {
            // The factorisation grows with n^3: a file may not make a reader factor for hours.
            return Err(format!(
                "{n} support points (at most {MAX_SUPPORT} are read)"
            ));
        }
        if self.support_features.len() != n * f || self.noise.len() != n {
            return Err(format!(
                "{} support features and {} noise values for {n} points of {f} features",
                self.support_features.len(),
                self.noise.len()
            ));
        }
        let finite = self.support_features.iter().all(|v| v.is_finite());
        if !finite || self.noise.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err("a support feature is not finite or a noise value not positive".into());
        }
        Ok(())
    }

    /// Checks what a loaded GP must satisfy before evaluation (sizes, finite numbers).
    pub fn check(&self, input_len: usize) -> Result<(), String> {
        self.check_support()?;
        let n = self.support_len;
        if self.kernel.input_len() > input_len {
            return Err(format!(
                "kernel reads input {} of a {input_len}-dimensional state",
                self.kernel.input_len() - 1
            ));
        }
        if self.coefficients.len() != n {
            return Err(format!(
                "{} coefficients for {n} points",
                self.coefficients.len()
            ));
        }
        if self.cholesky.len() != n * (n + 1) / 2 {
            return Err(format!(
                "{} Cholesky entries for {n} points",
                self.cholesky.len()
            ));
        }
        if let Some(l) = &self.linear {
            if l.slopes.len() != input_len {
                return Err(format!("{} slopes for {input_len} inputs", l.slopes.len()));
            }
        }
        let mut numbers = self.coefficients.iter().chain(&self.cholesky);
        if numbers.any(|v| !v.is_finite()) || !self.lambda.is_finite() || self.lambda <= 0.0 {
            return Err("a number is not finite (or lambda not positive)".into());
        }
        let mut offset = 0;
        for i in 0..n {
            if self.cholesky[offset + i] <= 0.0 {
                return Err(format!("Cholesky diagonal {i} is not positive"));
            }
            offset += i + 1;
        }
        Ok(())
    }
}

/// The columns of `m` one after another.
fn column_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols());
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            out.push(m[(i, j)]);
        }
    }
    out
}

pub use crate::gp_compact::CompactFactor;
pub use crate::gp_eval::{dot, GpScratch};
