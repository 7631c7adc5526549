//! One REPS iteration on synthetic robot samples (the paper's damped velocity model), with the
//! report a training run logs: `cargo run --release -p learn --example reps_iteration -- 2000`.

#[path = "../tests/learn_checks/support/mod.rs"]
mod support;

use std::time::Instant;

use learn::presets::robot_move;
use learn::reps_iteration;

fn main() {
    let n: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 1000,
        Some(Ok(n)) if n >= 10 => n,
        Some(_) => {
            eprintln!("usage: reps_iteration [SAMPLES >= 10]");
            std::process::exit(2);
        }
    };
    let samples = support::samples(n, 1);
    let config = robot_move(500.min(n));
    let started = Instant::now();
    match reps_iteration(&samples, &config, 0, 1, "examples/reps_iteration") {
        Ok(out) => {
            println!(
                "{n} samples: {:.2} s (model {:.2} s, dual {:.2} s, policy {:.2} s)",
                started.elapsed().as_secs_f64(),
                out.timings.model_s,
                out.timings.dual_s,
                out.timings.policy_s
            );
            println!(
                "REPS: {} Newton iterations, converged {}, eta {:.4}, KL {:.5} (epsilon {}), dual {:.5}, constraint {:.2e}",
                out.reps.iterations,
                out.reps.converged,
                out.reps.eta,
                out.reps.kl,
                config.reps.epsilon,
                out.reps.dual,
                out.reps.constraint_violation
            );
            println!(
                "policy: {} support points ({}), lambda per action {:?}",
                out.policy.support.chosen, out.policy.support.method, out.lambdas
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
