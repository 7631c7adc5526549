//! Prints a policy's mean and deviation next to the PD law on a few states (a diagnostic).
use learn::policy_file::{load, Expected};
use skills::pd_move::PdGains;
use train::sampler::pd_action;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "policies/move.ron".into());
    let policy = match load(std::path::Path::new(&path), &Expected::default()) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let mut ev = policy.evaluator();
    let gains = PdGains::builtin();
    for g in &policy.gps {
        println!(
            "lambda {:.3e} scale {} linear {:?} bw {:?}",
            g.lambda,
            g.kernel.scale,
            g.linear.as_ref().map(|l| (&l.slopes, l.offset)),
            g.kernel
                .dims
                .iter()
                .map(|d| d.bandwidth)
                .collect::<Vec<_>>()
        );
    }
    for s in [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.02, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0, 2.0, 0.0, 0.0],
        [0.3, 0.0, 0.0, 1.5, 0.0, 0.0],
        [0.0, 0.1, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
    ] {
        let (mut m, mut sd) = ([0.0; 3], [0.0; 3]);
        ev.mean_and_std(&s, &mut m, &mut sd)
            .expect("a finite state");
        let pd = pd_action(&gains, &s);
        println!("{s:?}: mean {:.3?} std {:.3?} pd {:.3?}", m, sd, pd);
    }
}
