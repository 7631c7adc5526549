//! Fixed controllers a policy's GPs correct (residual learning): the GPs learn the difference
//! between the action and the base controller's, and that difference fades out near the target,
//! so the last centimetres belong to the base alone.

use serde::{Deserialize, Serialize};

/// A base controller, written in the policy file as `linear((..))` or `braking((..))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BaseController {
    Linear(LinearBase),
    Braking(BrakingBase),
}

impl BaseController {
    /// The base action at `state` (eq. 1 layout: dx, dy, dtheta, vx, vy, omega).
    pub fn action(&self, state: &[f64], out: &mut [f64]) {
        match self {
            BaseController::Linear(b) => b.action(state, out),
            BaseController::Braking(b) => b.action(state, out),
        }
    }

    /// The factor of the learned correction at `state`: `1 - exp(-d^2 / (2 r^2))` with `d` the
    /// target's distance (`s0`, `s1`) and `r` the fade radius; 1 without fading.
    pub fn correction_gain(&self, state: &[f64]) -> f64 {
        let radius = match self {
            BaseController::Linear(b) => b.fade_radius,
            BaseController::Braking(b) => b.fade_radius,
        };
        if radius <= 0.0 || state.len() < 2 {
            return 1.0;
        }
        let d2 = state[0] * state[0] + state[1] * state[1];
        1.0 - (-d2 / (2.0 * radius * radius)).exp()
    }

    /// Whether the law is usable for `states` inputs and `actions` outputs.
    pub fn check(&self, states: usize, actions: usize) -> Result<(), String> {
        match self {
            BaseController::Linear(b) => b.check(states, actions),
            BaseController::Braking(b) => b.check(states, actions),
        }
    }
}

/// A linear law on the state, `a = gains * s`, with the first two actions clamped as a vector
/// to `max_speed` and the third to `max_angular` (the PD baseline is one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearBase {
    /// One row per action, one entry per state dimension.
    pub gains: Vec<Vec<f64>>,
    pub max_speed: f64,
    pub max_angular: f64,
    /// The correction fades out within about this distance of the target, m (0: no fading).
    #[serde(default)]
    pub fade_radius: f64,
}

impl LinearBase {
    pub fn action(&self, state: &[f64], out: &mut [f64]) {
        for (a, row) in self.gains.iter().enumerate().take(out.len()) {
            out[a] = row.iter().zip(state).map(|(g, s)| g * s).sum();
        }
        if out.len() >= 2 {
            let speed = out[0].hypot(out[1]);
            if speed > self.max_speed && speed > 0.0 {
                out[0] *= self.max_speed / speed;
                out[1] *= self.max_speed / speed;
            }
        }
        if out.len() >= 3 {
            out[2] = out[2].clamp(-self.max_angular, self.max_angular);
        }
    }

    fn check(&self, states: usize, actions: usize) -> Result<(), String> {
        if self.gains.len() != actions || self.gains.iter().any(|r| r.len() != states) {
            return Err(format!(
                "base controller: gains must be {actions} rows of {states}"
            ));
        }
        let finite = self.gains.iter().flatten().all(|g| g.is_finite());
        let limits_ok = self.max_speed > 0.0 && self.max_angular > 0.0 && self.fade_radius >= 0.0;
        if !finite || !limits_ok {
            return Err("base controller: gains must be finite and the limits positive".into());
        }
        Ok(())
    }
}

