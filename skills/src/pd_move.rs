//! `pd_move`: the paper's baseline controller. Per action a PD law on the offset of the
//! planner's sub-target in the robot frame, `v = kp e - kd v_measured`, then the speed clamped
//! (translation as a vector) and the change from the last command limited by the acceleration
//! in the field frame (limited in the robot frame, the command would turn with the robot while
//! it turns, and the path would bow).

use engine::geometry::{to_field_frame, to_robot_frame, wrap_angle, Vec2};
use engine::planner::Planner;
use engine::skill::{MoveParams, Skill, SkillContext, SkillError, SkillOutput, SkillStatus};
use serde::{Deserialize, Serialize};

use crate::command::SkillCommand;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdGains {
    pub kp_xy: f64,
    pub kd_xy: f64,
    pub kp_theta: f64,
    pub kd_theta: f64,
    pub max_speed: f64,
    pub max_acceleration: f64,
    pub max_angular_speed: f64,
    pub max_angular_acceleration: f64,
    pub position_tolerance: f64,
    pub angle_tolerance: f64,
    pub settle_speed: f64,
}

const BUILTIN_GAINS: &str = include_str!("../../configs/pd.ron");

impl PdGains {
    /// The gains of `configs/pd.ron` as compiled in, parsed once (every move without gains of
    /// its own takes them, every frame).
    pub fn builtin() -> PdGains {
        static GAINS: std::sync::OnceLock<PdGains> = std::sync::OnceLock::new();
        GAINS
            .get_or_init(|| match ron::from_str(BUILTIN_GAINS) {
                Ok(gains) => gains,
                // The file is part of the program; a test proves it parses.
                Err(e) => panic!("configs/pd.ron (built in): {e}"),
            })
            .clone()
    }
}

/// `pd_move`'s parameters: the common move parameters and, optionally, other gains than
/// `configs/pd.ron` (for tuning).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdMoveParams {
    pub target: engine::geometry::Pose,
    #[serde(default)]
    pub max_speed: Option<f64>,
    #[serde(default)]
    pub gains: Option<PdGains>,
}

impl PdMoveParams {
    fn split(&self) -> (MoveParams, PdGains) {
        (
            MoveParams {
                target: self.target,
                max_speed: self.max_speed,
            },
            self.gains.clone().unwrap_or_else(PdGains::builtin),
        )
    }
}

pub struct PdMove {
    params: MoveParams,
    gains: PdGains,
    /// The last command, field frame (`vx vy omega`); the measured velocity before the first
    /// (a move that takes over a moving robot does not brake it first).
    last: Option<[f64; 3]>,
    planner: Planner,
    /// The last tick's plan.
    route: Option<engine::planner::Plan>,
}

impl PdMove {
    pub fn new(params: MoveParams, gains: PdGains) -> PdMove {
        PdMove {
            params,
            gains,
            last: None,
            planner: Planner::default(),
            route: None,
        }
    }

    pub fn factory(command: &SkillCommand) -> Result<Box<dyn Skill<SkillCommand>>, SkillError> {
        let SkillCommand::PdMove(p) = command else {
            return Err(wrong("pd_move", command));
        };
        let (target, gains) = p.split();
        Ok(Box::new(PdMove::new(target, gains)))
    }

    /// A new move (the gains stay): how composites such as `gp_move`'s fallback drive it.
    pub fn set_move(&mut self, params: MoveParams) {
        self.params = params;
    }
}

/// The error of a skill handed another skill's command.
pub(crate) fn wrong(skill: &'static str, command: &SkillCommand) -> SkillError {
    use engine::skill::Command;
    SkillError::WrongCommand {
        skill,
        given: command.skill_name(),
    }
}

/// The PD law on a state of eq. 1 (`dx dy dtheta vx vy omega`, robot frame), the speed clamped
/// as a vector and the turn rate clamped; no acceleration limit (the robot's firmware ramps).
/// The trainer's default controller and the base of residual policies; `pd_move` adds its
/// acceleration limit on top.
pub fn pd_law(gains: &PdGains, state: &[f64; 6]) -> [f64; 3] {
    pd_law_within(gains, state, gains.max_speed)
}

/// [`pd_law`] with the speed clamped to `max_speed` instead of the gains' (a move's own limit).
pub fn pd_law_within(gains: &PdGains, state: &[f64; 6], max_speed: f64) -> [f64; 3] {
    let mut a = [
        gains.kp_xy * state[0] - gains.kd_xy * state[3],
        gains.kp_xy * state[1] - gains.kd_xy * state[4],
        gains.kp_theta * state[2] - gains.kd_theta * state[5],
    ];
    let speed = a[0].hypot(a[1]);
    if speed > max_speed {
        a[0] *= max_speed / speed;
        a[1] *= max_speed / speed;
    }
    a[2] = a[2].clamp(-gains.max_angular_speed, gains.max_angular_speed);
    a
}

