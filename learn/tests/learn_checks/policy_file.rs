//! A whole REPS iteration on robot-shaped samples, the policy file written and read back, and
//! every way a file can be wrong.

use crate::support;

use learn::policy_file::{self, Expected, PolicyFileError};
use learn::presets::{robot_move, ACTION_NAMES, STATE_NAMES};
use learn::{reps_iteration, MultiGpPolicy};

fn trained(n: usize, support: usize) -> MultiGpPolicy {
    let samples = support::samples(n, 5);
    let out = reps_iteration(&samples, &robot_move(support), 0, 5, "test").expect("iteration");
    assert!(out.reps.converged, "{:?}", out.reps);
    assert!((out.reps.kl - 0.5).abs() < 0.025, "KL {}", out.reps.kl);
    out.policy
}

#[test]
fn an_iteration_yields_a_policy_that_drives_towards_the_target() {
    let policy = trained(600, 150);
    assert_eq!(policy.support.chosen, 150);
    let mut eval = policy.evaluator();
    let mut action = [0.0; 3];
    // Target 1 m ahead and 1 m to the left, robot at rest: drive forward and left.
    eval.mean(&[1.0, 1.0, 0.0, 0.0, 0.0, 0.0], &mut action)
        .expect("evaluates");
    assert!(action[0] > 0.3 && action[1] > 0.3, "{action:?}");
    eval.mean(&[-1.0, -0.5, 0.0, 0.0, 0.0, 0.0], &mut action)
        .expect("evaluates");
    assert!(action[0] < -0.3 && action[1] < -0.1, "{action:?}");
    // Limits hold far outside the data.
    eval.mean(&[50.0, -50.0, 0.0, 0.0, 0.0, 0.0], &mut action)
        .expect("evaluates");
    assert!(action[0] <= 3.0 && action[1] >= -3.0);
    let mut mean = [0.0; 3];
    let mut std = [0.0; 3];
    eval.mean_and_std(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.0], &mut mean, &mut std)
        .expect("evaluates");
    assert!(std.iter().all(|s| *s > 0.0 && s.is_finite()));
    // The evaluator's single-precision deviation against the GP's exact one.
    for q in 0..30 {
        let s = [
            q as f64 * 0.13 - 2.0,
            1.0 - q as f64 * 0.07,
            q as f64 * 0.2 - 3.0,
            0.3,
            -0.2,
            0.1 * q as f64,
        ];
        eval.mean_and_std(&s, &mut mean, &mut std)
            .expect("evaluates");
        for (a, gp) in policy.gps.iter().enumerate() {
            let (m, v) = gp.mean_and_variance(&s, &mut gp.scratch()).expect("finite");
            let (low, high) = policy.action_limits[a];
            assert!((mean[a] - m.clamp(low, high)).abs() < 1e-12);
            assert!(
                (std[a] * std[a] - v).abs() < 1e-5 * gp.kernel.scale,
                "action {a}: variance {} vs exact {v}",
                std[a] * std[a]
            );
        }
    }
}

#[test]
fn a_saved_policy_loads_back_and_evaluates_the_same() {
    let policy = trained(300, 80);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("move.ron");
    let sum = policy_file::save(&policy, &path).expect("saves");
    assert_eq!(sum.len(), 64);
    let expected = Expected {
        state_names: Some(&STATE_NAMES),
        action_names: Some(&ACTION_NAMES),
    };
    let loaded = policy_file::load(&path, &expected).expect("loads");
    assert_eq!(loaded, policy);
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    let (mut ea, mut eb) = (policy.evaluator(), loaded.evaluator());
    for k in 0..20 {
        let s = [k as f64 * 0.1 - 1.0, 0.5, 0.3, 0.1, -0.2, 0.0];
        ea.mean(&s, &mut a).expect("evaluates");
        eb.mean(&s, &mut b).expect("evaluates");
        assert_eq!(a, b);
    }
}

#[test]
fn damaged_mismatched_and_inconsistent_files_are_refused_with_a_reason() {
    let policy = trained(300, 60);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("move.ron");
    policy_file::save(&policy, &path).expect("saves");
    let text = std::fs::read_to_string(&path).expect("read");
    let none = Expected::default();
    let load_text = |t: &str| policy_file::parse(t, "move.ron", &none);

    // One number changed: the checksum catches it.
    let at = text.find("coefficients:").expect("coefficients") + 20;
    let digit = text[at..]
        .find(|c: char| c.is_ascii_digit())
        .expect("digit")
        + at;
    let mut damaged = text.clone();
    let old = damaged.as_bytes()[digit];
    damaged.replace_range(digit..digit + 1, if old == b'7' { "3" } else { "7" });
    assert!(matches!(
        load_text(&damaged),
        Err(PolicyFileError::Checksum { .. })
    ));

    // Cut short: a parse error naming the file and position.
    let error = load_text(&text[..text.len() / 2]).expect_err("truncated");
    assert!(matches!(error, PolicyFileError::Parse { .. }));
    assert!(error.to_string().starts_with("move.ron:"), "{error}");

    // Another format or version.
    let other = text.replacen("stp-gp-policy", "something-else", 1);
    assert!(matches!(
        load_text(&other),
        Err(PolicyFileError::Format { .. })
    ));
    let newer = text.replacen("version: 2", "version: 9", 1);
    let error = load_text(&newer).expect_err("version");
    assert!(error.to_string().contains("format version 9"), "{error}");

    // A policy for other state dimensions.
    let wanted = ["x", "y"];
    let error = policy_file::parse(
        &text,
        "move.ron",
        &Expected {
            state_names: Some(&wanted),
            action_names: None,
        },
    )
    .expect_err("mismatch");
    assert!(matches!(error, PolicyFileError::Mismatch { .. }), "{error}");

    // Consistent checksum, inconsistent contents.
    let mut broken = policy.clone();
    broken.gps[1].coefficients.pop();
    let file = policy_file::PolicyFile {
        format: policy_file::FORMAT.into(),
        version: policy_file::VERSION,
        checksum: policy_file::checksum(&broken).expect("checksum"),
        policy: broken,
    };
    let error = load_text(&ron::to_string(&file).expect("ron")).expect_err("inconsistent");
    assert!(error.to_string().contains("GP of action 1 (vy)"), "{error}");

    // The Cholesky factor is rebuilt on reading (the file does not carry it): a noise value
    // that is not positive, or more support points than a reader factors, is refused.
    let with_checksum = |p: MultiGpPolicy| {
        let file = policy_file::PolicyFile {
            format: policy_file::FORMAT.into(),
            version: policy_file::VERSION,
            checksum: policy_file::checksum(&p).expect("checksum"),
            policy: p,
        };
        ron::to_string(&file).expect("ron")
    };
    assert!(!text.contains("cholesky"), "the factor is not written");
    let mut negative = policy.clone();
    negative.gps[2].noise[5] = -1.0;
    let error = load_text(&with_checksum(negative)).expect_err("noise");
    assert!(error.to_string().contains("GP 2: "), "{error}");
    let mut huge = policy.clone();
    huge.gps[0].support_len = learn::gp::MAX_SUPPORT + 1;
    let error = load_text(&with_checksum(huge)).expect_err("support");
    assert!(error.to_string().contains("support points"), "{error}");

    // A missing file names the path.
    let error = policy_file::load(&dir.path().join("nope.ron"), &none).expect_err("missing");
    assert!(error.to_string().contains("nope.ron"));
    // And save refuses an inconsistent policy.
    let mut bad = policy.clone();
    bad.action_limits.pop();
    assert!(policy_file::save(&bad, &dir.path().join("bad.ron")).is_err());
}
