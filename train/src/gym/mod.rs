//! The move task as a reinforcement-learning environment (the Python package's `stp.MoveEnv`
//! and its vector form are thin wrappers of these): one robot alone on the simulated field,
//! seen through the tracker as the trainer sees it, sent to random targets.
//!
//! Everything that defines the task is the trainer's, read from the same places: the state of
//! eq. 1 (`learn::presets::robot_frame_state`), the move reward (`MoveReward`), the targets,
//! the reset coin and the border (`learn::rollout::RolloutSampler`), the sample period (one
//! environment step: the action, a wanted robot-frame velocity, is held for it and sent at the
//! robot spec's accelerations every control period, as the sampler and `gp_move` send it).
//!
//! Episodes: one target each. An episode is truncated, never terminated (there is no terminal
//! state: the reward is a cost for being away from the target, and an end that stopped it
//! would be a prize): when the reset coin comes up (the trainer's new rollout; the robot goes
//! on from where it is, moving), when the robot crosses the border margin (it is put back at
//! the centre at rest at the next reset), or at the time limit.

pub mod vector;

use engine::geometry::Pose;
use engine::tracker::Estimate;
use learn::presets::{robot_frame_state, MoveReward};
use learn::rollout::{RolloutSampler, SamplingSettings};
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;
use sim::ModelKind;

use crate::field_robot::FieldRobot;
use crate::{TrainConfig, TrainError};

/// The size of an observation (eq. 1: the target in the robot frame, the angle to turn, the
/// robot-frame velocity and the turn rate).
pub const OBSERVATION_SIZE: usize = 6;
/// The size of an action (robot-frame vx, vy, omega).
pub const ACTION_SIZE: usize = 3;

/// What an environment is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveEnvConfig {
    pub model: ModelKind,
    /// A realism profile the simulator knows ("none", "realistic", "slow_radio", ...).
    pub realism: String,
    /// The simulated robot and its spec (None: the built-in robot).
    pub robot: Option<vocab::RobotConfig>,
    /// One step is `sample_period_s`; the reset probability is per step.
    pub sampling: SamplingSettings,
    pub reward: MoveReward,
    /// An episode is truncated after this long, s.
    pub max_episode_s: f64,
}

/// The time limit of an episode when none is given, s: the longest move of the task (4 m)
/// takes the shipped policy under 4 s.
pub const DEFAULT_MAX_EPISODE_S: f64 = 10.0;

impl MoveEnvConfig {
    /// The task of a training config: its model, realism, robot, sampling and reward.
    pub fn from_train(config: &TrainConfig) -> Result<MoveEnvConfig, TrainError> {
        Ok(MoveEnvConfig {
            model: config.model,
            realism: config.realism.clone(),
            robot: config.robot_spec()?,
            sampling: config.sampling.clone(),
            reward: config.reward,
            max_episode_s: DEFAULT_MAX_EPISODE_S,
        })
    }

    /// The shipped training's task (`configs/train.ron`).
    pub fn builtin() -> Result<MoveEnvConfig, TrainError> {
        Self::from_train(&TrainConfig::builtin()?)
    }

    /// Every value in its range; the error names the field.
    pub fn check(&self) -> Result<(), String> {
        self.sampling.check().map_err(|e| format!("sampling.{e}"))?;
        if !(self.max_episode_s.is_finite() && self.max_episode_s > 0.0) {
            return Err(format!(
                "max_episode_s must be a positive number of seconds, not {}",
                self.max_episode_s
            ));
        }
        Ok(())
    }
}

/// The options a caller gives a task by (Python's keyword arguments, Lua's table keys): the
/// training config, then the fields of `TaskChanges`.
pub const TASK_OPTIONS: [&str; 7] = [
    "config",
    "model",
    "realism",
    "robot",
    "reset_probability",
    "sample_period_s",
    "max_episode_s",
];

/// What a caller changes of a training config's task (Python's and Lua's options).
#[derive(Debug, Clone, Default)]
pub struct TaskChanges {
    pub model: Option<ModelKind>,
    pub realism: Option<String>,
    /// A robot config file.
    pub robot: Option<std::path::PathBuf>,
    pub reset_probability: Option<f64>,
    pub sample_period_s: Option<f64>,
    pub max_episode_s: Option<f64>,
}

