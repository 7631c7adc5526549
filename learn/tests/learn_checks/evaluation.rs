//! Evaluation of a GP, a policy and the model learner on a query it cannot answer: a
//! non-finite state, or a state or buffer too short. Each is an error, not a NaN with a
//! confident variance or a panic.

use faer::Mat;
use learn::presets::{state_kernel, ACTION_NAMES, STATE_NAMES};
use learn::{
    GpData, Kernel, LearnError, LinearPrior, MultiGpPolicy, PolicyMetadata, SupportRecord,
    TransitionModel, WeightedGp,
};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// A GP on the robot state (angle periodic) with a linear part.
fn state_gp(push: f64) -> WeightedGp {
    let n = 30;
    let inputs = Mat::from_fn(n, 6, |i, j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
    let targets: Vec<f64> = (0..n).map(|i| push + 0.3 * inputs[(i, 0)]).collect();
    let weights = vec![1.0; n];
    let data = GpData {
        inputs: inputs.as_ref(),
        targets: &targets,
        weights: &weights,
    };
    let prior = Some(LinearPrior {
        sigma_v: 1.0,
        sigma_b: 1.0,
    });
    WeightedGp::fit(&state_kernel(Some(1.0)), data, 0.1, prior).expect("fit")
}

fn policy() -> MultiGpPolicy {
    MultiGpPolicy {
        state_names: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        action_limits: vec![(-3.0, 3.0), (-3.0, 3.0), (-10.0, 10.0)],
        gps: vec![state_gp(0.5), state_gp(0.0), state_gp(-0.2)],
        base: None,
        support: SupportRecord {
            method: "test".into(),
            max_points: 30,
            from_samples: 30,
            chosen: 30,
        },
        metadata: PolicyMetadata {
            iteration: 0,
            seed: 0,
            samples: 30,
            mean_reward: 0.0,
            created_by: "evaluation test".into(),
        },
    }
}

const STATE: [f64; 6] = [0.4, -0.2, 1.0, 0.1, 0.0, 0.3];

fn text_of<T: std::fmt::Debug>(result: Result<T, LearnError>, shape: bool) -> String {
    match result {
        Err(e @ LearnError::Shape { .. }) if shape => e.to_string(),
        Err(e @ LearnError::Invalid { .. }) if !shape => e.to_string(),
        other => panic!(
            "expected a {} error, got {other:?}",
            ["invalid", "shape"][shape as usize]
        ),
    }
}

#[test]
fn a_gp_refuses_a_non_finite_input_instead_of_a_confident_nan() {
    let gp = state_gp(0.5);
    let mut scratch = gp.scratch();
    let (mean, variance) = gp.mean_and_variance(&STATE, &mut scratch).expect("finite");
    assert!(mean.is_finite() && variance > gp.lambda);
    for (index, bad) in [(2, f64::NAN), (5, f64::INFINITY)] {
        let mut state = STATE;
        state[index] = bad;
        let text = text_of(gp.mean_and_variance(&state, &mut scratch), false);
        assert!(text.contains(&format!("input {index} is {bad}")), "{text}");
        text_of(gp.mean(&state, &mut scratch), false);
    }
}

#[test]
fn a_gp_refuses_an_input_shorter_than_it_reads() {
    let gp = state_gp(0.5);
    let mut scratch = gp.scratch();
    let text = text_of(gp.mean(&STATE[..5], &mut scratch), true);
    assert!(text.contains("5 inputs") && text.contains('6'), "{text}");
    text_of(gp.mean_and_variance(&STATE[..2], &mut scratch), true);
    // The kernel reads the first two inputs, the linear part all six: six are needed.
    let mut short_kernel = state_gp(0.5);
    short_kernel.kernel.dims.truncate(2);
    text_of(short_kernel.mean(&STATE[..2], &mut scratch), true);
    // A scratch of another GP.
    let other = WeightedGp::fit(
        &Kernel::squared_exponential(&["x"]),
        GpData {
            inputs: Mat::from_fn(3, 1, |i, _| i as f64).as_ref(),
            targets: &[0.0, 1.0, 0.0],
            weights: &[1.0; 3],
        },
        0.1,
        None,
    )
    .expect("fit");
    text_of(gp.mean(&STATE, &mut other.scratch()), true);
}

#[test]
fn a_policy_refuses_a_non_finite_state_by_name() {
    let policy = policy();
    let mut eval = policy.evaluator();
    let mut rng = Pcg64Mcg::seed_from_u64(1);
    let (mut action, mut mean, mut std) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    eval.mean(&STATE, &mut action).expect("finite state");
    assert!(action.iter().all(|a| a.is_finite()));
    let mut state = STATE;
    state[2] = f64::NAN;
    let text = text_of(eval.mean(&state, &mut action), false);
    assert!(text.contains("dtheta (2) is NaN"), "{text}");
    text_of(eval.mean_and_std(&state, &mut mean, &mut std), false);
    text_of(eval.sample(&state, &mut rng, &mut action), false);
    text_of(
        eval.sample_scaled_with_mean(&state, &mut rng, 0.5, &mut action, &mut mean),
        false,
    );
}

#[test]
fn a_policy_refuses_a_short_state_or_buffer() {
    let policy = policy();
    let mut eval = policy.evaluator();
    let mut rng = Pcg64Mcg::seed_from_u64(1);
    let (mut action, mut mean, mut std) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let text = text_of(eval.mean(&STATE[..4], &mut action), true);
    assert!(
        text.contains("4 state values for 6 state dimensions"),
        "{text}"
    );
    let text = text_of(eval.mean(&STATE, &mut action[..2]), true);
    assert!(text.contains("action buffer of 2 for 3 actions"), "{text}");
    text_of(eval.mean_and_std(&STATE, &mut mean, &mut std[..1]), true);
    text_of(eval.sample(&STATE, &mut rng, &mut action[..1]), true);
    text_of(
        eval.sample_scaled_with_mean(&STATE, &mut rng, 1.0, &mut action, &mut mean[..2]),
        true,
    );
    // Longer buffers are fine: the extra entries are left alone.
    let mut long = [9.0; 5];
    eval.mean(&STATE, &mut long).expect("long buffer");
    assert_eq!(long[3..], [9.0, 9.0]);
}

#[test]
fn the_model_learner_refuses_queries_shorter_than_its_kernel_reads() {
    let kernel = Kernel::squared_exponential(&["s", "a"]);
    let inputs = Mat::from_fn(8, 2, |i, j| (i + j) as f64 * 0.3);
    let model = TransitionModel::fit(&kernel, inputs.as_ref(), 0.01).expect("model");
    let next = Mat::from_fn(8, 3, |i, j| ((i * j) % 5) as f64);
    let short = Mat::from_fn(4, 1, |i, _| i as f64);
    let text = text_of(model.expected(short.as_ref(), next.as_ref()), true);
    assert!(text.contains("1-column queries"), "{text}");
    let mut bad = Mat::from_fn(4, 2, |i, _| i as f64);
    bad[(1, 0)] = f64::NAN;
    let text = text_of(model.expected(bad.as_ref(), next.as_ref()), false);
    assert!(text.contains("query row 1 column 0 is NaN"), "{text}");
    let fine = Mat::from_fn(4, 2, |i, _| i as f64);
    let expected = model
        .expected(fine.as_ref(), next.as_ref())
        .expect("expected");
    assert_eq!((expected.nrows(), expected.ncols()), (4, 3));
}
