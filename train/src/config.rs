//! The settings of a training run (`configs/train.ron`).

use std::path::Path;

use learn::presets::MoveReward;
use serde::{Deserialize, Serialize};
use sim::ModelKind;
use vocab::config_file::{count, positive, probability, within, FieldError};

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
    /// How many samples of full weight the anchor counts as (`IterationConfig::anchor_weight`);
    /// none: one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anchor_weight: Option<usize>,
    /// Fit the GPs to the behaviour's mean plus this fraction of the exploration noise, in
    /// (0, 1] (`IterationConfig::noise_step`: a step size on the policy); none: 1, the
    /// actions themselves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_step: Option<f64>,
    /// With a base: the correction fades out within about this distance of the target,
    /// m (`LinearBase::fade_radius`; 0: no fading).
    pub fade_radius: f64,
    /// The KL bound of REPS (of the first update; see `epsilon_decay`).
    pub epsilon: f64,
    /// Shrink the KL bound over the updates (`EpsilonDecay::at`); none: `epsilon` for every
    /// update.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon_decay: Option<EpsilonDecay>,
    /// The weights the GPs are fitted with: the dual's (`joint`, eq. 9) or those of the part of
    /// the Bellman error that follows the exploration noise (`advantage`, `learn::advantage`).
    #[serde(default)]
    pub weighting: learn::Weighting,
    /// With `weighting: advantage`: the Bellman errors of the dual (`dual`) or of a value
    /// function fitted by LSTD (`lstd(discount: 0.95)`, `learn::lstd`).
    #[serde(default)]
    pub value_fit: learn::lstd::ValueFit,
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

/// A KL bound that shrinks over the updates: every update refits the GPs to a new batch, and
/// a smaller bound late in a run keeps the new policy's weights closer to uniform, so one batch
/// moves the policy less.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpsilonDecay {
    /// Each update's bound is this times the one before, in (0, 1].
    pub rate: f64,
    /// Down to this fraction of `learner.epsilon`, in (0, 1].
    pub floor: f64,
}

impl EpsilonDecay {
    /// The KL bound of update `iteration` (0: the first) for a first bound of `epsilon`:
    /// `epsilon * max(floor, rate^iteration)`.
    pub fn at(&self, epsilon: f64, iteration: u32) -> f64 {
        let exponent = i32::try_from(iteration).unwrap_or(i32::MAX);
        epsilon * self.rate.powi(exponent).max(self.floor)
    }
}

impl LearnerSettings {
    /// The KL bound of update `iteration` (0: the first).
    pub fn epsilon_at(&self, iteration: u32) -> f64 {
        match &self.epsilon_decay {
            Some(decay) => decay.at(self.epsilon, iteration),
            None => self.epsilon,
        }
    }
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
            anchor_weight: None,
            noise_step: None,
            fade_radius: 0.1,
            epsilon: 0.5,
            epsilon_decay: None,
            weighting: learn::Weighting::Joint,
            value_fit: learn::lstd::ValueFit::Dual,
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
        direction: [0.0; 2],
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
    /// Each rollout's length, s: its return sums the rewards of this long.
    pub seconds: f64,
    pub seed: u64,
    /// Then let the mean policy drive on until the robot comes to rest, at most this long in
    /// all, s, and measure the final offset there (the paper's fig. 11: where the robot
    /// converged); None: the offset after `seconds`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_seconds: Option<f64>,
}

