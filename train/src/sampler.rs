//! Collecting learning samples (section 5.2): the robot is sent to random targets; at every
//! sample step a new rollout starts with the reset probability; a robot near the field border is
//! driven back to the centre with `pd_move` and the rollout starts again there. One sample is
//! (s, a, r, s') over one sample period, the action held for that period.

use engine::geometry::{Pose, Vec2};
use faer::Mat;
use learn::presets::MoveReward;
use learn::{Samples, SharedEvaluator};
use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use skills::pd_move::PdGains;

use crate::field_robot::FieldRobot;
use crate::TrainError;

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

/// What picks the action while sampling.
pub enum Behaviour<'a> {
    /// A fixed law plus Gaussian noise of these deviations (the first iteration): the policy's
    /// base law or the PD baseline (`crate::config::pd_base`), or, with None, no motion at all
    /// (the prior of GPs that learn the actions from scratch).
    Noisy {
        base: Option<learn::BaseController>,
        noise: [f64; 3],
    },
    /// The learned policy with its own exploration: the mean plus the GP's predictive
    /// deviation times `noise_scale`.
    Policy {
        evaluator: &'a mut SharedEvaluator,
        noise_scale: f64,
    },
}

pub use skills::pd_move::pd_law as pd_action;

impl Behaviour<'_> {
    /// The exploring action and the mean it explores around.
    fn act<R: Rng>(&mut self, state: &[f64; 6], rng: &mut R) -> ([f64; 3], [f64; 3]) {
        match self {
            Behaviour::Noisy { base, noise } => {
                let mut mean = [0.0; 3];
                if let Some(base) = base {
                    base.action(state, &mut mean);
                }
                (add_noise(mean, noise, rng), mean)
            }
            Behaviour::Policy {
                evaluator,
                noise_scale,
            } => {
                let (mut a, mut mean) = ([0.0; 3], [0.0; 3]);
                evaluator.sample_scaled_with_mean(state, rng, *noise_scale, &mut a, &mut mean);
                (a, mean)
            }
        }
    }
}

/// `a` plus Gaussian noise of deviations `noise`.
fn add_noise<R: Rng>(mut a: [f64; 3], noise: &[f64; 3], rng: &mut R) -> [f64; 3] {
    for (value, std) in a.iter_mut().zip(noise.iter()) {
        if let Ok(n) = Normal::new(0.0, *std) {
            *value += n.sample(rng);
        }
    }
    a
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

/// A random target `distance` range away from `from`, inside the field by `margin`.
pub fn random_target<R: Rng>(
    rng: &mut R,
    from: Vec2,
    distance: (f64, f64),
    half: (f64, f64),
    margin: f64,
) -> Pose {
    let [x, y, theta] =
        learn::presets::random_target(rng, (from.x, from.y), distance, half, margin);
    Pose { x, y, theta }
}

use skills::gp_move::move_state as state_of;

/// Drives back to the centre with the PD law (not recorded).
fn return_to_centre(field: &mut FieldRobot, gains: &PdGains) {
    let centre = Pose::default();
    for _ in 0..2000 {
        let Some(robot) = field.observe() else {
            field.step([0.0; 3]);
            continue;
        };
        let state = state_of(&robot, centre);
        if state[0].hypot(state[1]) < 0.3 {
            field.step([0.0; 3]);
            return;
        }
        field.step(pd_action(gains, &state));
    }
}

/// A sample waiting for its s': s, a, the behaviour's mean action at s, and the target.
struct Pending {
    state: [f64; 6],
    action: [f64; 3],
    mean: [f64; 3],
    goal: Pose,
}

/// One sample: s, a, r, s', and the behaviour's mean action at s.
type Row = ([f64; 6], [f64; 3], f64, [f64; 6], [f64; 3]);

/// Collects `count` samples.
pub fn collect<R: Rng>(
    field: &mut FieldRobot,
    behaviour: &mut Behaviour<'_>,
    settings: &SamplingSettings,
    reward: &MoveReward,
    count: usize,
    rng: &mut R,
) -> Result<(Samples, SampleStats), TrainError> {
    let hold = (settings.sample_period_s / field.control_period())
        .round()
        .max(1.0) as usize;
    let half = {
        let f = &field.sim.config().field;
        (f.length / 2.0, f.width / 2.0)
    };
    let gains = PdGains::builtin();
    let mut rows: Vec<Row> = Vec::with_capacity(count);
    let mut stats = SampleStats::default();
    let mut target: Option<Pose> = None;
    // The last period's sample: its s' is the next observation.
    let mut pending: Option<Pending> = None;
    let mut guard = 0usize;
    while rows.len() < count {
        guard += 1;
        if guard > count * 20 + 10_000 {
            return Err(TrainError::Sampling(
                "the robot was not seen: no samples".into(),
            ));
        }
        let Some(robot) = field.observe() else {
            pending = None;
            field.step([0.0; 3]);
            continue;
        };
        if let Some(Pending {
            state,
            action,
            mean,
            goal,
        }) = pending.take()
        {
            let next_state = state_of(&robot, goal);
            let r = reward.reward(&next_state, &action);
            let finite = state
                .iter()
                .chain(next_state.iter())
                .chain(action.iter())
                .all(|v| v.is_finite())
                && r.is_finite();
            if finite {
                rows.push((state, action, r, next_state, mean));
            } else {
                stats.dropped_non_finite += 1;
            }
            if rng.random::<f64>() < settings.reset_probability {
                target = None;
            }
        }
        let position = robot.pose.position();
        let inside = position.x.abs() < half.0 - settings.border_margin
            && position.y.abs() < half.1 - settings.border_margin;
        if !inside {
            stats.border_returns += 1;
            return_to_centre(field, &gains);
            target = None;
            continue;
        }
        let goal = match target {
            Some(t) => t,
            None => {
                stats.rollouts += 1;
                let t = random_target(rng, position, settings.target_distance, half, 0.5);
                target = Some(t);
                t
            }
        };
        let state = state_of(&robot, goal);
        let (action, mean) = behaviour.act(&state, rng);
        field.step(action);
        for _ in 1..hold {
            field.observe();
            field.step(action);
        }
        pending = Some(Pending {
            state,
            action,
            mean,
            goal,
        });
    }
    let n = rows.len();
    let samples = Samples {
        states: Mat::from_fn(n, 6, |i, j| rows[i].0[j]),
        actions: Mat::from_fn(n, 3, |i, j| rows[i].1[j]),
        rewards: rows.iter().map(|r| r.2).collect(),
        next_states: Mat::from_fn(n, 6, |i, j| rows[i].3[j]),
        behaviour_means: Some(Mat::from_fn(n, 3, |i, j| rows[i].4[j])),
    };
    stats.samples = n;
    stats.mean_reward = samples.rewards.iter().sum::<f64>() / n.max(1) as f64;
    Ok((samples, stats))
}
