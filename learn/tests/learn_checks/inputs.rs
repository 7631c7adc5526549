//! What the fits do with inputs they cannot use: a non-finite number is named by where it is,
//! before it turns into a matrix that "is not positive definite".

use faer::Mat;
use learn::presets::robot_move;
use learn::{reps_iteration, GpData, Kernel, LearnError, LinearPrior, TransitionModel, WeightedGp};

use crate::support;

fn grid(n: usize, d: usize) -> Mat<f64> {
    Mat::from_fn(n, d, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.2 - 1.0)
}

/// The error's text, which must name what was wrong.
fn invalid(result: Result<impl std::fmt::Debug, LearnError>) -> String {
    match result {
        Err(e @ LearnError::Invalid { .. }) => e.to_string(),
        other => panic!("expected an invalid-input error, got {other:?}"),
    }
}

#[test]
fn a_gp_fit_names_the_non_finite_input_target_or_weight() {
    let kernel = Kernel::squared_exponential(&["a", "b", "c"]);
    let prior = Some(LinearPrior {
        sigma_v: 1.0,
        sigma_b: 1.0,
    });
    let (x, y, w) = (grid(12, 3), vec![0.5; 12], vec![1.0; 12]);
    let fit = |x: &Mat<f64>, y: &[f64], w: &[f64]| {
        let data = GpData {
            inputs: x.as_ref(),
            targets: y,
            weights: w,
        };
        WeightedGp::fit(&kernel, data, 0.1, prior).map(|gp| gp.support_len)
    };
    let mut bad_x = x.clone();
    bad_x[(7, 2)] = f64::NAN;
    let text = invalid(fit(&bad_x, &y, &w));
    assert!(text.contains("input row 7 column 2 is NaN"), "{text}");
    let mut bad_y = y.clone();
    bad_y[4] = f64::NEG_INFINITY;
    let text = invalid(fit(&x, &bad_y, &w));
    assert!(text.contains("target 4 is -inf"), "{text}");
    let mut bad_w = w.clone();
    bad_w[9] = f64::NAN;
    let text = invalid(fit(&x, &y, &bad_w));
    assert!(text.contains("weight 9 is NaN"), "{text}");
    // The marginal likelihood reads the same data.
    let data = GpData {
        inputs: bad_x.as_ref(),
        targets: &y,
        weights: &w,
    };
    let text = invalid(WeightedGp::log_marginal_likelihood(
        &kernel, data, 0.1, None,
    ));
    assert!(text.contains("input row 7 column 2"), "{text}");
}

#[test]
fn the_model_learner_names_a_non_finite_input() {
    let kernel = Kernel::squared_exponential(&["s", "a"]);
    let mut x = grid(10, 2);
    x[(3, 1)] = f64::INFINITY;
    let text = invalid(TransitionModel::fit(&kernel, x.as_ref(), 0.01).map(|m| m.len()));
    assert!(text.contains("input row 3 column 1 is inf"), "{text}");
}

#[test]
fn an_iteration_names_the_non_finite_sample() {
    let config = robot_move(40);
    let check = |damage: &dyn Fn(&mut learn::Samples), wanted: &str| {
        let mut samples = support::samples(80, 2);
        damage(&mut samples);
        let text = invalid(reps_iteration(&samples, &config, 0, 2, "test").map(|o| o.reps.eta));
        assert!(text.contains(wanted), "{wanted:?} missing from: {text}");
    };
    check(
        &|s| s.states[(5, 2)] = f64::NAN,
        "states row 5 column 2 is NaN",
    );
    check(
        &|s| s.actions[(6, 0)] = f64::INFINITY,
        "actions row 6 column 0",
    );
    check(
        &|s| s.next_states[(7, 4)] = f64::NAN,
        "next_states row 7 column 4",
    );
    check(&|s| s.rewards[8] = f64::NAN, "reward 8 is NaN");
}
