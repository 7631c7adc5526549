//! The training loop: sample with the current policy (the noisy PD law first), run one REPS
//! iteration on the newest batches, evaluate the new policy's mean on rollouts independent of
//! the training data, log, repeat. The best policy by evaluation return is kept.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use engine::geometry::Pose;
use faer::Mat;
use learn::hyper::LambdaRule;
use learn::iteration::IterationConfig;
use learn::presets::{robot_move, state_kernel};
use learn::{reps_iteration, MultiGpPolicy, Samples, SharedEvaluator};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::Serialize;
use skills::gp_move::GpMoveParams;
use skills::policy_store::PolicyStore;
use skills::{MoveSkill, SkillCommand};

use crate::config::{base_controller, pd_base, FirstBatch, TrainConfig};
use crate::field_robot::FieldRobot;
use crate::law_search::LawSearchLog;
use crate::sampler::{collect, Behaviour};
use crate::trials::{run_trials, TrialSettings, TrialSummary};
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

/// A policy that is its base controller alone: every GP is fitted to a zero correction (one
/// support point at the zero state), so its mean is the base law exactly. The reference a
/// residual policy's learning is measured against.
pub fn base_only_policy(
    config: &IterationConfig,
    base: learn::BaseController,
) -> Result<MultiGpPolicy, TrainError> {
    zero_correction_policy(config, Some(base))
}

/// The policy whose GPs know nothing (a zero mean) on `base`, or with None one that stands
/// still: the mean the first batch explores around with `first_batch: prior`.
pub fn zero_correction_policy(
    config: &IterationConfig,
    base: Option<learn::BaseController>,
) -> Result<MultiGpPolicy, TrainError> {
    let ds = config.state_names.len();
    let inputs = Mat::<f64>::zeros(1, ds);
    let gps = config
        .actions
        .iter()
        .map(|action| {
            let data = learn::GpData {
                inputs: inputs.as_ref(),
                targets: &[0.0],
                weights: &[1.0],
            };
            learn::WeightedGp::fit(&action.kernel, data, 1.0, None)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MultiGpPolicy {
        state_names: config.state_names.clone(),
        action_names: config.action_names.clone(),
        action_limits: config.action_limits.clone(),
        gps,
        base,
        support: learn::SupportRecord {
            method: "none (base law alone)".into(),
            max_points: 0,
            from_samples: 0,
            chosen: 1,
        },
        metadata: learn::PolicyMetadata {
            iteration: 0,
            seed: 0,
            samples: 0,
            mean_reward: 0.0,
            created_by: "the base controller alone".into(),
        },
    })
}

/// Evaluates `policy`'s mean (or, with None, `pd_move`) on the configuration's evaluation set.
pub fn evaluate(
    config: &TrainConfig,
    policy: Option<Arc<MultiGpPolicy>>,
) -> Result<TrialSummary, TrainError> {
    let e = &config.evaluation;
    evaluate_on(config, policy, e.rollouts, e.seed)
}

/// As `evaluate` on `count` other moves drawn with `seed` (the evaluation's length, reward and
/// sample period).
pub fn evaluate_on(
    config: &TrainConfig,
    policy: Option<Arc<MultiGpPolicy>>,
    count: usize,
    seed: u64,
) -> Result<TrialSummary, TrainError> {
    let store = PolicyStore::default();
    let registry = skills::registry_with(store.clone());
    let command = match &policy {
        Some(_) => SkillCommand::GpMove(GpMoveParams {
            policy: Some(TRAINING_POLICY.into()),
            ..GpMoveParams::default()
        }),
        None => MoveSkill::PdMove.to(Pose::default()),
    };
    let mut settings = TrialSettings::new(command, config.model, &config.realism, count, seed);
    settings.limit_s = config.evaluation.seconds;
    settings.full_length = true;
    settings.reward = config.reward;
    settings.sample_period_s = config.sampling.sample_period_s;
    if let Some(policy) = policy {
        store.insert(Path::new(TRAINING_POLICY), policy);
    }
    run_trials(&settings, &registry)
}

/// The name the policy being evaluated goes by in its store.
const TRAINING_POLICY: &str = "<training>";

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
