//! A small stand-in for the robot: the paper's damped velocity model (eq. 21) in the target
//! frame, to make samples with the shape of the real ones.
#![allow(dead_code)]

use faer::Mat;
use learn::Samples;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The reward used here: distance and angle to the target, and a little effort.
pub fn reward(s: &[f64], a: &[f64]) -> f64 {
    -(s[0] * s[0] + s[1] * s[1])
        - 0.1 * s[2] * s[2]
        - 0.001 * (a[0] * a[0] + a[1] * a[1] + 0.1 * a[2] * a[2])
}

/// One 0.05 s step of a robot whose velocity approaches the command by 40 % per step.
pub fn step(s: &[f64], a: &[f64]) -> [f64; 6] {
    let dt = 0.05;
    let v = [
        s[3] + 0.4 * (a[0] - s[3]),
        s[4] + 0.4 * (a[1] - s[4]),
        s[5] + 0.4 * (a[2] - s[5]),
    ];
    // The target moves opposite to the robot, and turns against its rotation.
    let (dx, dy) = (s[0] - v[0] * dt, s[1] - v[1] * dt);
    let turn = -v[2] * dt;
    let (sn, cs) = turn.sin_cos();
    let dtheta = (s[2] + turn + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    [
        cs * dx - sn * dy,
        sn * dx + cs * dy,
        dtheta,
        v[0],
        v[1],
        v[2],
    ]
}

/// `n` samples from random states and actions (a crude PD plus noise, as exploration).
/// The behaviour means are the P law, clamped.
pub fn samples(n: usize, seed: u64) -> Samples {
    let gain = 2.0;
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut states = Mat::<f64>::zeros(n, 6);
    let mut actions = Mat::<f64>::zeros(n, 3);
    let mut next = Mat::<f64>::zeros(n, 6);
    let mut means = Mat::<f64>::zeros(n, 3);
    let mut rewards = Vec::with_capacity(n);
    for i in 0..n {
        let mut u = |scale: f64| (rng.random::<f64>() * 2.0 - 1.0) * scale;
        let s = [u(2.0), u(2.0), u(3.0), u(1.5), u(1.5), u(3.0)];
        let a = [
            (gain * s[0] + u(1.0)).clamp(-3.0, 3.0),
            (gain * s[1] + u(1.0)).clamp(-3.0, 3.0),
            (gain * s[2] + u(2.0)).clamp(-10.0, 10.0),
        ];
        let s2 = step(&s, &a);
        for j in 0..6 {
            states[(i, j)] = s[j];
            next[(i, j)] = s2[j];
        }
        let mean = [
            (gain * s[0]).clamp(-3.0, 3.0),
            (gain * s[1]).clamp(-3.0, 3.0),
            (gain * s[2]).clamp(-10.0, 10.0),
        ];
        for j in 0..3 {
            actions[(i, j)] = a[j];
            means[(i, j)] = mean[j];
        }
        rewards.push(reward(&s, &a));
    }
    Samples {
        states,
        actions,
        rewards,
        next_states: next,
        behaviour_means: Some(means),
    }
}
