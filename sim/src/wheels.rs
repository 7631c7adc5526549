//! A four-wheel omnidirectional base: a velocity controller and a DC motor per wheel, and
//! wheel-carpet friction that sticks up to a limit and slips beyond it.
//!
//! Each step solves for the traction force at every wheel that keeps the wheel from slipping
//! (a 4x4 linear system coupling the wheels through the body), then clamps each force to its
//! friction limit (projected Gauss-Seidel) so a wheel asked for more traction than its normal
//! force allows slips. The normal forces shift with the acceleration (load transfer), the
//! motors lose torque with speed, and the wheel layout is not symmetric front to back: so the
//! response depends on direction, diagonal moves curve and hard stops overshoot.

use nalgebra::{Matrix4, Vector4};

use crate::config::{RobotConfig, WheelsConfig};
use crate::geometry::{rotate, Vec2};
use crate::limiter::BodyVelocity;

const GRAVITY: f64 = 9.81;
/// Gauss-Seidel sweeps over the traction forces when a wheel slips (see `step`).
const PGS_SWEEPS: usize = 2;

/// The constant part of the model, built once per robot configuration.
#[derive(Debug, Clone)]
pub struct WheelsModel {
    config: WheelsConfig,
    mass: f64,
    /// Drive direction of each wheel (robot frame) and the lever arm of its force.
    drive: [[f64; 3]; 4],
    /// Where each wheel touches the ground, robot frame.
    contact: [Vec2; 4],
    /// The no-slip system `r^2/J I + D M^-1 D^T` and its inverse.
    system: Matrix4<f64>,
    system_inverse: Matrix4<f64>,
    /// `M^-1` of the load transfer: `sum p p^T` over the contact points.
    load_inverse: nalgebra::Matrix2<f64>,
    /// `sum e e^T` over the roller axes: the rollers' drag on the body.
    roller_drag: nalgebra::Matrix2<f64>,
    /// Reciprocals, so a step divides only once (by `dt`).
    inv_radius: f64,
    inv_no_load_speed: f64,
    inv_wheel_inertia: f64,
    inv_mass: f64,
    inv_body_inertia: f64,
    inv_diagonal: [f64; 4],
    /// The physics step the constants below were made for.
    dt: f64,
    inv_dt: f64,
    /// Backward-Euler factor of the velocity controller at `dt`.
    implicit: f64,
}

/// What changes per robot: the wheel speeds and the last body acceleration (for load transfer).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelsState {
    pub wheel_speed: [f64; 4],
    /// The velocity controllers' integral of the speed error, rad.
    pub error_integral: [f64; 4],
    /// The wheel speeds asked for in the last step, for the acceleration feedforward.
    pub last_target: [f64; 4],
    pub acceleration: Vec2,
}

impl WheelsModel {
    pub fn new(robot: &RobotConfig, dt: f64) -> WheelsModel {
        let config = robot.wheels.clone();
        let l = config.distance;
        let mut drive = [[0.0; 3]; 4];
        let mut contact = [Vec2::zeros(); 4];
        let mut load = nalgebra::Matrix2::zeros();
        let mut roller_drag = nalgebra::Matrix2::zeros();
        for (i, angle) in config.angles_deg.iter().enumerate() {
            let (s, c) = angle.to_radians().sin_cos();
            drive[i] = [-s, c, l];
            contact[i] = Vec2::new(c, s) * l;
            load += contact[i] * contact[i].transpose();
            let axis = Vec2::new(c, s);
            roller_drag += axis * axis.transpose();
        }
        let r = config.radius;
        let inv_mass = [1.0 / robot.mass, 1.0 / robot.mass, 1.0 / robot.inertia];
        let mut system = Matrix4::identity() * (r * r / config.inertia);
        for i in 0..4 {
            for j in 0..4 {
                system[(i, j)] += (0..3)
                    .map(|k| drive[i][k] * inv_mass[k] * drive[j][k])
                    .sum::<f64>();
            }
        }
        // The system is symmetric positive definite (identity plus a Gram matrix), so it inverts.
        let system_inverse = system.try_inverse().unwrap_or_else(Matrix4::identity);
        let load_inverse = load
            .try_inverse()
            .unwrap_or_else(nalgebra::Matrix2::identity);
        WheelsModel {
            dt,
            inv_dt: 1.0 / dt,
            implicit: 1.0 / (1.0 + config.velocity_gain * dt / config.inertia),
            inv_radius: 1.0 / config.radius,
            inv_no_load_speed: 1.0 / config.no_load_speed,
            inv_wheel_inertia: 1.0 / config.inertia,
            inv_mass: 1.0 / robot.mass,
            inv_body_inertia: 1.0 / robot.inertia,
            inv_diagonal: [0, 1, 2, 3].map(|i| 1.0 / system[(i, i)]),
            config,
            mass: robot.mass,
            drive,
            contact,
            system,
            system_inverse,
            load_inverse,
            roller_drag,
        }
    }

    /// The wheel speeds (rad/s) that realise a robot-frame velocity.
    pub fn wheel_speeds_for(&self, body: BodyVelocity) -> [f64; 4] {
        self.drive
            .map(|d| (d[0] * body[0] + d[1] * body[1] + d[2] * body[2]) * self.inv_radius)
    }

