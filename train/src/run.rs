//! The training loop: sample with the current policy (the noisy PD law first), run one REPS
//! iteration on the newest batches, evaluate the new policy's mean on rollouts independent of
//! the training data, log, repeat. The best policy by evaluation return is kept.

use std::sync::Arc;
use std::time::Instant;

use learn::hyper::LambdaRule;
use learn::iteration::IterationConfig;
use learn::presets::{robot_move, state_kernel};
use learn::{reps_iteration, MultiGpPolicy, Samples, SharedEvaluator};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use crate::config::{base_controller, pd_base, FirstBatch, TrainConfig};
pub use crate::evaluation::{base_only_policy, evaluate, evaluate_on, zero_correction_policy};
use crate::field_robot::FieldRobot;
use crate::law_search::LawSearchLog;
use crate::sampler::{collect, Behaviour};
use crate::trials::TrialSummary;
use crate::TrainError;

/// One line of the per-iteration log.
#[derive(Debug, Clone, Serialize)]
pub struct IterationLog {
    pub iteration: u32,
    /// Samples REPS learned from (all kept batches).
    pub samples: usize,
    pub rollouts: usize,
    pub border_returns: usize,
    pub dropped_non_finite: usize,
    /// Mean reward per sample of the newest batch (with exploration).
    pub batch_mean_reward: f64,
    /// Mean return of the evaluation rollouts (mean policy, no exploration).
    pub eval_return: f64,
    pub eval_mean_offset_m: f64,
    pub eval_offset_ci95_m: f64,
    pub eval_median_offset_m: f64,
    pub eval_median_time_s: Option<f64>,
    pub eval_failures: usize,
    /// Lambda of each action's GP.
    pub lambda: Vec<f64>,
    /// Temperature and KL to uniform of the weights the GPs were fitted with (the dual's, or
    /// the advantage's with `weighting: advantage`).
    pub eta: f64,
    pub kl: f64,
    pub reps_converged: bool,
    pub seconds: f64,
}

pub struct TrainOutcome {
    /// `pd_move` on the same evaluation rollouts.
    pub pd_reference: TrialSummary,
    /// The base controller alone (residual learning only) on the same rollouts: the law the
    /// GPs correct (after the law search, when there is one).
    pub base_reference: Option<TrialSummary>,
    /// The law search's log and its starting law alone on the evaluation rollouts.
    pub law_search: Option<(Vec<LawSearchLog>, TrialSummary)>,
    /// The mean the first batch explored around, on the same rollouts: where learning started
    /// (pd_move, the base law, or standing still for GPs that learn the actions from scratch).
    pub prior_reference: TrialSummary,
    pub best: MultiGpPolicy,
    pub best_iteration: u32,
    pub log: Vec<IterationLog>,
}

/// The learner's settings as one iteration's configuration.
pub fn iteration_config(config: &TrainConfig) -> IterationConfig {
    let l = &config.learner;
    let mut c = robot_move(l.support_points);
    for action in &mut c.actions {
        action.kernel = state_kernel(l.squash);
        action.lambda = LambdaRule::MarginalLikelihood {
            min: l.lambda_bounds.0,
            max: l.lambda_bounds.1,
        };
        action.median_bandwidths = Some(l.bandwidth_factor);
        action.scale_bounds = l.scale_bounds;
    }
    c.value_kernel = state_kernel(l.squash);
    c.value_centres = l.value_centres;
    c.reps.epsilon = l.epsilon;
    c.weighting = l.weighting;
    c.support_method = l.support_method;
    c.base = base_controller(l);
    c.anchor_at_zero = l.anchor_at_zero;
    if !l.linear {
        c.linear = None;
    }
    c
}