/// The time-optimal stopping law as feedback: head for the target at the speed from which the
/// robot can still stop there with `acceleration`, `min(max_speed, sqrt(2 a d), gain d)`, and
/// turn likewise, `min(max_angular, sqrt(2 alpha |dtheta|), angular_gain |dtheta|)`. The linear
/// ends (`gain`) make the law smooth at the target, where the square root is infinitely steep.
/// Unlike a PD law it keeps full speed until the braking point instead of slowing down
/// exponentially over the last half metre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakingLaw {
    /// The deceleration the law plans to stop with, m/s^2.
    pub acceleration: f64,
    /// (m/s) per m near the target.
    pub gain: f64,
    pub max_speed: f64,
    /// rad/s^2.
    pub angular_acceleration: f64,
    /// (rad/s) per rad near the target heading.
    pub angular_gain: f64,
    pub max_angular: f64,
    /// How the deceleration the law plans with depends on `phi`, the direction to the target
    /// in the robot frame: it is `acceleration * exp(c2 cos 2 phi + c4 cos 4 phi)` for
    /// `direction = [c2, c4]`. A wheeled robot brakes harder along some directions than along
    /// others (the built-in one from 1.6 to 3.5 m/s^2, `sim/examples/achievable.rs`); for a
    /// robot that is symmetric front to back and left to right these two even harmonics are
    /// the first terms of that dependence. Zero (the default): one deceleration everywhere.
    #[serde(default, skip_serializing_if = "is_isotropic")]
    pub direction: [f64; 2],
}

fn is_isotropic(direction: &[f64; 2]) -> bool {
    *direction == [0.0; 2]
}

/// The braking law as a base controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakingBase {
    pub law: BrakingLaw,
    /// As `LinearBase::fade_radius`.
    #[serde(default)]
    pub fade_radius: f64,
}

/// `min(limit, sqrt(2 a x), gain x)` for `x >= 0`.
fn stopping_speed(x: f64, acceleration: f64, gain: f64, limit: f64) -> f64 {
    (2.0 * acceleration * x).sqrt().min(gain * x).min(limit)
}

impl BrakingLaw {
    /// The deceleration planned for a target at (dx, dy) in the robot frame.
    pub fn deceleration_towards(&self, dx: f64, dy: f64) -> f64 {
        let d2 = dx * dx + dy * dy;
        if is_isotropic(&self.direction) || d2 == 0.0 {
            return self.acceleration;
        }
        let cos2 = (dx * dx - dy * dy) / d2;
        let cos4 = 2.0 * cos2 * cos2 - 1.0;
        self.acceleration * (self.direction[0] * cos2 + self.direction[1] * cos4).exp()
    }

    pub fn action(&self, state: &[f64], out: &mut [f64]) {
        if out.len() >= 2 && state.len() >= 2 {
            let d = state[0].hypot(state[1]);
            let deceleration = self.deceleration_towards(state[0], state[1]);
            let speed = stopping_speed(d, deceleration, self.gain, self.max_speed);
            let (ux, uy) = if d > 0.0 {
                (state[0] / d, state[1] / d)
            } else {
                (0.0, 0.0)
            };
            out[0] = speed * ux;
            out[1] = speed * uy;
        }
        if out.len() >= 3 && state.len() >= 3 {
            let turn = state[2];
            out[2] = turn.signum()
                * stopping_speed(
                    turn.abs(),
                    self.angular_acceleration,
                    self.angular_gain,
                    self.max_angular,
                );
        }
    }

    /// Whether every acceleration, gain and limit is positive and finite.
    pub fn check(&self) -> Result<(), String> {
        let values = [
            self.acceleration,
            self.gain,
            self.max_speed,
            self.angular_acceleration,
            self.angular_gain,
            self.max_angular,
        ];
        if !values.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err("braking law: accelerations, gains and limits must be positive".into());
        }
        // exp(3) is a factor of 20 between directions: more is no robot.
        if !self
            .direction
            .iter()
            .all(|c| c.is_finite() && c.abs() <= 3.0)
        {
            return Err("braking law: the direction coefficients must lie in [-3, 3]".into());
        }
        Ok(())
    }
}

impl BrakingBase {
    pub fn action(&self, state: &[f64], out: &mut [f64]) {
        self.law.action(state, out);
    }

