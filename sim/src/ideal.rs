//! The paper's simulated robot (section 5.1): the robot-frame velocity approaches the setpoint
//! through a damping factor per axis (eq. 21); the position is integrated with that velocity and
//! turned with the robot (eqs. 22-23).

use crate::config::IdealConfig;
use crate::geometry::{rotate, small_angle_sin_cos, Vec2};
use crate::limiter::BodyVelocity;

/// The damping of eq. 21 converted to one physics step.
#[derive(Debug, Clone, Copy)]
pub struct IdealModel {
    per_step: [f64; 3],
}

impl IdealModel {
    /// The config gives the share of the error removed per `damping_period_s`; over a step of
    /// `dt` the same exponential approach removes `1 - (1 - k)^(dt / period)`.
    pub fn new(config: &IdealConfig, dt: f64) -> IdealModel {
        let (kx, ky, kt) = config.damping;
        let exponent = dt / config.damping_period_s;
        let per_step = [kx, ky, kt].map(|k| 1.0 - (1.0 - k).powf(exponent));
        IdealModel { per_step }
    }

    /// One step: sets the new field-frame velocity and angular velocity, and moves `position`
    /// and `heading`; `sin_cos` is that of the heading.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        setpoint: BodyVelocity,
        position: &mut Vec2,
        heading: &mut f64,
        (sin, cos): (f64, f64),
        velocity: &mut Vec2,
        angular: &mut f64,
        dt: f64,
    ) {
        let body = rotate(*velocity, cos, -sin);
        let k = self.per_step;
        // eq. 21 per axis.
        let body = Vec2::new(
            body.x + k[0] * (setpoint[0] - body.x),
            body.y + k[1] * (setpoint[1] - body.y),
        );
        *angular += k[2] * (setpoint[2] - *angular);
        // eqs. 22-23: move along the robot-frame velocity while the frame turns; integrating at
        // the middle of the turn is the rotation of eq. 23 applied to half the step each side.
        // (The headings at mid-step and at the end are composed from the turn, which is small.)
        let turn = *angular * dt;
        let (sin_half, cos_half) = small_angle_sin_cos(turn / 2.0);
        let (sin_mid, cos_mid) = (
            sin * cos_half + cos * sin_half,
            cos * cos_half - sin * sin_half,
        );
        *position += rotate(body, cos_mid, sin_mid) * dt;
        *heading += turn;
        let (sin_new, cos_new) = (
            sin_mid * cos_half + cos_mid * sin_half,
            cos_mid * cos_half - sin_mid * sin_half,
        );
        *velocity = rotate(body, cos_new, sin_new);
    }
}