/// Runs the whole training; `on_iteration` sees every log line as it is made.
pub fn train(
    config: &TrainConfig,
    created_by: &str,
    mut on_search: impl FnMut(&LawSearchLog),
    mut on_iteration: impl FnMut(&IterationLog),
) -> Result<TrainOutcome, TrainError> {
    config.check().map_err(|detail| TrainError::Config {
        path: "training config".into(),
        detail,
    })?;
    let mut iteration_config = iteration_config(config);
    let pd_reference = evaluate(config, None)?;
    let searched = match (&config.law_search, &iteration_config.base) {
        (Some(settings), Some(learn::BaseController::Braking(base))) => {
            Some((settings.clone(), base.clone()))
        }
        _ => None,
    };
    let law_search = match searched {
        Some((settings, start)) => {
            let start_law = start.law;
            let start_policy =
                base_only_policy(&iteration_config, learn::BaseController::Braking(start))?;
            let start_reference = evaluate(config, Some(Arc::new(start_policy)))?;
            let (law, log) = crate::law_search::search(
                config,
                &iteration_config,
                start_law,
                &settings,
                &mut on_search,
            )?;
            if let Some(learn::BaseController::Braking(base)) = &mut iteration_config.base {
                base.law = law;
            }
            Some((log, start_reference))
        }
        None => None,
    };
    let base_reference = match &iteration_config.base {
        Some(base) => {
            let policy = base_only_policy(&iteration_config, base.clone())?;
            Some(evaluate(config, Some(Arc::new(policy)))?)
        }
        None => None,
    };
    let prior_reference = match (config.first_batch, &base_reference) {
        (FirstBatch::Pd, _) => pd_reference.clone(),
        (FirstBatch::Prior, Some(base)) => base.clone(),
        (FirstBatch::Prior, None) => {
            let still = zero_correction_policy(&iteration_config, None)?;
            evaluate(config, Some(Arc::new(still)))?
        }
    };
    let mut rng = Pcg64Mcg::seed_from_u64(config.seed);
    let mut field = FieldRobot::new(config.model, &config.realism, config.seed)?;
    let mut batches: Vec<Samples> = Vec::new();
    let mut current: Option<Arc<MultiGpPolicy>> = None;
    let mut best: Option<(f64, u32, MultiGpPolicy)> = None;
    let mut log = Vec::new();
    for iteration in 0..config.iterations {
        let started = Instant::now();
        let mut evaluator = current.clone().map(SharedEvaluator::new);
        let mut behaviour = match evaluator.as_mut() {
            Some(e) => Behaviour::Policy {
                evaluator: e,
                noise_scale: config.exploration.at(iteration),
            },
            None => match config.first_batch {
                FirstBatch::Prior => Behaviour::Noisy {
                    base: iteration_config.base.clone(),
                    noise: config.initial_noise,
                },
                FirstBatch::Pd => Behaviour::Noisy {
                    base: Some(pd_base(0.0)),
                    noise: config.initial_noise,
                },
            },
        };
        let (batch, stats) = collect(
            &mut field,
            &mut behaviour,
            &config.sampling,
            &config.reward,
            config.samples_per_iteration,
            &mut rng,
        )?;
        batches.push(batch);
        if batches.len() > config.keep_batches {
            batches.remove(0);
        }
        let samples = Samples::concat(&batches);
        let mut out = reps_iteration(
            &samples,
            &iteration_config,
            iteration,
            config.seed,
            created_by,
        )?;
        out.policy.metadata.mean_reward = stats.mean_reward;
        let policy = Arc::new(out.policy);
        let evaluation = evaluate(config, Some(policy.clone()))?;
        let line = IterationLog {
            iteration,
            samples: samples.len(),
            rollouts: stats.rollouts,
            border_returns: stats.border_returns,
            dropped_non_finite: stats.dropped_non_finite,
            batch_mean_reward: stats.mean_reward,
            eval_return: evaluation.mean_return,
            eval_mean_offset_m: evaluation.mean_offset_m,
            eval_offset_ci95_m: evaluation.offset_ci95_m,
            eval_median_offset_m: evaluation.median_offset_m,
            eval_median_time_s: evaluation.median_time_s,
            eval_failures: evaluation.failures,
            lambda: out.lambdas.clone(),
            eta: out.fit_weights.eta,
            kl: out.fit_weights.kl,
            reps_converged: out.reps.converged,
            seconds: started.elapsed().as_secs_f64(),
        };
        on_iteration(&line);
        if best
            .as_ref()
            .is_none_or(|(r, _, _)| evaluation.mean_return > *r)
        {
            best = Some((evaluation.mean_return, iteration, (*policy).clone()));
        }
        log.push(line);
        current = Some(policy);
    }
    let (_, best_iteration, best) = best.ok_or_else(|| TrainError::Config {
        path: "training config".into(),
        detail: "iterations must be at least 1".into(),
    })?;
    Ok(TrainOutcome {
        pd_reference,
        base_reference,
        law_search,
        prior_reference,
        best,
        best_iteration,
        log,
    })
}
