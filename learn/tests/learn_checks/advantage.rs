//! Advantage weighting needs the behaviour's mean actions, of the samples' shape; batches keep
//! them when concatenated. (What the weights prefer is tested in `learn::advantage` on made-up
//! Bellman errors and, on the simulated robot, by `train/tests/train_scenarios/learning_from_scratch.rs`.)

use crate::support;

use learn::presets::robot_move;
use learn::{reps_iteration, LearnError, Weighting};

#[test]
fn advantage_weighting_without_behaviour_means_is_refused() {
    let mut samples = support::samples(300, 2);
    samples.behaviour_means = None;
    let mut config = robot_move(100);
    config.weighting = Weighting::Advantage;
    match reps_iteration(&samples, &config, 0, 2, "test") {
        Err(LearnError::Invalid { what, detail }) => {
            assert_eq!(what, "samples");
            assert!(detail.contains("mean action"), "{detail}");
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|o| o.fit_weights.kl)
        ),
    }
}

#[test]
fn behaviour_means_of_the_wrong_shape_are_refused() {
    let mut samples = support::samples(300, 2);
    samples.behaviour_means = Some(faer::Mat::zeros(299, 3));
    let out = reps_iteration(&samples, &robot_move(100), 0, 2, "test");
    assert!(
        matches!(out, Err(LearnError::Shape { .. })),
        "{:?}",
        out.map(|_| ())
    );
}

#[test]
fn batches_concatenate_in_order_keeping_means_only_when_all_have_them() {
    let (a, b) = (support::samples(5, 1), support::samples(3, 2));
    let both = learn::Samples::concat(&[a.clone(), b.clone()]);
    assert_eq!(both.len(), 8);
    assert_eq!(both.states[(6, 4)], b.states[(1, 4)]);
    assert_eq!(both.rewards[4], a.rewards[4]);
    let means = both.behaviour_means.as_ref().expect("means");
    assert_eq!(
        means[(7, 2)],
        b.behaviour_means.as_ref().expect("b")[(2, 2)]
    );
    let mut c = b.clone();
    c.behaviour_means = None;
    assert!(learn::Samples::concat(&[a, c]).behaviour_means.is_none());
}

#[test]
fn an_lstd_value_function_feeds_the_advantage_weights() {
    let samples = support::samples(300, 2);
    let mut config = robot_move(100);
    config.weighting = Weighting::Advantage;
    let dual = reps_iteration(&samples, &config, 0, 2, "test").expect("the dual's errors");
    config.value_fit = learn::lstd::ValueFit::Lstd { discount: 0.9 };
    let lstd = reps_iteration(&samples, &config, 0, 2, "test").expect("LSTD's errors");
    // The same KL bound, other weights: the value function is not the dual's.
    assert!((lstd.fit_weights.kl - config.reps.epsilon).abs() < 1e-6);
    let differ = dual
        .fit_weights
        .relative
        .iter()
        .zip(&lstd.fit_weights.relative)
        .any(|(a, b)| (a - b).abs() > 1e-6);
    assert!(differ, "LSTD's weights equal the dual's");
    config.value_fit = learn::lstd::ValueFit::Lstd { discount: 1.0 };
    assert!(reps_iteration(&samples, &config, 0, 2, "test").is_err());
}
