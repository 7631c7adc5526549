//! The robot firmware's command limiter, shared by both robot models: the commanded velocity
//! (robot frame) is clamped to the speed limits and the setpoint the motors follow is ramped
//! towards it with the acceleration limits.

use crate::config::Limits;

/// `[vx, vy, omega]` in the robot frame.
pub type BodyVelocity = [f64; 3];

/// The command clamped to the speed limits: translation as a vector, rotation on its own.
pub fn clamp_command(command: BodyVelocity, limits: &Limits) -> BodyVelocity {
    let [vx, vy, omega] = command;
    let speed = (vx * vx + vy * vy).sqrt();
    let scale = if speed > limits.max_speed {
        limits.max_speed / speed
    } else {
        1.0
    };
    [
        vx * scale,
        vy * scale,
        omega.clamp(-limits.max_angular_speed, limits.max_angular_speed),
    ]
}

/// Moves `setpoint` towards `target` by at most one step of the acceleration limits. Slowing
/// down (the target is slower than the setpoint, or points away from it) uses the deceleration
/// limit, everything else the acceleration limit.
pub fn ramp(setpoint: &mut BodyVelocity, target: BodyVelocity, limits: &Limits, dt: f64) {
    if *setpoint == target {
        return;
    }
    let (dx, dy) = (target[0] - setpoint[0], target[1] - setpoint[1]);
    let change = (dx * dx + dy * dy).sqrt();
    if change > 0.0 {
        let speed_sq = setpoint[0] * setpoint[0] + setpoint[1] * setpoint[1];
        let target_sq = target[0] * target[0] + target[1] * target[1];
        let along = setpoint[0] * target[0] + setpoint[1] * target[1];
        let slowing = target_sq < speed_sq || along < 0.0;
        let limit = if slowing {
            limits.max_deceleration
        } else {
            limits.max_acceleration
        } * dt;
        let scale = (limit / change).min(1.0);
        setpoint[0] += dx * scale;
        setpoint[1] += dy * scale;
    }
    let limit = limits.max_angular_acceleration * dt;
    setpoint[2] += (target[2] - setpoint[2]).clamp(-limit, limit);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        Limits {
            max_speed: 3.0,
            max_acceleration: 3.0,
            max_deceleration: 6.0,
            max_angular_speed: 10.0,
            max_angular_acceleration: 60.0,
        }
    }

    #[test]
    fn clamps_speed_as_a_vector() {
        let c = clamp_command([3.0, 4.0, 20.0], &limits());
        assert!((c[0].hypot(c[1]) - 3.0).abs() < 1e-12);
        assert!((c[0] / c[1] - 0.75).abs() < 1e-12);
        assert_eq!(c[2], 10.0);
    }

    #[test]
    fn ramps_up_with_acceleration_and_down_with_deceleration() {
        let mut sp = [0.0; 3];
        ramp(&mut sp, [2.0, 0.0, 0.0], &limits(), 0.01);
        assert!((sp[0] - 0.03).abs() < 1e-12);
        let mut sp = [2.0, 0.0, 0.0];
        ramp(&mut sp, [0.0, 0.0, 0.0], &limits(), 0.01);
        assert!((sp[0] - 1.94).abs() < 1e-12);
    }
}
