//! Small geometry: SI units, field frame with the origin at the centre, robot frame x forward,
//! angles counter-clockwise in (-pi, pi].

use serde::{Deserialize, Serialize};

pub type Vec2 = nalgebra::Vector2<f64>;

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // Most angles are within a turn of the interval (a physics step or a difference of two
    // headings): one add or subtract, exactly, without the remainder's rounding.
    if a > -PI && a <= PI {
        return a;
    }
    if a > PI && a <= 3.0 * PI {
        return a - TAU;
    }
    if a <= -PI && a > -3.0 * PI {
        return a + TAU;
    }
    let mut r = a % TAU;
    if r > PI {
        r -= TAU;
    } else if r <= -PI {
        r += TAU;
    }
    r
}

/// `v` (field frame) seen from a robot with heading `heading`.
pub fn to_robot_frame(v: Vec2, heading: f64) -> Vec2 {
    let (s, c) = heading.sin_cos();
    Vec2::new(c * v.x + s * v.y, -s * v.x + c * v.y)
}

/// `v` (robot frame) in the field frame.
pub fn to_field_frame(v: Vec2, heading: f64) -> Vec2 {
    let (s, c) = heading.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// A pose in the field frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_inverse() {
        let v = Vec2::new(0.3, -1.2);
        for h in [-3.0, -0.5, 0.0, 1.0, 3.1] {
            let back = to_field_frame(to_robot_frame(v, h), h);
            assert!((back - v).norm() < 1e-12);
        }
        // Facing +y, a point ahead (+y) is at +x in the robot frame.
        let r = to_robot_frame(Vec2::new(0.0, 1.0), std::f64::consts::FRAC_PI_2);
        assert!((r - Vec2::new(1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn wrap_angle_stays_in_the_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert_eq!(wrap_angle(-PI), PI);
        for k in -40..40 {
            let a = k as f64 * 0.77;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / std::f64::consts::TAU).fract().abs() < 1e-9);
        }
    }
}
