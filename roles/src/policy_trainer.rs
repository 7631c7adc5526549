//! `policy_trainer` (section 5.2): a thin role around the sampler the in-process fast path
//! uses too (`learn::rollout`): random targets, the reset probability, the return from the
//! border, the sample being completed. Its actions: the policy's mean plus its exploration
//! noise, or, before any policy exists, the PD law plus Gaussian noise, held for the sample
//! period (the `velocity` skill); back to the centre with the PD law, as the fast path.
//! Batches of samples go to the sink the role factory was given (a team over LCM publishes
//! them on `SAMPLES`).

use std::path::PathBuf;
use std::sync::Arc;

use engine::geometry::{Pose, Vec2};
use engine::role::{Role, RoleError};
use engine::world::World;
use learn::presets::MoveReward;
use learn::rollout::{within_return, Next, RolloutSample, RolloutSampler, SamplingSettings};
use msgs::stp::LearningSamples;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};
use skills::basic::VelocityParams;
use skills::gp_move::move_state;
use skills::pd_move::{pd_law, PdGains};
use skills::policy_store::{CurrentPolicy, PolicyStore};
use skills::SkillCommand;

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

pub struct PolicyTrainer {
    params: PolicyTrainerParams,
    policy: CurrentPolicy,
    rng: Option<Pcg64Mcg>,
    /// Made at the first frame, when the field's size is known.
    sampler: Option<RolloutSampler>,
    returning: bool,
    next_sample_at: f64,
    action: [f64; 3],
    /// The command sent last frame (field frame), for the acceleration limit.
    last_sent: Option<[f64; 3]>,
    buffer: LearningSamples,
    sink: SampleSink,
    gains: PdGains,
}

impl PolicyTrainerParams {
    fn sampling(&self) -> SamplingSettings {
        SamplingSettings {
            sample_period_s: self.sample_period_s,
            reset_probability: self.reset_probability,
            target_distance: self.target_distance,
            border_margin: self.border_margin,
        }
    }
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
                sampler: None,
                returning: false,
                next_sample_at: f64::NEG_INFINITY,
                action: [0.0; 3],
                last_sent: None,
                buffer: LearningSamples::default(),
                sink: sink.clone(),
                gains: PdGains::builtin(),
            }))
        }
    }

    fn record(&mut self, s: RolloutSample, source: String, version: i64) {
        let b = &mut self.buffer;
        if b.num_samples == 0 {
            b.source = source;
            b.dt = self.params.sample_period_s;
            b.state_dim = 6;
            b.action_dim = 3;
            b.policy_version = version;
        }
        b.states.push(s.state.to_vec());
        b.actions.push(s.action.to_vec());
        b.mean_actions.push(s.mean.to_vec());
        b.rewards.push(s.reward);
        b.next_states.push(s.next_state.to_vec());
        b.rollout_id.push(s.rollout as i32);
        b.rollout_start.push(s.start);
        b.num_samples += 1;
        if b.num_samples as usize >= self.params.batch {
            (self.sink)(std::mem::take(&mut self.buffer));
        }
    }
}

/// The exploring action at `state` and the mean it explores around: the policy's, or the noisy
/// PD law without one.
fn act(
    policy: &mut CurrentPolicy,
    params: &PolicyTrainerParams,
    gains: &PdGains,
    state: &[f64; 6],
    rng: &mut Pcg64Mcg,
) -> ([f64; 3], [f64; 3]) {
    let (mut a, mut mean) = ([0.0; 3], [0.0; 3]);
    match policy.get() {
        Ok(evaluator) => {
            // A state that is not finite is refused: the command stays zero, and the rollout
            // drops its sample as non-finite.
            let _ = evaluator.sample_scaled_with_mean(
                state,
                rng,
                params.exploration,
                &mut a,
                &mut mean,
            );
        }
        Err(_) => {
            mean = pd_law(gains, state);
            a = mean;
            let noise = params.initial_noise;
            for (value, std) in a.iter_mut().zip([noise.0, noise.1, noise.2]) {
                if let Ok(n) = Normal::new(0.0, std) {
                    *value += n.sample(rng);
                }
            }
        }
    }
    (a, mean)
}

