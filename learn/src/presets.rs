//! Ready configurations. `robot_move` is the paper's setting for one omnidirectional robot: the
//! state of eq. 1 `(dx, dy, dtheta, vx, vy, omega)` in the robot frame, the action of eq. 2
//! `(vx, vy, omega)` desired.

use crate::gp::LinearPrior;
use crate::hyper::LambdaRule;
use crate::iteration::{ActionConfig, IterationConfig, SupportMethod};
use crate::kernel::{DimKind, Kernel};
use crate::reps::RepsConfig;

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
        actions: vec![action.clone(), action.clone(), action],
        linear: Some(LinearPrior {
            sigma_v: 2.0,
            sigma_b: 0.5,
        }),
        support_points,
        support_method: SupportMethod::HighestWeight,
    }
}
