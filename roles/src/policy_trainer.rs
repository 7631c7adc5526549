//! `policy_trainer` (section 5.2): sends its robot to random targets and records what the
//! current move policy does. Every sample period it completes the last sample (s, a, r, s'),
//! starts a new rollout with the reset probability, and picks the next action: the policy's
//! mean plus its exploration noise, or, before any policy exists, the PD law plus Gaussian
//! noise. The action is held for the period (the `velocity` skill). Near the field border the
//! robot is driven back to the centre with `pd_move` and the rollout starts again there.
//! Batches of samples go to the sink the role factory was given (a team over LCM publishes
//! them on `SAMPLES`).

use std::path::PathBuf;
use std::sync::Arc;

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::skill::MoveParams;
use engine::world::World;
use learn::presets::{random_target, MoveReward};
use msgs::stp::LearningSamples;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use skills::basic::VelocityParams;
use skills::gp_move::move_state;
use skills::pd_move::{pd_law, PdGains};
use skills::policy_store::{CurrentPolicy, PolicyStore};
use skills::{MoveSkill, SkillCommand};

use crate::spec::{wrong, RoleSpec};
use crate::RoleContext;

/// Where a trainer's batches of samples go.
pub type SampleSink = Arc<dyn Fn(LearningSamples) + Send + Sync>;

/// A sink that drops what it gets (a team that trains nothing).
pub fn discard_samples() -> SampleSink {
    Arc::new(|_| {})
}

/// A sink that publishes every batch on `SAMPLES` (a failure is logged: the next batch may go).
pub fn publish_samples(lcm: lcm_rs::Lcm) -> SampleSink {
    Arc::new(move |batch| {
        if let Err(e) = lcm.publish_message(msgs::channels::SAMPLES, &batch) {
            tracing::warn!("SAMPLES: {e}");
        }
    })
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolicyTrainerParams {
    #[serde(default)]
    pub seed: u64,
    /// The policy file to explore with; the store's default when not given.
    #[serde(default)]
    pub policy: Option<String>,
    #[serde(default = "defaults::reset_probability")]
    pub reset_probability: f64,
    #[serde(default = "defaults::sample_period")]
    pub sample_period_s: f64,
    #[serde(default = "defaults::target_distance")]
    pub target_distance: (f64, f64),
    #[serde(default = "defaults::border_margin")]
    pub border_margin: f64,
    /// Samples per `SAMPLES` message.
    #[serde(default = "defaults::batch")]
    pub batch: usize,
    /// The policy's exploration: its predictive deviation times this.
    #[serde(default = "defaults::exploration")]
    pub exploration: f64,
    /// Noise around the PD law while there is no policy (vx, vy, omega).
    #[serde(default = "defaults::initial_noise")]
    pub initial_noise: (f64, f64, f64),
    #[serde(default)]
    pub reward: Option<MoveReward>,
}

mod defaults {
    pub fn reset_probability() -> f64 {
        0.02
    }
    pub fn sample_period() -> f64 {
        0.04
    }
    pub fn target_distance() -> (f64, f64) {
        (0.05, 4.0)
    }
    pub fn border_margin() -> f64 {
        0.3
    }
    pub fn batch() -> usize {
        250
    }
    pub fn exploration() -> f64 {
        1.0
    }
    pub fn initial_noise() -> (f64, f64, f64) {
        (0.4, 0.4, 1.0)
    }
}

/// The sample being taken: its state, action, target and rollout.
#[derive(Debug, Clone, Copy)]
struct Pending {
    state: [f64; 6],
    action: [f64; 3],
    mean: [f64; 3],
    target: Pose,
    rollout: i32,
    start: bool,
}

pub struct PolicyTrainer {
    params: PolicyTrainerParams,
    policy: CurrentPolicy,
    rng: Option<Pcg64Mcg>,
    target: Option<Pose>,
    rollout: i32,
    rollout_fresh: bool,
    returning: bool,
    next_sample_at: f64,
    pending: Option<Pending>,
    action: [f64; 3],
    buffer: LearningSamples,
    sink: SampleSink,
    gains: PdGains,
}

impl PolicyTrainer {
    pub fn factory(
        store: PolicyStore,
        sink: SampleSink,
    ) -> impl Fn(&RoleSpec) -> Result<Box<crate::Role>, RoleError> + Send + Sync + 'static {
        move |spec| {
            let RoleSpec::PolicyTrainer(params) = spec else {
                return Err(wrong("policy_trainer", spec));
            };
            check(params)?;
            Ok(Box::new(PolicyTrainer {
                policy: CurrentPolicy::new(
                    store.clone(),
                    params.policy.as_ref().map(PathBuf::from),
                ),
                params: params.clone(),
                rng: None,
                target: None,
                rollout: 0,
                rollout_fresh: true,
                returning: false,
                next_sample_at: f64::NEG_INFINITY,
                pending: None,
                action: [0.0; 3],
                buffer: LearningSamples::default(),
                sink: sink.clone(),
                gains: PdGains::builtin(),
            }))
        }
    }

    /// The exploring action at `state` and the mean it explores around: the policy's, or the
    /// noisy PD law without one.
    fn act(&mut self, state: &[f64; 6]) -> ([f64; 3], [f64; 3]) {
        let rng = self.rng.get_or_insert_with(|| Pcg64Mcg::seed_from_u64(0));
        let (mut a, mut mean) = ([0.0; 3], [0.0; 3]);
        match self.policy.get() {
            Ok(evaluator) => evaluator.sample_scaled_with_mean(
                state,
                rng,
                self.params.exploration,
                &mut a,
                &mut mean,
            ),
            Err(_) => {
                mean = pd_law(&self.gains, state);
                a = mean;
                let noise = self.params.initial_noise;
                for (value, std) in a.iter_mut().zip([noise.0, noise.1, noise.2]) {
                    if let Ok(n) = Normal::new(0.0, std) {
                        *value += n.sample(rng);
                    }
                }
            }
        }
        (a, mean)
    }

    fn record(&mut self, p: Pending, next_state: [f64; 6], source: String, version: i64) {
        let reward = self.params.reward.unwrap_or_default();
        let b = &mut self.buffer;
        if b.num_samples == 0 {
            b.source = source;
            b.dt = self.params.sample_period_s;
            b.state_dim = 6;
            b.action_dim = 3;
            b.policy_version = version;
        }
        b.states.push(p.state.to_vec());
        b.actions.push(p.action.to_vec());
        b.mean_actions.push(p.mean.to_vec());
        b.rewards.push(reward.reward(&next_state, &p.action));
        b.next_states.push(next_state.to_vec());
        b.rollout_id.push(p.rollout);
        b.rollout_start.push(p.start);
        b.num_samples += 1;
        if b.num_samples as usize >= self.params.batch {
            (self.sink)(std::mem::take(&mut self.buffer));
        }
    }
}

