//! The multi-GP policy of section 3.3 (fig. 6): one weighted GP per action dimension, each with
//! its own kernel and exploration level, all reading the whole state; actions clamped to limits.

use std::borrow::Borrow;
use std::sync::Arc;

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::base::BaseController;
use crate::error::LearnError;
use crate::gp::{CompactFactor, GpScratch, WeightedGp};

/// How the support points were chosen from the weighted samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportRecord {
    /// `highest_weight` or `weighted_sample`.
    pub method: String,
    pub max_points: usize,
    pub from_samples: usize,
    pub chosen: usize,
}

/// Where a policy came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyMetadata {
    pub iteration: u32,
    pub seed: u64,
    pub samples: usize,
    /// Mean reward per sample of the data it was learned from.
    pub mean_reward: f64,
    /// Free text: the command or script that produced it.
    pub created_by: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultiGpPolicy {
    pub state_names: Vec<String>,
    pub action_names: Vec<String>,
    /// `(low, high)` per action.
    pub action_limits: Vec<(f64, f64)>,
    /// One GP per action, in the order of `action_names`.
    pub gps: Vec<WeightedGp>,
    /// When given, the GPs model the difference to this controller, whose action is added.
    #[serde(default)]
    pub base: Option<BaseController>,
    pub support: SupportRecord,
    pub metadata: PolicyMetadata,
}

impl MultiGpPolicy {
    /// Checks that the policy can be evaluated: one GP and one limit per action, every GP
    /// consistent with the state size.
    pub fn check(&self) -> Result<(), String> {
        let actions = self.action_names.len();
        if self.gps.len() != actions || self.action_limits.len() != actions {
            return Err(format!(
                "{actions} actions, {} GPs, {} action limits",
                self.gps.len(),
                self.action_limits.len()
            ));
        }
        for (a, (gp, (low, high))) in self.gps.iter().zip(&self.action_limits).enumerate() {
            gp.check(self.state_names.len())
                .map_err(|e| format!("GP of action {} ({}): {e}", a, self.action_names[a]))?;
            if !(low.is_finite() && high.is_finite() && low < high) {
                return Err(format!(
                    "action {}: limits ({low}, {high}) are not an interval",
                    self.action_names[a]
                ));
            }
        }
        if let Some(base) = &self.base {
            base.check(self.state_names.len(), actions)?;
        }
        Ok(())
    }

    /// An evaluator with its buffers, so that each evaluation allocates nothing.
    pub fn evaluator(&self) -> PolicyEvaluator<&MultiGpPolicy> {
        PolicyEvaluator::new(self)
    }
}

/// Policies with more actions than this have no base controller added beyond it.
const MAX_ACTIONS: usize = 8;

/// Evaluates a policy (borrowed, or shared as `Arc<MultiGpPolicy>`) without allocating. The
/// single-precision factors behind the deviation are built on the first call that needs them,
/// so an evaluator used for the mean alone is cheap to create.
pub struct PolicyEvaluator<P: Borrow<MultiGpPolicy>> {
    policy: P,
    scratch: Vec<GpScratch>,
    factors: Vec<CompactFactor>,
}

/// An evaluator that owns a share of its policy (a skill keeps one per robot).
pub type SharedEvaluator = PolicyEvaluator<Arc<MultiGpPolicy>>;

impl<P: Borrow<MultiGpPolicy>> PolicyEvaluator<P> {
    pub fn new(policy: P) -> PolicyEvaluator<P> {
        let scratch = policy
            .borrow()
            .gps
            .iter()
            .map(WeightedGp::scratch)
            .collect();
        PolicyEvaluator {
            policy,
            scratch,
            factors: Vec::new(),
        }
    }

    pub fn policy(&self) -> &MultiGpPolicy {
        self.policy.borrow()
    }

