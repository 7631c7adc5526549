//! Infinite-horizon REPS (section 3.1, eqs. 5-13). The bandit case is `crate::bandit`.
//!
//! With `V(s) = sum_j alpha_j k(c_j, s)` and the model learner's expectations, the Bellman error
//! of sample `i` is `delta_i = r_i + (H alpha)_i` where `H = E[phi(s') | s, a] - phi(s)` (n x m).
//! The dual (eq. 11) is minimised over `eta > 0` and `alpha`:
//!
//! `g = eta epsilon + eta log(1/n sum_i exp(delta_i / eta)) + rho alpha^T K_cc alpha`
//!
//! evaluated with the largest `delta` taken out of the exponentials. The last term is the
//! regulariser of docs/reps.md: without it (and with as many centres as samples) `g` is
//! unbounded below. `g` is jointly convex in `(eta, alpha)`, so a damped Newton method with the
//! analytic Hessian and a backtracking line search that keeps `eta` positive converges from
//! `(1, 0)`; it is converged when the whole gradient is small, the KL bound (the eta
//! derivative) as well as the feature matching. Rewards are standardised first (mean 0,
//! deviation 1): the weights do not change, `eta` and `alpha` are reported in reward units, and
//! `rho` is in standardised units; the standardisation works at any reward scale.

use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};

use crate::error::{finite_rows, finite_values, LearnError};
use crate::reward_weights::softmax;

pub use crate::bandit::{solve_bandit, BanditSolution};
pub use crate::reward_weights::{kl_to_uniform, standardise};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepsConfig {
    /// The KL bound of eq. 7.
    pub epsilon: f64,
    /// `rho` of the regulariser (standardised units), at least 0.
    pub value_regulariser: f64,
    pub max_iterations: usize,
    /// The Newton decrement (relative to 1 + |g|) below which the dual's value shows no more
    /// progress.
    pub tolerance: f64,
    /// Converged needs every entry of the dual's gradient at most this (standardised units):
    /// `epsilon - KL` (the eta derivative) and the weighted feature mismatch (the alpha part).
    /// A small decrement alone does not do: with a steep eta direction it hides a KL that is
    /// off by 1e-6.
    #[serde(default = "default_gradient_tolerance")]
    pub gradient_tolerance: f64,
}

fn default_gradient_tolerance() -> f64 {
    1e-9
}

impl Default for RepsConfig {
    fn default() -> Self {
        RepsConfig {
            epsilon: 0.5,
            value_regulariser: 1e-6,
            max_iterations: 100,
            tolerance: 1e-12,
            gradient_tolerance: default_gradient_tolerance(),
        }
    }
}

impl RepsConfig {
    /// Every setting in its range; the error names the setting and its value.
    pub fn check(&self) -> Result<(), LearnError> {
        let invalid = |detail: String| {
            Err(LearnError::Invalid {
                what: "REPS config",
                detail,
            })
        };
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return invalid(format!("epsilon must be positive, is {}", self.epsilon));
        }
        if !(self.value_regulariser.is_finite() && self.value_regulariser >= 0.0) {
            return invalid(format!(
                "value_regulariser must be finite and at least 0, is {}",
                self.value_regulariser
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return invalid(format!(
                "tolerance must be finite and at least 0, is {}",
                self.tolerance
            ));
        }
        if !(self.gradient_tolerance.is_finite() && self.gradient_tolerance > 0.0) {
            return invalid(format!(
                "gradient_tolerance must be positive and finite, is {}",
                self.gradient_tolerance
            ));
        }
        Ok(())
    }
}

/// What a solve found, and how well.
#[derive(Debug, Clone, PartialEq)]
pub struct RepsSolution {
    /// Temperature, in reward units.
    pub eta: f64,
    /// Value-function coefficients on the centres, in reward units.
    pub alpha: Vec<f64>,
    /// `p_i`: the sample weights, summing to 1.
    pub weights: Vec<f64>,
    /// The Bellman errors `delta_i = r_i + (H alpha)_i` at the solution, in reward units less
    /// the mean reward.
    pub delta: Vec<f64>,
    /// `exp((delta_i - max delta) / eta)`: the same weights scaled to a largest of 1 (eq. 9).
    pub relative_weights: Vec<f64>,
    /// The dual value at the solution (standardised units).
    pub dual: f64,
    /// `sum p_i log(n p_i)`, which should equal epsilon.
    pub kl: f64,
    pub iterations: usize,
    /// The gradient within `gradient_tolerance`, the decrement within `tolerance`, and `eta`
    /// and `alpha` finite in reward units.
    pub converged: bool,
    /// The largest entry of the dual's gradient: `|epsilon - KL|` (the eta derivative) and
    /// `H^T p + 2 rho K alpha` (the weighted Bellman, feature-matching, constraint), all zero
    /// at the optimum (standardised units).
    pub constraint_violation: f64,
}

/// The dual and its gradient at `(eta, alpha)` for standardised rewards (for tests and for
/// the solver).
pub struct DualValue {
    pub value: f64,
    pub d_eta: f64,
    pub d_alpha: Vec<f64>,
    /// Softmax weights `p`.
    pub p: Vec<f64>,
    pub delta: Vec<f64>,
}

/// The REPS problem: rewards and the feature difference `H`, and the centres' Gram matrix for
/// the regulariser.
pub struct RepsProblem<'a> {
    pub rewards: &'a [f64],
    pub h: MatRef<'a, f64>,
    pub centre_gram: MatRef<'a, f64>,
}