fn check(p: &PolicyTrainerParams) -> Result<(), RoleError> {
    let bad = |detail: &str| RoleError::Params {
        role: "policy_trainer".into(),
        detail: detail.into(),
    };
    if !(p.sample_period_s > 0.0 && p.sample_period_s <= 1.0) {
        return Err(bad("sample_period_s must lie in (0, 1]"));
    }
    if !(0.0..=1.0).contains(&p.reset_probability) {
        return Err(bad("reset_probability must lie in [0, 1]"));
    }
    if !(p.target_distance.0 >= 0.0 && p.target_distance.0 < p.target_distance.1) {
        return Err(bad(
            "target_distance must be (min, max) with 0 <= min < max",
        ));
    }
    if p.batch == 0 || p.batch > 10_000 {
        return Err(bad("batch must lie in [1, 10000]"));
    }
    Ok(())
}

fn state_of(ctx: &RoleContext<'_>, target: Pose) -> [f64; 6] {
    move_state(ctx.robot, target)
}

impl Role<SkillCommand, RoleSpec> for PolicyTrainer {
    fn name(&self) -> &'static str {
        "policy_trainer"
    }

    fn update(&mut self, spec: &RoleSpec) -> Result<(), RoleError> {
        let RoleSpec::PolicyTrainer(p) = spec else {
            return Err(wrong("policy_trainer", spec));
        };
        check(p)?;
        self.policy.set_path(p.policy.as_ref().map(PathBuf::from));
        self.params = p.clone();
        Ok(())
    }

    fn position(&self, _world: &World) -> Option<Vec2> {
        None
    }

    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let seed = self.params.seed ^ (ctx.robot.id as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        self.rng
            .get_or_insert_with(|| Pcg64Mcg::seed_from_u64(seed));
        let field = &ctx.world.field;
        let half = (field.length / 2.0, field.width / 2.0);
        let p = ctx.robot.pose.position();
        let inside = p.x.abs() < half.0 - self.params.border_margin
            && p.y.abs() < half.1 - self.params.border_margin;
        if !inside && !self.returning {
            self.returning = true;
            self.pending = None;
            self.target = None;
        }
        if self.returning {
            if p.norm() < 0.3 {
                self.returning = false;
            } else {
                return MoveSkill::PdMove.command(MoveParams::to(Pose {
                    x: 0.0,
                    y: 0.0,
                    theta: ctx.robot.pose.theta,
                }));
            }
        }
        let now = ctx.world.time;
        if now + 1e-9 >= self.next_sample_at {
            self.next_sample_at = now + self.params.sample_period_s;
            let version = self.policy.version();
            if let Some(pending) = self.pending.take() {
                let next_state = state_of(ctx, pending.target);
                let source = format!("{}/{}", ctx.world.color.name(), ctx.robot.id);
                self.record(pending, next_state, source, version);
                let rng = self
                    .rng
                    .get_or_insert_with(|| Pcg64Mcg::seed_from_u64(seed));
                if rand::RngExt::random::<f64>(rng) < self.params.reset_probability {
                    self.target = None;
                }
            }
            let target = match self.target {
                Some(t) => t,
                None => {
                    let rng = self
                        .rng
                        .get_or_insert_with(|| Pcg64Mcg::seed_from_u64(seed));
                    let [x, y, theta] =
                        random_target(rng, (p.x, p.y), self.params.target_distance, half, 0.5);
                    self.rollout += 1;
                    self.rollout_fresh = true;
                    let t = Pose { x, y, theta };
                    self.target = Some(t);
                    t
                }
            };
            let state = state_of(ctx, target);
            let (action, mean) = self.act(&state);
            self.action = action;
            self.pending = Some(Pending {
                state,
                action,
                mean,
                target,
                rollout: self.rollout,
                start: std::mem::replace(&mut self.rollout_fresh, false),
            });
        }
        SkillCommand::Velocity(VelocityParams {
            vx: self.action[0],
            vy: self.action[1],
            omega: self.action[2],
        })
    }
}
