//! REPS at its limits: when a solve may call itself converged, settings it must refuse, and an
//! iteration whose dual does not converge.

use faer::Mat;
use learn::presets::robot_move;
use learn::reps;
use learn::{reps_iteration, Kernel, LearnError, RepsConfig, RepsProblem};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::support;

/// Rewards, a feature difference `H` and the centres' Gram matrix, at random.
fn problem_data(seed: u64, n: usize, m: usize) -> (Vec<f64>, Mat<f64>, Mat<f64>) {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let rewards: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
    let h = Mat::from_fn(n, m, |_, _| 0.2 * (rng.random::<f64>() - 0.5));
    let centres = Mat::from_fn(m, 2, |_, _| rng.random::<f64>() * 2.0);
    let gram = Kernel::squared_exponential(&["a", "b"]).gram(centres.as_ref());
    (rewards, h, gram)
}

#[test]
fn a_converged_solve_meets_the_kl_bound_and_reports_the_eta_gradient() {
    // Robot-shaped iterations on which the solver used to stop on the Newton decrement with
    // KL - epsilon of 2e-7 and 3e-7 (seeds 5 and 1).
    for seed in [1, 5] {
        let samples = support::samples(600, seed);
        let config = robot_move(150);
        let out = reps_iteration(&samples, &config, 0, seed, "test").expect("iteration");
        let solution = &out.reps;
        let kl_error = (solution.kl - config.reps.epsilon).abs();
        assert!(solution.converged, "seed {seed}: {solution:?}");
        assert!(kl_error <= 1e-9, "seed {seed}: KL - epsilon {kl_error:e}");
        assert!(
            solution.constraint_violation <= config.reps.tolerance,
            "seed {seed}: violation {:e}",
            solution.constraint_violation
        );
        // The eta derivative of the dual is epsilon - KL: the violation includes it.
        assert!(
            solution.constraint_violation >= kl_error - 1e-14,
            "seed {seed}: violation {:e} below the KL error {kl_error:e}",
            solution.constraint_violation
        );
    }
}

#[test]
fn the_reported_violation_is_the_largest_gradient_entry_eta_included() {
    // Stopped after two Newton steps: not converged, and the KL is still off.
    let (rewards, h, gram) = problem_data(2, 200, 6);
    let problem = RepsProblem {
        rewards: &rewards,
        h: h.as_ref(),
        centre_gram: gram.as_ref(),
    };
    let config = RepsConfig {
        max_iterations: 2,
        ..RepsConfig::default()
    };
    let solution = reps::solve(&problem, &config).expect("solves");
    let kl_error = (solution.kl - config.epsilon).abs();
    assert!(!solution.converged && kl_error > 1e-3, "{solution:?}");
    assert!(
        solution.constraint_violation >= kl_error - 1e-12,
        "violation {:e}, KL error {kl_error:e}",
        solution.constraint_violation
    );
}

#[test]
fn a_regulariser_that_is_not_a_number_or_negative_is_refused_by_name() {
    let (rewards, h, gram) = problem_data(3, 50, 4);
    let problem = RepsProblem {
        rewards: &rewards,
        h: h.as_ref(),
        centre_gram: gram.as_ref(),
    };
    for rho in [f64::NAN, -1e-6, f64::INFINITY] {
        let config = RepsConfig {
            value_regulariser: rho,
            ..RepsConfig::default()
        };
        let error = match reps::solve(&problem, &config) {
            Ok(s) => panic!("rho {rho} taken: converged {}, eta {}", s.converged, s.eta),
            Err(e) => e,
        };
        let text = error.to_string();
        assert!(
            text.contains("value_regulariser") && text.contains(&rho.to_string()),
            "{text}"
        );
    }
    // Zero is allowed.
    let config = RepsConfig {
        value_regulariser: 0.0,
        ..RepsConfig::default()
    };
    assert!(reps::solve(&problem, &config).is_ok());
}

#[test]
fn an_iteration_whose_dual_does_not_converge_returns_no_policy() {
    // As many centres as samples and no regulariser: the dual is unbounded below and eta runs
    // off to about 1e105.
    let samples = support::samples(100, 1);
    let mut config = robot_move(60);
    config.value_centres = 100;
    config.reps.value_regulariser = 0.0;
    let error = match reps_iteration(&samples, &config, 0, 1, "test") {
        Ok(out) => panic!("a policy from eta {:e}, KL {}", out.reps.eta, out.reps.kl),
        Err(e) => e,
    };
    assert!(matches!(error, LearnError::NotConverged { .. }), "{error}");
    let text = error.to_string();
    for word in ["REPS dual", "eta", "KL", "epsilon 0.5"] {
        assert!(text.contains(word), "{word:?} missing from: {text}");
    }
}
