//! The multi-GP policy of section 3.3 (fig. 6): one weighted GP per action dimension, each with
//! its own kernel and exploration level, all reading the whole state; actions clamped to limits.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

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
        Ok(())
    }

    /// An evaluator with its buffers, so that each evaluation allocates nothing.
    pub fn evaluator(&self) -> PolicyEvaluator<'_> {
        PolicyEvaluator {
            policy: self,
            scratch: self.gps.iter().map(WeightedGp::scratch).collect(),
            factors: self.gps.iter().map(CompactFactor::new).collect(),
        }
    }
}

/// Evaluates a policy without allocating.
pub struct PolicyEvaluator<'a> {
    policy: &'a MultiGpPolicy,
    scratch: Vec<GpScratch>,
    factors: Vec<CompactFactor>,
}

impl PolicyEvaluator<'_> {
    /// The mean action (eq. 2), clamped to the limits.
    pub fn mean(&mut self, state: &[f64], action: &mut [f64]) {
        for (a, gp) in self.policy.gps.iter().enumerate() {
            let (low, high) = self.policy.action_limits[a];
            action[a] = gp.mean(state, &mut self.scratch[a]).clamp(low, high);
        }
    }

    /// The mean and predictive variance of action `a` (the variance through the compact
    /// factor).
    fn moments(&mut self, a: usize, state: &[f64]) -> (f64, f64) {
        let gp = &self.policy.gps[a];
        let m = gp.mean(state, &mut self.scratch[a]);
        let explained = self.factors[a].explained(&self.scratch[a].k);
        (m, (gp.kernel.scale + gp.lambda - explained).max(gp.lambda))
    }

    /// The mean (clamped) and the predictive standard deviation of every action.
    pub fn mean_and_std(&mut self, state: &[f64], mean: &mut [f64], std: &mut [f64]) {
        for a in 0..self.policy.gps.len() {
            let (low, high) = self.policy.action_limits[a];
            let (m, v) = self.moments(a, state);
            mean[a] = m.clamp(low, high);
            std[a] = v.sqrt();
        }
    }

    /// An exploring action: the mean plus Gaussian noise of the predictive deviation, clamped.
    pub fn sample<R: Rng>(&mut self, state: &[f64], rng: &mut R, action: &mut [f64]) {
        for (a, out) in action.iter_mut().enumerate().take(self.policy.gps.len()) {
            let (low, high) = self.policy.action_limits[a];
            let (m, v) = self.moments(a, state);
            let z: f64 = StandardNormal.sample(rng);
            *out = (m + v.sqrt() * z).clamp(low, high);
        }
    }
}
