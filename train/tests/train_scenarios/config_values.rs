//! Every number of `configs/train.ron` is checked: each one in turn set to NaN, inf, -1, 0 and
//! 1e300 is refused with an error naming the file and the field, unless listed here as valid;
//! nothing panics. A path that is not a regular file is refused without blocking.

use std::path::Path;

use train::TrainConfig;
use vocab::config_file::senseless_values_accepted;

const TRAIN_RON: &str = include_str!("../../../configs/train.ron");

#[test]
fn every_number_of_the_training_config_is_checked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("train.ron");
    let name = path.display().to_string();
    // Valid zeros: any seed, no reset, no noise, no border margin, a weight or smoothing of
    // the reward left out, no fading, no minimum deviation.
    let allowed = [
        "seed",
        "sampling.reset_probability",
        "sampling.target_distance.0",
        "sampling.border_margin",
        "initial_noise.0",
        "initial_noise.1",
        "initial_noise.2",
        "exploration.start",
        "exploration.min",
        "reward.position",
        "reward.angle",
        "reward.effort",
        "reward.eps",
        "reward.outside",
        "learner.fade_radius",
        "law_search.min_deviation",
        "evaluation.seed",
    ]
    .map(|field| (field, "0"));
    let wrong = senseless_values_accepted(&name, TRAIN_RON, &allowed, |_, text| {
        std::fs::write(&path, text).map_err(|e| e.to_string())?;
        TrainConfig::load(&path)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn a_training_config_that_is_no_regular_file_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut paths = vec![
        Path::new("/dev/zero").to_path_buf(),
        dir.path().to_path_buf(),
    ];
    let fifo = dir.path().join("fifo.ron");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        paths.push(fifo);
    }
    for path in paths {
        let e = TrainConfig::load(&path)
            .expect_err("not a file")
            .to_string();
        assert!(
            e.contains(&path.display().to_string()) && e.contains("not a regular file"),
            "{e}"
        );
    }
}

#[test]
fn a_border_margin_wider_than_half_the_field_is_refused() {
    // With 5 m no pose of the 9 x 6 m training field is inside the margin: the sampler only
    // drove back to the centre, for minutes, until its guard gave up.
    let mut config = TrainConfig::builtin().expect("built in");
    config.sampling.border_margin = 5.0;
    let e = config.check().expect_err("5 m");
    assert!(e.starts_with("sampling.border_margin:"), "{e}");
}

#[test]
fn about_as_many_value_centres_as_samples_are_refused_naming_both() {
    let text = TRAIN_RON.replace("samples_per_iteration: 2000", "samples_per_iteration: 500");
    let e = TrainConfig::from_ron("train.ron", &text).expect_err("300 centres for 500 samples");
    let e = e.to_string();
    assert!(
        e.contains("learner.value_centres") && e.contains("samples_per_iteration (500)"),
        "{e}"
    );
    let text = TRAIN_RON.replace("samples_per_iteration: 2000", "samples_per_iteration: 600");
    assert!(TrainConfig::from_ron("train.ron", &text).is_ok());
}

#[test]
fn an_lstd_value_function_is_refused_with_the_dual_weights_or_a_discount_of_one() {
    let lstd = |discount: &str, weighting: &str| {
        TRAIN_RON.replace(
            "weighting: joint,",
            &format!("weighting: {weighting},\n        value_fit: lstd(discount: {discount}),"),
        )
    };
    let e = TrainConfig::from_ron("train.ron", &lstd("0.95", "joint")).expect_err("joint");
    let e = e.to_string();
    assert!(
        e.contains("learner.value_fit") && e.contains("weighting: advantage"),
        "{e}"
    );
    let e = TrainConfig::from_ron("train.ron", &lstd("1.0", "advantage")).expect_err("1.0");
    let e = e.to_string();
    assert!(
        e.contains("learner.value_fit") && e.contains("discount"),
        "{e}"
    );
    assert!(TrainConfig::from_ron("train.ron", &lstd("0.95", "advantage")).is_ok());
}

#[test]
fn a_noise_step_outside_zero_to_one_is_refused_by_name() {
    for step in [0.0, -0.5, 1.5, f64::NAN] {
        let mut config = TrainConfig::builtin().expect("built in");
        config.learner.noise_step = Some(step);
        let e = config.check().expect_err("refused");
        assert!(e.starts_with("learner.noise_step:"), "step {step}: {e}");
    }
    let mut config = TrainConfig::builtin().expect("built in");
    config.learner.noise_step = Some(0.5);
    assert!(config.check().is_ok());
    // Written as RON it is the same field.
    let text = TRAIN_RON.replace(
        "fade_radius: 0.1,",
        "fade_radius: 0.1,\n        noise_step: Some(0.5),",
    );
    let from_text = TrainConfig::from_ron("train.ron", &text).expect("parses");
    assert_eq!(from_text.learner.noise_step, Some(0.5));
}
