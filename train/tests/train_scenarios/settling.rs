//! The evaluation's settling (`evaluation.settle_seconds`): the return still sums the rollout's
//! first `seconds`, the offset is measured where the robot came to rest, and a settling time
//! shorter than the rollouts is refused by name.

use sim::ModelKind;
use train::run::evaluate;
use train::TrainConfig;

fn ideal(rollouts: usize, seconds: f64, settle: Option<f64>) -> TrainConfig {
    let mut c = TrainConfig {
        model: ModelKind::Ideal,
        realism: "none".into(),
        ..TrainConfig::default()
    };
    c.evaluation.rollouts = rollouts;
    c.evaluation.seconds = seconds;
    c.evaluation.settle_seconds = settle;
    c
}

#[test]
fn settling_keeps_the_return_and_measures_the_offset_at_rest() {
    // pd_move on 1.5 s moves: far from done after 1.5 s, at rest well within 12 s.
    let short = evaluate(&ideal(4, 1.5, None), None).expect("short");
    let settled = evaluate(&ideal(4, 1.5, Some(12.0)), None).expect("settled");
    assert!(
        (short.mean_return - settled.mean_return).abs() < 1e-9,
        "return {} against {}",
        short.mean_return,
        settled.mean_return
    );
    assert!(
        settled.mean_offset_m < 0.01 && short.mean_offset_m > 0.1,
        "offset {} at rest, {} after 1.5 s",
        settled.mean_offset_m,
        short.mean_offset_m
    );
    // A move that came to rest ends before the limit.
    assert!(
        settled.moves.iter().all(|m| m.driven_s < 12.0),
        "{:?}",
        settled.moves.iter().map(|m| m.driven_s).collect::<Vec<_>>()
    );
}

#[test]
fn a_settling_time_shorter_than_the_rollouts_is_refused() {
    let e = ideal(4, 5.0, Some(3.0)).check().expect_err("refused");
    assert!(e.contains("evaluation.settle_seconds"), "{e}");
    assert!(ideal(4, 5.0, Some(5.0)).check().is_ok());
}
