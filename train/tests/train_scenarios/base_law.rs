//! The braking base law as training sees it: the base-alone reference policy drives exactly by
//! the law, and a config with an unusable law is refused naming the field.

use train::config::{base_controller, BaseChoice};
use train::run::{base_only_policy, iteration_config};
use train::TrainConfig;

fn braking_config() -> TrainConfig {
    let mut c = TrainConfig::default();
    c.learner.base = BaseChoice::Braking;
    c
}

#[test]
fn the_base_alone_policy_is_the_braking_law() {
    let c = braking_config();
    let base = base_controller(&c.learner).expect("a base");
    let policy = base_only_policy(&iteration_config(&c), base.clone()).expect("policy");
    policy.check().expect("consistent");
    let mut evaluator = policy.evaluator();
    for state in [
        [3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.4, -0.3, 1.0, 1.0, 0.5, 2.0],
        [0.01, 0.0, -0.02, 0.0, 0.0, 0.0],
    ] {
        let (mut mean, mut law) = ([0.0; 3], [0.0; 3]);
        evaluator.mean(&state, &mut mean).expect("a mean");
        base.action(&state, &mut law);
        for a in 0..3 {
            assert!(
                (mean[a] - law[a]).abs() < 1e-9,
                "{state:?}: {mean:?} vs {law:?}"
            );
        }
    }
    // Far away it drives at the law's full speed; 0.5 m out at sqrt(2 a d) = 1.41 m/s.
    let mut mean = [0.0; 3];
    evaluator
        .mean(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0], &mut mean)
        .expect("a mean");
    assert!((mean[0] - c.learner.braking.max_speed).abs() < 1e-9);
    evaluator
        .mean(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.0], &mut mean)
        .expect("a mean");
    assert!((mean[0] - 2.0f64.sqrt()).abs() < 1e-9, "{mean:?}");
}

#[test]
fn an_unusable_braking_law_or_scale_bound_is_refused() {
    let mut c = braking_config();
    c.learner.braking.acceleration = -1.0;
    let e = c.check().expect_err("negative acceleration");
    assert!(e.contains("learner") && e.contains("braking"), "{e}");
    let mut c = braking_config();
    c.learner.scale_bounds = Some((1.0, 0.1));
    let e = c.check().expect_err("empty interval");
    assert!(e.contains("scale_bounds"), "{e}");
    assert!(braking_config().check().is_ok());
}
