//! The shrinking KL bound (`learner.epsilon_decay`): each update's weights meet
//! `epsilon * max(floor, rate^k)`, and a rate or floor outside (0, 1] is refused by name.

use learn::Weighting;
use train::config::{BaseChoice, EpsilonDecay, ExplorationSchedule, FirstBatch};
use train::run::train;
use train::TrainConfig;

/// The paper's setting, small: three updates of 400 samples.
fn small_from_scratch(decay: Option<EpsilonDecay>) -> TrainConfig {
    let mut c = TrainConfig {
        model: sim::ModelKind::Ideal,
        realism: "none".into(),
        iterations: 3,
        samples_per_iteration: 400,
        keep_batches: 2,
        first_batch: FirstBatch::Prior,
        initial_noise: [1.0, 1.0, 2.0],
        exploration: ExplorationSchedule {
            start: 2.0,
            decay: 1.0,
            min: 2.0,
        },
        law_search: None,
        ..TrainConfig::default()
    };
    c.learner.base = BaseChoice::None;
    c.learner.linear = false;
    c.learner.support_points = 100;
    c.learner.value_centres = 100;
    c.learner.weighting = Weighting::Advantage;
    c.learner.epsilon = 0.5;
    c.learner.epsilon_decay = decay;
    c.evaluation.rollouts = 3;
    c
}

#[test]
fn each_update_meets_its_shrunk_kl_bound() {
    let decay = EpsilonDecay {
        rate: 0.5,
        floor: 0.4,
    };
    let config = small_from_scratch(Some(decay));
    config.check().expect("valid");
    let outcome = train(&config, "test", |_| {}, |_| {}).expect("train");
    let kls: Vec<f64> = outcome.log.iter().map(|l| l.kl).collect();
    // 0.5, then 0.5 x 0.5, then the floor: 0.5 x 0.4.
    let bounds = [0.5, 0.25, 0.2];
    assert_eq!(kls.len(), bounds.len(), "{kls:?}");
    for (kl, bound) in kls.iter().zip(bounds) {
        assert!((kl - bound).abs() < 1e-6, "KL {kls:?} against {bounds:?}");
    }
}

#[test]
fn a_rate_or_floor_outside_zero_to_one_is_refused_by_name() {
    for (rate, floor, field) in [
        (0.0, 0.3, "learner.epsilon_decay.rate"),
        (1.5, 0.3, "learner.epsilon_decay.rate"),
        (f64::NAN, 0.3, "learner.epsilon_decay.rate"),
        (0.9, 0.0, "learner.epsilon_decay.floor"),
        (0.9, 2.0, "learner.epsilon_decay.floor"),
    ] {
        let e = small_from_scratch(Some(EpsilonDecay { rate, floor }))
            .check()
            .expect_err("refused");
        assert!(e.contains(field), "rate {rate}, floor {floor}: {e}");
    }
    assert!(small_from_scratch(Some(EpsilonDecay {
        rate: 1.0,
        floor: 1.0
    }))
    .check()
    .is_ok());
}