    fn check(&self, states: usize, actions: usize) -> Result<(), String> {
        if states < 3 || actions < 3 {
            return Err(format!(
                "braking base controller: needs the (dx, dy, dtheta, ..) state and the \
                 (vx, vy, omega) action, not {states} states and {actions} actions"
            ));
        }
        self.law.check()?;
        if self.fade_radius.is_nan() || self.fade_radius < 0.0 {
            return Err("braking base controller: the fade radius must be >= 0".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn braking() -> BrakingBase {
        BrakingBase {
            law: BrakingLaw {
                acceleration: 2.0,
                gain: 8.0,
                max_speed: 2.2,
                angular_acceleration: 20.0,
                angular_gain: 6.0,
                max_angular: 6.0,
                direction: [0.0; 2],
            },
            fade_radius: 0.1,
        }
    }

    #[test]
    fn the_braking_law_cruises_brakes_and_ends_linearly() {
        let b = braking();
        let mut out = [0.0; 3];
        // Far: full speed towards the target (here straight left in the robot frame).
        b.action(&[0.0, 3.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        assert!(out[0].abs() < 1e-12 && (out[1] - 2.2).abs() < 1e-12);
        // 0.5 m: the speed that stops in 0.5 m at 2 m/s^2.
        b.action(&[0.3, -0.4, 0.0, 1.0, 0.0, 0.0], &mut out);
        assert!((out[0].hypot(out[1]) - 2.0f64.sqrt()).abs() < 1e-12);
        assert!((out[1] / out[0] + 4.0 / 3.0).abs() < 1e-12);
        // 1 cm: linear, smooth through zero.
        b.action(&[0.01, 0.0, -0.01, 0.0, 0.0, 0.0], &mut out);
        assert!((out[0] - 0.08).abs() < 1e-12 && (out[2] + 0.06).abs() < 1e-12);
        b.action(&[0.0; 6], &mut out);
        assert_eq!(out, [0.0; 3]);
    }

    #[test]
    fn a_directional_law_brakes_later_where_the_robot_brakes_harder() {
        let mut b = braking();
        b.law.direction = [0.2, 0.3];
        // Along x (phi = 0): cos 2 phi = cos 4 phi = 1; at 45 degrees cos 4 phi = -1.
        let along = b.law.deceleration_towards(0.5, 0.0);
        assert!((along - 2.0 * 0.5f64.exp()).abs() < 1e-12);
        let diagonal = b.law.deceleration_towards(0.5, 0.5);
        assert!((diagonal - 2.0 * (-0.3f64).exp()).abs() < 1e-12);
        // Backwards and sideways mirror forwards and the other side.
        assert!((b.law.deceleration_towards(-0.5, 0.0) - along).abs() < 1e-12);
        let side = b.law.deceleration_towards(0.0, 0.7);
        assert!((b.law.deceleration_towards(0.0, -0.7) - side).abs() < 1e-12);
        assert!((side - 2.0 * 0.1f64.exp()).abs() < 1e-12);
        // So at the same distance it is faster along x than on the diagonal.
        let mut out = [0.0; 3];
        b.action(&[0.4, 0.0, 0.0, 0.0, 0.0, 0.0], &mut out);
        let fast = out[0].hypot(out[1]);
        b.action(
            &[0.4 / 2f64.sqrt(), 0.4 / 2f64.sqrt(), 0.0, 0.0, 0.0, 0.0],
            &mut out,
        );
        assert!(fast > out[0].hypot(out[1]) + 0.1);
        // An isotropic law is the old one; coefficients out of range are refused.
        b.law.direction = [0.0; 2];
        assert_eq!(b.law.deceleration_towards(0.5, 0.5), 2.0);
        b.law.direction = [f64::NAN, 0.0];
        assert!(b.law.check().is_err());
        b.law.direction = [0.0, 3.5];
        assert!(b.law.check().is_err());
    }

    #[test]
    fn the_correction_fades_at_the_target_and_bad_laws_are_refused() {
        let b = BaseController::Braking(braking());
        assert!(b.correction_gain(&[0.0; 6]) == 0.0);
        assert!(b.correction_gain(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]) > 0.99);
        assert!(b.check(6, 3).is_ok());
        let mut bad = braking();
        bad.law.acceleration = f64::NAN;
        assert!(BaseController::Braking(bad).check(6, 3).is_err());
        assert!(b.check(2, 2).is_err());
    }
}
