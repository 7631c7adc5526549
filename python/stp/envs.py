"""Gymnasium environments of stp's move task (the Rust side is `train::gym`).

One robot alone on the simulated field is sent to random targets as stp's trainer sends it: the
observation is the paper's state (the target in the robot frame, the angle to turn, the
robot-frame velocity and turn rate), an action is a wanted robot-frame velocity (vx, vy, omega)
within the robot's limits, held for one sample period and sent at the robot's accelerations
every 10 ms control period, and the reward is the trainer's move reward. The task (model,
realism profile, robot, sample period, reset probability, target distances, reward) is that of
a training config: the shipped `configs/train.ron` unless `config=` names another.

Episodes are truncated, never terminated: when the trainer would start a new rollout (the reset
probability, per step; the robot goes on from where it is), when the robot crosses the border
margin (the next reset puts it at the centre at rest), or at `max_episode_s`.
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv

from ._native import EPISODE_ENDS, OBSERVATION_SIZE, MoveCore, VecMoveCore

def _spaces(core) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    low, high = core.action_bounds()
    observation = gym.spaces.Box(-np.inf, np.inf, shape=(OBSERVATION_SIZE,), dtype=np.float64)
    action = gym.spaces.Box(np.array(low), np.array(high), dtype=np.float64)
    return observation, action


def _task(options: dict[str, Any]) -> dict[str, Any]:
    """The options as the native side takes them (files as strings; it checks the names)."""
    return {k: (os.fspath(v) if k in ("config", "robot") and v is not None else v) for k, v in options.items()}


class MoveEnv(gym.Env):
    """One robot going to random targets.

    Options (all optional): ``config`` (a training config file), ``model`` ("ideal" or
    "wheels"), ``realism`` (a realism profile: "none", "realistic", "slow_radio"), ``robot`` (a
    robot config file), ``reset_probability``, ``sample_period_s`` (one step), ``max_episode_s``.
    """

    metadata = {"render_modes": []}

    def __init__(self, seed: int = 0, **options: Any):
        self._core = MoveCore(seed, **_task(options))
        self.observation_space, self.action_space = _spaces(self._core)
        self.step_seconds = self._core.step_seconds
        self.max_episode_steps = self._core.max_episode_steps

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs = self._core.reset(seed)
        return obs, self._info(None)

    def step(self, action):
        action = np.ascontiguousarray(action, dtype=np.float64).reshape(-1)
        obs, reward, terminated, truncated, end = self._core.step(action)
        return obs, reward, terminated, truncated, self._info(end)

    def _info(self, end: str | None) -> dict[str, Any]:
        return {
            "target": np.array(self._core.target),
            "time": self._core.time,
            "episode_end": end or "",
        }

    @property
    def truth(self) -> np.ndarray:
        """The simulator's truth: x, y, heading (field frame)."""
        return np.array(self._core.truth)


class VecMoveEnv(VectorEnv):
    """``num_envs`` robots, each on a field of its own, stepped in Rust in one call.

    Environment k is seeded ``seed + k``, so the vector equals ``num_envs`` single
    :class:`MoveEnv` side by side, step for step. Autoreset in the same step: an environment
    whose episode ends is reset at once; its row of the observations is the new episode's
    first, ``infos["final_obs"]`` (with the mask ``infos["_final_obs"]``) holds the observation
    the episode ended on, and ``infos["episode_end"]`` says why (0: it goes on, k:
    ``stp.EPISODE_ENDS[k - 1]``). With ``copy=False`` the arrays returned are the environment's
    own buffers, overwritten by the next step (the fastest; copy them to keep them).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int, seed: int = 0, copy: bool = True, **options: Any):
        self._core = VecMoveCore(num_envs, seed, **_task(options))
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = _spaces(self._core)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.step_seconds = self._core.step_seconds
        self.max_episode_steps = self._core.max_episode_steps
        self.copy = copy
        n = num_envs
        self._obs = np.zeros((n, OBSERVATION_SIZE))
        self._final = np.zeros((n, OBSERVATION_SIZE))
        self._rewards = np.zeros(n)
        self._terminated = np.zeros(n, dtype=bool)
        self._truncated = np.zeros(n, dtype=bool)
        self._ends = np.zeros(n, dtype=np.int8)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._core.reset(self._obs, seed)
        return self._out(self._obs), {}

    def step(self, actions):
        actions = np.ascontiguousarray(actions, dtype=np.float64)
        if actions.shape != (self.num_envs, 3):
            actions = actions.reshape(self.num_envs, 3)
        self._core.step(
            actions,
            self._obs,
            self._rewards,
            self._terminated,
            self._truncated,
            self._final,
            self._ends,
        )
        infos: dict[str, Any] = {"episode_end": self._out(self._ends)}
        done = self._ends != 0
        if done.any():
            final = np.full(self.num_envs, None, dtype=object)
            for k in np.flatnonzero(done):
                final[k] = self._final[k].copy()
            infos["final_obs"] = final
            infos["_final_obs"] = done
        return (
            self._out(self._obs),
            self._out(self._rewards),
            self._out(self._terminated),
            self._out(self._truncated),
            infos,
        )

    def _out(self, array: np.ndarray) -> np.ndarray:
        return array.copy() if self.copy else array

    @staticmethod
    def end_name(code: int) -> str:
        """The name of an episode-end code of ``infos["episode_end"]`` ("" for 0)."""
        return EPISODE_ENDS[code - 1] if code > 0 else ""
