//! Collecting learning samples in process (section 5.2), the fast path: one robot on its own
//! simulated field, driven through the sampler the `policy_trainer` role uses too
//! (`learn::rollout`); near the border it is driven back to the centre with the PD law. One
//! sample is (s, a, r, s') over one sample period, the action held for that period as the
//! wanted command: what is sent follows it at the robot spec's accelerations every control
//! frame (`FieldRobot::drive`), as `gp_move` sends the policy's command, so the policy is
//! learned under the limit it drives with.

use engine::geometry::{Pose, Vec2};
use faer::Mat;
use learn::presets::MoveReward;
use learn::rollout::{Next, RolloutSample, RolloutSampler};
use learn::{Samples, SharedEvaluator};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use skills::pd_move::PdGains;

use crate::harness::RobotHarness;
use crate::TrainError;

pub use learn::rollout::{SampleStats, SamplingSettings};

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
                // The state comes from the tracker, six finite numbers: a refusal cannot
                // happen, and would leave the robot standing (a zero action) rather than
                // send what the policy could not compute.
                if evaluator
                    .sample_scaled_with_mean(state, rng, *noise_scale, &mut a, &mut mean)
                    .is_err()
                {
                    (a, mean) = ([0.0; 3], [0.0; 3]);
                }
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

/// Drives back to the centre of the robot's area with the PD law (not recorded), as
/// `policy_trainer` does.
fn return_to_centre<H: RobotHarness + ?Sized>(field: &mut H, gains: &PdGains) {
    let c = field.area().centre;
    let centre = Pose {
        x: c.x,
        y: c.y,
        theta: 0.0,
    };
    for _ in 0..2000 {
        let Some(robot) = field.observe() else {
            field.drive([0.0; 3]);
            continue;
        };
        let state = state_of(&robot, centre);
        if learn::rollout::within_return(&state) {
            field.drive([0.0; 3]);
            return;
        }
        field.drive(pd_action(gains, &state));
    }
}

/// Collects `count` samples with the sampler both paths share (`learn::rollout`).
pub fn collect<R: Rng, H: RobotHarness + ?Sized>(
    field: &mut H,
    behaviour: &mut Behaviour<'_>,
    settings: &SamplingSettings,
    reward: &MoveReward,
    count: usize,
    rng: &mut R,
) -> Result<(Samples, SampleStats), TrainError> {
    let hold = (settings.sample_period_s / field.control_period())
        .round()
        .max(1.0) as usize;
    // The sampler keeps to a field centred on the origin: it sees the robot relative to its
    // area's centre (states are relative to targets, so nothing else changes).
    let area = field.area();
    let half = area.half;
    let gains = PdGains::builtin();
    let mut sampler = RolloutSampler::new(settings.clone(), *reward, half);
    let mut rows: Vec<RolloutSample> = Vec::with_capacity(count);
    let mut guard = 0usize;
    while rows.len() < count {
        guard += 1;
        if guard > count * 20 + 10_000 {
            return Err(TrainError::Sampling(
                "the robot was not seen: no samples".into(),
            ));
        }
        let Some(robot) = field.observe() else {
            sampler.interrupt();
            field.drive([0.0; 3]);
            continue;
        };
        let pose = [
            robot.pose.x - area.centre.x,
            robot.pose.y - area.centre.y,
            robot.pose.theta,
        ];
        let velocity = [robot.velocity.x, robot.velocity.y, robot.angular];
        let (done, next) =
            sampler.step(pose, velocity, rng, |state, rng| behaviour.act(state, rng));
        rows.extend(done);
        match next {
            Next::ReturnToCentre => return_to_centre(field, &gains),
            // The sample keeps `action`, the one the behaviour drew, not what was sent: REPS
            // weights the behaviour's choices by their likelihood under it (the advantage
            // weights the deviation from the mean it was drawn around), and the GPs learn what
            // `gp_move` asks of the policy, the wanted command it then limits itself. The sent
            // command also depends on the last one, which the state does not hold.
            Next::Act(action) => {
                field.drive(action);
                for _ in 1..hold {
                    field.observe();
                    field.drive(action);
                }
            }
        }
    }
    let n = rows.len();
    let samples = Samples {
        states: Mat::from_fn(n, 6, |i, j| rows[i].state[j]),
        actions: Mat::from_fn(n, 3, |i, j| rows[i].action[j]),
        rewards: rows.iter().map(|r| r.reward).collect(),
        next_states: Mat::from_fn(n, 6, |i, j| rows[i].next_state[j]),
        behaviour_means: Some(Mat::from_fn(n, 3, |i, j| rows[i].mean[j])),
    };
    let mut stats = sampler.stats();
    stats.samples = n;
    stats.mean_reward = samples.rewards.iter().sum::<f64>() / n.max(1) as f64;
    Ok((samples, stats))
}