    /// The largest torque the motor can give at wheel speed `w`, forwards and backwards.
    fn torque_range(&self, w: f64) -> (f64, f64) {
        let c = &self.config;
        let ratio = w * self.inv_no_load_speed;
        // Both ends inside the current limit: beyond the no-load speed (a robot teleported or
        // pushed faster than its motors drive) the motor line alone would give an empty range.
        let limit = c.max_torque;
        let upper = (c.stall_torque * (1.0 - ratio)).max(-limit).min(limit);
        let lower = (-c.stall_torque * (1.0 + ratio)).max(-limit).min(limit);
        (upper, lower)
    }

    /// One step of `dt` towards the robot-frame `setpoint`; moves the body. `sin_cos` is that of
    /// the heading.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        state: &mut WheelsState,
        setpoint: BodyVelocity,
        position: &mut Vec2,
        heading: &mut f64,
        (sin, cos): (f64, f64),
        velocity: &mut Vec2,
        angular: &mut f64,
        dt: f64,
    ) {
        let c = &self.config;
        let r = c.radius;
        let body = rotate(*velocity, cos, -sin);
        let omega = *angular;

        // Motor torque from each wheel's velocity controller; backward Euler on the wheel's own
        // inertia keeps the loop stable at coarse steps.
        let target = self.wheel_speeds_for(setpoint);
        let inv_j = self.inv_wheel_inertia;
        let (inv_dt, implicit) = if dt == self.dt {
            (self.inv_dt, self.implicit)
        } else {
            (1.0 / dt, 1.0 / (1.0 + c.velocity_gain * dt * inv_j))
        };
        let mut torque = [0.0; 4];
        for i in 0..4 {
            let w = state.wheel_speed[i];
            let (upper, lower) = self.torque_range(w);
            let error = target[i] - w;
            // Feedforward of the setpoint's acceleration: without it the PI loop lags the ramp
            // and overshoots when the ramp ends.
            let feedforward = c.feedforward_inertia * (target[i] - state.last_target[i]) * inv_dt;
            state.last_target[i] = target[i];
            let wanted = c.velocity_gain * error * implicit
                + c.integral_gain * state.error_integral[i]
                + feedforward;
            // Not `clamp`, which panics on NaN bounds.
            torque[i] = wanted.max(lower).min(upper);
            // Anti-windup: the integral only grows while the motor is not saturated.
            if wanted == torque[i] || wanted.signum() != error.signum() {
                state.error_integral[i] += error * dt;
            }
        }

        // Forces on the body other than traction: roller drag, plus the turning of the robot
        // frame (velocity held in a rotating frame), both as accelerations in the robot frame.
        let drag = -(self.roller_drag * body) * (c.roller_viscous * self.inv_mass);
        let frame = Vec2::new(omega * body.y, -omega * body.x);
        let other = drag + frame;

        // Friction limits from the normal forces, shifted by the last acceleration.
        let tilt = self.load_inverse * state.acceleration * (self.mass * c.center_of_mass_height);
        let limit = self
            .contact
            .map(|p| c.friction * (self.mass * GRAVITY / 4.0 - p.dot(&tilt)).max(0.0));

        // Traction that makes every wheel roll without slipping at the end of the step.
        let mut rhs = Vector4::zeros();
        let mut slip = [0.0; 4];
        for i in 0..4 {
            let d = self.drive[i];
            let ground = d[0] * body.x + d[1] * body.y + d[2] * omega;
            slip[i] = r * state.wheel_speed[i] - ground;
            let drift = d[0] * other.x + d[1] * other.y;
            rhs[i] = slip[i] * inv_dt + r * torque[i] * inv_j - drift;
        }
        let mut force = self.system_inverse * rhs;
        if (0..4).any(|i| force[i].abs() > limit[i]) {
            // Some wheel slips: its force sits at the limit (plus viscous slip friction), the
            // others adjust: projected Gauss-Seidel on the same system, from the clamped
            // no-slip solution. The system is strongly diagonal (each wheel's own inertia
            // outweighs its coupling to the others about 40 to 1), so each sweep shrinks the
            // error some fortyfold: two sweeps leave it below a thousandth of the correction.
            for i in 0..4 {
                force[i] = force[i].clamp(-limit[i], limit[i]);
            }
            for _ in 0..PGS_SWEEPS {
                for i in 0..4 {
                    let mut sum = rhs[i];
                    for j in 0..4 {
                        if j != i {
                            sum -= self.system[(i, j)] * force[j];
                        }
                    }
                    let free = sum * self.inv_diagonal[i];
                    force[i] = if free.abs() > limit[i] {
                        // Slipping: Coulomb at the limit, and viscous friction on the slip speed.
                        let viscous = (c.viscous * slip[i].abs()).min(free.abs() - limit[i]);
                        (limit[i] + viscous).copysign(free)
                    } else {
                        free
                    };
                }
            }
        }

        // Wheels and body.
        let mut push = Vec2::zeros();
        let mut turn = 0.0;
        for i in 0..4 {
            state.wheel_speed[i] += dt * (torque[i] - r * force[i]) * inv_j;
            let d = self.drive[i];
            push += Vec2::new(d[0], d[1]) * force[i];
            turn += d[2] * force[i];
        }
        let accel_body = push * self.inv_mass + drag;
        state.acceleration = accel_body;
        let alpha = turn * self.inv_body_inertia;
        let accel_field = rotate(accel_body, cos, sin);
        *velocity += accel_field * dt;
        *angular += alpha * dt;
        *position += *velocity * dt;
        *heading += *angular * dt;
    }
}