/// `pd_law` with these gains as a residual policy's base controller (the same law: the gain rows
/// read `dx dy dtheta vx vy omega`), the correction fading out within `fade_radius` m.
pub fn pd_base(gains: &PdGains, fade_radius: f64) -> learn::BaseController {
    let g = gains;
    learn::BaseController::Linear(learn::LinearBase {
        gains: vec![
            vec![g.kp_xy, 0.0, 0.0, -g.kd_xy, 0.0, 0.0],
            vec![0.0, g.kp_xy, 0.0, 0.0, -g.kd_xy, 0.0],
            vec![0.0, 0.0, g.kp_theta, 0.0, 0.0, -g.kd_theta],
        ],
        max_speed: g.max_speed,
        max_angular: g.max_angular_speed,
        fade_radius,
    })
}

/// Moves `from` towards `to` by at most `limit` (as a vector over the first two entries).
pub fn limit_change(from: [f64; 3], to: [f64; 3], linear: f64, angular: f64) -> [f64; 3] {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let change = (dx * dx + dy * dy).sqrt();
    let scale = if change > linear {
        linear / change
    } else {
        1.0
    };
    [
        from[0] + dx * scale,
        from[1] + dy * scale,
        from[2] + (to[2] - from[2]).clamp(-angular, angular),
    ]
}

impl Skill<SkillCommand> for PdMove {
    fn name(&self) -> &'static str {
        "pd_move"
    }

    fn update(&mut self, command: &SkillCommand) -> Result<(), SkillError> {
        let SkillCommand::PdMove(p) = command else {
            return Err(wrong("pd_move", command));
        };
        let (target, gains) = p.split();
        self.params = target;
        self.gains = gains;
        Ok(())
    }

    fn plan(&self) -> Option<&engine::planner::Plan> {
        self.route.as_ref()
    }

    fn tick(&mut self, ctx: &SkillContext<'_>) -> SkillOutput {
        let g = &self.gains;
        let pose = ctx.robot.pose;
        let plan = self.planner.plan_for(ctx, self.params.target);
        let (steer, target) = (plan.sub_target, plan.target);
        self.route = Some(plan);
        let offset = to_robot_frame(Vec2::new(steer.x - pose.x, steer.y - pose.y), pose.theta);
        let angle = wrap_angle(steer.theta - pose.theta);
        let velocity = to_robot_frame(ctx.robot.velocity, pose.theta);
        // The state of eq. 1 in the robot frame, as the trainer's law reads it.
        let state = [
            offset.x,
            offset.y,
            angle,
            velocity.x,
            velocity.y,
            ctx.robot.angular,
        ];
        let max_speed = self
            .params
            .max_speed
            .map_or(g.max_speed, |m| m.min(g.max_speed));
        let wanted = pd_law_within(g, &state, max_speed);
        let wanted_field = to_field_frame(Vec2::new(wanted[0], wanted[1]), pose.theta);
        let last = self
            .last
            .unwrap_or_else(|| crate::settle::measured_command(ctx.robot, max_speed));
        // Speeding up at what the robot can (the heading overshot by 19 degrees and the path
        // bowed when the command outran it), braking at the gains' own rate.
        let linear =
            crate::settle::change_rate(last, wanted_field, &ctx.world.robot, g.max_acceleration);
        let sent = crate::settle::sent_command(
            ctx.robot,
            last,
            [wanted_field.x, wanted_field.y, wanted[2]],
            linear * ctx.dt,
            g.max_angular_acceleration * ctx.dt,
            &*ctx.world.robot,
            ctx.dt,
        );
        self.last = Some(sent.field_frame);
        let command = sent.robot_frame;
        let settled = crate::settle::Tolerances {
            position: g.position_tolerance,
            angle: g.angle_tolerance,
            speed: g.settle_speed,
        }
        .settled(ctx.robot, target);
        SkillOutput::drive(
            command,
            if settled {
                SkillStatus::Succeeded
            } else {
                SkillStatus::Running
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_gains_parse() {
        let parsed: PdGains = ron::from_str(BUILTIN_GAINS).expect("configs/pd.ron parses");
        assert_eq!(PdGains::builtin(), parsed);
    }

    /// The residual policies' linear base made from the gains is the same law as `pd_law`
    /// (one law, two forms: the learning library knows no skills).
    #[test]
    fn the_linear_base_of_the_gains_is_the_pd_law() {
        let gains = PdGains::builtin();
        let base = pd_base(&gains, 0.0);
        let mut out = [0.0; 3];
        for k in 0..200 {
            let s = |i: usize| ((k * 7 + i * 13) % 23) as f64 / 5.0 - 2.3;
            let state = [s(0), s(1), s(2) / 2.0, s(3), s(4), s(5) * 2.0];
            base.action(&state, &mut out);
            let law = pd_law(&gains, &state);
            for i in 0..3 {
                assert!(
                    (out[i] - law[i]).abs() < 1e-12,
                    "state {state:?}: {out:?} vs {law:?}"
                );
            }
        }
    }
}
