//! The training loop: sample with the current policy (the noisy PD law first), run one REPS
//! iteration on the newest batches, evaluate the new policy's mean on rollouts independent of
//! the training data, log, repeat. The best policy by evaluation return is kept.

use std::sync::Arc;
use std::time::Instant;

use learn::hyper::LambdaRule;
use learn::iteration::IterationConfig;
use learn::presets::{robot_move, state_kernel};
use learn::{reps_iteration, MultiGpPolicy, Samples};
use serde::{Deserialize, Serialize};

use crate::arena::{Arena, Explore, InProcess, Stage};
use crate::checkpoint::{Best, Checkpoints, SamplesRecord, TrainState};
use crate::config::{base_controller, pd_base, FirstBatch, TrainConfig};
pub use crate::evaluation::{base_only_policy, evaluate, evaluate_on, zero_correction_policy};
use crate::law_search::{LawSearchLog, SearchState};
use crate::trials::TrialSummary;
use crate::TrainError;

/// One line of the per-iteration log.
#[derive(Debug, Clone, Serialize, Deserialize)]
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
    /// Robot time spent on the training so far (every robot's, summed), s.
    #[serde(default)]
    pub robot_seconds: f64,
    /// Of `seconds`, the wall time the arena spent on this iteration's rollouts (its batch and
    /// its evaluation); the rest is the learning's own cost.
    #[serde(default)]
    pub rollout_seconds: f64,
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
    c.value_fit = l.value_fit;
    c.support_method = l.support_method;
    c.base = base_controller(l);
    c.anchor_at_zero = l.anchor_at_zero;
    c.anchor_weight = l.anchor_weight.unwrap_or(1);
    c.noise_step = l.noise_step.unwrap_or(1.0);
    if !l.linear {
        c.linear = None;
    }
    c
}

/// Runs the whole training in process; `on_iteration` sees every log line as it is made.
pub fn train(
    config: &TrainConfig,
    created_by: &str,
    mut on_search: impl FnMut(&LawSearchLog),
    mut on_iteration: impl FnMut(&IterationLog),
) -> Result<TrainOutcome, TrainError> {
    check(config)?;
    let mut arena = InProcess::new(config)?;
    let mut state = TrainState::new(config);
    train_on(
        &mut arena,
        &mut state,
        config,
        created_by,
        &mut on_search,
        &mut on_iteration,
        &RunOptions::default(),
    )
}

/// The log line of an iteration that made no update: the last evaluation stands (the prior's
/// before the first update).
fn unchanged_line(
    state: &TrainState,
    iteration: u32,
    stats: &crate::sampler::SampleStats,
    samples: usize,
    started: Instant,
    rollout_seconds: f64,
) -> IterationLog {
    let last = state.log.last();
    let prior = state.prior_reference.as_ref();
    let pick = |from_log: fn(&IterationLog) -> f64, from_prior: fn(&TrialSummary) -> f64| {
        last.map(from_log)
            .or(prior.map(from_prior))
            .unwrap_or(f64::NAN)
    };
    IterationLog {
        iteration,
        samples,
        rollouts: stats.rollouts,
        border_returns: stats.border_returns,
        dropped_non_finite: stats.dropped_non_finite,
        batch_mean_reward: stats.mean_reward,
        eval_return: pick(|l| l.eval_return, |p| p.mean_return),
        eval_mean_offset_m: pick(|l| l.eval_mean_offset_m, |p| p.mean_offset_m),
        eval_offset_ci95_m: pick(|l| l.eval_offset_ci95_m, |p| p.offset_ci95_m),
        eval_median_offset_m: pick(|l| l.eval_median_offset_m, |p| p.median_offset_m),
        eval_median_time_s: last
            .map(|l| l.eval_median_time_s)
            .or(prior.map(|p| p.median_time_s))
            .flatten(),
        eval_failures: last
            .map(|l| l.eval_failures)
            .or(prior.map(|p| p.failures))
            .unwrap_or(0),
        lambda: last.map(|l| l.lambda.clone()).unwrap_or_default(),
        // No weights were made (JSON, and so a checkpoint, has no NaN).
        eta: 0.0,
        kl: 0.0,
        reps_converged: false,
        seconds: started.elapsed().as_secs_f64(),
        robot_seconds: state.robot_seconds,
        rollout_seconds,
    }
}

