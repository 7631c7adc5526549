//! Evaluating a policy (section 5.3): its mean, or `pd_move` without one, drives the
//! configuration's evaluation moves; and the policies learning is measured against (the base
//! law alone, the GPs that know nothing). Used by the training loop and the law search.

use std::path::Path;
use std::sync::Arc;

use engine::geometry::Pose;
use faer::Mat;
use learn::iteration::IterationConfig;
use learn::MultiGpPolicy;
use skills::gp_move::GpMoveParams;
use skills::policy_store::PolicyStore;
use skills::{MoveSkill, SkillCommand};

use crate::config::TrainConfig;
use crate::trials::{run_trials, TrialSettings, TrialSummary};
use crate::TrainError;

/// A policy that is its base controller alone: every GP is fitted to a zero correction (one
/// support point at the zero state), so its mean is the base law exactly. The reference a
/// residual policy's learning is measured against.
pub fn base_only_policy(
    config: &IterationConfig,
    base: learn::BaseController,
) -> Result<MultiGpPolicy, TrainError> {
    zero_correction_policy(config, Some(base))
}

/// What a policy of GPs that know nothing records as its support.
fn no_support() -> learn::SupportRecord {
    learn::SupportRecord {
        method: "none (base law alone)".into(),
        max_points: 0,
        from_samples: 0,
        chosen: 1,
    }
}

/// One GP per kernel fitted to a single zero at the origin with full weight: a zero mean
/// everywhere (the correction that knows nothing).
fn knowing_nothing<'a>(
    kernels: impl Iterator<Item = &'a learn::Kernel>,
    states: usize,
) -> Result<Vec<learn::WeightedGp>, TrainError> {
    let inputs = Mat::<f64>::zeros(1, states);
    let data = || learn::GpData {
        inputs: inputs.as_ref(),
        targets: &[0.0],
        weights: &[1.0],
    };
    Ok(kernels
        .map(|kernel| learn::WeightedGp::fit(kernel, data(), 1.0, None))
        .collect::<Result<Vec<_>, _>>()?)
}

/// The policy whose GPs know nothing (a zero mean) on `base`, or with None one that stands
/// still: the mean the first batch explores around with `first_batch: prior`.
pub fn zero_correction_policy(
    config: &IterationConfig,
    base: Option<learn::BaseController>,
) -> Result<MultiGpPolicy, TrainError> {
    let kernels = config.actions.iter().map(|a| &a.kernel);
    let gps = knowing_nothing(kernels, config.state_names.len())?;
    Ok(MultiGpPolicy {
        state_names: config.state_names.clone(),
        action_names: config.action_names.clone(),
        action_limits: config.action_limits.clone(),
        gps,
        base,
        support: no_support(),
        metadata: learn::PolicyMetadata {
            iteration: 0,
            seed: 0,
            samples: 0,
            mean_reward: 0.0,
            created_by: "the base controller alone".into(),
        },
    })
}

/// `policy`'s base law alone (its GPs replaced by ones that know nothing, with the same
/// kernels): the ablation of what the GP correction adds. None for a policy without a base.
pub fn base_law_of(policy: &MultiGpPolicy) -> Result<Option<MultiGpPolicy>, TrainError> {
    let Some(base) = policy.base.clone() else {
        return Ok(None);
    };
    let gps = knowing_nothing(
        policy.gps.iter().map(|gp| &gp.kernel),
        policy.state_names.len(),
    )?;
    Ok(Some(MultiGpPolicy {
        gps,
        support: no_support(),
        metadata: learn::PolicyMetadata {
            created_by: format!("the base law of {}", policy.metadata.created_by),
            ..policy.metadata.clone()
        },
        base: Some(base),
        ..policy.clone()
    }))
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
    let (mut settings, registry) = trial_setup(config, policy, count, seed);
    settings.robot = config.robot_spec()?.map(std::sync::Arc::new);
    run_trials(&settings, &registry)
}

/// The trials that evaluate `policy`'s mean (None: `pd_move`), and a skill registry whose
/// `gp_move` has the policy.
pub fn trial_setup(
    config: &TrainConfig,
    policy: Option<Arc<MultiGpPolicy>>,
    count: usize,
    seed: u64,
) -> (TrialSettings, skills::SkillRegistry) {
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
    let e = &config.evaluation;
    settings.limit_s = e.settle_seconds.unwrap_or(e.seconds);
    settings.return_s = e.settle_seconds.map(|_| e.seconds);
    settings.full_length = true;
    settings.reward = config.reward;
    settings.sample_period_s = config.sampling.sample_period_s;
    if let Some(policy) = policy {
        store.insert(Path::new(TRAINING_POLICY), policy);
    }
    (settings, registry)
}

/// The name the policy being evaluated goes by in its store.
const TRAINING_POLICY: &str = "<training>";
