//! The weighted GP against a direct dense computation, and its use of the weights.

use faer::linalg::solvers::DenseSolveCore;
use faer::Mat;
use learn::{DimKind, GpData, Kernel, LinearPrior, WeightedGp};

fn kernel() -> Kernel {
    let mut k = Kernel::squared_exponential(&["dx", "dy", "dtheta"]);
    k.scale = 0.8;
    k.dims[0].bandwidth = 0.7;
    k.dims[1].bandwidth = 1.3;
    k.dims[1].squash = Some(1.5);
    k.dims[2].kind = DimKind::Periodic {
        period: std::f64::consts::TAU,
    };
    k.dims[2].bandwidth = 0.9;
    k
}

fn data(n: usize) -> (Mat<f64>, Vec<f64>, Vec<f64>) {
    let x = Mat::from_fn(n, 3, |i, j| {
        ((i * 13 + j * 7) % 17) as f64 * 0.23 - 1.9 + 0.01 * j as f64
    });
    let y = (0..n)
        .map(|i| (x[(i, 0)] * 1.3).sin() + 0.4 * x[(i, 1)] - 0.2 * x[(i, 2)].cos())
        .collect();
    let w = (0..n)
        .map(|i| 0.05 + ((i * 31) % 10) as f64 / 10.0)
        .collect();
    (x, y, w)
}

#[test]
fn mean_and_variance_equal_a_dense_computation_with_an_explicit_inverse() {
    let (x, y, w) = data(40);
    let k = kernel();
    let lambda = 0.05;
    for prior in [
        None,
        Some(LinearPrior {
            sigma_v: 2.0,
            sigma_b: 3.0,
        }),
    ] {
        let gp = WeightedGp::fit(
            &k,
            GpData {
                inputs: x.as_ref(),
                targets: &y,
                weights: &w,
            },
            lambda,
            prior,
        )
        .expect("fits");
        let largest = w.iter().cloned().fold(0.0, f64::max);
        let mut a = Mat::from_fn(40, 40, |i, j| {
            let xi: Vec<f64> = (0..3).map(|d| x[(i, d)]).collect();
            let xj: Vec<f64> = (0..3).map(|d| x[(j, d)]).collect();
            k.value(&xi, &xj)
        });
        for i in 0..40 {
            a[(i, i)] += lambda / (w[i] / largest);
        }
        let inverse = a.partial_piv_lu().inverse();
        let row = |i: usize| (0..3).map(|d| x[(i, d)]).collect::<Vec<f64>>();
        let plane = |s: &[f64]| gp.linear.as_ref().map(|l| l.value(s)).unwrap_or(0.0);
        let residual: Vec<f64> = (0..40).map(|i| y[i] - plane(&row(i))).collect();
        let mut scratch = gp.scratch();
        for q in 0..15 {
            let s = [q as f64 * 0.3 - 2.0, 1.0 - q as f64 * 0.17, q as f64 * 0.5];
            let ks: Vec<f64> = (0..40).map(|i| k.value(&s, &row(i))).collect();
            let mut mean = plane(&s);
            let mut quad = 0.0;
            for i in 0..40 {
                for j in 0..40 {
                    mean += ks[i] * inverse[(i, j)] * residual[j];
                    quad += ks[i] * inverse[(i, j)] * ks[j];
                }
            }
            let variance = k.scale + lambda - quad;
            let (m, v) = gp.mean_and_variance(&s, &mut scratch).expect("finite");
            assert!((m - mean).abs() < 1e-9, "mean {m} vs {mean}");
            assert!((v - variance).abs() < 1e-9, "variance {v} vs {variance}");
            assert!((gp.mean(&s, &mut scratch).expect("finite") - m).abs() < 1e-15);
        }
    }
}

#[test]
fn a_weighted_gp_follows_high_weight_samples_and_ignores_zero_weight_ones() {
    // 1-D: the good samples lie on sin(x); a second set at the same places says -3 with
    // weight zero, and a third says +2 with a tiny weight.
    let n = 60;
    let x = Mat::from_fn(n, 1, |i, _| (i % 20) as f64 * 0.3 - 3.0);
    let mut y = Vec::new();
    let mut w = Vec::new();
    for i in 0..n {
        let xi = x[(i, 0)];
        match i / 20 {
            0 => {
                y.push(xi.sin());
                w.push(1.0);
            }
            1 => {
                y.push(-3.0);
                w.push(0.0);
            }
            _ => {
                y.push(2.0);
                w.push(1e-4);
            }
        }
    }
    let mut k = Kernel::squared_exponential(&["x"]);
    k.dims[0].bandwidth = 0.5;
    let gp = WeightedGp::fit(
        &k,
        GpData {
            inputs: x.as_ref(),
            targets: &y,
            weights: &w,
        },
        0.01,
        None,
    )
    .expect("fits");
    assert_eq!(gp.support_len, 40, "zero-weight samples are left out");
    let mut scratch = gp.scratch();
    for q in 0..25 {
        let s = q as f64 * 0.2 - 2.5;
        let m = gp.mean(&[s], &mut scratch).expect("finite");
        assert!((m - s.sin()).abs() < 0.05, "at {s}: {m} vs {}", s.sin());
    }
    // Giving the +2 samples the same weight pulls the mean half-way.
    let w_equal: Vec<f64> = w.iter().map(|&v| if v > 0.0 { 1.0 } else { 0.0 }).collect();
    let equal = WeightedGp::fit(
        &k,
        GpData {
            inputs: x.as_ref(),
            targets: &y,
            weights: &w_equal,
        },
        0.01,
        None,
    )
    .expect("fits");
    let mut scratch = equal.scratch();
    let m = equal.mean(&[0.0], &mut scratch).expect("finite");
    assert!((m - 1.0).abs() < 0.1, "equal weights: {m}");
    // And the variance is lowest where the data are.
    let (_, near) = gp
        .mean_and_variance(&[0.0], &mut gp.scratch())
        .expect("finite");
    let (_, far) = gp
        .mean_and_variance(&[8.0], &mut gp.scratch())
        .expect("finite");
    assert!(near < 0.05 && far > 0.9, "near {near}, far {far}");
}

#[test]
fn bad_fits_are_errors_not_panics() {
    let (x, y, w) = data(10);
    let k = kernel();
    let fit = |y: &[f64], w: &[f64], lambda: f64| {
        WeightedGp::fit(
            &k,
            GpData {
                inputs: x.as_ref(),
                targets: y,
                weights: w,
            },
            lambda,
            None,
        )
    };
    assert!(fit(&y, &w[..9], 0.1).is_err());
    assert!(fit(&y, &[0.0; 10], 0.1).is_err());
    assert!(fit(&y, &w, 0.0).is_err());
    let mut bad = w.clone();
    bad[3] = f64::NAN;
    assert!(fit(&y, &bad, 0.1).is_err());
    let mut y_bad = y.clone();
    y_bad[0] = f64::INFINITY;
    assert!(fit(&y_bad, &w, 0.1).is_err());
}
