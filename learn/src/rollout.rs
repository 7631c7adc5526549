//! The sampling loop of section 5.2, one sample step at a time, for whoever drives the robot:
//! the in-process fast path (`train::sampler`) and the `policy_trainer` role of a team. The robot
//! is sent to random targets; at every sample step the last sample (s, a, r, s') is completed,
//! a new rollout starts with the reset probability, a robot near the field border is sent back
//! to the centre (not recorded; the rollout ends), and the next action is chosen and held for
//! one sample period. The caller moves the robot; the sampler decides.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

use crate::presets::{random_target, robot_frame_state, MoveReward};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSettings {
    /// Time between s and s'; the action is held for it, s.
    pub sample_period_s: f64,
    /// Chance per sample step that a new rollout (a new target) starts.
    pub reset_probability: f64,
    /// New targets lie this far from the robot, m (uniform).
    pub target_distance: (f64, f64),
    /// Closer than this to the field's edge sends the robot back to the centre, m.
    pub border_margin: f64,
}

impl Default for SamplingSettings {
    fn default() -> Self {
        SamplingSettings {
            sample_period_s: 0.04,
            reset_probability: 0.02,
            target_distance: (0.05, 4.0),
            border_margin: 0.3,
        }
    }
}

impl SamplingSettings {
    /// Every setting in its range; the error names the setting.
    pub fn check(&self) -> Result<(), String> {
        if !(self.sample_period_s > 0.0 && self.sample_period_s <= 1.0) {
            return Err("sample_period_s must lie in (0, 1]".into());
        }
        if !(0.0..=1.0).contains(&self.reset_probability) {
            return Err("reset_probability must lie in [0, 1]".into());
        }
        let (lo, hi) = self.target_distance;
        if !(lo >= 0.0 && lo < hi && hi.is_finite()) {
            return Err("target_distance must be (min, max) with 0 <= min < max".into());
        }
        if !(self.border_margin.is_finite() && self.border_margin >= 0.0) {
            return Err("border_margin must be >= 0".into());
        }
        Ok(())
    }
}

/// What happened while sampling.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SampleStats {
    pub samples: usize,
    pub rollouts: usize,
    pub border_returns: usize,
    /// Samples with a non-finite entry, dropped.
    pub dropped_non_finite: usize,
    pub mean_reward: f64,
}

/// One completed sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RolloutSample {
    pub state: [f64; 6],
    pub action: [f64; 3],
    /// The behaviour's mean action at `state` (what the exploration was drawn around).
    pub mean: [f64; 3],
    pub reward: f64,
    pub next_state: [f64; 6],
    /// Which rollout (target) it belongs to, counted from 1.
    pub rollout: usize,
    /// The first sample of its rollout.
    pub start: bool,
}

/// What the robot does until the next sample step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Next {
    /// Hold this robot-frame command for the sample period.
    Act([f64; 3]),
    /// Drive back to the centre (`within_return` says when it is there), then sample again.
    ReturnToCentre,
}

#[derive(Debug, Clone, Copy)]
struct Pending {
    state: [f64; 6],
    action: [f64; 3],
    mean: [f64; 3],
    target: [f64; 3],
    rollout: usize,
    start: bool,
}

/// The sampler of one robot.
#[derive(Debug, Clone)]
pub struct RolloutSampler {
    settings: SamplingSettings,
    reward: MoveReward,
    /// Half the field's length and width, m.
    half: (f64, f64),
    target: Option<[f64; 3]>,
    pending: Option<Pending>,
    rollout: usize,
    fresh: bool,
    stats: SampleStats,
    reward_sum: f64,
}

/// A robot returning to the centre is back within this distance of it, m.
pub const RETURN_RADIUS: f64 = 0.3;

/// Whether a robot `state` (eq. 1, with the centre as its target) is back at the centre.
pub fn within_return(state_to_centre: &[f64; 6]) -> bool {
    state_to_centre[0].hypot(state_to_centre[1]) < RETURN_RADIUS
}

impl RolloutSampler {
    /// A sampler on a field of half size `half` (length, width), m.
    pub fn new(settings: SamplingSettings, reward: MoveReward, half: (f64, f64)) -> RolloutSampler {
        RolloutSampler {
            settings,
            reward,
            half,
            target: None,
            pending: None,
            rollout: 0,
            fresh: true,
            stats: SampleStats::default(),
            reward_sum: 0.0,
        }
    }

    pub fn settings(&self) -> &SamplingSettings {
        &self.settings
    }

    /// What sampling has done so far (`samples` and `mean_reward` count completed samples).
    pub fn stats(&self) -> SampleStats {
        let mut s = self.stats.clone();
        s.mean_reward = self.reward_sum / s.samples.max(1) as f64;
        s
    }

    /// A new target for a robot at `pose`: `target_distance` away, any heading, inside the
    /// field by 0.5 m (the move distribution of both samplers and of `MoveEnv`).
    pub fn draw_target<R: Rng>(&self, rng: &mut R, pose: [f64; 3]) -> [f64; 3] {
        random_target(
            rng,
            (pose[0], pose[1]),
            self.settings.target_distance,
            self.half,
            0.5,
        )
    }