impl MoveEnvConfig {
    /// This task with `changes` made, checked.
    pub fn changed(mut self, changes: &TaskChanges) -> Result<MoveEnvConfig, TrainError> {
        if let Some(model) = changes.model {
            self.model = model;
        }
        if let Some(realism) = &changes.realism {
            self.realism.clone_from(realism);
        }
        if let Some(path) = &changes.robot {
            let bad = |detail: String| TrainError::Config {
                path: path.display().to_string(),
                detail,
            };
            let text = vocab::read_config_file(path).map_err(|e| bad(e.to_string()))?;
            let spec =
                vocab::RobotConfig::from_ron(&path.display().to_string(), &text).map_err(bad)?;
            self.robot = Some(spec);
        }
        if let Some(p) = changes.reset_probability {
            self.sampling.reset_probability = p;
        }
        if let Some(s) = changes.sample_period_s {
            self.sampling.sample_period_s = s;
        }
        if let Some(s) = changes.max_episode_s {
            self.max_episode_s = s;
        }
        self.check().map_err(|detail| TrainError::Config {
            path: "MoveEnv".into(),
            detail,
        })?;
        Ok(self)
    }
}

/// Why an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EpisodeEnd {
    /// The reset coin came up: a new target from where the robot is.
    NewTarget,
    /// The robot crossed the border margin.
    Border,
    /// `max_episode_s` passed.
    TimeLimit,
}

impl EpisodeEnd {
    pub fn name(self) -> &'static str {
        match self {
            EpisodeEnd::NewTarget => "new_target",
            EpisodeEnd::Border => "border",
            EpisodeEnd::TimeLimit => "time_limit",
        }
    }
}

/// One step's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub observation: [f64; OBSERVATION_SIZE],
    pub reward: f64,
    /// Always false (see the module's doc); kept for the environment interfaces.
    pub terminated: bool,
    /// Why the episode ended this step (None: it goes on).
    pub end: Option<EpisodeEnd>,
}

impl Step {
    pub fn truncated(&self) -> bool {
        self.end.is_some()
    }
}

pub struct MoveEnv {
    config: MoveEnvConfig,
    field: FieldRobot,
    /// The sampler's targets, border and reset coin (its sampling loop is not used).
    moves: RolloutSampler,
    rng: Pcg64Mcg,
    /// Control periods an action is held for.
    hold: usize,
    target: [f64; 3],
    /// The robot as last seen (kept while it is unseen).
    robot: Option<Estimate>,
    observation: [f64; OBSERVATION_SIZE],
    episode_steps: u64,
    max_episode_steps: u64,
    /// The last episode ended at the border: the next reset puts the robot at the centre.
    out: bool,
    low: [f64; ACTION_SIZE],
    high: [f64; ACTION_SIZE],
}

impl MoveEnv {
    /// An environment seeded with `seed`; `reset` must be called before the first `step`.
    pub fn new(config: MoveEnvConfig, seed: u64) -> Result<MoveEnv, TrainError> {
        config.check().map_err(|detail| TrainError::Config {
            path: "MoveEnv".into(),
            detail,
        })?;
        let field =
            FieldRobot::with_robot(config.model, &config.realism, seed, config.robot.as_ref())?;
        let period = field.control_period();
        let hold = (config.sampling.sample_period_s / period).round().max(1.0) as usize;
        let max_episode_steps =
            ((config.max_episode_s / (hold as f64 * period)).round() as u64).max(1);
        let f = &field.sim.config().field;
        let moves = RolloutSampler::new(
            config.sampling.clone(),
            config.reward,
            (f.length / 2.0, f.width / 2.0),
        );
        let limits = &field.spec().limits;
        let (v, w) = (limits.max_speed, limits.max_angular_speed);
        Ok(MoveEnv {
            hold,
            max_episode_steps,
            low: [-v, -v, -w],
            high: [v, v, w],
            config,
            field,
            moves,
            rng: Pcg64Mcg::seed_from_u64(seed),
            target: [0.0; 3],
            robot: None,
            observation: [0.0; OBSERVATION_SIZE],
            episode_steps: 0,
            out: true,
        })
    }