impl Default for EvaluationSettings {
    fn default() -> Self {
        EvaluationSettings {
            rollouts: 100,
            seconds: 5.0,
            seed: 1_000_003,
            settle_seconds: None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    pub seed: u64,
    pub model: ModelKind,
    pub realism: String,
    /// The robot trained on, a robot file (`configs/robot.ron`'s form; relative to the config
    /// file); None: the built-in robot. Its spec is the simulated robot's too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<std::path::PathBuf>,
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
            robot: None,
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
        Self::from_ron("configs/train.ron (built in)", BUILTIN_TRAIN)
    }

    /// Reads a RON file (a regular file of at most `vocab::config_file::MAX_CONFIG_BYTES`);
    /// errors name the file and the field, and for syntax errors the line and column.
    pub fn load(path: &Path) -> Result<TrainConfig, TrainError> {
        let text = vocab::read_config_file(path).map_err(|e| TrainError::Config {
            path: path.display().to_string(),
            detail: e.to_string(),
        })?;
        let mut config = Self::from_ron(&path.display().to_string(), &text)?;
        if let (Some(robot), Some(dir)) = (&config.robot, path.parent()) {
            if robot.is_relative() {
                config.robot = Some(dir.join(robot));
            }
        }
        config.robot_spec()?;
        Ok(config)
    }

    /// The robot the config names, read and checked (None: the built-in one).
    pub fn robot_spec(&self) -> Result<Option<vocab::RobotConfig>, TrainError> {
        let Some(path) = &self.robot else {
            return Ok(None);
        };
        let bad = |detail: String| TrainError::Config {
            path: path.display().to_string(),
            detail,
        };
        let text = vocab::read_config_file(path).map_err(|e| bad(e.to_string()))?;
        vocab::RobotConfig::from_ron(&path.display().to_string(), &text)
            .map(Some)
            .map_err(bad)
    }

    /// A training config's text, checked; `origin` (the file) names it in errors.
    pub fn from_ron(origin: &str, text: &str) -> Result<TrainConfig, TrainError> {
        let bad = |detail: String| TrainError::Config {
            path: origin.to_string(),
            detail,
        };
        let config: TrainConfig = ron::from_str(text)
            .map_err(|e| bad(vocab::config_file::describe_ron_error(text, &e)))?;
        config.check().map_err(bad)?;
        Ok(config)
    }

    /// Every value in its range; the error (`field: what is wrong`) names the field as written
    /// in `configs/train.ron` (`learner.lambda_bounds.0`).
    pub fn check(&self) -> Result<(), String> {
        self.check_values().map_err(|e| e.to_string())
    }

    fn check_values(&self) -> Result<(), FieldError> {
        count("iterations", self.iterations.into(), 1, 10_000)?;
        count(
            "samples_per_iteration",
            self.samples_per_iteration as u64,
            50,
            20_000,
        )?;
        count("keep_batches", self.keep_batches as u64, 1, 100)?;
        let s = &self.sampling;
        positive("sampling.sample_period_s", s.sample_period_s, 1.0)?;
        probability("sampling.reset_probability", s.reset_probability)?;
        interval(
            "sampling.target_distance",
            s.target_distance,
            0.0,
            20.0,
            true,
        )?;
        // The training field is 9 x 6 m: a margin of more than 2 m leaves no room to move.
        within("sampling.border_margin", s.border_margin, 0.0, 2.0)?;
        for (i, n) in self.initial_noise.iter().enumerate() {
            within(&format!("initial_noise.{i}"), *n, 0.0, 100.0)?;
        }
        let x = &self.exploration;
        within("exploration.start", x.start, 0.0, 100.0)?;
        positive("exploration.decay", x.decay, 1.0)?;
        within("exploration.min", x.min, 0.0, 100.0)?;
        let r = &self.reward;
        within("reward.position", r.position, 0.0, 1000.0)?;
        within("reward.angle", r.angle, 0.0, 1000.0)?;
        within("reward.effort", r.effort, 0.0, 1000.0)?;
        within("reward.eps", r.eps, 0.0, 10.0)?;
        within("reward.outside", r.outside, 0.0, 1000.0)?;
        let l = &self.learner;
        if let Some(squash) = l.squash {
            positive("learner.squash", squash, 100.0)?;
        }
        // The anchor at zero adds its points; a policy file holds at most MAX_SUPPORT.
        let anchors = l.anchor_weight.unwrap_or(1);
        count("learner.anchor_weight", anchors as u64, 1, 1000)?;
        count(
            "learner.support_points",
            l.support_points as u64,
            1,
            (learn::gp::MAX_SUPPORT - anchors) as u64,
        )?;
        if let Some(step) = l.noise_step {
            positive("learner.noise_step", step, 1.0)?;
        }
        let b = &l.braking;
        positive("learner.braking.acceleration", b.acceleration, 100.0)?;
        positive("learner.braking.gain", b.gain, 1000.0)?;
        positive("learner.braking.max_speed", b.max_speed, 20.0)?;
        positive(
            "learner.braking.angular_acceleration",
            b.angular_acceleration,
            1000.0,
        )?;
        positive("learner.braking.angular_gain", b.angular_gain, 1000.0)?;
        positive("learner.braking.max_angular", b.max_angular, 1000.0)?;
        within("learner.fade_radius", l.fade_radius, 0.0, 10.0)?;
        positive("learner.epsilon", l.epsilon, 100.0)?;
        if let Some(decay) = &l.epsilon_decay {
            positive("learner.epsilon_decay.rate", decay.rate, 1.0)?;
            positive("learner.epsilon_decay.floor", decay.floor, 1.0)?;
        }
        count("learner.value_centres", l.value_centres as u64, 1, 10_000)?;
        // As many value centres as samples make the dual unbounded (its features can match
        // any rewards): the first iteration learns from one batch.
        if l.value_centres * 2 > self.samples_per_iteration {
            return Err(FieldError::new(
                "learner.value_centres",
                format!(
                    "{} is more than half of samples_per_iteration ({}); the REPS dual is \
                     unbounded with about as many value centres as samples",
                    l.value_centres, self.samples_per_iteration
                ),
            ));
        }
        interval("learner.lambda_bounds", l.lambda_bounds, 0.0, 1e6, false)?;
        positive("learner.bandwidth_factor", l.bandwidth_factor, 1000.0)?;
        if let Some(bounds) = l.scale_bounds {
            interval("learner.scale_bounds", bounds, 0.0, 1e6, false)?;
        }
        l.value_fit
            .check()
            .map_err(|e| FieldError::new("learner.value_fit", e))?;
        if l.value_fit != learn::lstd::ValueFit::Dual && l.weighting == learn::Weighting::Joint {
            return Err(FieldError::new(
                "learner.value_fit",
                "an LSTD value function feeds the advantage weights: it needs weighting: advantage",
            ));
        }
        if let Some(base) = base_controller(l) {
            base.check(6, 3)
                .map_err(|e| FieldError::new("learner.base", e))?;
        }
        if let Some(search) = &self.law_search {
            if l.base != BaseChoice::Braking {
                return Err(FieldError::new(
                    "law_search",
                    "law_search needs learner.base: braking",
                ));
            }
            search.check_values().map_err(|e| e.under("law_search"))?;
        }
        let e = &self.evaluation;
        count("evaluation.rollouts", e.rollouts as u64, 1, 100_000)?;
        positive("evaluation.seconds", e.seconds, 600.0)?;
        if let Some(settle) = e.settle_seconds {
            positive("evaluation.settle_seconds", settle, 600.0)?;
            if settle < e.seconds {
                return Err(FieldError::new(
                    "evaluation.settle_seconds",
                    format!(
                        "{settle} is shorter than evaluation.seconds ({})",
                        e.seconds
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// An interval `(low, high)` with `low < high`, both finite in `[min, max]` (with `low_zero`
/// false, `low` above `min`); the error names the element (`field.0`, `field.1`).
fn interval(
    field: &str,
    (low, high): (f64, f64),
    min: f64,
    max: f64,
    low_zero: bool,
) -> Result<(), FieldError> {
    let low_field = format!("{field}.0");
    within(&low_field, low, min, max)?;
    if !low_zero && low == min {
        return Err(FieldError::new(
            low_field,
            format!("must be above {min}, is {low:?}"),
        ));
    }
    within(&format!("{field}.1"), high, min, max)?;
    if low >= high {
        return Err(FieldError::new(
            format!("{field}.1"),
            format!("(min, max) needs min < max, is ({low:?}, {high:?})"),
        ));
    }
    Ok(())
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
    /// Evaluate the search's mean law on the evaluation moves after every iteration (robot
    /// time spent only to watch the learning: for learning curves).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub evaluate_each: bool,
    /// Search the law's direction coefficients too (`BrakingLaw::direction`: how its
    /// deceleration depends on the direction to the target in the robot frame), from the
    /// starting law's, with `start_deviation` as their deviation.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub per_direction: bool,
}

impl LawSearchSettings {
    /// Every setting in its range; the error names the setting.
    pub fn check(&self) -> Result<(), String> {
        self.check_values().map_err(|e| format!("law_search.{e}"))
    }

    fn check_values(&self) -> Result<(), FieldError> {
        count("iterations", self.iterations.into(), 1, 1000)?;
        count("candidates", self.candidates as u64, 4, 10_000)?;
        count("moves", self.moves as u64, 1, 100_000)?;
        positive("epsilon", self.epsilon, 100.0)?;
        positive("start_deviation", self.start_deviation, 10.0)?;
        within("min_deviation", self.min_deviation, 0.0, 10.0)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_kl_bound_shrinks_by_its_rate_down_to_its_floor() {
        let decay = super::EpsilonDecay {
            rate: 0.9,
            floor: 0.3,
        };
        assert_eq!(decay.at(0.5, 0), 0.5);
        assert!((decay.at(0.5, 2) - 0.5 * 0.81).abs() < 1e-12);
        // 0.9^12 = 0.28 is below the floor.
        assert!((decay.at(0.5, 12) - 0.15).abs() < 1e-12);
        assert_eq!(decay.at(0.5, u32::MAX), 0.15);
        let mut settings = super::LearnerSettings::default();
        assert_eq!(settings.epsilon_at(7), settings.epsilon);
        settings.epsilon_decay = Some(decay);
        assert!((settings.epsilon_at(2) - 0.5 * 0.81).abs() < 1e-12);
    }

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