    /// Whether a robot at `pose` is inside the field by the border margin (outside, it is
    /// sent back to the centre).
    pub fn inside(&self, pose: [f64; 3]) -> bool {
        let margin = self.settings.border_margin;
        pose[0].abs() < self.half.0 - margin && pose[1].abs() < self.half.1 - margin
    }

    /// The reset coin, thrown once per completed sample: whether a new rollout starts.
    pub fn new_target_due<R: Rng>(&self, rng: &mut R) -> bool {
        rng.random::<f64>() < self.settings.reset_probability
    }

    /// The robot was not seen: the sample in progress is lost (its s' is unknown).
    pub fn interrupt(&mut self) {
        self.pending = None;
    }

    /// One sample step with the robot at `pose` (x, y, heading; field frame) moving at
    /// `velocity` (vx, vy, omega; field frame). Returns the completed sample (None at the start
    /// or when it had a non-finite entry, which is counted) and what to do next; `act` gives the
    /// action at a state of eq. 1 and the mean it explores around.
    pub fn step<R: Rng>(
        &mut self,
        pose: [f64; 3],
        velocity: [f64; 3],
        rng: &mut R,
        act: impl FnOnce(&[f64; 6], &mut R) -> ([f64; 3], [f64; 3]),
    ) -> (Option<RolloutSample>, Next) {
        let mut done = None;
        if let Some(p) = self.pending.take() {
            let next_state = robot_frame_state(pose, velocity, p.target);
            let reward = self.reward.reward(&next_state, &p.action);
            let finite = p
                .state
                .iter()
                .chain(next_state.iter())
                .chain(p.action.iter())
                .all(|v| v.is_finite())
                && reward.is_finite();
            if finite {
                self.stats.samples += 1;
                self.reward_sum += reward;
                done = Some(RolloutSample {
                    state: p.state,
                    action: p.action,
                    mean: p.mean,
                    reward,
                    next_state,
                    rollout: p.rollout,
                    start: p.start,
                });
            } else {
                self.stats.dropped_non_finite += 1;
            }
            if self.new_target_due(rng) {
                self.target = None;
            }
        }
        if !self.inside(pose) {
            self.stats.border_returns += 1;
            self.target = None;
            return (done, Next::ReturnToCentre);
        }
        let target = match self.target {
            Some(t) => t,
            None => {
                self.stats.rollouts += 1;
                self.rollout += 1;
                self.fresh = true;
                let t = self.draw_target(rng, pose);
                self.target = Some(t);
                t
            }
        };
        let state = robot_frame_state(pose, velocity, target);
        let (action, mean) = act(&state, rng);
        self.pending = Some(Pending {
            state,
            action,
            mean,
            target,
            rollout: self.rollout,
            start: std::mem::replace(&mut self.fresh, false),
        });
        (done, Next::Act(action))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn samples_chain_state_to_next_state_and_the_border_sends_the_robot_back() {
        let mut s = RolloutSampler::new(
            SamplingSettings::default(),
            MoveReward::default(),
            (4.5, 3.0),
        );
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let act = |_: &[f64; 6], _: &mut rand_pcg::Pcg64Mcg| ([0.1, 0.0, 0.0], [0.0; 3]);
        let (none, next) = s.step([0.0, 0.0, 0.0], [0.0; 3], &mut rng, act);
        assert!(none.is_none() && next == Next::Act([0.1, 0.0, 0.0]));
        let (sample, _) = s.step([0.004, 0.0, 0.0], [0.1, 0.0, 0.0], &mut rng, act);
        let sample = sample.expect("completed");
        assert_eq!((sample.rollout, sample.start), (1, true));
        assert!((sample.state[0] - sample.next_state[0] - 0.004).abs() < 1e-12);
        let (sample, next) = s.step([4.4, 0.0, 0.0], [0.0; 3], &mut rng, act);
        assert!(sample.is_some());
        assert_eq!(next, Next::ReturnToCentre);
        assert_eq!(s.stats().border_returns, 1);
        // Back at the centre: a new rollout.
        let (none, _) = s.step([0.1, 0.0, 0.0], [0.0; 3], &mut rng, act);
        assert!(none.is_none());
        assert_eq!(s.stats().rollouts, 2);
        let bad = |_: &[f64; 6], _: &mut rand_pcg::Pcg64Mcg| ([f64::NAN, 0.0, 0.0], [0.0; 3]);
        s.step([0.1, 0.0, 0.0], [0.0; 3], &mut rng, bad);
        let (none, _) = s.step([0.1, 0.0, 0.0], [0.0; 3], &mut rng, act);
        assert!(none.is_none());
        assert_eq!(s.stats().dropped_non_finite, 1);
        assert!(SamplingSettings {
            reset_probability: 2.0,
            ..SamplingSettings::default()
        }
        .check()
        .expect_err("out of range")
        .contains("reset_probability"));
    }
}
