//! How a GP's noise `lambda` (and optionally its scale) is set at each iteration: fixed,
//! scheduled, or chosen by the weighted marginal likelihood inside bounds. The bounds are the
//! guard against what the paper saw (scales and bandwidths running away, lambda never falling):
//! bandwidths are not optimised at all (the median heuristic sets them), and lambda and scale
//! move only inside the intervals given.

use serde::{Deserialize, Serialize};

use crate::error::LearnError;
use crate::gp::{GpData, LinearPrior, WeightedGp};
use crate::kernel::Kernel;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum LambdaRule {
    Fixed(f64),
    /// `max(start * factor^iteration, min)`.
    Schedule {
        start: f64,
        factor: f64,
        min: f64,
    },
    /// The weighted marginal likelihood's maximum over `[min, max]` (golden section on log lambda).
    MarginalLikelihood {
        min: f64,
        max: f64,
    },
}

/// Golden-section search for the maximum of `f` over `[lo, hi]` in `log` space.
pub fn maximise_log(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, steps: usize) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo.ln(), hi.ln());
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c.exp()), f(d.exp()));
    for _ in 0..steps {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c.exp());
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d.exp());
        }
    }
    ((a + b) / 2.0).exp()
}

/// The lambda for this iteration (and, with `scale_bounds`, the kernel scale it was chosen with).
pub fn choose(
    rule: &LambdaRule,
    iteration: u32,
    kernel: &mut Kernel,
    scale_bounds: Option<(f64, f64)>,
    data: GpData<'_>,
    prior: Option<LinearPrior>,
) -> Result<f64, LearnError> {
    if let Some((lo, hi)) = scale_bounds {
        // A bound of 0 or below has no logarithm, and the search would set the scale to NaN.
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi) {
            return Err(LearnError::Invalid {
                what: "scale_bounds",
                detail: format!("({lo}, {hi}) must be finite with 0 < lower <= upper"),
            });
        }
    }
    let lambda = match rule {
        LambdaRule::Fixed(l) => *l,
        LambdaRule::Schedule { start, factor, min } => {
            (start * factor.powi(iteration as i32)).max(*min)
        }
        LambdaRule::MarginalLikelihood { min, max } => {
            if !(*min > 0.0 && min < max && max.is_finite()) {
                return Err(LearnError::Invalid {
                    what: "lambda bounds",
                    detail: format!("[{min}, {max}] is not a positive interval"),
                });
            }
            let likelihood = |kernel: &Kernel, l: f64| {
                WeightedGp::log_marginal_likelihood(kernel, data, l, prior)
                    .unwrap_or(f64::NEG_INFINITY)
            };
            let mut lambda = maximise_log(|l| likelihood(kernel, l), *min, *max, 40);
            if let Some((lo, hi)) = scale_bounds {
                // Two rounds of coordinate ascent, scale then lambda, both inside their bounds.
                for _ in 0..2 {
                    let mut trial = kernel.clone();
                    let scale = maximise_log(
                        |s| {
                            trial.scale = s;
                            likelihood(&trial, lambda)
                        },
                        lo,
                        hi,
                        40,
                    );
                    kernel.scale = scale;
                    lambda = maximise_log(|l| likelihood(kernel, l), *min, *max, 40);
                }
            }
            lambda
        }
    };
    if !(lambda.is_finite() && lambda > 0.0) {
        return Err(LearnError::Invalid {
            what: "lambda rule",
            detail: format!("gave lambda {lambda}"),
        });
    }
    Ok(lambda)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_maximum_in_log_space() {
        let best = maximise_log(|x| -(x.ln() - 0.5f64.ln()).powi(2), 1e-4, 1e3, 60);
        assert!((best - 0.5).abs() < 1e-6, "{best}");
    }

    #[test]
    fn schedules_fall_to_their_floor() {
        let rule = LambdaRule::Schedule {
            start: 1.0,
            factor: 0.5,
            min: 0.1,
        };
        let mut k = Kernel::squared_exponential(&["x"]);
        let x = faer::Mat::from_fn(3, 1, |i, _| i as f64);
        let data = GpData {
            inputs: x.as_ref(),
            targets: &[0.0, 1.0, 0.0],
            weights: &[1.0, 1.0, 1.0],
        };
        let at = |i, k: &mut Kernel| choose(&rule, i, k, None, data, None).expect("lambda");
        assert_eq!(at(0, &mut k), 1.0);
        assert_eq!(at(2, &mut k), 0.25);
        assert_eq!(at(10, &mut k), 0.1);
    }

    #[test]
    fn marginal_likelihood_finds_the_noise_level_and_stays_in_bounds() {
        // y = sin(x) + noise of deviation 0.1: the likelihood should pick lambda near 0.01.
        let n = 120;
        let x = faer::Mat::from_fn(n, 1, |i, _| i as f64 * 0.05);
        let noise = |i: usize| (((i * 7919) % 1000) as f64 / 1000.0 - 0.5) * 0.1 * 12f64.sqrt();
        let y: Vec<f64> = (0..n).map(|i| (i as f64 * 0.05).sin() + noise(i)).collect();
        let w = vec![1.0; n];
        let data = GpData {
            inputs: x.as_ref(),
            targets: &y,
            weights: &w,
        };
        let mut k = Kernel::squared_exponential(&["x"]);
        let rule = LambdaRule::MarginalLikelihood {
            min: 1e-5,
            max: 10.0,
        };
        let lambda = choose(&rule, 0, &mut k, Some((0.1, 10.0)), data, None).expect("lambda");
        assert!(lambda > 0.003 && lambda < 0.03, "lambda {lambda}");
        assert!(k.scale >= 0.1 && k.scale <= 10.0);
        // Bounds hold even when the data push past them.
        let tight = LambdaRule::MarginalLikelihood { min: 0.5, max: 1.0 };
        let lambda = choose(&tight, 0, &mut k, None, data, None).expect("lambda");
        assert!((0.5..=1.0).contains(&lambda));
    }

    #[test]
    fn scale_bounds_must_be_finite_and_ordered_above_zero() {
        let x = faer::Mat::from_fn(20, 1, |i, _| i as f64 * 0.1);
        let y: Vec<f64> = (0..20).map(|i| (i as f64 * 0.1).sin()).collect();
        let w = vec![1.0; 20];
        let data = GpData {
            inputs: x.as_ref(),
            targets: &y,
            weights: &w,
        };
        let rule = LambdaRule::MarginalLikelihood {
            min: 1e-4,
            max: 1.0,
        };
        for bounds in [
            (0.0, 1.0),
            (-1.0, 1.0),
            (1.0, 0.1),
            (f64::NAN, 1.0),
            (1e-3, f64::INFINITY),
        ] {
            let mut k = Kernel::squared_exponential(&["x"]);
            let result = choose(&rule, 0, &mut k, Some(bounds), data, None);
            let text = match result {
                Err(e) => e.to_string(),
                Ok(l) => panic!("{bounds:?} taken: lambda {l}, scale {}", k.scale),
            };
            let shown = format!("({}, {})", bounds.0, bounds.1);
            assert!(
                text.contains("scale_bounds") && text.contains(&shown),
                "{text}"
            );
        }
        // Equal bounds fix the scale.
        let mut k = Kernel::squared_exponential(&["x"]);
        choose(&rule, 0, &mut k, Some((0.5, 0.5)), data, None).expect("lambda");
        assert_eq!(k.scale, 0.5);
    }
}