/// A part of a checkpoint that its later parts need (a checkpoint edited by hand).
fn missing(what: &str) -> TrainError {
    TrainError::Config {
        path: "checkpoint".into(),
        detail: format!("{what} is missing"),
    }
}

fn check(config: &TrainConfig) -> Result<(), TrainError> {
    config.check().map_err(|detail| TrainError::Config {
        path: "training config".into(),
        detail,
    })
}

/// How a run on an arena is kept and cut short.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// A checkpoint after every evaluation of a reference and every iteration.
    pub checkpoints: Option<Checkpoints>,
    /// Stop after this many iterations of the correction stage in this run (the checkpoint
    /// keeps the rest).
    pub stop_after: Option<u32>,
}

/// Runs the training on `arena` from `state` (a new one, or a checkpoint's).
pub fn train_on(
    arena: &mut dyn Arena,
    state: &mut TrainState,
    config: &TrainConfig,
    created_by: &str,
    on_search: &mut dyn FnMut(&LawSearchLog),
    on_iteration: &mut dyn FnMut(&IterationLog),
    options: &RunOptions,
) -> Result<TrainOutcome, TrainError> {
    check(config)?;
    let checkpoints = options.checkpoints.as_ref();
    let save = |state: &mut TrainState, arena: &dyn Arena| -> Result<(), TrainError> {
        state.robot_seconds = arena.robot_seconds();
        match checkpoints {
            Some(c) => c.write(state),
            None => Ok(()),
        }
    };
    let mut iteration_config = iteration_config(config);
    let e = &config.evaluation;
    if state.pd_reference.is_none() {
        arena.begin(Stage::References, 0)?;
        state.pd_reference = Some(arena.evaluate_on(config, None, e.rollouts, e.seed)?);
        save(state, arena)?;
    }
    let searched = match (&config.law_search, &iteration_config.base) {
        (Some(settings), Some(learn::BaseController::Braking(base))) => {
            Some((settings.clone(), base.clone()))
        }
        _ => None,
    };
    if let Some((settings, start)) = &searched {
        if state.start_reference.is_none() {
            arena.begin(Stage::References, 1)?;
            let policy = base_only_policy(
                &iteration_config,
                learn::BaseController::Braking(start.clone()),
            )?;
            state.start_reference =
                Some(arena.evaluate_on(config, Some(Arc::new(policy)), e.rollouts, e.seed)?);
            state.search = Some(SearchState::new(config, start.law, settings));
            save(state, arena)?;
        }
        while let Some(search) = state
            .search
            .as_mut()
            .filter(|s| s.done() < settings.iterations)
        {
            arena.begin(Stage::LawSearch, search.done())?;
            on_search(search.iterate(arena, config, &iteration_config, settings)?);
            save(state, arena)?;
        }
        state.law = state.search.as_ref().map(SearchState::law);
    }
    if let (Some(law), Some(learn::BaseController::Braking(base))) =
        (state.law, &mut iteration_config.base)
    {
        base.law = law;
    }
    if state.prior_reference.is_none() {
        arena.begin(Stage::BaseReferences, 0)?;
        state.base_reference = match &iteration_config.base {
            Some(base) => {
                let policy = base_only_policy(&iteration_config, base.clone())?;
                Some(arena.evaluate_on(config, Some(Arc::new(policy)), e.rollouts, e.seed)?)
            }
            None => None,
        };
        state.prior_reference = Some(match (config.first_batch, &state.base_reference) {
            (FirstBatch::Pd, _) => state
                .pd_reference
                .clone()
                .ok_or_else(|| missing("pd_reference"))?,
            (FirstBatch::Prior, Some(base)) => base.clone(),
            (FirstBatch::Prior, None) => {
                let still = zero_correction_policy(&iteration_config, None)?;
                arena.evaluate_on(config, Some(Arc::new(still)), e.rollouts, e.seed)?
            }
        });
        save(state, arena)?;
    }
    let mut batches = state
        .batches
        .iter()
        .map(|b| b.samples())
        .collect::<Result<Vec<Samples>, String>>()
        .map_err(|detail| TrainError::Config {
            path: "checkpoint".into(),
            detail,
        })?;
    let mut current: Option<Arc<MultiGpPolicy>> = state.current.clone().map(Arc::new);
    let first = state.log.len() as u32;
    let last = match options.stop_after {
        Some(n) => config.iterations.min(first + n),
        None => config.iterations,
    };
    for iteration in first..last {
        let started = Instant::now();
        arena.begin(Stage::Correction, iteration)?;
        let explore = match &current {
            Some(policy) => Explore::Policy {
                policy: policy.clone(),
                noise_scale: config.exploration.at(iteration),
            },
            None => match config.first_batch {
                FirstBatch::Prior => Explore::Noisy {
                    base: iteration_config.base.clone(),
                    noise: config.initial_noise,
                },
                FirstBatch::Pd => Explore::Noisy {
                    base: Some(pd_base(0.0)),
                    noise: config.initial_noise,
                },
            },
        };
        let collecting = Instant::now();
        let (batch, stats) = arena.collect(config, &explore, iteration)?;
        let mut rollout_seconds = collecting.elapsed().as_secs_f64();
        batches.push(batch);
        if batches.len() > config.keep_batches {
            batches.remove(0);
        }
        let samples = Samples::concat(&batches);
        iteration_config.reps.epsilon = config.learner.epsilon_at(iteration);
        let mut out = match reps_iteration(
            &samples,
            &iteration_config,
            iteration,
            config.seed,
            created_by,
        ) {
            Ok(out) => out,
            // A dual that did not converge gives no update: the policy stays as it was and the
            // next iteration samples again (a run of hours on a real field must not end here).
            Err(e @ learn::LearnError::NotConverged { .. }) => {
                tracing::warn!("iteration {iteration}: {e}; no update, the policy stays");
                let line = unchanged_line(
                    state,
                    iteration,
                    &stats,
                    samples.len(),
                    started,
                    rollout_seconds,
                );
                on_iteration(&line);
                state.log.push(line);
                state.batches = batches.iter().map(SamplesRecord::of).collect();
                save(state, arena)?;
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        out.policy.metadata.mean_reward = stats.mean_reward;
        let policy = Arc::new(out.policy);
        let evaluating = Instant::now();
        let evaluation = arena.evaluate_on(config, Some(policy.clone()), e.rollouts, e.seed)?;
        rollout_seconds += evaluating.elapsed().as_secs_f64();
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
            robot_seconds: arena.robot_seconds(),
            rollout_seconds,
        };
        on_iteration(&line);
        if state
            .best
            .as_ref()
            .is_none_or(|b| evaluation.mean_return > b.eval_return)
        {
            state.best = Some(Best {
                eval_return: evaluation.mean_return,
                iteration,
                policy: (*policy).clone(),
            });
        }
        state.log.push(line);
        state.batches = batches.iter().map(SamplesRecord::of).collect();
        state.current = Some((*policy).clone());
        current = Some(policy);
        save(state, arena)?;
    }
    let best = state.best.clone().ok_or_else(|| TrainError::Config {
        path: "training config".into(),
        detail: if state.log.is_empty() {
            "iterations must be at least 1".into()
        } else {
            "no iteration made an update: every REPS dual failed to converge (see the warnings)"
                .into()
        },
    })?;
    let law_search = match (&state.search, &state.start_reference) {
        (Some(search), Some(start)) => Some((search.log.clone(), start.clone())),
        _ => None,
    };
    Ok(TrainOutcome {
        pd_reference: state
            .pd_reference
            .clone()
            .ok_or_else(|| missing("pd_reference"))?,
        base_reference: state.base_reference.clone(),
        law_search,
        prior_reference: state
            .prior_reference
            .clone()
            .ok_or_else(|| missing("prior_reference"))?,
        best: best.policy,
        best_iteration: best.iteration,
        log: state.log.clone(),
    })
}
