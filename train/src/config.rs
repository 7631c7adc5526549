//! The settings of a training run (`configs/train.ron`).

use std::path::Path;

use learn::presets::MoveReward;
use serde::{Deserialize, Serialize};
use sim::ModelKind;

use crate::sampler::SamplingSettings;
use crate::TrainError;

/// How the policy of each iteration is learned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerSettings {
    /// Squashing (eq. 18) of the position dimensions, m; none: the plain squared exponential.
    pub squash: Option<f64>,
    /// Fit the linear part (eqs. 19-20) first.
    pub linear: bool,
    pub support_points: usize,
    pub support_method: learn::SupportMethod,
    /// What the GPs learn: the actions (`none`), or the correction to a base controller
    /// (residual learning; the policy file carries the base law): the PD baseline (`pd`) or the
    /// braking law (`braking`, with `braking`'s limits).
    pub base: BaseChoice,
    /// The braking base law's limits (used with `base: braking`).
    #[serde(default = "wheels_braking")]
    pub braking: learn::BrakingLaw,
    /// A support point at the zero state with a zero correction (see `IterationConfig`).
    pub anchor_at_zero: bool,
    /// With a base: the correction fades out within about this distance of the target,
    /// m (`LinearBase::fade_radius`; 0: no fading).
    pub fade_radius: f64,
    /// The KL bound of REPS.
    pub epsilon: f64,
    /// The weights the GPs are fitted with: the dual's (`joint`, eq. 9) or those of the part of
    /// the Bellman error that follows the exploration noise (`advantage`, `learn::advantage`).
    #[serde(default)]
    pub weighting: learn::Weighting,
    pub value_centres: usize,
    /// Bounds of lambda (chosen by the marginal likelihood).
    pub lambda_bounds: (f64, f64),
    /// GP bandwidths as this multiple of the median distance.
    pub bandwidth_factor: f64,
    /// Let the marginal likelihood also choose each GP's scale (signal variance) inside these
    /// bounds; none: the kernel's scale of 1. A residual policy needs it: with a scale of 1
    /// (m/s)^2 the GP takes the first batch's exploration noise for a correction.
    #[serde(default)]
    pub scale_bounds: Option<(f64, f64)>,
}

impl Default for LearnerSettings {
    fn default() -> Self {
        LearnerSettings {
            squash: Some(1.0),
            linear: true,
            support_points: 500,
            support_method: learn::SupportMethod::Spread,
            base: BaseChoice::Pd,
            braking: wheels_braking(),
            anchor_at_zero: true,
            fade_radius: 0.1,
            epsilon: 0.5,
            weighting: learn::Weighting::Joint,
            value_centres: 150,
            lambda_bounds: (1e-4, 1.0),
            bandwidth_factor: 1.0,
            scale_bounds: None,
        }
    }
}

/// The first iteration's behaviour.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstBatch {
    /// The policy's prior: the base law, or (learning the actions) standing still, plus the
    /// noise; the paper's start from a policy that knows nothing.
    #[default]
    Prior,
    /// The PD baseline plus the noise (a demonstration to start from).
    Pd,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseChoice {
    None,
    Pd,
    Braking,
}

/// The braking base law's default limits: what the wheeled robot follows without
/// overshooting (`scripts/tune_trajectory.lua`: planned with 2 m/s^2 it stays on the plan, with
/// its 3 m/s^2 it does not).
pub fn wheels_braking() -> learn::BrakingLaw {
    learn::BrakingLaw {
        acceleration: 2.0,
        gain: 8.0,
        max_speed: 3.0,
        angular_acceleration: 20.0,
        angular_gain: 8.0,
        max_angular: 8.0,
    }
}

/// The PD law of `configs/pd.ron` as a policy's base controller.
pub fn pd_base(fade_radius: f64) -> learn::BaseController {
    skills::pd_move::pd_base(&skills::pd_move::PdGains::builtin(), fade_radius)
}

