//! `gp_move`: the learned move. The state of eq. 1 (the target in the robot frame, the robot's
//! velocity in its own frame) goes into the multi-GP policy and its mean is the command (eq. 2);
//! with `explore` the command is drawn around the mean with the GP's predictive deviation
//! (seeded). Without a usable policy file it drives with `pd_move` and says why once.

use std::path::PathBuf;

use engine::geometry::Pose;
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};
use learn::presets::robot_frame_state;
use learn::SharedEvaluator;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::command::SkillCommand;
use crate::pd_move::{wrong, PdGains, PdMove};
use crate::policy_store::{CurrentPolicy, PolicyStore};

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpMoveParams {
    pub target: Pose,
    #[serde(default)]
    pub max_speed: Option<f64>,
    /// The policy file; the store's default (`policies/move.ron`) when not given.
    #[serde(default)]
    pub policy: Option<String>,
    /// Draw the command around the mean (training); the mean alone otherwise.
    #[serde(default)]
    pub explore: bool,
    /// Seed of the exploration noise.
    #[serde(default)]
    pub seed: u64,
}

pub struct GpMove {
    params: GpMoveParams,
    policy: CurrentPolicy,
    fallback: PdMove,
    rng: Pcg64Mcg,
    planner: engine::planner::Planner,
    /// The last tick's plan (the fallback's when it drives).
    route: Option<engine::planner::Plan>,
    /// Whether the last tick drove with the fallback (no policy).
    fell_back: bool,
    /// The last command, field frame (`vx vy omega`); the measured velocity before the first.
    last: Option<[f64; 3]>,
}

/// What telemetry shows for a `gp_move` driving with its fallback.
pub const FALLBACK_NAME: &str = "gp_move (fallback: pd_move)";

impl GpMove {
    pub fn new(params: GpMoveParams, store: PolicyStore) -> GpMove {
        let fallback = PdMove::new(move_params(&params), PdGains::builtin());
        GpMove {
            rng: Pcg64Mcg::seed_from_u64(params.seed),
            policy: CurrentPolicy::new(store, params.policy.as_ref().map(PathBuf::from)),
            params,
            fallback,
            planner: engine::planner::Planner::default(),
            route: None,
            fell_back: false,
            last: None,
        }
    }

    /// A factory for the registry: every skill it makes shares `store`.
    pub fn factory(
        store: PolicyStore,
    ) -> impl Fn(&SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> + Send + Sync + 'static
    {
        move |command| {
            let SkillCommand::GpMove(p) = command else {
                return Err(wrong("gp_move", command));
            };
            Ok(Box::new(GpMove::new(p.clone(), store.clone())))
        }
    }

    /// The current policy, (re)built when the store holds a newer one; None: fall back. The
    /// store logs why, once per file (not once per skill: roles make new skills often).
    fn policy(&mut self) -> Option<&mut SharedEvaluator> {
        self.policy.get().ok()
    }
}

/// The state of eq. 1 for a tracked robot going to `target` (what `gp_move`, the trainer and
/// the sampler feed the policy).
pub fn move_state(robot: &engine::tracker::Estimate, target: Pose) -> [f64; 6] {
    robot_frame_state(
        [robot.pose.x, robot.pose.y, robot.pose.theta],
        [robot.velocity.x, robot.velocity.y, robot.angular],
        [target.x, target.y, target.theta],
    )
}

fn move_params(p: &GpMoveParams) -> MoveParams {
    MoveParams {
        target: p.target,
        max_speed: p.max_speed,
    }
}

impl Skill<SkillCommand> for GpMove {
    fn name(&self) -> &'static str {
        "gp_move"
    }

    fn shown_name(&self) -> &'static str {
        if self.fell_back {
            FALLBACK_NAME
        } else {
            "gp_move"
        }
    }

    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::GpMove(p) = command else {
            return Err(wrong("gp_move", command));
        };
        if p.seed != self.params.seed {
            self.rng = Pcg64Mcg::seed_from_u64(p.seed);
        }
        self.policy.set_path(p.policy.as_ref().map(PathBuf::from));
        self.fallback.set_move(move_params(p));
        self.params = p.clone();
        Ok(())
    }

    fn plan(&self) -> Option<&engine::planner::Plan> {
        if self.fell_back {
            self.fallback.plan()
        } else {
            self.route.as_ref()
        }
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let pose = ctx.robot.pose;
        self.fell_back = self.policy().is_none();
        if self.fell_back {
            return self.fallback.tick(ctx);
        }
        // The policy drives to the planner's sub-target; settling is judged at the target.
        let route = self.planner.plan_for(ctx, self.params.target);
        let (steer, target) = (route.sub_target, route.target);
        self.route = Some(route);
        let state = robot_frame_state(
            [pose.x, pose.y, pose.theta],
            [
                ctx.robot.velocity.x,
                ctx.robot.velocity.y,
                ctx.robot.angular,
            ],
            [steer.x, steer.y, steer.theta],
        );
        let explore = self.params.explore;
        let max_speed = self.params.max_speed;
        let mut action = [0.0; 3];
        let mut rng = self.rng.clone();
        let Some(evaluator) = self.policy() else {
            return self.fallback.tick(ctx);
        };
        // A state that is not finite is refused, and the action stays zero.
        if explore {
            let _ = evaluator.sample(&state, &mut rng, &mut action);
        } else {
            let _ = evaluator.mean(&state, &mut action);
        }
        self.rng = rng;
        if let Some(limit) = max_speed {
            let speed = action[0].hypot(action[1]);
            if speed > limit && speed > 0.0 {
                action[0] *= limit / speed;
                action[1] *= limit / speed;
            }
        }
        // The robot spec's acceleration, in the field frame, from where the robot is: the
        // command needs no ramp downstream (a robot without one would swing off its course).
        let spec = &*ctx.world.robot;
        let sent = crate::settle::limited_command(
            ctx.robot,
            self.last,
            action,
            spec,
            max_speed.unwrap_or(spec.limits.max_speed),
            ctx.dt,
        );
        self.last = Some(sent.field_frame);
        let action = sent.robot_frame;
        let settled = crate::settle::Tolerances::default().settled(ctx.robot, target);
        SkillOutput::drive(
            action,
            if settled {
                SkillStatus::Succeeded
            } else {
                SkillStatus::Running
            },
        )
    }
}