    pub fn config(&self) -> &MoveEnvConfig {
        &self.config
    }

    /// The action box: the robot spec's speed limits (robot frame; an action outside is
    /// clipped to it).
    pub fn action_bounds(&self) -> ([f64; ACTION_SIZE], [f64; ACTION_SIZE]) {
        (self.low, self.high)
    }

    /// Simulated seconds per step.
    pub fn step_seconds(&self) -> f64 {
        self.hold as f64 * self.field.control_period()
    }

    pub fn max_episode_steps(&self) -> u64 {
        self.max_episode_steps
    }

    /// Starts an episode. With a seed, the field, its noise and the targets start again from
    /// it and the robot stands at the centre; without, the robot goes on from where it is
    /// (put at the centre at rest if the last episode ended at the border) to a new target.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<[f64; OBSERVATION_SIZE], TrainError> {
        if let Some(seed) = seed {
            self.field = FieldRobot::with_robot(
                self.config.model,
                &self.config.realism,
                seed,
                self.config.robot.as_ref(),
            )?;
            self.rng = Pcg64Mcg::seed_from_u64(seed);
            self.out = true;
        }
        if self.out {
            self.field.teleport(Pose::default())?;
            self.robot = None;
            self.out = false;
        }
        self.see();
        let pose = self.pose();
        self.target = self.moves.draw_target(&mut self.rng, pose);
        self.episode_steps = 0;
        self.observation = self.state();
        Ok(self.observation)
    }

    /// Holds `action` (robot frame, clipped to the action box; a non-finite entry counts as
    /// 0) for one step.
    pub fn step(&mut self, action: [f64; ACTION_SIZE]) -> Step {
        let mut wanted = [0.0; ACTION_SIZE];
        for (k, a) in action.iter().enumerate() {
            wanted[k] = if a.is_finite() {
                a.clamp(self.low[k], self.high[k])
            } else {
                0.0
            };
        }
        self.field.drive(wanted);
        for _ in 1..self.hold {
            self.see();
            self.field.drive(wanted);
        }
        self.see();
        self.episode_steps += 1;
        self.observation = self.state();
        let reward = self.config.reward.reward(&self.observation, &wanted);
        let end = if !self.moves.inside(self.pose()) {
            self.out = true;
            Some(EpisodeEnd::Border)
        } else if self.moves.new_target_due(&mut self.rng) {
            Some(EpisodeEnd::NewTarget)
        } else if self.episode_steps >= self.max_episode_steps {
            Some(EpisodeEnd::TimeLimit)
        } else {
            None
        };
        Step {
            observation: self.observation,
            reward,
            terminated: false,
            end,
        }
    }

    /// The last observation.
    pub fn observation(&self) -> [f64; OBSERVATION_SIZE] {
        self.observation
    }

    /// The episode's target (x, y, heading; field frame).
    pub fn target(&self) -> [f64; 3] {
        self.target
    }

    /// The simulator's truth: x, y, heading.
    pub fn truth(&self) -> [f64; 3] {
        let p = self.field.truth();
        [p.x, p.y, p.theta]
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.field.sim.time()
    }

    fn see(&mut self) {
        if let Some(robot) = self.field.observe() {
            self.robot = Some(robot);
        }
    }

    /// The robot as the tracker last saw it (the truth before it was ever seen).
    fn pose(&self) -> [f64; 3] {
        match &self.robot {
            Some(r) => [r.pose.x, r.pose.y, r.pose.theta],
            None => self.truth(),
        }
    }

    fn state(&self) -> [f64; OBSERVATION_SIZE] {
        let velocity = self
            .robot
            .map_or([0.0; 3], |r| [r.velocity.x, r.velocity.y, r.angular]);
        robot_frame_state(self.pose(), velocity, self.target)
    }
}

#[cfg(test)]
mod tests;
