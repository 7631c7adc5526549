//! REPS: analytic gradients, the bandit case against a root search, and a solve on a synthetic
//! MDP whose KL and Bellman constraint are checked.

use faer::Mat;
use learn::reps::{self, kl_to_uniform, solve_bandit};
use learn::{Kernel, RepsConfig, RepsProblem, TransitionModel};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

fn random_problem(seed: u64, n: usize, m: usize) -> (Vec<f64>, Mat<f64>, Mat<f64>) {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let rewards: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
    let h = Mat::from_fn(n, m, |_, _| rng.random::<f64>() - 0.5);
    let centres = Mat::from_fn(m, 2, |_, _| rng.random::<f64>() * 2.0);
    let gram = Kernel::squared_exponential(&["a", "b"]).gram(centres.as_ref());
    (rewards, h, gram)
}

#[test]
fn dual_gradients_match_finite_differences() {
    for seed in 0..5 {
        let (rewards, h, gram) = random_problem(seed, 60, 7);
        let problem = RepsProblem {
            rewards: &rewards,
            h: h.as_ref(),
            centre_gram: gram.as_ref(),
        };
        let mut rng = Pcg64Mcg::seed_from_u64(100 + seed);
        let eta = 0.3 + rng.random::<f64>();
        let alpha: Vec<f64> = (0..7).map(|_| rng.random::<f64>() - 0.5).collect();
        let (eps, rho) = (0.4, 0.05);
        let at = problem.dual(&rewards, eps, rho, eta, &alpha);
        let step = 1e-6;
        let numeric_eta = (problem.dual(&rewards, eps, rho, eta + step, &alpha).value
            - problem.dual(&rewards, eps, rho, eta - step, &alpha).value)
            / (2.0 * step);
        let relative = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-3);
        assert!(
            relative(at.d_eta, numeric_eta) < 1e-5,
            "d/deta {} vs {numeric_eta}",
            at.d_eta
        );
        for j in 0..7 {
            let mut plus = alpha.clone();
            let mut minus = alpha.clone();
            plus[j] += step;
            minus[j] -= step;
            let numeric = (problem.dual(&rewards, eps, rho, eta, &plus).value
                - problem.dual(&rewards, eps, rho, eta, &minus).value)
                / (2.0 * step);
            assert!(
                relative(at.d_alpha[j], numeric) < 1e-5,
                "d/dalpha_{j} {} vs {numeric}",
                at.d_alpha[j]
            );
        }
    }
}