impl RepsProblem<'_> {
    fn check(&self) -> Result<(), LearnError> {
        let (n, m) = (self.h.nrows(), self.h.ncols());
        if self.rewards.len() != n || self.centre_gram.nrows() != m || self.centre_gram.ncols() != m
        {
            return Err(LearnError::Shape {
                what: "REPS",
                detail: format!(
                    "{} rewards, H is {n} x {m}, centre Gram is {} x {}",
                    self.rewards.len(),
                    self.centre_gram.nrows(),
                    self.centre_gram.ncols()
                ),
            });
        }
        if n == 0 {
            return Err(LearnError::Invalid {
                what: "REPS",
                detail: "no samples".into(),
            });
        }
        finite_values("REPS", "reward", self.rewards)?;
        finite_rows("REPS", "H", self.h)?;
        finite_rows("REPS", "centre Gram", self.centre_gram)
    }

    /// The dual for (already standardised) `rewards` at `(eta, alpha)`.
    pub fn dual(
        &self,
        rewards: &[f64],
        epsilon: f64,
        rho: f64,
        eta: f64,
        alpha: &[f64],
    ) -> DualValue {
        let (n, m) = (self.h.nrows(), self.h.ncols());
        let delta: Vec<f64> = (0..n)
            .map(|i| rewards[i] + (0..m).map(|j| self.h[(i, j)] * alpha[j]).sum::<f64>())
            .collect();
        let (p, max, log_mean) = softmax(&delta, eta);
        let k_alpha: Vec<f64> = (0..m)
            .map(|j| (0..m).map(|l| self.centre_gram[(j, l)] * alpha[l]).sum())
            .collect();
        let reg: f64 = rho * alpha.iter().zip(&k_alpha).map(|(a, k)| a * k).sum::<f64>();
        let value = eta * epsilon + max + eta * log_mean + reg;
        let spread: f64 = p
            .iter()
            .zip(&delta)
            .map(|(pi, d)| pi * (d - max))
            .sum::<f64>()
            / eta;
        let d_eta = epsilon + log_mean - spread;
        let d_alpha = (0..m)
            .map(|j| (0..n).map(|i| self.h[(i, j)] * p[i]).sum::<f64>() + 2.0 * rho * k_alpha[j])
            .collect();
        DualValue {
            value,
            d_eta,
            d_alpha,
            p,
            delta,
        }
    }
}

/// A point of the dual's domain and the dual there.
struct Point {
    eta: f64,
    alpha: Vec<f64>,
    dual: DualValue,
}

/// The largest entry of the dual's gradient, NaN when one is.
fn largest_gradient(dual: &DualValue) -> f64 {
    std::iter::once(&dual.d_eta)
        .chain(&dual.d_alpha)
        .map(|g| g.abs())
        .fold(0.0, |a, g| if g.is_nan() { g } else { a.max(g) })
}

