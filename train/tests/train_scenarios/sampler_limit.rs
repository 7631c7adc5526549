//! The training sampler drives under the acceleration limit `gp_move` drives with (issue 16):
//! the action it draws is held as the wanted command, and what it sends follows it at the robot
//! spec's accelerations, in the field frame, every control frame, returns to the centre
//! included. The samples keep the drawn actions.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use train::field_robot::FieldRobot;
use train::run::iteration_config;
use train::sampler::{collect, Behaviour};
use train::TrainConfig;

#[test]
fn the_sampler_sends_commands_within_the_specs_acceleration() {
    let config = TrainConfig::builtin().expect("configs/train.ron");
    let mut field = FieldRobot::new(config.model, &config.realism, 3).expect("field");
    field.record_commands();
    // The first batch as training draws it: the base law with the initial noise.
    let mut behaviour = Behaviour::Noisy {
        base: iteration_config(&config).base,
        noise: config.initial_noise,
    };
    let mut rng = Pcg64Mcg::seed_from_u64(3);
    let count = 600;
    let (samples, stats) = collect(
        &mut field,
        &mut behaviour,
        &config.sampling,
        &config.reward,
        count,
        &mut rng,
    )
    .expect("samples");
    assert_eq!(samples.len(), count);
    assert!(
        stats.border_returns > 0,
        "{stats:?}: no return to the centre"
    );

    let dt = field.control_period();
    let limits = field.spec().limits.clone();
    let (linear, angular) = (
        limits.max_acceleration * dt,
        limits.max_angular_acceleration * dt,
    );
    let sent = field.sent();
    let hold = (config.sampling.sample_period_s / dt).round() as usize;
    assert!(sent.len() >= count * hold, "{} commands", sent.len());
    let (mut most_linear, mut most_angular) = (0.0f64, 0.0f64);
    for (k, pair) in sent.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let change = (b[0] - a[0]).hypot(b[1] - a[1]);
        let turn = (b[2] - a[2]).abs();
        assert!(
            change <= linear + 1e-9 && turn <= angular + 1e-9,
            "frame {k}: {a:?} -> {b:?} changes by {change} m/s and {turn} rad/s (limits {linear}, {angular})"
        );
        most_linear = most_linear.max(change);
        most_angular = most_angular.max(turn);
    }
    // The limit binds: the held actions jump by more than it from one sample to the next.
    assert!(most_linear > 0.99 * linear, "{most_linear}");
    assert!(most_angular > 0.99 * angular, "{most_angular}");

    // The samples hold what the behaviour drew, not what was sent: consecutive actions of a
    // rollout differ by far more than one frame's change (noise of 0.4 m/s).
    let jumps = (1..samples.len())
        .filter(|&i| {
            let a = &samples.actions;
            (a[(i, 0)] - a[(i - 1, 0)]).hypot(a[(i, 1)] - a[(i - 1, 1)]) > hold as f64 * linear
        })
        .count();
    assert!(jumps > count / 4, "{jumps} of {count} actions jump");
}
