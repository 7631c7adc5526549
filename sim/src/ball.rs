//! The ball: it slides after every hit until its speed has dropped to a share of the speed it
//! was given, then rolls; in the air it flies and bounces.

use crate::config::BallConfig;
use crate::geometry::Vec2;

const GRAVITY: f64 = 9.81;
/// A bounce slower than this ends the flight.
const LANDING_SPEED: f64 = 0.1;

#[derive(Debug, Clone, PartialEq)]
pub struct Ball {
    pub position: Vec2,
    /// Height of the centre above the ground; `radius` when on the ground.
    pub z: f64,
    pub velocity: Vec2,
    pub vz: f64,
    /// Sliding until the speed falls to `roll_speed`.
    pub sliding: bool,
    pub roll_speed: f64,
}

impl Ball {
    pub fn at_rest(position: Vec2, config: &BallConfig) -> Ball {
        Ball {
            position,
            z: config.radius,
            velocity: Vec2::zeros(),
            vz: 0.0,
            sliding: false,
            roll_speed: 0.0,
        }
    }

    pub fn in_air(&self, config: &BallConfig) -> bool {
        self.z > config.radius + 1e-9 || self.vz > 0.0
    }

    /// Gives the ball a new ground velocity (a kick, a hit): it slides again.
    pub fn hit(&mut self, velocity: Vec2, config: &BallConfig) {
        self.velocity = velocity;
        self.sliding = true;
        self.roll_speed = velocity.norm() * config.roll_speed_ratio;
    }

    pub fn kinetic_energy(&self, config: &BallConfig) -> f64 {
        0.5 * config.mass * (self.velocity.norm_squared() + self.vz * self.vz)
    }

    /// Free motion over one step: flight, or sliding / rolling deceleration on the ground.
    pub fn step(&mut self, config: &BallConfig, dt: f64) {
        if self.in_air(config) {
            self.vz -= GRAVITY * dt;
            self.position += self.velocity * dt;
            self.z += self.vz * dt;
            if self.z <= config.radius {
                self.z = config.radius;
                if self.vz < 0.0 {
                    self.vz = -self.vz * config.restitution_ground;
                    if self.vz < LANDING_SPEED {
                        self.vz = 0.0;
                        let v = self.velocity;
                        self.hit(v, config);
                    }
                }
            }
            return;
        }
        let speed = self.velocity.norm();
        if speed == 0.0 {
            return;
        }
        if self.sliding && speed <= self.roll_speed {
            self.sliding = false;
        }
        let deceleration = if self.sliding {
            config.sliding_deceleration
        } else {
            config.rolling_deceleration
        };
        let new_speed = speed - deceleration * dt;
        if new_speed <= config.stop_speed.max(0.0) && !self.sliding {
            // Moves the last bit at the mean speed, then rests.
            self.position += self.velocity * (0.5 * dt);
            self.velocity = Vec2::zeros();
            return;
        }
        let new_velocity = self.velocity * (new_speed.max(0.0) / speed);
        self.position += (self.velocity + new_velocity) * (0.5 * dt);
        self.velocity = new_velocity;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> BallConfig {
        BallConfig {
            radius: 0.0215,
            mass: 0.046,
            sliding_deceleration: 3.0,
            rolling_deceleration: 0.26,
            roll_speed_ratio: 0.64,
            stop_speed: 0.005,
            restitution_robot: 0.3,
            restitution_wall: 0.6,
            restitution_ground: 0.5,
        }
    }

    #[test]
    fn slides_then_rolls_then_stops() {
        let c = config();
        let mut ball = Ball::at_rest(Vec2::zeros(), &c);
        ball.hit(Vec2::new(4.0, 0.0), &c);
        let dt = 0.001;
        let mut t = 0.0;
        while ball.velocity.norm() > 0.0 && t < 30.0 {
            ball.step(&c, dt);
            t += dt;
        }
        // Sliding from 4 to 2.56 m/s at 3 m/s^2, then rolling to rest at 0.26 m/s^2.
        let slide_t = (4.0 - 2.56) / 3.0;
        let roll_t = 2.56 / 0.26;
        let distance = (4.0 + 2.56) / 2.0 * slide_t + 2.56 * roll_t / 2.0;
        assert!((t - (slide_t + roll_t)).abs() < 0.05, "stopped after {t} s");
        assert!(
            (ball.position.x - distance).abs() < 0.02,
            "rolled {}",
            ball.position.x
        );
    }

    #[test]
    fn a_chip_lands_and_rolls_on() {
        let c = config();
        let mut ball = Ball::at_rest(Vec2::zeros(), &c);
        ball.velocity = Vec2::new(3.0, 0.0);
        ball.vz = 3.0;
        for _ in 0..3000 {
            ball.step(&c, 0.001);
        }
        assert!(!ball.in_air(&c));
        assert!(ball.position.x > 1.5);
    }
}
