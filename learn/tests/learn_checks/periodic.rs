//! A periodic state dimension (the angle to turn, dtheta) stays periodic in the policy: the
//! linear part gets no slope along it, so the mean does not jump where the angle wraps at ±pi.
//! Policy files written with such a slope still load.

use std::f64::consts::PI;

use faer::Mat;
use learn::policy_file::{self, Expected};
use learn::presets::{robot_move, state_kernel};
use learn::{reps_iteration, GpData, LinearPrior, WeightedGp};

use crate::support;

/// Robot states at the half turn from both sides: `dtheta = pi - d` and `-pi + d`.
fn across_the_seam(k: usize, d: f64) -> ([f64; 6], [f64; 6]) {
    let t = k as f64;
    let a = [
        0.3 * t.sin(),
        -0.4 + 0.1 * t,
        PI - d,
        0.2,
        -0.1 * t.cos(),
        0.5,
    ];
    let mut b = a;
    b[2] = -PI + d;
    (a, b)
}

#[test]
fn a_gp_fitted_with_a_linear_part_has_no_slope_along_the_angle() {
    // Targets that grow with dtheta over (-pi, pi): a plane would take a slope of 1 along it.
    let n = 60;
    let x = Mat::from_fn(n, 6, |i, j| match j {
        2 => -PI + (i as f64 + 0.5) * 2.0 * PI / n as f64,
        _ => ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0,
    });
    let y: Vec<f64> = (0..n).map(|i| x[(i, 2)] + 0.5 * x[(i, 0)]).collect();
    let w = vec![1.0; n];
    let data = GpData {
        inputs: x.as_ref(),
        targets: &y,
        weights: &w,
    };
    let prior = LinearPrior {
        sigma_v: 2.0,
        sigma_b: 1.0,
    };
    let gp = WeightedGp::fit(&state_kernel(Some(1.0)), data, 0.05, Some(prior)).expect("fit");
    let linear = gp.linear.as_ref().expect("a linear part");
    assert_eq!(linear.slopes[2], 0.0, "slopes {:?}", linear.slopes);
    // The other dimensions keep theirs.
    assert!(linear.slopes[0] > 0.2, "slopes {:?}", linear.slopes);
    let mut scratch = gp.scratch();
    for k in 0..5 {
        let (a, b) = across_the_seam(k, 1e-9);
        let (ma, mb) = (gp.mean(&a, &mut scratch), gp.mean(&b, &mut scratch));
        let (ma, mb) = (ma.expect("mean"), mb.expect("mean"));
        assert!((ma - mb).abs() < 1e-6, "state {a:?}: {ma} and {mb}");
    }
}

#[test]
fn a_trained_policy_is_continuous_where_the_angle_wraps() {
    let samples = support::samples(300, 5);
    let out = reps_iteration(&samples, &robot_move(80), 0, 5, "test").expect("iteration");
    for gp in &out.policy.gps {
        let mut scratch = gp.scratch();
        for k in 0..8 {
            let (a, b) = across_the_seam(k, 1e-9);
            let ma = gp.mean(&a, &mut scratch).expect("mean");
            let mb = gp.mean(&b, &mut scratch).expect("mean");
            assert!((ma - mb).abs() < 1e-6, "state {a:?}: {ma} and {mb}");
        }
    }
}

#[test]
fn a_policy_file_with_a_slope_along_the_angle_still_loads() {
    let samples = support::samples(200, 3);
    let mut policy = reps_iteration(&samples, &robot_move(40), 0, 3, "test")
        .expect("iteration")
        .policy;
    // What earlier fits wrote: a slope on every dimension, the angle's included.
    for gp in &mut policy.gps {
        gp.linear.as_mut().expect("a linear part").slopes[2] = 0.25;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("old.ron");
    policy_file::save(&policy, &path).expect("saves");
    let loaded = policy_file::load(&path, &Expected::default()).expect("loads");
    assert_eq!(loaded, policy);
    // And it evaluates as written, slope and all.
    let gp = &loaded.gps[0];
    let (a, b) = across_the_seam(0, 1e-9);
    let mut scratch = gp.scratch();
    let jump = gp.mean(&a, &mut scratch).expect("mean") - gp.mean(&b, &mut scratch).expect("mean");
    assert!((jump - 0.25 * 2.0 * PI).abs() < 1e-6, "jump {jump}");
}
