//! The vector environment of the move task (`train::gym`), in Rust alone: one step of 64
//! robots, 10 ms steps, each robot driven towards its target (the Python package's
//! `python/bench/vec_env_speed.py` times the same from Python; the difference is the cost of
//! the call).

use criterion::{criterion_group, criterion_main, Criterion};
use sim::ModelKind;
use train::gym::vector::{StepBuffers, VecMoveEnv};
use train::gym::{MoveEnvConfig, OBSERVATION_SIZE};

const ROBOTS: usize = 64;

fn step_64(c: &mut Criterion) {
    let mut group = c.benchmark_group("vec_move_env");
    for model in [ModelKind::Ideal, ModelKind::Wheels] {
        let mut task = MoveEnvConfig::builtin().expect("the built-in task");
        task.model = model;
        task.sampling.sample_period_s = 0.01;
        let mut envs = VecMoveEnv::new(task, ROBOTS, 1).expect("the environments");
        let mut obs = vec![0.0; ROBOTS * OBSERVATION_SIZE];
        envs.reset(Some(1), &mut obs).expect("reset");
        let mut finals = vec![0.0; ROBOTS * OBSERVATION_SIZE];
        let mut rewards = vec![0.0; ROBOTS];
        let (mut terminated, mut truncated) = (vec![false; ROBOTS], vec![false; ROBOTS]);
        let mut ends = vec![None; ROBOTS];
        let mut actions = vec![0.0; ROBOTS * 3];
        group.bench_function(format!("{}_64_robots_one_10ms_step", model.name()), |b| {
            b.iter(|| {
                // Towards the target, as the Python benchmark's agent.
                for (a, o) in actions.chunks_exact_mut(3).zip(obs.chunks_exact(6)) {
                    a.copy_from_slice(&[3.0 * o[0], 3.0 * o[1], 4.0 * o[2]]);
                }
                envs.step(
                    &actions,
                    StepBuffers {
                        observations: &mut obs,
                        rewards: &mut rewards,
                        terminated: &mut terminated,
                        truncated: &mut truncated,
                        final_observations: &mut finals,
                        ends: &mut ends,
                    },
                )
                .expect("step");
            })
        });
    }
    group.finish();
}

criterion_group!(benches, step_64);
criterion_main!(benches);
