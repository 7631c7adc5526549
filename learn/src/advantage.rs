//! Policy weights that follow the action rather than the state.
//!
//! The dual's weights `exp(delta / eta)` (eq. 9) reweight the joint distribution of (s, a). When
//! one action is held for a short period (0.1 s on a robot whose firmware ramps the velocity),
//! the part of `delta` that depends on the state (how far from the target a sample was) is far
//! larger than the part that depends on the action, so `eta` grows to cover the first and the
//! weighted GP fit sees almost no preference among the actions taken at one state: the GP mean
//! then follows noise. (`scripts/reps_weights.lua`, one batch from the noisy PD law: the
//! correlation of the log weights with the part of the exploration noise that points at the
//! target is 0.02 on the ideal model, -0.02 on wheels; with these weights 0.13 and 0.27.)
//!
//! Here the Bellman errors of the solved dual are turned into an advantage in three steps:
//! 1. the state part is removed: `delta` less its ridge regression on the value features (V's
//!    own features, plus a constant);
//! 2. the rest is projected on the exploration noise times features of the state (compatible
//!    features: an advantage linear in the noise, `(a - mu(s))^T G psi(s)`). The noise is drawn
//!    independently of the state, so whatever state-only error is left in step 1 does not bias
//!    the projection, and the regression pools every sample;
//! 3. the bandit dual (eqs. 3-4) turns the advantages into weights with the same KL bound.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

use crate::error::{finite_rows, LearnError};
use crate::kernel::{squash, DimKind, Kernel};
use crate::reps::solve_bandit;

/// The advantage of every sample and the weights made from it.
#[derive(Debug, Clone, PartialEq)]
pub struct AdvantageWeights {
    pub advantages: Vec<f64>,
    /// `p_i`, summing to one.
    pub weights: Vec<f64>,
    /// The same scaled to a largest of one.
    pub relative_weights: Vec<f64>,
    /// Temperature of the bandit dual, in reward units.
    pub eta: f64,
    pub kl: f64,
}

/// The inputs, one row per sample.
pub struct AdvantageProblem<'a> {
    /// Bellman errors of the solved dual.
    pub delta: &'a [f64],
    /// V's features at each sample's state (n x m).
    pub value_features: MatRef<'a, f64>,
    pub states: MatRef<'a, f64>,
    /// The exploration noise: action less the behaviour's mean action (n x actions).
    pub noise: MatRef<'a, f64>,
    /// Gives each state dimension's kind and squashing for the state features `psi`.
    pub state_kernel: &'a Kernel,
}

/// Least squares with a small ridge (relative to the mean diagonal): `(X^T X + r I)^-1 X^T y`,
/// returned as the fitted values `X w`.
fn ridge_fit(x: MatRef<'_, f64>, y: &[f64], relative_ridge: f64) -> Result<Vec<f64>, LearnError> {
    let p = x.ncols();
    let mut gram = x.transpose() * x;
    let trace = (0..p).map(|i| gram[(i, i)]).sum::<f64>() / p.max(1) as f64;
    for i in 0..p {
        gram[(i, i)] += relative_ridge * trace.max(1e-300);
    }
    let target = Mat::from_fn(y.len(), 1, |i, _| y[i]);
    let rhs = x.transpose() * &target;
    let llt = gram
        .llt(Side::Lower)
        .map_err(|_| LearnError::NotPositiveDefinite {
            what: "advantage regression",
            hint: "more samples or fewer value centres",
        })?;
    let w = llt.solve(&rhs);
    let fitted = x * &w;
    Ok((0..y.len()).map(|i| fitted[(i, 0)]).collect())
}

/// `psi(s)`: a constant and one feature per state dimension (squashed where the kernel
/// squashes; the sine of an angle), each scaled to a root mean square of one.
fn state_features(states: MatRef<'_, f64>, kernel: &Kernel) -> Mat<f64> {
    let n = states.nrows();
    let mut psi = Mat::from_fn(n, kernel.dims.len() + 1, |i, j| {
        if j == 0 {
            return 1.0;
        }
        let d = &kernel.dims[j - 1];
        let v = states[(i, d.index)];
        match (&d.kind, d.squash) {
            (DimKind::Periodic { period }, _) => (std::f64::consts::TAU * v / period).sin(),
            (DimKind::SquaredExponential, Some(t0)) => squash(v, t0),
            (DimKind::SquaredExponential, None) => v,
        }
    });
    for j in 1..psi.ncols() {
        let rms = ((0..n).map(|i| psi[(i, j)].powi(2)).sum::<f64>() / n.max(1) as f64).sqrt();
        if rms > 1e-12 {
            for i in 0..n {
                psi[(i, j)] /= rms;
            }
        }
    }
    psi
}

