//! The paper's setting on the ideal model: GPs that learn the actions themselves (no base law),
//! the first batch explored around standing still. With the advantage weighting the policy
//! learns to drive to the target within a few iterations; the dual's joint weights, on the same
//! samples, stay near standing still.

use learn::Weighting;
use train::config::{BaseChoice, ExplorationSchedule, FirstBatch};
use train::run::train;
use train::TrainConfig;

fn from_scratch(weighting: Weighting) -> TrainConfig {
    let mut c = TrainConfig {
        model: sim::ModelKind::Ideal,
        realism: "none".into(),
        iterations: 3,
        samples_per_iteration: 1500,
        keep_batches: 2,
        first_batch: FirstBatch::Prior,
        initial_noise: [1.0, 1.0, 2.0],
        exploration: ExplorationSchedule {
            start: 2.0,
            decay: 1.0,
            min: 0.05,
        },
        law_search: None,
        ..TrainConfig::default()
    };
    c.sampling.sample_period_s = 0.1;
    c.sampling.reset_probability = 0.05;
    c.learner.base = BaseChoice::None;
    c.learner.linear = false;
    c.learner.squash = Some(1.0);
    c.learner.support_points = 500;
    c.learner.value_centres = 300;
    c.learner.lambda_bounds = (0.05, 1.0);
    c.learner.weighting = weighting;
    c.evaluation.rollouts = 30;
    c.check().expect("valid");
    c
}

#[test]
fn advantage_weighting_learns_to_move_from_scratch() {
    let outcome =
        train(&from_scratch(Weighting::Advantage), "test", |_| {}, |_| {}).expect("train");
    let still = outcome.prior_reference.mean_return;
    let returns: Vec<f64> = outcome.log.iter().map(|l| l.eval_return).collect();
    assert!(
        outcome.log.iter().all(|l| (l.kl - 0.5).abs() < 1e-6),
        "KL bound met: {:?}",
        outcome.log.iter().map(|l| l.kl).collect::<Vec<_>>()
    );
    let best = returns.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        best > still + 0.1 * still.abs(),
        "standing still {still:.1}, iterations {returns:?}"
    );
    let joint = train(&from_scratch(Weighting::Joint), "test", |_| {}, |_| {}).expect("train");
    let joint_best = joint
        .log
        .iter()
        .map(|l| l.eval_return)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        best > joint_best,
        "advantage {returns:?}, joint {:?}",
        joint.log.iter().map(|l| l.eval_return).collect::<Vec<_>>()
    );
}
