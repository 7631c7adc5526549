//! Kernels over named input dimensions (section 3.3 and 4 of the paper): squared exponential
//! (eq. 15), periodic for angles (eq. 16), their product (eq. 17), and the tanh squashing of
//! position dimensions (eq. 18). The linear part of eqs. 19-20 is in `linear`.
//!
//! Every kernel here is `scale * exp(-||phi(x) - phi(y)||^2 / 2)` for a feature map `phi`: a
//! squared-exponential dimension contributes `squash(x) / bandwidth`, a periodic one
//! `(cos(2 pi x / p), sin(2 pi x / p)) / l` (because `4 sin^2(pi (x - y) / p)` is the squared
//! distance of those points on the unit circle). Gram matrices and policy evaluation work on
//! the features; `value` evaluates the paper's formulas directly and the tests compare the two.

use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

use crate::fastmath::exp_neg;

/// How one input dimension enters the kernel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum DimKind {
    /// eq. 15 on this dimension.
    SquaredExponential,
    /// eq. 16 with this period (2 pi for angles).
    Periodic { period: f64 },
}

/// One input dimension of a product kernel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelDim {
    pub name: String,
    /// Position of the dimension in the input vector.
    pub index: usize,
    pub kind: DimKind,
    /// `bw` of eq. 15, or `l` of eq. 16.
    pub bandwidth: f64,
    /// eq. 18: `t0 tanh(x / t0)` before the kernel, with this `t0`.
    pub squash: Option<f64>,
}

/// A product kernel (eq. 17) with one overall scale (`theta_0` of eq. 15 times `sigma^2` of
/// eq. 16: the product of per-dimension scales is one number).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Kernel {
    pub scale: f64,
    pub dims: Vec<KernelDim>,
}

/// eq. 18: keeps the slope 1 at zero and squashes into (-t0, t0).
pub fn squash(x: f64, t0: f64) -> f64 {
    t0 * (x / t0).tanh()
}

/// eq. 15 on one dimension: `scale exp(-(x - y)^2 / (2 bw^2))`.
pub fn squared_exponential(x: f64, y: f64, scale: f64, bandwidth: f64) -> f64 {
    scale * (-(x - y) * (x - y) / (2.0 * bandwidth * bandwidth)).exp()
}

/// eq. 16: `sigma^2 exp(-2 sin^2(pi |x - y| / p) / l^2)`.
pub fn periodic(x: f64, y: f64, scale: f64, l: f64, period: f64) -> f64 {
    let s = (std::f64::consts::PI * (x - y).abs() / period).sin();
    scale * (-2.0 * s * s / (l * l)).exp()
}

impl Kernel {
    /// Squared-exponential dimensions `names[i]` at index `i`, bandwidth 1, no squashing.
    pub fn squared_exponential(names: &[&str]) -> Kernel {
        Kernel {
            scale: 1.0,
            dims: names
                .iter()
                .enumerate()
                .map(|(index, name)| KernelDim {
                    name: name.to_string(),
                    index,
                    kind: DimKind::SquaredExponential,
                    bandwidth: 1.0,
                    squash: None,
                })
                .collect(),
        }
    }

    /// Length of the feature vector.
    pub fn feature_len(&self) -> usize {
        self.dims
            .iter()
            .map(|d| match d.kind {
                DimKind::SquaredExponential => 1,
                DimKind::Periodic { .. } => 2,
            })
            .sum()
    }

    /// The input indices of the periodic dimensions.
    pub fn periodic_indices(&self) -> Vec<usize> {
        self.dims
            .iter()
            .filter(|d| matches!(d.kind, DimKind::Periodic { .. }))
            .map(|d| d.index)
            .collect()
    }

    /// The largest input index the kernel reads, plus one.
    pub fn input_len(&self) -> usize {
        self.dims.iter().map(|d| d.index + 1).max().unwrap_or(0)
    }

    /// Writes the features of `x` into `out` (length `feature_len`).
    #[inline]
    pub fn features_into(&self, x: &[f64], out: &mut [f64]) {
        let mut k = 0;
        for d in &self.dims {
            let v = x[d.index];
            match d.kind {
                DimKind::SquaredExponential => {
                    let v = match d.squash {
                        Some(t0) => squash(v, t0),
                        None => v,
                    };
                    out[k] = v / d.bandwidth;
                    k += 1;
                }
                DimKind::Periodic { period } => {
                    let (s, c) = (std::f64::consts::TAU * v / period).sin_cos();
                    out[k] = c / d.bandwidth;
                    out[k + 1] = s / d.bandwidth;
                    k += 2;
                }
            }
        }
    }

