//! REPS at its limits: when a solve may call itself converged, settings it must refuse, rewards
//! of extreme scale, and an iteration whose dual does not converge.

use faer::Mat;
use learn::presets::robot_move;
use learn::reps::{self, solve_bandit};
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
        assert!(
            solution.converged,
            "seed {seed}: {} steps, violation {:e}",
            solution.iterations, solution.constraint_violation
        );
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
fn a_solve_cut_short_meets_the_kl_bound_and_reports_the_feature_mismatch_left() {
    // Stopped after k Newton steps, eta is solved for the KL bound at the alpha reached: the
    // KL is exact, and what is left (the reported violation) is the feature mismatch. That
    // counts as converged within 1e-6 (a mismatch along the Hessian's flat directions, where
    // a long solve stalls), and not beyond.
    let (rewards, h, gram) = problem_data(2, 200, 6);
    let problem = RepsProblem {
        rewards: &rewards,
        h: h.as_ref(),
        centre_gram: gram.as_ref(),
    };
    let mut stalled_but_converged = 0;
    let mut not_converged = 0;
    for k in 1..=12 {
        let config = RepsConfig {
            max_iterations: k,
            ..RepsConfig::default()
        };
        let solution = reps::solve(&problem, &config).expect("solves");
        let kl_error = (solution.kl - config.epsilon).abs();
        assert!(kl_error <= 1e-12, "{k} steps: KL - epsilon {kl_error:e}");
        let violation = solution.constraint_violation;
        assert_eq!(
            solution.converged,
            violation <= 1e-6,
            "{k} steps: violation {violation:e}"
        );
        if solution.converged && violation > config.gradient_tolerance {
            stalled_but_converged += 1;
        }
        if !solution.converged {
            not_converged += 1;
        }
    }
    assert!(
        not_converged > 0 && stalled_but_converged > 0,
        "{not_converged} {stalled_but_converged}"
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
#[test]
fn rewards_of_any_scale_give_the_same_weights_and_a_finite_eta() {
    let (rewards, h, gram) = problem_data(4, 120, 5);
    let config = RepsConfig::default();
    let solve = |rewards: &[f64]| {
        let problem = RepsProblem {
            rewards,
            h: h.as_ref(),
            centre_gram: gram.as_ref(),
        };
        reps::solve(&problem, &config).expect("solves")
    };
    let reference = solve(&rewards);
    assert!(reference.converged);
    for scale in [1e-300, 1e-200, 1e-160, 1e160, 1e200, 1e300] {
        let scaled: Vec<f64> = rewards.iter().map(|r| r * scale).collect();
        let s = solve(&scaled);
        assert!(
            s.converged && s.eta.is_finite(),
            "scale {scale:e}: converged {}, eta {:e}, KL {}",
            s.converged,
            s.eta,
            s.kl
        );
        assert!(
            (s.eta / scale - reference.eta).abs() <= 1e-9 * reference.eta,
            "scale {scale:e}: eta {:e}, expected {:e}",
            s.eta,
            reference.eta * scale
        );
        assert!((s.kl - config.epsilon).abs() <= 1e-9, "scale {scale:e}");
        for (a, b) in s.weights.iter().zip(&reference.weights) {
            assert!(
                (a - b).abs() <= 1e-9 * b,
                "scale {scale:e}: weight {a} vs {b}"
            );
        }
    }
    // Near the largest number, with a tight bound: eta (well above the rewards' spread) does
    // not fit in a double, and such a point is not called converged.
    let largest = rewards.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    let huge: Vec<f64> = rewards.iter().map(|r| r / largest * f64::MAX).collect();
    let tight = RepsConfig {
        epsilon: 0.01,
        ..RepsConfig::default()
    };
    let problem = RepsProblem {
        rewards: &huge,
        h: h.as_ref(),
        centre_gram: gram.as_ref(),
    };
    let s = reps::solve(&problem, &tight).expect("solves");
    assert!(
        !s.eta.is_finite() && !s.converged,
        "eta {:e}, converged {}",
        s.eta,
        s.converged
    );
    // A large common offset on a small spread: the offset goes, the spread stays.
    let offset: Vec<f64> = rewards.iter().map(|r| 1e6 + r).collect();
    let s = solve(&offset);
    for (a, b) in s.weights.iter().zip(&reference.weights) {
        assert!((a - b).abs() <= 1e-6 * b, "offset: weight {a} vs {b}");
    }
}

#[test]
fn bandit_weights_do_not_depend_on_the_rewards_scale() {
    let mut rng = Pcg64Mcg::seed_from_u64(9);
    let rewards: Vec<f64> = (0..50).map(|_| rng.random::<f64>() * 4.0 - 2.0).collect();
    let reference = solve_bandit(&rewards, 0.5).expect("solves");
    for scale in [1e-300, 1e-160, 1e160, 1e300] {
        let scaled: Vec<f64> = rewards.iter().map(|r| r * scale).collect();
        let s = solve_bandit(&scaled, 0.5).expect("solves");
        assert!(s.eta.is_finite(), "scale {scale:e}: eta {}", s.eta);
        assert!(
            (s.eta / scale - reference.eta).abs() <= 1e-9 * reference.eta,
            "scale {scale:e}: eta {:e}",
            s.eta
        );
        assert!((s.kl - 0.5).abs() <= 1e-9, "scale {scale:e}: KL {}", s.kl);
        for (a, b) in s.weights.iter().zip(&reference.weights) {
            assert!(
                (a - b).abs() <= 1e-9 * b,
                "scale {scale:e}: weight {a} vs {b}"
            );
        }
    }
}

#[test]
fn a_bandit_eta_beyond_the_largest_number_is_an_error() {
    let error = solve_bandit(&[0.0, f64::MAX], 0.01).expect_err("overflow");
    assert!(error.to_string().contains("overflows"), "{error}");
}

#[test]
fn equal_bandit_rewards_give_uniform_weights() {
    for rewards in [vec![-3.25; 16], vec![1e300; 3], vec![0.0]] {
        let s = solve_bandit(&rewards, 0.5).expect("uniform weights");
        let n = rewards.len() as f64;
        assert!(
            s.weights.iter().all(|w| (w - 1.0 / n).abs() < 1e-15),
            "{s:?}"
        );
        assert_eq!(s.kl, 0.0);
        assert_eq!(s.eta, f64::INFINITY, "no finite temperature is singled out");
    }
}