/// The base controller the learner's settings name (None: the GPs learn the actions).
pub fn base_controller(l: &LearnerSettings) -> Option<learn::BaseController> {
    match l.base {
        BaseChoice::None => None,
        BaseChoice::Pd => Some(pd_base(l.fade_radius)),
        BaseChoice::Braking => Some(learn::BaseController::Braking(learn::BrakingBase {
            law: l.braking,
            fade_radius: l.fade_radius,
        })),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplorationSchedule {
    pub start: f64,
    pub decay: f64,
    pub min: f64,
}

impl ExplorationSchedule {
    pub fn at(&self, iteration: u32) -> f64 {
        (self.start * self.decay.powi(iteration.saturating_sub(1) as i32)).max(self.min)
    }
}

/// Section 5.3's evaluation: rollouts independent of the training data, the mean policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSettings {
    pub rollouts: usize,
    pub seconds: f64,
    pub seed: u64,
}

impl Default for EvaluationSettings {
    fn default() -> Self {
        EvaluationSettings {
            rollouts: 100,
            seconds: 5.0,
            seed: 1_000_003,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    pub seed: u64,
    pub model: ModelKind,
    pub realism: String,
    pub iterations: u32,
    pub samples_per_iteration: usize,
    /// REPS learns from the last this many batches (1: only the newest).
    pub keep_batches: usize,
    pub sampling: SamplingSettings,
    /// What drives the robot in the first iteration, with `initial_noise` added.
    #[serde(default)]
    pub first_batch: FirstBatch,
    /// Noise of the first iteration's actions (vx, vy, omega).
    pub initial_noise: [f64; 3],
    /// From the second iteration the exploration is the GP's predictive deviation times
    /// `max(start * decay^(iteration - 1), min)`: the deviation alone stays as high as the
    /// noise in the data it was fitted to (the paper's lambda that would not go to zero).
    pub exploration: ExplorationSchedule,
    pub reward: MoveReward,
    pub learner: LearnerSettings,
    /// With `base: braking`: first learn the braking law's parameters by episodic REPS from
    /// `learner.braking` (`crate::law_search`); the GPs then correct the law found.
    #[serde(default)]
    pub law_search: Option<LawSearchSettings>,
    pub evaluation: EvaluationSettings,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            seed: 1,
            model: ModelKind::Wheels,
            realism: "realistic".into(),
            iterations: 10,
            samples_per_iteration: 3000,
            keep_batches: 1,
            sampling: SamplingSettings::default(),
            first_batch: FirstBatch::Prior,
            initial_noise: [0.4, 0.4, 1.0],
            exploration: ExplorationSchedule {
                start: 0.5,
                decay: 0.8,
                min: 0.05,
            },
            reward: MoveReward::default(),
            learner: LearnerSettings::default(),
            law_search: None,
            evaluation: EvaluationSettings::default(),
        }
    }
}

const BUILTIN_TRAIN: &str = include_str!("../../configs/train.ron");

impl TrainConfig {
    /// `configs/train.ron` as compiled in (a test checks it parses and passes `check`).
    pub fn builtin() -> Result<TrainConfig, TrainError> {
        let bad = |detail: String| TrainError::Config {
            path: "configs/train.ron (built in)".into(),
            detail,
        };
        let config: TrainConfig = ron::from_str(BUILTIN_TRAIN).map_err(|e| bad(e.to_string()))?;
        config.check().map_err(bad)?;
        Ok(config)
    }

    /// Reads a RON file; errors name the file, line and column.
    pub fn load(path: &Path) -> Result<TrainConfig, TrainError> {
        let text = std::fs::read_to_string(path).map_err(|e| TrainError::Config {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        let config: TrainConfig = ron::from_str(&text).map_err(|e| TrainError::Config {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        config.check().map_err(|detail| TrainError::Config {
            path: path.display().to_string(),
            detail,
        })?;
        Ok(config)
    }

    pub fn check(&self) -> Result<(), String> {
        let s = &self.sampling;
        if !(s.sample_period_s > 0.0 && s.sample_period_s <= 1.0) {
            return Err(format!(
                "sampling.sample_period_s must lie in (0, 1], is {}",
                s.sample_period_s
            ));
        }
        if !(0.0..=1.0).contains(&s.reset_probability) {
            return Err(format!(
                "sampling.reset_probability must lie in [0, 1], is {}",
                s.reset_probability
            ));
        }
        if !(s.target_distance.0 >= 0.0 && s.target_distance.0 < s.target_distance.1) {
            return Err("sampling.target_distance must be (min, max) with 0 <= min < max".into());
        }
        if self.samples_per_iteration < 50 || self.samples_per_iteration > 20_000 {
            return Err(format!(
                "samples_per_iteration must lie in [50, 20000], is {}",
                self.samples_per_iteration
            ));
        }
        if self.keep_batches == 0 {
            return Err("keep_batches must be at least 1".into());
        }
        if self
            .initial_noise
            .iter()
            .any(|n| !(n.is_finite() && *n >= 0.0))
        {
            return Err("initial_noise must be three deviations >= 0".into());
        }
        let x = &self.exploration;
        if !(x.start >= 0.0 && x.decay > 0.0 && x.decay <= 1.0 && x.min >= 0.0) {
            return Err("exploration needs start >= 0, 0 < decay <= 1, min >= 0".into());
        }
        let l = &self.learner;
        if l.support_points == 0 || l.value_centres == 0 {
            return Err("learner.support_points and learner.value_centres must be positive".into());
        }
        if l.support_points >= learn::gp::MAX_SUPPORT {
            // One more point may be the anchor at zero; a policy file holds at most MAX_SUPPORT.
            return Err(format!(
                "learner.support_points must be below {} (what a policy file may hold)",
                learn::gp::MAX_SUPPORT
            ));
        }
        if l.epsilon.is_nan() || l.epsilon <= 0.0 {
            return Err(format!(
                "learner.epsilon must be positive, is {}",
                l.epsilon
            ));
        }
        if !(l.fade_radius.is_finite() && l.fade_radius >= 0.0) {
            return Err("learner.fade_radius must be >= 0".into());
        }
        if let Some((low, high)) = l.scale_bounds {
            if !(low > 0.0 && low < high && high.is_finite()) {
                return Err("learner.scale_bounds must be (min, max) with 0 < min < max".into());
            }
        }
        if let Some(base) = base_controller(l) {
            base.check(6, 3).map_err(|e| format!("learner: {e}"))?;
        }
        if let Some(search) = &self.law_search {
            if l.base != BaseChoice::Braking {
                return Err("law_search needs learner.base: braking".into());
            }
            search.check()?;
        }
        if !(l.lambda_bounds.0 > 0.0 && l.lambda_bounds.0 < l.lambda_bounds.1) {
            return Err("learner.lambda_bounds must be (min, max) with 0 < min < max".into());
        }
        if self.evaluation.rollouts == 0
            || self.evaluation.rollouts > 100_000
            || self.evaluation.seconds.is_nan()
            || self.evaluation.seconds <= 0.0
            || self.evaluation.seconds > 600.0
        {
            return Err("evaluation needs rollouts in [1, 100000] and seconds in (0, 600]".into());
        }
        if self.iterations > 10_000 || self.keep_batches == 0 || self.keep_batches > 100 {
            return Err("iterations must be at most 10000, keep_batches in [1, 100]".into());
        }
        Ok(())
    }
}

/// The search's settings (`law_search` in `configs/train.ron`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawSearchSettings {
    pub iterations: u32,
    /// Candidate laws per iteration.
    pub candidates: usize,
    /// Moves each candidate drives (the same for all candidates of an iteration).
    pub moves: usize,
    /// The KL bound between the candidates' weights and uniform.
    pub epsilon: f64,
    /// Starting deviation of each `ln` parameter (acceleration, gain, angular acceleration).
    pub start_deviation: f64,
    /// The deviations never fall below this (so the search keeps looking).
    pub min_deviation: f64,
}

impl LawSearchSettings {
    pub fn check(&self) -> Result<(), String> {
        if self.iterations == 0 || self.candidates < 4 || self.moves == 0 {
            return Err("law_search needs iterations >= 1, candidates >= 4 and moves >= 1".into());
        }
        if self.iterations > 1000 || self.candidates > 10_000 || self.moves > 100_000 {
            return Err(
                "law_search allows at most 1000 iterations, 10000 candidates, 100000 moves".into(),
            );
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let min_ok = self.min_deviation.is_finite() && self.min_deviation >= 0.0;
        if !(positive(self.epsilon) && positive(self.start_deviation) && min_ok) {
            return Err(
                "law_search: epsilon and start_deviation must be positive, min_deviation >= 0"
                    .into(),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_built_in_training_config_is_the_file_and_passes_its_checks() {
        let builtin = super::TrainConfig::builtin().expect("built in");
        let file = super::TrainConfig::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../configs/train.ron"
        )))
        .expect("the file");
        assert_eq!(builtin, file);
    }
}