    /// The features of every row of `points` (n x input) as an n x feature_len matrix.
    pub fn features(&self, points: MatRef<'_, f64>) -> Mat<f64> {
        let f = self.feature_len();
        let mut out = Mat::<f64>::zeros(points.nrows(), f);
        let mut row = vec![0.0; points.ncols()];
        let mut feat = vec![0.0; f];
        for i in 0..points.nrows() {
            for (j, r) in row.iter_mut().enumerate() {
                *r = points[(i, j)];
            }
            self.features_into(&row, &mut feat);
            for (j, v) in feat.iter().enumerate() {
                out[(i, j)] = *v;
            }
        }
        out
    }

    /// The kernel from the paper's formulas (eqs. 15-18), one dimension at a time.
    pub fn value(&self, x: &[f64], y: &[f64]) -> f64 {
        let mut k = self.scale;
        for d in &self.dims {
            let (a, b) = (x[d.index], y[d.index]);
            k *= match d.kind {
                DimKind::SquaredExponential => {
                    let (a, b) = match d.squash {
                        Some(t0) => (squash(a, t0), squash(b, t0)),
                        None => (a, b),
                    };
                    squared_exponential(a, b, 1.0, d.bandwidth)
                }
                DimKind::Periodic { period } => periodic(a, b, 1.0, d.bandwidth, period),
            };
        }
        k
    }

    /// The kernel between two feature vectors.
    #[inline(always)]
    pub fn from_features(&self, a: &[f64], b: &[f64]) -> f64 {
        let mut q = 0.0;
        for (x, y) in a.iter().zip(b) {
            q += (x - y) * (x - y);
        }
        self.scale * exp_neg(-0.5 * q)
    }

    /// `K[i][j] = k(a_i, b_j)` from feature matrices.
    pub fn cross_features(&self, a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
        let f = a.ncols();
        // Row-major copies so the inner loop runs over contiguous memory.
        let ar = row_major(a);
        let br = row_major(b);
        Mat::from_fn(a.nrows(), b.nrows(), |i, j| {
            self.from_features(&ar[i * f..(i + 1) * f], &br[j * f..(j + 1) * f])
        })
    }

    /// `K[i][j] = k(a_i, b_j)` for rows of inputs.
    pub fn cross(&self, a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
        let fa = self.features(a);
        let fb = self.features(b);
        self.cross_features(fa.as_ref(), fb.as_ref())
    }

    /// The Gram matrix of the rows of `points`.
    pub fn gram(&self, points: MatRef<'_, f64>) -> Mat<f64> {
        let f = self.features(points);
        let n = f.nrows();
        let k = f.ncols();
        let fr = row_major(f.as_ref());
        let mut g = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            g[(i, i)] = self.scale;
            for j in 0..i {
                let v = self.from_features(&fr[i * k..(i + 1) * k], &fr[j * k..(j + 1) * k]);
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
        }
        g
    }

    /// Sets every bandwidth to `factor` times the median distance between points along its
    /// dimension (after squashing; for periodic dimensions the chord `2 |sin(pi d / p)|`), over
    /// at most 400 evenly spaced rows. A dimension where all points agree keeps its bandwidth.
    pub fn set_median_bandwidths(&mut self, points: MatRef<'_, f64>, factor: f64) {
        let n = points.nrows();
        let step = n.div_ceil(400).max(1);
        let rows: Vec<usize> = (0..n).step_by(step).collect();
        for d in &mut self.dims {
            let values: Vec<f64> = rows
                .iter()
                .map(|&i| {
                    let v = points[(i, d.index)];
                    match (&d.kind, d.squash) {
                        (DimKind::SquaredExponential, Some(t0)) => squash(v, t0),
                        _ => v,
                    }
                })
                .collect();
            let mut distances = Vec::with_capacity(values.len() * values.len() / 2);
            for i in 0..values.len() {
                for j in 0..i {
                    let delta = values[i] - values[j];
                    distances.push(match d.kind {
                        DimKind::SquaredExponential => delta.abs(),
                        DimKind::Periodic { period } => {
                            2.0 * (std::f64::consts::PI * delta / period).sin().abs()
                        }
                    });
                }
            }
            if let Some(median) = median(&mut distances) {
                if median > 1e-12 {
                    d.bandwidth = factor * median;
                }
            }
        }
    }

