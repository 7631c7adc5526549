//! What separates the AI from the truth: camera captures at the camera rate, each with seeded
//! noise, delivered after the vision delay; commands delayed and sometimes lost.

use std::collections::VecDeque;

use msgs::stp::{Pose2d, Twist2d, VisionRobot};
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

use crate::config::RealismProfile;
use crate::geometry::wrap_angle;
use crate::world::World;

/// One camera capture of the whole field, noise included.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    pub time: f64,
    pub ball_visible: bool,
    pub ball_position: [f64; 3],
    pub ball_velocity: [f64; 3],
    pub robots: Vec<VisionRobot>,
}

/// Seeds of the independent random streams, so turning one effect on does not shift another.
const VISION_STREAM: u64 = 0x5649_5349_4f4e;
const COMMAND_STREAM: u64 = 0x0043_4f4d_4d41_4e44;

fn stream(seed: u64, salt: u64) -> Pcg64Mcg {
    // splitmix64 of seed and salt: nearby seeds give unrelated streams.
    let mut z = seed ^ salt.rotate_left(17);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    Pcg64Mcg::seed_from_u64(z)
}

#[derive(Debug, Clone)]
pub struct Realism {
    pub profile: RealismProfile,
    pub name: String,
    vision_rng: Pcg64Mcg,
    /// One stream per team: which team's commands the node reads first must not matter.
    command_rng: [Pcg64Mcg; 2],
    next_capture: f64,
    captures: VecDeque<Capture>,
    /// Spent captures whose vectors are reused, so a long run does not allocate per frame.
    spare: Vec<Capture>,
}

impl Realism {
    pub fn new(profile: RealismProfile, name: &str, seed: u64) -> Realism {
        Realism {
            profile,
            name: name.to_string(),
            vision_rng: stream(seed, VISION_STREAM),
            command_rng: [
                stream(seed, COMMAND_STREAM),
                stream(seed, COMMAND_STREAM.wrapping_add(1)),
            ],
            next_capture: 0.0,
            captures: VecDeque::new(),
            spare: Vec::new(),
        }
    }

    /// Switches profile while running; captures already taken stay.
    pub fn set_profile(&mut self, profile: RealismProfile, name: &str) {
        self.profile = profile;
        self.name = name.to_string();
    }

    /// True when the camera captures at its own rate (otherwise once per frame).
    pub fn has_camera_rate(&self) -> bool {
        self.profile.camera_rate_hz > 0.0
    }

    /// Takes a capture if the camera is due at `time` (called after every physics step).
    pub fn after_step(&mut self, world: &World, time: f64) {
        if self.has_camera_rate() && time + 1e-9 >= self.next_capture {
            self.capture(world, time);
            let period = 1.0 / self.profile.camera_rate_hz;
            self.next_capture += period;
            if self.next_capture < time {
                self.next_capture = time + period;
            }
        }
    }

    fn gaussian(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            return 0.0;
        }
        let z: f64 = StandardNormal.sample(&mut self.vision_rng);
        z * sigma
    }

    fn missed(&mut self, probability: f64) -> bool {
        probability > 0.0 && self.vision_rng.random::<f64>() < probability
    }

    /// A capture of `world` at `time`, with noise.
    pub fn capture(&mut self, world: &World, time: f64) {
        let mut capture = self.spare.pop().unwrap_or(Capture {
            time,
            ball_visible: true,
            ball_position: [0.0; 3],
            ball_velocity: [0.0; 3],
            robots: Vec::new(),
        });
        capture.time = time;
        capture.robots.clear();
        let p = self.profile.clone();
        for robot in &world.robots {
            let visible = !self.missed(p.robot_miss_probability);
            capture.robots.push(VisionRobot {
                team: robot.team.index() as i8,
                id: robot.id as i32,
                visible,
                pose: Pose2d {
                    x: robot.position.x + self.gaussian(p.position_noise_m),
                    y: robot.position.y + self.gaussian(p.position_noise_m),
                    theta: wrap_angle(robot.heading + self.gaussian(p.angle_noise_rad)),
                },
                velocity: Twist2d {
                    vx: robot.velocity.x + self.gaussian(p.velocity_noise_mps),
                    vy: robot.velocity.y + self.gaussian(p.velocity_noise_mps),
                    omega: robot.angular + self.gaussian(p.velocity_noise_mps),
                },
            });
        }
        let ball = &world.ball;
        capture.ball_visible = !self.missed(p.ball_miss_probability);
        capture.ball_position = [
            ball.position.x + self.gaussian(p.ball_noise_m),
            ball.position.y + self.gaussian(p.ball_noise_m),
            ball.z,
        ];
        capture.ball_velocity = [ball.velocity.x, ball.velocity.y, ball.vz];
        self.captures.push_back(capture);
    }

    /// The newest capture taken no later than `time - vision_delay`, dropping older ones. Right
    /// after a reset, when no capture is that old yet, the oldest there is.
    pub fn delivered(&mut self, time: f64) -> Option<&Capture> {
        let due = time - self.profile.vision_delay_s + 1e-9;
        while self.captures.len() >= 2 && self.captures[1].time <= due {
            if let Some(old) = self.captures.pop_front() {
                self.spare.push(old);
            }
        }
        self.captures.front()
    }

    /// Forgets every capture (after a reset or teleport the old ones are wrong).
    pub fn clear(&mut self, time: f64) {
        while let Some(c) = self.captures.pop_front() {
            self.spare.push(c);
        }
        self.next_capture = time;
    }

    /// Whether the next command of `team` is lost on the way to its robot.
    pub fn command_lost(&mut self, team: crate::config::TeamColor) -> bool {
        let p = self.profile.command_loss_probability;
        p > 0.0 && self.command_rng[team.index()].random::<f64>() < p
    }
}