    /// A state of the policy's dimensions, finite, and every output buffer (name, length)
    /// long enough for the actions: what evaluation reads and writes.
    fn check(&self, state: &[f64], buffers: &[(&str, usize)]) -> Result<(), LearnError> {
        let policy = self.policy.borrow();
        let (dims, actions) = (policy.state_names.len(), policy.gps.len());
        if state.len() != dims {
            return Err(LearnError::Shape {
                what: "policy evaluation",
                detail: format!("{} state values for {dims} state dimensions", state.len()),
            });
        }
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(LearnError::Invalid {
                what: "policy evaluation",
                detail: format!("state {} ({i}) is {}", policy.state_names[i], state[i]),
            });
        }
        if let Some((name, len)) = buffers.iter().find(|(_, len)| *len < actions) {
            return Err(LearnError::Shape {
                what: "policy evaluation",
                detail: format!("{name} buffer of {len} for {actions} actions"),
            });
        }
        Ok(())
    }

    /// The base controller's action (zero without one) and the factor of the correction.
    fn base(&self, state: &[f64]) -> ([f64; MAX_ACTIONS], f64) {
        let mut out = [0.0; MAX_ACTIONS];
        let policy = self.policy.borrow();
        let mut gain = 1.0;
        if let Some(base) = &policy.base {
            let n = policy.gps.len().min(MAX_ACTIONS);
            base.action(state, &mut out[..n]);
            gain = base.correction_gain(state);
        }
        (out, gain)
    }

    /// The mean action (eq. 2, plus the base controller), clamped to the limits. A state that
    /// is not finite or not of the policy's dimensions, or a short buffer, is an error (and
    /// `action` is left as it was).
    pub fn mean(&mut self, state: &[f64], action: &mut [f64]) -> Result<(), LearnError> {
        self.check(state, &[("action", action.len())])?;
        let (base, gain) = self.base(state);
        let policy = self.policy.borrow();
        for (a, gp) in policy.gps.iter().enumerate() {
            let (low, high) = policy.action_limits[a];
            let b = base.get(a).copied().unwrap_or(0.0);
            action[a] = (b + gain * gp.mean(state, &mut self.scratch[a])?).clamp(low, high);
        }
        Ok(())
    }

    /// The mean and predictive variance of action `a` (the variance through the compact
    /// factor).
    fn moments(&mut self, a: usize, state: &[f64]) -> Result<(f64, f64), LearnError> {
        let policy = self.policy.borrow();
        if self.factors.is_empty() {
            self.factors = policy.gps.iter().map(CompactFactor::new).collect();
        }
        let gp = &policy.gps[a];
        let m = gp.mean(state, &mut self.scratch[a])?;
        let explained = self.factors[a].explained(&self.scratch[a].k);
        Ok((m, (gp.kernel.scale + gp.lambda - explained).max(gp.lambda)))
    }

    /// The mean (clamped) and the predictive standard deviation of every action; errors as
    /// `mean`.
    pub fn mean_and_std(
        &mut self,
        state: &[f64],
        mean: &mut [f64],
        std: &mut [f64],
    ) -> Result<(), LearnError> {
        self.check(state, &[("mean", mean.len()), ("std", std.len())])?;
        let (base, gain) = self.base(state);
        for a in 0..self.policy.borrow().gps.len() {
            let (low, high) = self.policy.borrow().action_limits[a];
            let (m, v) = self.moments(a, state)?;
            mean[a] = (base.get(a).copied().unwrap_or(0.0) + gain * m).clamp(low, high);
            std[a] = gain * v.sqrt();
        }
        Ok(())
    }

    /// An exploring action: the mean plus Gaussian noise of the predictive deviation, clamped;
    /// errors as `mean`.
    pub fn sample<R: Rng>(
        &mut self,
        state: &[f64],
        rng: &mut R,
        action: &mut [f64],
    ) -> Result<(), LearnError> {
        self.sample_scaled(state, rng, 1.0, action)
    }

    /// As `sample` with the deviation times `scale` (a decaying exploration): the clamped mean
    /// plus the scaled noise, clamped again.
    pub fn sample_scaled<R: Rng>(
        &mut self,
        state: &[f64],
        rng: &mut R,
        scale: f64,
        action: &mut [f64],
    ) -> Result<(), LearnError> {
        self.check(state, &[("action", action.len())])?;
        self.explore(state, rng, scale, action, None)
    }

    /// As `sample_scaled`, also writing the clamped mean the noise was added to.
    pub fn sample_scaled_with_mean<R: Rng>(
        &mut self,
        state: &[f64],
        rng: &mut R,
        scale: f64,
        action: &mut [f64],
        mean: &mut [f64],
    ) -> Result<(), LearnError> {
        self.check(state, &[("action", action.len()), ("mean", mean.len())])?;
        self.explore(state, rng, scale, action, Some(mean))
    }

    /// The exploring action at a checked state, and the mean when asked for.
    fn explore<R: Rng>(
        &mut self,
        state: &[f64],
        rng: &mut R,
        scale: f64,
        action: &mut [f64],
        mut mean_out: Option<&mut [f64]>,
    ) -> Result<(), LearnError> {
        let (base, gain) = self.base(state);
        for a in 0..self.policy.borrow().gps.len() {
            let (low, high) = self.policy.borrow().action_limits[a];
            let (m, v) = self.moments(a, state)?;
            let z: f64 = StandardNormal.sample(rng);
            let mean = (base.get(a).copied().unwrap_or(0.0) + gain * m).clamp(low, high);
            action[a] = (mean + scale * (gain * v.sqrt()) * z).clamp(low, high);
            if let Some(out) = mean_out.as_deref_mut() {
                out[a] = mean;
            }
        }
        Ok(())
    }
}