    /// Checks the parameters: positive scale and bandwidths, positive periods and squash widths.
    pub fn check(&self) -> Result<(), String> {
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(format!("kernel scale must be positive, is {}", self.scale));
        }
        for d in &self.dims {
            if !(d.bandwidth.is_finite() && d.bandwidth > 0.0) {
                return Err(format!(
                    "{}: bandwidth must be positive, is {}",
                    d.name, d.bandwidth
                ));
            }
            if let DimKind::Periodic { period } = d.kind {
                if !(period.is_finite() && period > 0.0) {
                    return Err(format!("{}: period must be positive, is {period}", d.name));
                }
            }
            if let Some(t0) = d.squash {
                if !(t0.is_finite() && t0 > 0.0) {
                    return Err(format!(
                        "{}: squash width must be positive, is {t0}",
                        d.name
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The median of `values` (reordered), `None` when empty.
pub fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    Some(*m)
}

/// The rows of `m` one after another.
pub fn row_major(m: MatRef<'_, f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.nrows() * m.ncols());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out.push(m[(i, j)]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn robot_kernel() -> Kernel {
        let mut k = Kernel::squared_exponential(&["dx", "dy", "dtheta", "vx", "vy", "omega"]);
        k.scale = 1.7;
        k.dims[2].kind = DimKind::Periodic { period: 2.0 * PI };
        k.dims[2].bandwidth = 0.8;
        k.dims[0].squash = Some(0.5);
        k.dims[1].squash = Some(0.5);
        k.dims[0].bandwidth = 0.3;
        k.dims[3].bandwidth = 1.2;
        k
    }

    #[test]
    fn features_reproduce_the_papers_formulas() {
        let k = robot_kernel();
        let x = [0.3, -1.2, 2.9, 0.5, -0.1, 1.0];
        let y = [-0.2, 0.4, -3.0, 1.5, 0.3, -2.0];
        let mut fx = vec![0.0; k.feature_len()];
        let mut fy = vec![0.0; k.feature_len()];
        k.features_into(&x, &mut fx);
        k.features_into(&y, &mut fy);
        let direct = k.value(&x, &y);
        assert!((k.from_features(&fx, &fy) - direct).abs() < 1e-14 * direct.max(1e-300));
    }

    #[test]
    fn periodic_kernel_treats_theta_and_theta_plus_two_pi_alike() {
        let k = robot_kernel();
        let x = [0.1, 0.2, 0.7, 0.0, 0.0, 0.0];
        let mut y = x;
        y[2] += 2.0 * PI;
        assert!((k.value(&x, &y) - k.scale).abs() < 1e-12);
        let mut z = x;
        z[2] -= 4.0 * PI;
        let (mut a, mut b) = (vec![0.0; k.feature_len()], vec![0.0; k.feature_len()]);
        k.features_into(&x, &mut a);
        k.features_into(&z, &mut b);
        assert!((k.from_features(&a, &b) - k.scale).abs() < 1e-12);
        // ...while a half turn is far.
        let mut w = x;
        w[2] += PI;
        assert!(k.value(&x, &w) < 0.1 * k.scale);
    }

    #[test]
    fn squashing_keeps_slope_one_near_zero_and_bounds_far_away() {
        for t0 in [0.2, 1.0, 3.0] {
            let h = 1e-6;
            let slope = (squash(h, t0) - squash(-h, t0)) / (2.0 * h);
            assert!((slope - 1.0).abs() < 1e-9, "t0 {t0}: slope {slope}");
            assert!(squash(1e3, t0) <= t0 && squash(1e3, t0) > 0.999 * t0);
            assert!(squash(2.0 * t0, t0) < 0.97 * t0);
            assert!(squash(-1e3, t0) >= -t0);
        }
    }

    #[test]
    fn gram_is_symmetric_with_the_scale_on_the_diagonal() {
        let k = robot_kernel();
        let points = Mat::from_fn(30, 6, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.3 - 1.5);
        let g = k.gram(points.as_ref());
        let c = k.cross(points.as_ref(), points.as_ref());
        for i in 0..30 {
            assert_eq!(g[(i, i)], k.scale);
            for j in 0..30 {
                assert_eq!(g[(i, j)], g[(j, i)]);
                assert!((g[(i, j)] - c[(i, j)]).abs() < 1e-14);
                let row = |r: usize| (0..6).map(|d| points[(r, d)]).collect::<Vec<_>>();
                assert!((g[(i, j)] - k.value(&row(i), &row(j))).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn median_heuristic_sets_bandwidths_from_the_data() {
        let mut k = Kernel::squared_exponential(&["a", "b"]);
        let points = Mat::from_fn(101, 2, |i, j| if j == 0 { i as f64 } else { 5.0 });
        k.set_median_bandwidths(points.as_ref(), 1.0);
        // Distances 1..100 between 101 evenly spaced points: median about 29.
        assert!(
            (k.dims[0].bandwidth - 29.0).abs() < 2.0,
            "{}",
            k.dims[0].bandwidth
        );
        // A constant dimension keeps its bandwidth.
        assert_eq!(k.dims[1].bandwidth, 1.0);
    }
}
