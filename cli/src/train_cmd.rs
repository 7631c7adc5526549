//! `stp train`: the training loop of `train::run` from a RON config, with a progress bar, the
//! per-iteration log (CSV and JSON) and the best policy written as a policy file; in process,
//! or with `--url` on an external field (`train_external`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use train::run::{train, IterationLog};
use train::TrainConfig;

/// The shipped training config (built in too).
const DEFAULT_CONFIG: &str = "configs/train.ron";

#[derive(Debug, Args)]
pub struct TrainArgs {
    /// Training settings (RON).
    #[arg(long, default_value = DEFAULT_CONFIG)]
    pub config: PathBuf,
    /// Where the best policy goes.
    #[arg(long, default_value = "policies/move.ron")]
    pub out: PathBuf,
    /// The per-iteration log; `.csv` and `.json` beside each other (default: next to --out).
    #[arg(long)]
    pub log: Option<PathBuf>,
    /// Override the config's iterations.
    #[arg(long)]
    pub iterations: Option<u32>,
    /// Override the config's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    #[command(flatten)]
    pub external: crate::train_external::ExternalArgs,
}

pub fn csv_header() -> &'static str {
    "iteration,samples,rollouts,batch_mean_reward,eval_return,eval_mean_offset_m,eval_offset_ci95_m,eval_median_offset_m,eval_median_time_s,eval_failures,lambda_vx,lambda_vy,lambda_omega,eta,kl,reps_converged,seconds,robot_seconds,rollout_seconds"
}

pub fn csv_line(l: &IterationLog) -> String {
    let lambda = |i: usize| l.lambda.get(i).copied().unwrap_or(f64::NAN);
    format!(
        "{},{},{},{:.6},{:.4},{:.5},{:.5},{:.5},{},{},{:.3e},{:.3e},{:.3e},{:.4},{:.4},{},{:.2},{:.1},{:.2}",
        l.iteration,
        l.samples,
        l.rollouts,
        l.batch_mean_reward,
        l.eval_return,
        l.eval_mean_offset_m,
        l.eval_offset_ci95_m,
        l.eval_median_offset_m,
        l.eval_median_time_s
            .map_or(String::new(), |t| format!("{t:.2}")),
        l.eval_failures,
        lambda(0),
        lambda(1),
        lambda(2),
        l.eta,
        l.kl,
        l.reps_converged,
        l.seconds,
        l.robot_seconds,
        l.rollout_seconds
    )
}

