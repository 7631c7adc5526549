//! The anchor at zero (`IterationConfig::anchor_at_zero`, `anchor_weight`): a policy fitted to
//! actions that are all biased still takes about no action at the target at rest once the
//! anchor weighs enough, and it weighs by how many samples it counts as.

use crate::support;

use learn::presets::robot_move;
use learn::reps_iteration;

/// The policy's mean action at the zero state, fitted to samples whose actions carry a bias of
/// 0.5 m/s (and rad/s), with the anchor counting as `weight` samples.
fn action_at_zero(weight: usize) -> [f64; 3] {
    let mut samples = support::samples(400, 5);
    for i in 0..samples.len() {
        for a in 0..3 {
            samples.actions[(i, a)] += 0.5;
        }
    }
    let mut config = robot_move(200);
    config.anchor_at_zero = true;
    config.anchor_weight = weight;
    let out = reps_iteration(&samples, &config, 0, 5, "test").expect("iteration");
    assert_eq!(out.policy.support.chosen, 200);
    let mut action = [0.0; 3];
    out.policy
        .evaluator()
        .mean(&[0.0; 6], &mut action)
        .expect("mean");
    action
}

#[test]
fn a_heavier_anchor_holds_the_action_at_the_target_closer_to_zero() {
    let light = action_at_zero(1);
    let heavy = action_at_zero(100);
    for a in 0..3 {
        assert!(
            heavy[a].abs() < light[a].abs() && heavy[a].abs() < 0.1,
            "action {a}: {} with the anchor as one sample, {} as 100",
            light[a],
            heavy[a]
        );
    }
}