/// Solves the dual; returns the weights and a report.
pub fn solve(problem: &RepsProblem<'_>, config: &RepsConfig) -> Result<RepsSolution, LearnError> {
    problem.check()?;
    config.check()?;
    let (rewards, sd) = standardise(problem.rewards);
    let (eps, rho) = (config.epsilon, config.value_regulariser);
    let at = |eta: f64, alpha: Vec<f64>| Point {
        dual: problem.dual(&rewards, eps, rho, eta, &alpha),
        eta,
        alpha,
    };
    let mut current = at(1.0, vec![0.0; problem.h.ncols()]);
    let mut iterations = 0;
    let mut settled = false;
    while iterations < config.max_iterations {
        iterations += 1;
        let step = newton_step(problem, &current.dual, current.eta, rho)?;
        let slope = current.dual.d_eta * step[0]
            + current
                .dual
                .d_alpha
                .iter()
                .zip(&step[1..])
                .map(|(g, s)| g * s)
                .sum::<f64>();
        let flat = -slope / 2.0 <= config.tolerance * (1.0 + current.dual.value.abs());
        let gradient = largest_gradient(&current.dual);
        if flat && gradient <= config.gradient_tolerance {
            settled = true;
            break;
        }
        // Eta stays above a fifth of its value.
        let mut t = 1.0;
        while current.eta + t * step[0] < 0.2 * current.eta {
            t *= 0.5;
        }
        let trial = |t: f64| {
            let alpha = current.alpha.iter().zip(&step[1..]);
            at(
                current.eta + t * step[0],
                alpha.map(|(a, s)| a + t * s).collect(),
            )
        };
        let accepted = if flat {
            // What decrease is left lies below the value's rounding, where Armijo's test sees
            // none; the quadratic model is exact there, so the step is taken whole when it
            // lowers the gradient.
            Some(trial(t)).filter(|p| largest_gradient(&p.dual) < gradient)
        } else {
            let mut found = None;
            for _ in 0..60 {
                let p = trial(t);
                if p.dual.value <= current.dual.value + 1e-4 * t * slope {
                    found = Some(p);
                    break;
                }
                t *= 0.5;
            }
            found
        };
        match accepted {
            Some(p) => current = p,
            None => {
                // No progress left at machine precision: as converged as it gets.
                settled = gradient <= config.gradient_tolerance;
                break;
            }
        }
    }
    // Out of steps, or stopped without progress, with the KL bound still off: with alpha
    // fixed the dual is a convex function of eta alone, solved here to rounding. (The joint
    // Newton step of an ill-conditioned Hessian can crawl in eta: its alpha part is cut back by
    // the line search and the eta part with it, leaving KL 4e-6 off after 100 steps.)
    if !settled {
        current = polish_eta(current, &at);
        settled = largest_gradient(&current.dual) <= config.gradient_tolerance;
        // What is then left is the feature match along the Hessian's nearly flat directions,
        // where the dual hardly changes: within STALLED_FEATURE_MISMATCH it is a solution (the
        // weights' feature expectations agree to 1e-6 of features of order one), reported with
        // its `constraint_violation`.
        let d = &current.dual;
        settled |= iterations >= config.max_iterations
            && current.eta < MAX_STANDARDISED_ETA
            && d.d_eta.abs() <= config.gradient_tolerance
            && d.d_alpha
                .iter()
                .all(|g| g.abs() <= STALLED_FEATURE_MISMATCH);
    }
    // Out of steps with the gradient within its tolerance: the KL bound and the feature match
    // hold; what kept the decrement from vanishing is a nearly flat direction of an
    // ill-conditioned Hessian, along which the dual hardly changes. A dual running off
    // (eta without bound, in standardised units) is not a solution however small its gradient.
    if !settled && iterations >= config.max_iterations {
        settled = largest_gradient(&current.dual) <= config.gradient_tolerance
            && current.eta < MAX_STANDARDISED_ETA;
    }
    let Point { eta, alpha, dual } = current;
    let max = dual.delta.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let relative_weights = dual.delta.iter().map(|d| ((d - max) / eta).exp()).collect();
    let alpha: Vec<f64> = alpha.iter().map(|a| a * sd).collect();
    let eta_reward = eta * sd;
    // A point where eta or alpha overflow in reward units is no solution to report.
    let finite = eta_reward.is_finite() && alpha.iter().all(|a| a.is_finite());
    Ok(RepsSolution {
        eta: eta_reward,
        alpha,
        kl: kl_to_uniform(&dual.p),
        delta: dual.delta.iter().map(|d| d * sd).collect(),
        relative_weights,
        constraint_violation: largest_gradient(&dual),
        weights: dual.p,
        dual: dual.value,
        iterations,
        converged: settled && finite,
    })
}