/// The advantage weights with KL bound `epsilon`.
pub fn advantage_weights(
    problem: &AdvantageProblem<'_>,
    epsilon: f64,
) -> Result<AdvantageWeights, LearnError> {
    let n = problem.delta.len();
    let shapes_agree = problem.value_features.nrows() == n
        && problem.states.nrows() == n
        && problem.noise.nrows() == n;
    if !shapes_agree || n == 0 {
        return Err(LearnError::Shape {
            what: "advantage weights",
            detail: format!(
                "{n} Bellman errors, {} value-feature rows, {} states, {} noise rows",
                problem.value_features.nrows(),
                problem.states.nrows(),
                problem.noise.nrows()
            ),
        });
    }
    finite_rows("advantage weights", "exploration noise", problem.noise)?;
    // 1. The state part of delta.
    let m = problem.value_features.ncols();
    let phi = Mat::from_fn(n, m + 1, |i, j| {
        if j < m {
            problem.value_features[(i, j)]
        } else {
            1.0
        }
    });
    let state_part = ridge_fit(phi.as_ref(), problem.delta, 1e-6)?;
    let rest: Vec<f64> = problem
        .delta
        .iter()
        .zip(&state_part)
        .map(|(d, b)| d - b)
        .collect();
    // 2. Projected on noise x psi(s).
    let psi = state_features(problem.states, problem.state_kernel);
    let (k, da) = (psi.ncols(), problem.noise.ncols());
    let compatible = Mat::from_fn(n, k * da, |i, j| {
        problem.noise[(i, j / k)] * psi[(i, j % k)]
    });
    let advantages = ridge_fit(compatible.as_ref(), &rest, 1e-6)?;
    // 3. The bandit dual.
    let bandit = solve_bandit(&advantages, epsilon)?;
    let max = bandit.weights.iter().cloned().fold(0.0, f64::max);
    let relative_weights = bandit.weights.iter().map(|p| p / max).collect();
    Ok(AdvantageWeights {
        advantages,
        weights: bandit.weights,
        relative_weights,
        eta: bandit.eta,
        kl: bandit.kl,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64Mcg;

    /// Bellman errors = a large state-only term + a small term that rewards noise along +x:
    /// the weights must prefer positive noise, whatever the state term does.
    #[test]
    fn weights_follow_the_action_not_the_state() {
        let n = 2000;
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        let states = Mat::from_fn(n, 2, |_, _| 4.0 * rng.random::<f64>() - 2.0);
        let noise = Mat::from_fn(n, 1, |_, _| 2.0 * rng.random::<f64>() - 1.0);
        let delta: Vec<f64> = (0..n)
            .map(|i| -5.0 * states[(i, 0)].abs() + 0.2 * noise[(i, 0)] + 0.1 * rng.random::<f64>())
            .collect();
        let kernel = Kernel::squared_exponential(&["x", "y"]);
        let centres = Mat::from_fn(40, 2, |i, j| states[(i * 7, j)]);
        let features = kernel.cross_features(
            kernel.features(states.as_ref()).as_ref(),
            kernel.features(centres.as_ref()).as_ref(),
        );
        let out = advantage_weights(
            &AdvantageProblem {
                delta: &delta,
                value_features: features.as_ref(),
                states: states.as_ref(),
                noise: noise.as_ref(),
                state_kernel: &kernel,
            },
            0.5,
        )
        .expect("solves");
        assert!((out.kl - 0.5).abs() < 1e-6, "KL {}", out.kl);
        let (mut up, mut down) = (0.0, 0.0);
        for i in 0..n {
            if noise[(i, 0)] > 0.0 {
                up += out.weights[i];
            } else {
                down += out.weights[i];
            }
        }
        assert!(up > 0.8, "weight on positive noise {up}, negative {down}");
        // The state term is gone: near and far states keep about the same share.
        let far: f64 = (0..n)
            .filter(|&i| states[(i, 0)].abs() > 1.0)
            .map(|i| out.weights[i])
            .sum();
        assert!((far - 0.5).abs() < 0.1, "weight on far states {far}");
    }

    #[test]
    fn mismatched_rows_are_refused() {
        let kernel = Kernel::squared_exponential(&["x"]);
        let states = Mat::<f64>::zeros(3, 1);
        let noise = Mat::<f64>::zeros(2, 1);
        let features = Mat::<f64>::zeros(3, 2);
        let out = advantage_weights(
            &AdvantageProblem {
                delta: &[0.0, 1.0, 2.0],
                value_features: features.as_ref(),
                states: states.as_ref(),
                noise: noise.as_ref(),
                state_kernel: &kernel,
            },
            0.5,
        );
        assert!(matches!(out, Err(LearnError::Shape { .. })), "{out:?}");
    }
}
