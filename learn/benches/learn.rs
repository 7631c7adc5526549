//! Policy evaluation for one robot, and one whole REPS iteration at growing sample counts.

#[path = "../tests/learn_checks/support/mod.rs"]
mod support;

use std::time::{Duration, Instant};

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use learn::presets::robot_move;
use learn::reps_iteration;

fn policy_evaluation(c: &mut Criterion) {
    // 500 support points, trained on 1,500 samples.
    let samples = support::samples(1500, 11);
    let out = reps_iteration(&samples, &robot_move(500), 0, 11, "bench").expect("iteration");
    assert_eq!(out.policy.support.chosen, 500);
    let policy = out.policy;
    let mut eval = policy.evaluator();
    let states: Vec<[f64; 6]> = (0..64)
        .map(|k| {
            let t = k as f64 * 0.1;
            [
                t.sin() * 2.0,
                t.cos(),
                (t * 3.0).sin() * 3.0,
                0.5 * t.cos(),
                -0.3,
                0.2,
            ]
        })
        .collect();
    let mut group = c.benchmark_group("policy_500_support_6d_3_actions");
    let mut k = 0;
    group.bench_function("mean", |b| {
        let mut action = [0.0; 3];
        b.iter(|| {
            k = (k + 1) % states.len();
            eval.mean(black_box(&states[k]), &mut action)
                .expect("evaluates");
            action
        })
    });
    group.bench_function("mean_and_std", |b| {
        let (mut mean, mut std) = ([0.0; 3], [0.0; 3]);
        b.iter(|| {
            k = (k + 1) % states.len();
            eval.mean_and_std(black_box(&states[k]), &mut mean, &mut std)
                .expect("evaluates");
            (mean, std)
        })
    });
    group.finish();
}

fn reps_iterations(c: &mut Criterion) {
    let mut group = c.benchmark_group("reps_iteration");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    let mut timings = Vec::new();
    for n in [250usize, 500, 1000, 2000, 4000] {
        let samples = support::samples(n, 3);
        let config = robot_move(500.min(n));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let started = Instant::now();
                    let out = reps_iteration(&samples, &config, 0, 3, "bench").expect("iteration");
                    total += started.elapsed();
                    black_box(out.policy);
                }
                timings.push((n, total.as_secs_f64() / iters as f64));
                total
            })
        });
    }
    group.finish();
    // The exponent of time against samples, from the last measurement at each size.
    let mut last: Vec<(f64, f64)> = Vec::new();
    for (n, t) in &timings {
        match last.iter_mut().find(|(m, _)| *m == *n as f64) {
            Some(entry) => entry.1 = *t,
            None => last.push((*n as f64, *t)),
        }
    }
    if last.len() >= 2 {
        let k = last.len() as f64;
        let (sx, sy) = last
            .iter()
            .fold((0.0, 0.0), |(a, b), (n, t)| (a + n.ln(), b + t.ln()));
        let (mx, my) = (sx / k, sy / k);
        let num: f64 = last
            .iter()
            .map(|(n, t)| (n.ln() - mx) * (t.ln() - my))
            .sum();
        let den: f64 = last.iter().map(|(n, _)| (n.ln() - mx).powi(2)).sum();
        println!(
            "reps_iteration: time ~ samples^{:.2} over {:?}",
            num / den,
            last
        );
    }
}

criterion_group!(benches, policy_evaluation, reps_iterations);
criterion_main!(benches);
