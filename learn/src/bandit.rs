//! The bandit case of REPS (no state, eqs. 3-4): `eta` with `sum p_i log(n p_i) = epsilon` for
//! `p = softmax(R / eta)`.

use crate::error::LearnError;
use crate::reward_weights::{kl_to_uniform, softmax, standardise};

#[derive(Debug, Clone, PartialEq)]
pub struct BanditSolution {
    /// The temperature, in reward units; infinite when all rewards are equal (the weights are
    /// then uniform whatever it is, and only an infinite one gives uniform weights for any
    /// rewards).
    pub eta: f64,
    pub weights: Vec<f64>,
    pub kl: f64,
    pub iterations: usize,
}

/// Solves the bandit dual by safeguarded Newton on `eta` (the dual is convex in it) inside a
/// bracket kept by bisection.
pub fn solve_bandit(rewards: &[f64], epsilon: f64) -> Result<BanditSolution, LearnError> {
    if rewards.is_empty() {
        return Err(LearnError::Invalid {
            what: "bandit REPS",
            detail: "no rewards".into(),
        });
    }
    if let Some(i) = rewards.iter().position(|r| !r.is_finite()) {
        return Err(LearnError::Invalid {
            what: "bandit REPS",
            detail: format!("reward {i} is {}", rewards[i]),
        });
    }
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(LearnError::Invalid {
            what: "bandit REPS",
            detail: format!("epsilon must be positive and finite, is {epsilon}"),
        });
    }
    let n = rewards.len() as f64;
    // Equal rewards (the law search may see equal returns): every weighting of them is as good,
    // and the uniform one has KL 0, inside any bound.
    if rewards.iter().all(|&r| r == rewards[0]) {
        return Ok(BanditSolution {
            eta: f64::INFINITY,
            weights: vec![1.0 / n; rewards.len()],
            kl: 0.0,
            iterations: 0,
        });
    }
    let (r, sd) = standardise(rewards);
    let max = r.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let best = r.iter().filter(|&&v| v == max).count() as f64;
    // The KL can reach at most log(n / number of best samples) (all weight on the best).
    let reachable = (n / best).ln();
    if epsilon >= reachable {
        return Err(LearnError::Invalid {
            what: "bandit REPS",
            detail: format!("epsilon {epsilon} must lie in (0, {reachable}) for these rewards"),
        });
    }
    let kl_at = |eta: f64| {
        let (p, _, _) = softmax(&r, eta);
        (kl_to_uniform(&p), p)
    };
    // Bracket: KL falls as eta grows.
    let (mut lo, mut hi) = (1e-3, 1.0);
    while kl_at(lo).0 < epsilon {
        lo *= 0.1;
    }
    while kl_at(hi).0 > epsilon {
        hi *= 10.0;
    }
    let mut eta = (lo * hi).sqrt();
    let mut iterations = 0;
    for _ in 0..200 {
        iterations += 1;
        let (kl, p) = kl_at(eta);
        let f = kl - epsilon;
        if f > 0.0 {
            lo = eta;
        } else {
            hi = eta;
        }
        if f.abs() <= 1e-14 * epsilon.max(1.0) || (hi - lo) <= 1e-15 * hi {
            break;
        }
        // dKL/deta = -Var_p(r) / eta^3 (the dual's second derivative, negated).
        let mean: f64 = p.iter().zip(&r).map(|(a, b)| a * b).sum();
        let var: f64 = p
            .iter()
            .zip(&r)
            .map(|(a, b)| a * (b - mean) * (b - mean))
            .sum();
        let derivative = -var / (eta * eta * eta);
        let newton = eta - f / derivative;
        eta = if derivative < 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    let (kl, weights) = kl_at(eta);
    if !(eta * sd).is_finite() {
        return Err(LearnError::Invalid {
            what: "bandit REPS",
            detail: format!(
                "eta {eta} (standardised) times the rewards' deviation {sd:e} overflows"
            ),
        });
    }
    Ok(BanditSolution {
        eta: eta * sd,
        weights,
        kl,
        iterations,
    })
}
