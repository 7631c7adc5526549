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
//! `(1, 0)`. Rewards are standardised first (mean 0, deviation 1): the weights do not change, `eta`
//! and `alpha` are reported in reward units, and `rho` is in standardised units.

use faer::{Mat, MatRef, Side};
use serde::{Deserialize, Serialize};

use crate::error::LearnError;
use crate::reward_weights::softmax;

pub use crate::bandit::{solve_bandit, BanditSolution};
pub use crate::reward_weights::{kl_to_uniform, standardise};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepsConfig {
    /// The KL bound of eq. 7.
    pub epsilon: f64,
    /// `rho` of the regulariser (standardised units).
    pub value_regulariser: f64,
    pub max_iterations: usize,
    /// Stop when the Newton decrement is below this (relative to 1 + |g|).
    pub tolerance: f64,
}

impl Default for RepsConfig {
    fn default() -> Self {
        RepsConfig {
            epsilon: 0.5,
            value_regulariser: 1e-6,
            max_iterations: 100,
            tolerance: 1e-12,
        }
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
    pub converged: bool,
    /// The largest entry of `H^T p + 2 rho K alpha`: the weighted Bellman (feature-matching)
    /// constraint, zero at the optimum (standardised units).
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
        if self.rewards.iter().any(|r| !r.is_finite()) {
            return Err(LearnError::Invalid {
                what: "REPS",
                detail: "a reward is not finite".into(),
            });
        }
        Ok(())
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

/// Solves the dual; returns the weights and a report.
pub fn solve(problem: &RepsProblem<'_>, config: &RepsConfig) -> Result<RepsSolution, LearnError> {
    problem.check()?;
    if !(config.epsilon.is_finite() && config.epsilon > 0.0) {
        return Err(LearnError::Invalid {
            what: "REPS",
            detail: format!("epsilon must be positive, is {}", config.epsilon),
        });
    }
    let (rewards, sd) = standardise(problem.rewards);
    let (n, m) = (problem.h.nrows(), problem.h.ncols());
    let (eps, rho) = (config.epsilon, config.value_regulariser.max(0.0));
    let mut eta = 1.0;
    let mut alpha = vec![0.0; m];
    let mut current = problem.dual(&rewards, eps, rho, eta, &alpha);
    let mut iterations = 0;
    let mut converged = false;
    while iterations < config.max_iterations {
        iterations += 1;
        let step = newton_step(problem, &current, eta, rho)?;
        let slope = current.d_eta * step[0]
            + current
                .d_alpha
                .iter()
                .zip(&step[1..])
                .map(|(g, s)| g * s)
                .sum::<f64>();
        if -slope / 2.0 <= config.tolerance * (1.0 + current.value.abs()) {
            converged = true;
            break;
        }
        // Backtracking: eta stays above a fifth of its value, then Armijo.
        let mut t = 1.0;
        while eta + t * step[0] < 0.2 * eta {
            t *= 0.5;
        }
        let mut accepted = None;
        for _ in 0..60 {
            let eta_new = eta + t * step[0];
            let alpha_new: Vec<f64> = alpha
                .iter()
                .zip(&step[1..])
                .map(|(a, s)| a + t * s)
                .collect();
            let trial = problem.dual(&rewards, eps, rho, eta_new, &alpha_new);
            if trial.value <= current.value + 1e-4 * t * slope {
                accepted = Some((eta_new, alpha_new, trial));
                break;
            }
            t *= 0.5;
        }
        match accepted {
            Some((e, a, trial)) => {
                eta = e;
                alpha = a;
                current = trial;
            }
            None => {
                // No decrease left at machine precision: as converged as it gets.
                converged =
                    current.d_alpha.iter().all(|g| g.abs() < 1e-6) && current.d_eta.abs() < 1e-6;
                break;
            }
        }
    }
    let max = current
        .delta
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let relative_weights = current
        .delta
        .iter()
        .map(|d| ((d - max) / eta).exp())
        .collect();
    let constraint_violation = current.d_alpha.iter().fold(0.0f64, |a, g| a.max(g.abs()));
    let _ = n;
    Ok(RepsSolution {
        eta: eta * sd,
        alpha: alpha.iter().map(|a| a * sd).collect(),
        kl: kl_to_uniform(&current.p),
        delta: current.delta.iter().map(|d| d * sd).collect(),
        weights: current.p,
        relative_weights,
        dual: current.value,
        iterations,
        converged,
        constraint_violation,
    })
}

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
