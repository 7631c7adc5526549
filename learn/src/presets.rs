//! Ready configurations. `robot_move` is the paper's setting for one omnidirectional robot: the
//! state of eq. 1 `(dx, dy, dtheta, vx, vy, omega)` in the robot frame, the action of eq. 2
//! `(vx, vy, omega)` desired.

use crate::gp::LinearPrior;
use crate::hyper::LambdaRule;
use crate::iteration::{ActionConfig, IterationConfig, SupportMethod, Weighting};
use crate::kernel::{DimKind, Kernel};
use crate::reps::RepsConfig;
use serde::{Deserialize, Serialize};

pub const STATE_NAMES: [&str; 6] = ["dx", "dy", "dtheta", "vx", "vy", "omega"];
pub const ACTION_NAMES: [&str; 3] = ["vx", "vy", "omega"];

/// A product kernel over the robot state: squared exponential on every dimension but
/// `dtheta` (periodic, 2 pi); positions squashed (eq. 18) with `squash` when given.
pub fn state_kernel(squash: Option<f64>) -> Kernel {
    let mut k = Kernel::squared_exponential(&STATE_NAMES);
    k.dims[2].kind = DimKind::Periodic {
        period: std::f64::consts::TAU,
    };
    k.dims[0].squash = squash;
    k.dims[1].squash = squash;
    k
}

/// The state kernel followed by the three action dimensions.
pub fn state_action_kernel() -> Kernel {
    let mut k = state_kernel(None);
    for (i, name) in ACTION_NAMES.iter().enumerate() {
        k.dims.push(crate::kernel::KernelDim {
            name: format!("a_{name}"),
            index: STATE_NAMES.len() + i,
            kind: DimKind::SquaredExponential,
            bandwidth: 1.0,
            squash: None,
        });
    }
    k
}

/// The paper's configuration with squashing (eq. 18, 1 m) and the linear part (eqs. 19-20);
/// lambda by marginal likelihood inside [1e-4, 1]; `support_points` of the highest weight.
pub fn robot_move(support_points: usize) -> IterationConfig {
    let action = ActionConfig {
        kernel: state_kernel(Some(1.0)),
        lambda: LambdaRule::MarginalLikelihood {
            min: 1e-4,
            max: 1.0,
        },
        median_bandwidths: Some(1.0),
        scale_bounds: None,
    };
    IterationConfig {
        state_names: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        action_limits: vec![(-3.0, 3.0), (-3.0, 3.0), (-10.0, 10.0)],
        model_kernel: state_action_kernel(),
        model_lambda: 1e-2,
        model_median_bandwidths: Some(1.0),
        value_kernel: state_kernel(Some(1.0)),
        value_centres: 150,
        value_median_bandwidths: Some(1.0),
        reps: RepsConfig::default(),
        weighting: Weighting::Joint,
        value_fit: crate::lstd::ValueFit::Dual,
        actions: vec![action.clone(), action.clone(), action],
        linear: Some(LinearPrior {
            sigma_v: 2.0,
            sigma_b: 0.5,
        }),
        support_points,
        support_method: SupportMethod::HighestWeight,
        base: None,
        anchor_at_zero: false,
        anchor_weight: 1,
        noise_step: 1.0,
    }
}

/// The state of eq. 1 for a robot at `(x, y, theta)` moving with `(vx, vy)` (field frame) and
/// `omega`, going to `target = (x, y, theta)`: the target's offset and the velocity in the robot
/// frame, the angle to turn wrapped to (-pi, pi], and omega. In `STATE_NAMES` order.
pub fn robot_frame_state(pose: [f64; 3], velocity: [f64; 3], target: [f64; 3]) -> [f64; 6] {
    let (s, c) = pose[2].sin_cos();
    let (ex, ey) = (target[0] - pose[0], target[1] - pose[1]);
    let mut dtheta = (target[2] - pose[2]).rem_euclid(std::f64::consts::TAU);
    if dtheta > std::f64::consts::PI {
        dtheta -= std::f64::consts::TAU;
    }
    [
        c * ex + s * ey,
        -s * ex + c * ey,
        dtheta,
        c * velocity[0] + s * velocity[1],
        -s * velocity[0] + c * velocity[1],
        velocity[2],
    ]
}

/// A random move target for a robot at `from`: `distance` (min, max) away in a uniform
/// direction, clamped inside a field of half sizes `half` by `margin`, any heading. Used by both
/// samplers (in-process and the `policy_trainer` role), so both draw the same moves.
pub fn random_target<R: rand::Rng>(
    rng: &mut R,
    from: (f64, f64),
    distance: (f64, f64),
    half: (f64, f64),
    margin: f64,
) -> [f64; 3] {
    use rand::RngExt;
    let d = distance.0 + (distance.1 - distance.0) * rng.random::<f64>();
    let angle = std::f64::consts::TAU * rng.random::<f64>();
    let (lx, ly) = (half.0 - margin, half.1 - margin);
    [
        (from.0 + d * angle.cos()).clamp(-lx, lx),
        (from.1 + d * angle.sin()).clamp(-ly, ly),
        std::f64::consts::PI * (2.0 * rng.random::<f64>() - 1.0),
    ]
}

/// The reward of one control step of a move, the same for learning and for evaluation:
/// `-(position * smooth_norm(dx, dy) + angle * |dtheta| + effort * |a|^2)` on the state reached
/// (s'), with `smooth_norm = sqrt(d^2 + eps^2) - eps`. The distance enters linearly, not
/// squared, so the reward keeps pulling at the last centimetres (a squared error vanishes
/// there, which is one reason the paper's policies stopped short of the target); `eps` makes it
/// smooth at zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoveReward {
    pub position: f64,
    pub angle: f64,
    pub effort: f64,
    pub eps: f64,
    /// A further penalty for every step not yet within 2 cm and 2 degrees of the target: the
    /// time to reach it, which is what the comparison measures.
    #[serde(default)]
    pub outside: f64,
}

impl Default for MoveReward {
    fn default() -> Self {
        MoveReward {
            position: 1.0,
            angle: 0.2,
            effort: 0.001,
            eps: 0.01,
            outside: 0.3,
        }
    }
}

impl MoveReward {
    pub fn reward(&self, next_state: &[f64], action: &[f64]) -> f64 {
        let d = next_state[0].hypot(next_state[1]);
        let smooth = (d * d + self.eps * self.eps).sqrt() - self.eps;
        let effort: f64 = action.iter().map(|a| a * a).sum();
        let outside = d >= 0.02 || next_state[2].abs() >= 2f64.to_radians();
        -(self.position * smooth
            + self.angle * next_state[2].abs()
            + self.effort * effort
            + if outside { self.outside } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_state_is_in_the_robot_frame() {
        // Facing +y, target 1 m ahead in the field's +y: straight ahead in the robot frame.
        let half_pi = std::f64::consts::FRAC_PI_2;
        let s = robot_frame_state([0.0, 0.0, half_pi], [0.0, 2.0, 0.5], [0.0, 1.0, -half_pi]);
        assert!((s[0] - 1.0).abs() < 1e-12 && s[1].abs() < 1e-12);
        assert!((s[2].abs() - std::f64::consts::PI).abs() < 1e-12);
        assert!((s[3] - 2.0).abs() < 1e-12 && s[4].abs() < 1e-12 && s[5] == 0.5);
        let t = robot_frame_state([0.0, 0.0, 3.0], [0.0; 3], [1.0, 0.0, -3.0]);
        assert!((t[2] - (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
    }
}