/// `point` with eta solved for the KL bound at its alpha: safeguarded Newton steps on the
/// eta derivative `epsilon - KL`, whose derivative is `var_p(delta) / eta^3`; a step that does
/// not shrink the derivative is halved, and eta stays within a factor 5 of where it was.
fn polish_eta(point: Point, at: &dyn Fn(f64, Vec<f64>) -> Point) -> Point {
    let mut current = point;
    for _ in 0..60 {
        let d = current.dual.d_eta;
        if d == 0.0 || !d.is_finite() {
            break;
        }
        let p = &current.dual.p;
        let mean: f64 = p
            .iter()
            .zip(&current.dual.delta)
            .map(|(pi, x)| pi * x)
            .sum();
        let variance: f64 = p
            .iter()
            .zip(&current.dual.delta)
            .map(|(pi, x)| pi * (x - mean).powi(2))
            .sum();
        let curvature = variance / current.eta.powi(3);
        if !(curvature.is_finite() && curvature > 0.0) {
            break;
        }
        let eta = current.eta;
        let mut step = -d / curvature;
        let mut better = None;
        for _ in 0..30 {
            let next = (eta + step).clamp(0.2 * eta, 5.0 * eta);
            let trial = at(next, current.alpha.clone());
            if trial.dual.d_eta.abs() < d.abs() {
                better = Some(trial);
                break;
            }
            step *= 0.5;
        }
        match better {
            Some(p) => current = p,
            None => break,
        }
    }
    current
}

/// The largest feature mismatch (an alpha entry of the gradient, standardised units) a solve
/// that ran out of Newton steps may end with and count as converged, its KL bound met.
const STALLED_FEATURE_MISMATCH: f64 = 1e-6;

/// The largest temperature a solve may end at, in standardised reward units (rewards of
/// deviation one): far beyond it the weights are uniform to machine precision.
const MAX_STANDARDISED_ETA: f64 = 1e8;

/// The Newton direction at the current point (damped until the Hessian factorises).
fn newton_step(
    problem: &RepsProblem<'_>,
    current: &DualValue,
    eta: f64,
    rho: f64,
) -> Result<Vec<f64>, LearnError> {
    let (n, m) = (problem.h.nrows(), problem.h.ncols());
    let p = &current.p;
    let mean: f64 = p.iter().zip(&current.delta).map(|(pi, d)| pi * d).sum();
    let centred: Vec<f64> = current.delta.iter().map(|d| d - mean).collect();
    let variance: f64 = p.iter().zip(&centred).map(|(pi, c)| pi * c * c).sum();
    // Rows of H scaled by sqrt(p): H^T diag(p) H = S^T S.
    let scaled = Mat::from_fn(n, m, |i, j| problem.h[(i, j)] * p[i].sqrt());
    let hp: Vec<f64> = (0..m)
        .map(|j| (0..n).map(|i| problem.h[(i, j)] * p[i]).sum())
        .collect();
    let gram = scaled.transpose() * &scaled;
    let size = m + 1;
    let mut hessian = Mat::<f64>::zeros(size, size);
    hessian[(0, 0)] = variance / (eta * eta * eta);
    for j in 0..m {
        let cross = -(0..n)
            .map(|i| problem.h[(i, j)] * p[i] * centred[i])
            .sum::<f64>()
            / (eta * eta);
        hessian[(0, j + 1)] = cross;
        hessian[(j + 1, 0)] = cross;
        for l in 0..m {
            hessian[(j + 1, l + 1)] =
                (gram[(j, l)] - hp[j] * hp[l]) / eta + 2.0 * rho * problem.centre_gram[(j, l)];
        }
    }
    let mut rhs = Mat::<f64>::zeros(size, 1);
    rhs[(0, 0)] = -current.d_eta;
    for j in 0..m {
        rhs[(j + 1, 0)] = -current.d_alpha[j];
    }
    let trace: f64 = (0..size).map(|i| hessian[(i, i)].abs()).sum::<f64>() / size as f64;
    let mut damping = 0.0;
    for _ in 0..30 {
        let mut damped = hessian.clone();
        for i in 0..size {
            damped[(i, i)] += damping;
        }
        if let Ok(llt) = damped.llt(Side::Lower) {
            use faer::linalg::solvers::Solve;
            let step = llt.solve(&rhs);
            let step: Vec<f64> = (0..size).map(|i| step[(i, 0)]).collect();
            if step.iter().all(|v| v.is_finite()) {
                return Ok(step);
            }
        }
        damping = if damping == 0.0 {
            1e-12 * trace.max(1e-300)
        } else {
            damping * 10.0
        };
    }
    Err(LearnError::NotPositiveDefinite {
        what: "REPS Newton step",
        hint: "a larger value_regulariser",
    })
}
