//! Evaluating a fitted weighted GP at a state: the predictive mean and variance of `gp`, without
//! allocating. The input is checked first: a non-finite one would give a NaN mean with the
//! variance clamped to exactly `lambda` (a confident-looking answer), a short one a panic.

use crate::error::LearnError;
use crate::fastmath::exp_neg;
use crate::gp::WeightedGp;

/// Buffers of one evaluation.
#[derive(Debug, Clone)]
pub struct GpScratch {
    features: Vec<f64>,
    pub(crate) k: Vec<f64>,
    v: Vec<f64>,
}

impl WeightedGp {
    /// Buffers for evaluation without allocating.
    pub fn scratch(&self) -> GpScratch {
        GpScratch {
            features: vec![0.0; self.kernel.feature_len()],
            k: vec![0.0; self.support_len],
            v: vec![0.0; self.support_len],
        }
    }

    /// How many inputs evaluation reads: the kernel's and the linear part's.
    pub fn input_len(&self) -> usize {
        let slopes = self.linear.as_ref().map_or(0, |l| l.slopes.len());
        self.kernel.input_len().max(slopes)
    }

    /// `x` long enough and finite where it is read, `scratch` made for this GP.
    fn check_query(&self, x: &[f64], scratch: &GpScratch) -> Result<(), LearnError> {
        let needed = self.input_len();
        if x.len() < needed {
            return Err(LearnError::Shape {
                what: "GP evaluation",
                detail: format!("{} inputs, the GP reads {needed}", x.len()),
            });
        }
        if let Some(i) = x[..needed].iter().position(|v| !v.is_finite()) {
            return Err(LearnError::Invalid {
                what: "GP evaluation",
                detail: format!("input {i} is {}", x[i]),
            });
        }
        let n = self.support_len;
        let f = self.kernel.feature_len();
        if scratch.features.len() != f || scratch.k.len() != n || scratch.v.len() != n {
            return Err(LearnError::Shape {
                what: "GP evaluation",
                detail: format!(
                    "scratch for {} features and {} points, the GP has {f} and {n}",
                    scratch.features.len(),
                    scratch.k.len()
                ),
            });
        }
        Ok(())
    }

    pub(crate) fn kernel_vector(&self, x: &[f64], scratch: &mut GpScratch) {
        let n = self.support_len;
        self.kernel.features_into(x, &mut scratch.features);
        let k = &mut scratch.k[..n];
        k.fill(0.0);
        for (f, &value) in scratch.features.iter().enumerate() {
            let column = &self.support_features[f * n..(f + 1) * n];
            for (ki, si) in k.iter_mut().zip(column) {
                let d = value - si;
                *ki += d * d;
            }
        }
        let scale = self.kernel.scale;
        for ki in k.iter_mut() {
            *ki = scale * exp_neg(-0.5 * *ki);
        }
    }

    /// The predictive mean at `x` (the kernel vector is left in `scratch.k`).
    pub fn mean(&self, x: &[f64], scratch: &mut GpScratch) -> Result<f64, LearnError> {
        self.check_query(x, scratch)?;
        self.kernel_vector(x, scratch);
        let plane = self.linear.as_ref().map(|l| l.value(x)).unwrap_or(0.0);
        Ok(plane + dot(&scratch.k, &self.coefficients))
    }

    /// The predictive mean and variance (including the noise `lambda`) at `x`.
    pub fn mean_and_variance(
        &self,
        x: &[f64],
        scratch: &mut GpScratch,
    ) -> Result<(f64, f64), LearnError> {
        let mean = self.mean(x, scratch)?;
        // v = L^-1 k by forward substitution over the packed rows.
        let mut offset = 0;
        for i in 0..self.support_len {
            let row = &self.cholesky[offset..offset + i + 1];
            let partial = dot(&row[..i], &scratch.v[..i]);
            scratch.v[i] = (scratch.k[i] - partial) / row[i];
            offset += i + 1;
        }
        let explained = dot(&scratch.v, &scratch.v);
        let variance = (self.kernel.scale + self.lambda - explained).max(self.lambda);
        Ok((mean, variance))
    }
}

/// A dot product with four accumulators, so the compiler can keep several lanes busy.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let chunks = n / 4;
    for c in 0..chunks {
        let i = c * 4;
        acc[0] += a[i] * b[i];
        acc[1] += a[i + 1] * b[i + 1];
        acc[2] += a[i + 2] * b[i + 2];
        acc[3] += a[i + 3] * b[i + 3];
    }
    let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for i in chunks * 4..n {
        sum += a[i] * b[i];
    }
    sum
}
