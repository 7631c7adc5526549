//! The step size on the policy (`IterationConfig::noise_step`): the GPs are fitted to the
//! behaviour's mean plus that fraction of the exploration noise, so a half step lands half way
//! between the behaviour's mean and the fit of the actions; a step outside (0, 1], or one
//! below 1 without the behaviour's means, is refused by name.

use crate::support;

use faer::Mat;
use learn::presets::robot_move;
use learn::reps_iteration;

/// The policy's mean action in a visited state, fitted with `step` to samples whose behaviour
/// stood still (means of zero) and whose every action was 1 (m/s, rad/s).
fn fitted_action(step: f64) -> [f64; 3] {
    let mut samples = support::samples(400, 5);
    let n = samples.len();
    samples.actions = Mat::from_fn(n, 3, |_, _| 1.0);
    samples.behaviour_means = Some(Mat::zeros(n, 3));
    let mut config = robot_move(200);
    config.noise_step = step;
    let out = reps_iteration(&samples, &config, 0, 5, "test").expect("iteration");
    let mut action = [0.0; 3];
    out.policy
        .evaluator()
        .mean(&[0.5, -0.3, 0.2, 0.1, 0.1, 0.0], &mut action)
        .expect("mean");
    action
}

#[test]
fn a_half_step_fits_half_of_the_noise() {
    let full = fitted_action(1.0);
    let half = fitted_action(0.5);
    for a in 0..3 {
        assert!(
            (full[a] - 1.0).abs() < 0.05 && (half[a] - 0.5).abs() < 0.05,
            "action {a}: {} with the full step, {} with half",
            full[a],
            half[a]
        );
    }
}

#[test]
fn a_step_outside_zero_to_one_or_without_behaviour_means_is_refused() {
    let samples = support::samples(200, 3);
    for step in [0.0, -0.5, 1.5, f64::NAN] {
        let mut config = robot_move(100);
        config.noise_step = step;
        let e = reps_iteration(&samples, &config, 0, 3, "test").expect_err("refused");
        assert!(e.to_string().contains("noise_step"), "step {step}: {e}");
    }
    let mut without_means = samples.clone();
    without_means.behaviour_means = None;
    let mut config = robot_move(100);
    config.noise_step = 0.5;
    let e = reps_iteration(&without_means, &config, 0, 3, "test").expect_err("refused");
    assert!(e.to_string().contains("noise_step"), "{e}");
}
