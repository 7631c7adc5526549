//! The linear part of eqs. 19-20: a plane fitted to the (weighted) data first, so the GP only
//! models what the plane leaves. With eq. 19's priors (`sigma_v` on the slopes, `sigma_b` on the
//! offset) and the GP's noise `lambda / w_i`, the plane is the posterior mean of Bayesian linear
//! regression: `(X^T W X + lambda diag(1/sigma_v^2 .., 1/sigma_b^2)) theta = X^T W y`. Periodic
//! dimensions get no slope, so the mean stays periodic; files from fits that gave them one
//! still load (the format is the same) and evaluate as written.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};

use crate::error::{finite_rows, finite_values, LearnError};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearPart {
    /// One slope per input dimension.
    pub slopes: Vec<f64>,
    pub offset: f64,
}

impl LinearPart {
    pub fn value(&self, x: &[f64]) -> f64 {
        self.offset + self.slopes.iter().zip(x).map(|(w, v)| w * v).sum::<f64>()
    }

    /// Fits the plane to rows `x` with targets `y`, weights `w` and noise `lambda`. The columns
    /// in `periodic` get no slope (0): a plane is not periodic, so a slope along an angle would
    /// make the mean jump by `slope * period` where the angle wraps.
    pub fn fit(
        x: MatRef<'_, f64>,
        y: &[f64],
        w: &[f64],
        lambda: f64,
        sigma_v: f64,
        sigma_b: f64,
        periodic: &[usize],
    ) -> Result<LinearPart, LearnError> {
        let (n, d) = (x.nrows(), x.ncols());
        if y.len() != n || w.len() != n {
            return Err(LearnError::Shape {
                what: "linear part",
                detail: format!("{n} rows, {} targets, {} weights", y.len(), w.len()),
            });
        }
        finite_rows("linear part", "input", x)?;
        finite_values("linear part", "target", y)?;
        finite_values("linear part", "weight", w)?;
        // The columns with a slope, then the offset.
        let sloped: Vec<usize> = (0..d).filter(|j| !periodic.contains(j)).collect();
        let k = sloped.len();
        let mut normal = Mat::<f64>::zeros(k + 1, k + 1);
        let mut rhs = Mat::<f64>::zeros(k + 1, 1);
        let column = |i: usize, a: usize| if a < k { x[(i, sloped[a])] } else { 1.0 };
        for i in 0..n {
            for a in 0..=k {
                let xa = column(i, a) * w[i];
                rhs[(a, 0)] += xa * y[i];
                for b in 0..=k {
                    normal[(a, b)] += xa * column(i, b);
                }
            }
        }
        for a in 0..k {
            normal[(a, a)] += lambda / (sigma_v * sigma_v);
        }
        normal[(k, k)] += lambda / (sigma_b * sigma_b);
        let llt = normal
            .llt(Side::Lower)
            .map_err(|_| LearnError::NotPositiveDefinite {
                what: "linear part",
                hint: "positive sigma_v, sigma_b and lambda",
            })?;
        let theta = llt.solve(&rhs);
        let mut slopes = vec![0.0; d];
        for (a, &j) in sloped.iter().enumerate() {
            slopes[j] = theta[(a, 0)];
        }
        Ok(LinearPart {
            slopes,
            offset: theta[(k, 0)],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_plane_and_follows_the_weights() {
        let x = Mat::from_fn(50, 2, |i, j| (i as f64 * 0.37 + j as f64 * 1.3).sin());
        let y: Vec<f64> = (0..50)
            .map(|i| 2.0 * x[(i, 0)] - 0.5 * x[(i, 1)] + 0.3)
            .collect();
        let w = vec![1.0; 50];
        let p = LinearPart::fit(x.as_ref(), &y, &w, 1e-9, 10.0, 10.0, &[]).expect("fits");
        assert!((p.slopes[0] - 2.0).abs() < 1e-6 && (p.slopes[1] + 0.5).abs() < 1e-6);
        assert!((p.offset - 0.3).abs() < 1e-6);
        // Zero weight on half the points, which lie on another plane: ignored.
        let mut y2 = y.clone();
        let mut w2 = w.clone();
        for i in 0..25 {
            y2[i] = 100.0;
            w2[i] = 0.0;
        }
        let p2 = LinearPart::fit(x.as_ref(), &y2, &w2, 1e-9, 10.0, 10.0, &[]).expect("fits");
        assert!((p2.slopes[0] - 2.0).abs() < 1e-5 && (p2.offset - 0.3).abs() < 1e-5);
    }
}
