//! A value function fitted for policy evaluation, in place of the dual's multiplier.
//!
//! The REPS dual's `theta` makes the weights' feature expectations match; it is a Lagrange
//! multiplier, not an estimate of the behaviour's value, and its Bellman errors carry whatever
//! the constraint needed. Least-squares temporal differences (LSTD) fit `V(s) = theta^T phi(s)`
//! to the behaviour's own returns: `theta` solves `sum phi(s) (phi(s) - gamma phi(s'))^T theta =
//! sum phi(s) (r - mean r)` (a small ridge keeps it solvable), and the temporal-difference
//! errors `r - mean r + gamma V(s') - V(s)` are what an action did beyond what its state was
//! worth. The advantage weights (`crate::advantage`) take them instead of the dual's `delta`.
//! The mean reward is taken out so that the constant part of V does not have to carry
//! `mean r / (1 - gamma)`.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

use crate::error::LearnError;

/// The value function's setting: the dual's multiplier, or LSTD with a discount per sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ValueFit {
    /// The dual's `theta` (the paper's).
    #[default]
    Dual,
    /// LSTD with this discount per sample (0.95 at 0.1 s: a horizon of about 2 s).
    Lstd { discount: f64 },
}

impl ValueFit {
    pub fn check(&self) -> Result<(), String> {
        match self {
            ValueFit::Dual => Ok(()),
            ValueFit::Lstd { discount }
                if discount.is_finite() && (0.0..1.0).contains(discount) =>
            {
                Ok(())
            }
            ValueFit::Lstd { discount } => Err(format!(
                "value_fit: the LSTD discount must lie in [0, 1), not {discount}"
            )),
        }
    }
}

/// The temporal-difference errors of the LSTD value function over `phi` (the features at each
/// sample's state, n x m) and `phi_next` (at its next state).
pub fn td_errors(
    phi: MatRef<'_, f64>,
    phi_next: MatRef<'_, f64>,
    rewards: &[f64],
    discount: f64,
) -> Result<Vec<f64>, LearnError> {
    let (n, m) = (phi.nrows(), phi.ncols());
    if phi_next.nrows() != n || phi_next.ncols() != m || rewards.len() != n || n == 0 {
        return Err(LearnError::Invalid {
            what: "LSTD",
            detail: format!(
                "{n} x {m} features, {} x {} next features and {} rewards do not agree",
                phi_next.nrows(),
                phi_next.ncols(),
                rewards.len()
            ),
        });
    }
    ValueFit::Lstd { discount }
        .check()
        .map_err(|detail| LearnError::Invalid {
            what: "LSTD",
            detail,
        })?;
    let mean = rewards.iter().sum::<f64>() / n as f64;
    let centred = Mat::from_fn(n, 1, |i, _| rewards[i] - mean);
    let difference = Mat::from_fn(n, m, |i, j| phi[(i, j)] - discount * phi_next[(i, j)]);
    let mut a = phi.transpose() * &difference;
    // A ridge of 1e-6 of the mean diagonal of phi^T phi: features that no sample excites
    // would leave the system singular.
    let trace = (0..m)
        .map(|j| (0..n).map(|i| phi[(i, j)].powi(2)).sum::<f64>())
        .sum::<f64>()
        / m.max(1) as f64;
    for j in 0..m {
        a[(j, j)] += 1e-6 * trace.max(1e-300);
    }
    let b = phi.transpose() * &centred;
    let theta = a.partial_piv_lu().solve(&b);
    if (0..m).any(|j| !theta[(j, 0)].is_finite()) {
        return Err(LearnError::NotConverged {
            what: "LSTD",
            detail: "the value function's system is singular (fewer value centres help)".into(),
        });
    }
    let v = phi * &theta;
    let v_next = phi_next * &theta;
    Ok((0..n)
        .map(|i| centred[(i, 0)] + discount * v_next[(i, 0)] - v[(i, 0)])
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of states 0..k, moving one to the right each step, reward 1 in the last state
    /// (which returns to 0). With one indicator feature per state LSTD is exact, so its TD
    /// errors vanish, while a wrong V leaves them large.
    #[test]
    fn with_exact_features_the_td_errors_vanish() {
        let k = 5;
        let n = 200;
        let state = |i: usize| i % k;
        let phi = Mat::from_fn(n, k, |i, j| (state(i) == j) as u8 as f64);
        let phi_next = Mat::from_fn(n, k, |i, j| (state(i + 1) == j) as u8 as f64);
        let rewards: Vec<f64> = (0..n).map(|i| (state(i) == k - 1) as u8 as f64).collect();
        let errors = td_errors(phi.as_ref(), phi_next.as_ref(), &rewards, 0.9).expect("lstd");
        let largest = errors.iter().map(|e| e.abs()).fold(0.0, f64::max);
        assert!(largest < 1e-4, "{largest}");
        // Without the value function (V = 0) the errors are the centred rewards.
        let spread = rewards.iter().map(|r| (r - 0.2).abs()).fold(0.0, f64::max);
        assert!(spread > 0.7);
    }

    #[test]
    fn bad_shapes_and_discounts_are_refused_by_name() {
        let phi = Mat::<f64>::zeros(3, 2);
        let e = td_errors(phi.as_ref(), phi.as_ref(), &[0.0; 2], 0.9).expect_err("shape");
        assert!(e.to_string().contains("3 rewards") || e.to_string().contains("2 rewards"));
        let e = td_errors(phi.as_ref(), phi.as_ref(), &[0.0; 3], 1.0).expect_err("discount");
        assert!(e.to_string().contains("discount"), "{e}");
        assert!(ValueFit::Lstd { discount: f64::NAN }.check().is_err());
        assert!(ValueFit::Dual.check().is_ok());
    }
}
