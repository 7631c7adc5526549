//! Many move environments stepped in one call, with flat buffers in and out (row-major,
//! environment by environment), so that a caller's arrays are read and written in place.
//! An environment whose episode ends is reset in the same step (Gymnasium's "same step"
//! autoreset): its row of the observations is the new episode's first, and the observation
//! the episode ended on goes to `final_observations`. Environment `k` is seeded with
//! `seed + k`, so the vector equals that many single environments stepped side by side.

use super::{EpisodeEnd, MoveEnv, MoveEnvConfig, ACTION_SIZE, OBSERVATION_SIZE};
use crate::TrainError;

/// The most environments one vector holds (each is a field of its own, about 40 kB).
pub const MAX_ENVS: usize = 65_536;

pub struct VecMoveEnv {
    envs: Vec<MoveEnv>,
}

/// The buffers one `step` writes: `n x OBSERVATION_SIZE` observations and final observations,
/// `n` rewards, terminations, truncations and episode ends.
pub struct StepBuffers<'a> {
    pub observations: &'a mut [f64],
    pub rewards: &'a mut [f64],
    pub terminated: &'a mut [bool],
    pub truncated: &'a mut [bool],
    /// The observation an episode ended on (rows of the environments whose episode went on
    /// are left as they were).
    pub final_observations: &'a mut [f64],
    pub ends: &'a mut [Option<EpisodeEnd>],
}

impl VecMoveEnv {
    pub fn new(config: MoveEnvConfig, count: usize, seed: u64) -> Result<VecMoveEnv, TrainError> {
        if count == 0 || count > MAX_ENVS {
            return Err(TrainError::Config {
                path: "VecMoveEnv".into(),
                detail: format!("1 to {MAX_ENVS} environments, not {count}"),
            });
        }
        let envs = (0..count)
            .map(|k| MoveEnv::new(config.clone(), seed.wrapping_add(k as u64)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(VecMoveEnv { envs })
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    pub fn env(&self, k: usize) -> Option<&MoveEnv> {
        self.envs.get(k)
    }

    /// Resets every environment (seeded `seed + k` when a seed is given) into `observations`.
    pub fn reset(&mut self, seed: Option<u64>, observations: &mut [f64]) -> Result<(), TrainError> {
        self.check_len("observations", observations.len(), OBSERVATION_SIZE)?;
        for (k, (env, row)) in self
            .envs
            .iter_mut()
            .zip(observations.chunks_exact_mut(OBSERVATION_SIZE))
            .enumerate()
        {
            row.copy_from_slice(&env.reset(seed.map(|s| s.wrapping_add(k as u64)))?);
        }
        Ok(())
    }

    /// Steps every environment with its row of `actions`.
    pub fn step(&mut self, actions: &[f64], out: StepBuffers<'_>) -> Result<(), TrainError> {
        self.check_len("actions", actions.len(), ACTION_SIZE)?;
        self.check_len("observations", out.observations.len(), OBSERVATION_SIZE)?;
        self.check_len(
            "final_observations",
            out.final_observations.len(),
            OBSERVATION_SIZE,
        )?;
        for (name, len) in [
            ("rewards", out.rewards.len()),
            ("terminated", out.terminated.len()),
            ("truncated", out.truncated.len()),
            ("ends", out.ends.len()),
        ] {
            self.check_len(name, len, 1)?;
        }
        let rows = actions
            .chunks_exact(ACTION_SIZE)
            .zip(out.observations.chunks_exact_mut(OBSERVATION_SIZE))
            .zip(out.final_observations.chunks_exact_mut(OBSERVATION_SIZE));
        for (k, ((env, ((action, obs), last)), reward)) in self
            .envs
            .iter_mut()
            .zip(rows)
            .zip(out.rewards.iter_mut())
            .enumerate()
        {
            let step = env.step([action[0], action[1], action[2]]);
            *reward = step.reward;
            out.terminated[k] = step.terminated;
            out.truncated[k] = step.truncated();
            out.ends[k] = step.end;
            if step.truncated() || step.terminated {
                last.copy_from_slice(&step.observation);
                obs.copy_from_slice(&env.reset(None)?);
            } else {
                obs.copy_from_slice(&step.observation);
            }
        }
        Ok(())
    }

    fn check_len(&self, name: &str, len: usize, per_env: usize) -> Result<(), TrainError> {
        if len != self.envs.len() * per_env {
            return Err(TrainError::Config {
                path: "VecMoveEnv".into(),
                detail: format!(
                    "{name} has {len} numbers; {} environments need {}",
                    self.envs.len(),
                    self.envs.len() * per_env
                ),
            });
        }
        Ok(())
    }
}