/// The root of KL(eta) = epsilon by plain bisection on log(eta).
fn bisect_eta(rewards: &[f64], epsilon: f64) -> f64 {
    let kl = |eta: f64| {
        let max = rewards.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let z: Vec<f64> = rewards.iter().map(|r| ((r - max) / eta).exp()).collect();
        let s: f64 = z.iter().sum();
        let p: Vec<f64> = z.iter().map(|v| v / s).collect();
        kl_to_uniform(&p)
    };
    let (mut lo, mut hi) = (1e-8f64, 1e8f64);
    for _ in 0..400 {
        let mid = (lo * hi).sqrt();
        if kl(mid) > epsilon {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

#[test]
fn bandit_eta_solves_the_kl_bound_and_ignores_a_reward_shift() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    for epsilon in [0.05, 0.5, 1.5] {
        let rewards: Vec<f64> = (0..200).map(|_| rng.random::<f64>() * 10.0 - 3.0).collect();
        let solution = solve_bandit(&rewards, epsilon).expect("solves");
        let reference = bisect_eta(&rewards, epsilon);
        assert!(
            (solution.eta - reference).abs() <= 1e-8 * reference,
            "eta {} vs bisection {reference}",
            solution.eta
        );
        assert!((solution.kl - epsilon).abs() < 1e-8 * epsilon);
        let shifted: Vec<f64> = rewards.iter().map(|r| r + 1234.5).collect();
        let again = solve_bandit(&shifted, epsilon).expect("solves");
        assert!((again.eta - solution.eta).abs() <= 1e-9 * solution.eta);
        for (a, b) in again.weights.iter().zip(&solution.weights) {
            assert!((a - b).abs() < 1e-12);
        }
    }
    // A bound the rewards cannot reach is an error, not a hang.
    assert!(solve_bandit(&[1.0, 2.0], 5.0).is_err());
}

/// A 1-D MDP: the state drifts by the action plus noise; the reward punishes distance from 0.
fn synthetic_mdp(seed: u64, n: usize) -> (Mat<f64>, Vec<f64>, Mat<f64>) {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut sa = Mat::<f64>::zeros(n, 2);
    let mut next = Mat::<f64>::zeros(n, 1);
    let mut rewards = Vec::with_capacity(n);
    for i in 0..n {
        let s = rng.random::<f64>() * 2.0 - 1.0;
        let a = rng.random::<f64>() * 0.6 - 0.3;
        let noise = (rng.random::<f64>() - 0.5) * 0.02;
        sa[(i, 0)] = s;
        sa[(i, 1)] = a;
        next[(i, 0)] = (s + a + noise).clamp(-1.0, 1.0);
        rewards.push(-s * s - 0.1 * a * a);
    }
    (sa, rewards, next)
}

#[test]
fn a_solve_on_a_synthetic_mdp_meets_the_kl_bound_and_the_bellman_constraint() {
    let n = 400;
    let (sa, rewards, next) = synthetic_mdp(3, n);
    let mut model_kernel = Kernel::squared_exponential(&["s", "a"]);
    model_kernel.dims[0].bandwidth = 0.15;
    model_kernel.dims[1].bandwidth = 0.1;
    let model = TransitionModel::fit(&model_kernel, sa.as_ref(), 1e-3).expect("model");
    let mut value_kernel = Kernel::squared_exponential(&["s"]);
    value_kernel.dims[0].bandwidth = 0.3;
    let centres = Mat::from_fn(15, 1, |i, _| -1.0 + 2.0 * i as f64 / 14.0);
    let states = Mat::from_fn(n, 1, |i, _| sa[(i, 0)]);
    let phi = value_kernel.cross(states.as_ref(), centres.as_ref());
    let phi_next = value_kernel.cross(next.as_ref(), centres.as_ref());
    let expected = model
        .expected_at_samples(phi_next.as_ref())
        .expect("expectation");
    let h = &expected - &phi;
    let gram = value_kernel.gram(centres.as_ref());
    let problem = RepsProblem {
        rewards: &rewards,
        h: h.as_ref(),
        centre_gram: gram.as_ref(),
    };
    let config = RepsConfig {
        epsilon: 0.5,
        value_regulariser: 1e-6,
        max_iterations: 200,
        tolerance: 1e-14,
        gradient_tolerance: 1e-10,
    };
    let solution = reps::solve(&problem, &config).expect("solves");
    assert!(solution.converged, "{solution:?}");
    assert!(
        (solution.kl - config.epsilon).abs() < 0.05 * config.epsilon,
        "KL {} for epsilon {}",
        solution.kl,
        config.epsilon
    );
    assert!(
        solution.constraint_violation < 1e-7,
        "weighted Bellman constraint off by {}",
        solution.constraint_violation
    );
    assert!((solution.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    // The weights favour actions that drive the state towards 0: a s < 0.
    let weighted: f64 = (0..n)
        .map(|i| solution.weights[i] * sa[(i, 0)] * sa[(i, 1)])
        .sum();
    let uniform: f64 = (0..n).map(|i| sa[(i, 0)] * sa[(i, 1)]).sum::<f64>() / n as f64;
    assert!(
        weighted < uniform - 0.01,
        "weighted a*s {weighted}, uniform {uniform}"
    );
    // A shift of all rewards changes no weight.
    let shifted: Vec<f64> = rewards.iter().map(|r| r - 50.0).collect();
    let again = reps::solve(
        &RepsProblem {
            rewards: &shifted,
            ..problem
        },
        &config,
    )
    .expect("solves");
    for (a, b) in again.weights.iter().zip(&solution.weights) {
        assert!((a - b).abs() < 1e-9);
    }
}
