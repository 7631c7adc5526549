//! Episodic REPS over the braking law: from a cautious law the search learns a faster one,
//! which does better on moves it never drove.

use std::sync::Arc;

use learn::BaseController;
use train::config::{base_controller, BaseChoice};
use train::law_search::{search, LawSearchSettings};
use train::run::{base_only_policy, evaluate, iteration_config};
use train::TrainConfig;

#[test]
fn the_search_learns_a_faster_law_from_a_cautious_one() {
    let mut config = TrainConfig::default();
    config.learner.base = BaseChoice::Braking;
    config.learner.braking.acceleration = 0.6;
    config.learner.braking.gain = 3.0;
    config.evaluation.rollouts = 8;
    config.evaluation.seconds = 4.0;
    config.sampling.sample_period_s = 0.1;
    let settings = LawSearchSettings {
        iterations: 4,
        candidates: 6,
        moves: 3,
        epsilon: 0.5,
        start_deviation: 0.3,
        min_deviation: 0.1,
        evaluate_each: true,
        per_direction: false,
    };
    config.law_search = Some(settings.clone());
    config.check().expect("valid");
    let iteration = iteration_config(&config);
    let start = config.learner.braking;
    let mut lines = 0;
    let (law, log) = search(&config, &iteration, start, &settings, |_| lines += 1).expect("search");
    assert_eq!((lines, log.len()), (4, 4));
    assert!(
        log.iter().all(|l| (l.kl - 0.5).abs() < 1e-6),
        "KL bound met"
    );
    assert!(
        law.acceleration > start.acceleration,
        "{} -> {}",
        start.acceleration,
        law.acceleration
    );
    // On the evaluation moves (not the search's) the law found beats the one it started from.
    let alone = |law| {
        let Some(BaseController::Braking(mut base)) = base_controller(&config.learner) else {
            panic!("a braking base");
        };
        base.law = law;
        let policy = base_only_policy(&iteration, BaseController::Braking(base)).expect("policy");
        evaluate(&config, Some(Arc::new(policy)))
            .expect("evaluate")
            .mean_return
    };
    let (before, after) = (alone(start), alone(law));
    assert!(after > before, "return {before} -> {after}");
    // Each iteration's mean law was evaluated on the same moves (the last one is the law
    // found), and the robot time grows with every iteration.
    let last = log[3].evaluation.as_ref().expect("evaluated");
    assert!(
        (last.eval_return - after).abs() < 1e-12,
        "{} vs {after}",
        last.eval_return
    );
    assert!(log.iter().all(|l| l.evaluation.is_some()));
    assert!(log
        .windows(2)
        .all(|w| w[1].robot_seconds > w[0].robot_seconds));
}

#[test]
fn a_law_search_without_the_braking_base_is_refused() {
    let mut config = TrainConfig {
        law_search: Some(LawSearchSettings {
            evaluate_each: false,
            per_direction: false,
            iterations: 1,
            candidates: 3,
            moves: 1,
            epsilon: 0.5,
            start_deviation: 0.3,
            min_deviation: 0.1,
        }),
        ..TrainConfig::default()
    };
    let e = config.check().expect_err("pd base");
    assert!(e.contains("law_search needs learner.base: braking"), "{e}");
    config.learner.base = BaseChoice::Braking;
    let e = config.check().expect_err("three candidates");
    assert!(
        e.contains("law_search.candidates") && e.contains("is 3"),
        "{e}"
    );
}

#[test]
fn a_search_per_direction_moves_the_direction_coefficients_and_keeps_them_in_range() {
    let mut config = TrainConfig::default();
    config.learner.base = BaseChoice::Braking;
    config.evaluation.rollouts = 4;
    config.evaluation.seconds = 4.0;
    let settings = LawSearchSettings {
        iterations: 2,
        candidates: 6,
        moves: 3,
        epsilon: 0.5,
        start_deviation: 0.3,
        min_deviation: 0.1,
        evaluate_each: false,
        per_direction: true,
    };
    config.law_search = Some(settings.clone());
    config.check().expect("valid");
    let iteration = iteration_config(&config);
    let start = config.learner.braking;
    assert_eq!(start.direction, [0.0; 2]);
    let (law, log) = search(&config, &iteration, start, &settings, |_| {}).expect("search");
    // Five parameters searched: the two coefficients left zero, with deviations of their own.
    assert!(log.iter().all(|l| l.deviation.len() == 5));
    assert!(
        law.direction.iter().all(|c| *c != 0.0),
        "{:?}",
        law.direction
    );
    assert_eq!(law.direction, log[1].direction);
    law.check().expect("a law the policy accepts");
    // The law found drives: its policy is made and evaluated like any other.
    let Some(BaseController::Braking(mut base)) = base_controller(&config.learner) else {
        panic!("a braking base");
    };
    base.law = law;
    let policy = base_only_policy(&iteration, BaseController::Braking(base)).expect("policy");
    let s = evaluate(&config, Some(Arc::new(policy))).expect("evaluate");
    assert!(s.mean_return.is_finite());
}