fn check(p: &PolicyTrainerParams) -> Result<(), RoleError> {
    let bad = |detail: String| RoleError::Params {
        role: "policy_trainer".into(),
        detail,
    };
    p.sampling().check().map_err(bad)?;
    if p.batch == 0 || p.batch > 10_000 {
        return Err(bad("batch must lie in [1, 10000]".into()));
    }
    Ok(())
}

/// The robot's state of eq. 1 towards the centre of the field.
fn to_centre(ctx: &RoleContext<'_>) -> [f64; 6] {
    move_state(
        ctx.robot,
        Pose {
            x: 0.0,
            y: 0.0,
            theta: ctx.robot.pose.theta,
        },
    )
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
        if p.sampling() != self.params.sampling() {
            self.sampler = None;
        }
        self.params = p.clone();
        Ok(())
    }

    fn position(&self, _world: &World) -> Option<Vec2> {
        None
    }

    fn decide(&mut self, ctx: &RoleContext<'_>) -> SkillCommand {
        let seed = self.params.seed ^ (ctx.robot.id as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let rng = self
            .rng
            .get_or_insert_with(|| Pcg64Mcg::seed_from_u64(seed));
        if self.returning {
            let state = to_centre(ctx);
            if !within_return(&state) {
                let wanted = pd_law(&self.gains, &state);
                return self.send(ctx, wanted);
            }
            // There: stand this frame, sample from the next.
            self.returning = false;
            self.next_sample_at = f64::NEG_INFINITY;
            return self.send(ctx, [0.0; 3]);
        }
        let now = ctx.world.time;
        if now + 1e-9 >= self.next_sample_at {
            self.next_sample_at = now + self.params.sample_period_s;
            let field = &ctx.world.field;
            let sampler = self.sampler.get_or_insert_with(|| {
                RolloutSampler::new(
                    self.params.sampling(),
                    self.params.reward.unwrap_or_default(),
                    (field.length / 2.0, field.width / 2.0),
                )
            });
            let r = ctx.robot;
            let (policy, params, gains) = (&mut self.policy, &self.params, &self.gains);
            let (done, next) = sampler.step(
                [r.pose.x, r.pose.y, r.pose.theta],
                [r.velocity.x, r.velocity.y, r.angular],
                rng,
                |state, rng| act(policy, params, gains, state, rng),
            );
            if let Some(sample) = done {
                let source = format!("{}/{}", ctx.world.color.name(), ctx.robot.id);
                let version = self.policy.version();
                self.record(sample, source, version);
            }
            match next {
                Next::Act(action) => self.action = action,
                Next::ReturnToCentre => {
                    self.returning = true;
                    let wanted = pd_law(&self.gains, &to_centre(ctx));
                    return self.send(ctx, wanted);
                }
            }
        }
        self.send(ctx, self.action)
    }
}

impl PolicyTrainer {
    /// `wanted` (robot frame) as the robot is sent it: the drawn action (or the way back) is
    /// what the robot is asked for; what it is sent follows it at the robot spec's
    /// accelerations, as `gp_move` sends its policy's command and as the in-process training
    /// sends it (`train::field_robot::FieldRobot::drive`).
    fn send(&mut self, ctx: &RoleContext<'_>, wanted: [f64; 3]) -> SkillCommand {
        let spec = &*ctx.world.robot;
        let sent = skills::settle::limited_command(
            ctx.robot,
            self.last_sent,
            wanted,
            spec,
            spec.limits.max_speed,
            ctx.dt,
        );
        self.last_sent = Some(sent.field_frame);
        SkillCommand::Velocity(VelocityParams {
            vx: sent.robot_frame[0],
            vy: sent.robot_frame[1],
            omega: sent.robot_frame[2],
        })
    }
}