pub fn run(args: &TrainArgs) -> Result<()> {
    // The shipped config when its default name is not found here (any working directory).
    let builtin = !args.config.exists() && args.config == std::path::Path::new(DEFAULT_CONFIG);
    let mut config = if builtin {
        TrainConfig::builtin()?
    } else {
        TrainConfig::load(&args.config)?
    };
    if let Some(n) = args.iterations {
        config.iterations = n;
    }
    if let Some(s) = args.seed {
        config.seed = s;
    }
    let created_by = format!(
        "stp train --config {} --out {} (iterations {}, seed {})",
        args.config.display(),
        args.out.display(),
        config.iterations,
        config.seed
    );
    let bar = indicatif::ProgressBar::new(config.iterations as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} iteration {pos}/{len} {elapsed} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let search_line = |l: &train::law_search::LawSearchLog| {
        format!(
            "law search {}: candidates' mean return {:.3} (best {:.3}); law acceleration {:.3} m/s^2, gain {:.2} 1/s, angular acceleration {:.1} rad/s^2",
            l.iteration,
            l.mean_candidate_return,
            l.best_candidate_return,
            l.acceleration,
            l.gain,
            l.angular_acceleration
        ) + &if l.direction == [0.0; 2] {
            String::new()
        } else {
            format!(
                ", direction {:.3} (cos 2 phi), {:.3} (cos 4 phi)",
                l.direction[0], l.direction[1]
            )
        }
    };
    let on_iteration = |line: &IterationLog| {
        bar.inc(1);
        bar.set_message(format!(
            "return {:.1}, offset {:.3} m, time {}, {:.0} robot-s",
            line.eval_return,
            line.eval_mean_offset_m,
            line.eval_median_time_s
                .map_or("-".to_string(), |t| format!("{t:.2} s")),
            line.robot_seconds
        ));
        say(&bar, csv_line(line));
    };
    let outcome = match &args.external.url {
        None => train(
            &config,
            &created_by,
            |l| say(&bar, search_line(l)),
            on_iteration,
        )?,
        Some(url) => {
            let outcome = crate::train_external::train_on_field(
                &args.external,
                url,
                &config,
                &created_by,
                &args.out,
                &|line| say(&bar, line),
                &search_line,
                on_iteration,
            )?;
            if outcome.log.len() < config.iterations as usize {
                bar.finish_and_clear();
                println!(
                    "stopped after {} of {} iterations (--stop-after); go on with --resume",
                    outcome.log.len(),
                    config.iterations
                );
            }
            outcome
        }
    };
    bar.finish_and_clear();
    println!("{}", reference_line("pd_move", &outcome.pd_reference));
    if let Some((_, start)) = &outcome.law_search {
        println!("{}", reference_line("the starting braking law", start));
    }
    if let Some(base) = &outcome.base_reference {
        println!("{}", reference_line("the base law alone", base));
    }
    if config.first_batch == train::config::FirstBatch::Prior && outcome.base_reference.is_none() {
        println!(
            "{}",
            reference_line("standing still (the prior)", &outcome.prior_reference)
        );
    }
    if let Some(dir) = args.out.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
        }
    }
    let mut best = outcome.best;
    best.metadata.created_by = created_by;
    learn::policy_file::save(&best, &args.out)?;
    let log = args
        .log
        .clone()
        .unwrap_or_else(|| args.out.with_extension("log"));
    let mut csv = String::from(csv_header());
    csv.push('\n');
    for line in &outcome.log {
        csv += &csv_line(line);
        csv.push('\n');
    }
    let csv_path = log.with_extension("csv");
    std::fs::write(&csv_path, csv).with_context(|| format!("{}", csv_path.display()))?;
    let json_path = log.with_extension("json");
    let json = serde_json::json!({
        "config": config,
        "iterations": outcome.log,
        "best_iteration": outcome.best_iteration,
        "pd_move_reference": reference_json(&outcome.pd_reference),
        "base_law_reference": outcome.base_reference.as_ref().map(reference_json),
        "prior_reference": reference_json(&outcome.prior_reference),
        "law_search": outcome.law_search.as_ref().map(|(log, start)| serde_json::json!({
            "iterations": log,
            "starting_law_reference": reference_json(start),
        })),
    });
    std::fs::write(&json_path, serde_json::to_string_pretty(&json)?)
        .with_context(|| format!("{}", json_path.display()))?;
    println!(
        "{} iterations in {:.0} s; best: iteration {} -> {}; log {} and {}",
        outcome.log.len(),
        started.elapsed().as_secs_f64(),
        outcome.best_iteration,
        args.out.display(),
        csv_path.display(),
        json_path.display()
    );
    Ok(())
}

/// A line above the progress bar, or on stderr when there is no terminal to draw it on.
fn say(bar: &indicatif::ProgressBar, line: String) {
    if bar.is_hidden() {
        eprintln!("{line}");
    } else {
        bar.println(line);
    }
}

/// One reference controller's evaluation, for the terminal.
fn reference_line(name: &str, r: &train::trials::TrialSummary) -> String {
    format!(
        "{name} on the evaluation rollouts: return {:.4}, offset {:.5} m (+- {:.5}), median offset {:.5} m, median time {}",
        r.mean_return,
        r.mean_offset_m,
        r.offset_ci95_m,
        r.median_offset_m,
        r.median_time_s.map_or("-".to_string(), |t| format!("{t:.2} s"))
    )
}

/// One reference controller's evaluation, for the JSON log (the keys of the iteration lines).
fn reference_json(r: &train::trials::TrialSummary) -> serde_json::Value {
    serde_json::json!({
        "eval_return": r.mean_return,
        "eval_mean_offset_m": r.mean_offset_m,
        "eval_offset_ci95_m": r.offset_ci95_m,
        "eval_median_offset_m": r.median_offset_m,
        "eval_median_time_s": r.median_time_s,
        "eval_failures": r.failures,
    })
}
