"""stp from Python: the move task of stp's trainer as Gymnasium environments stepped in Rust,
stp's policy files, and its learning library.

    import stp
    env = stp.MoveEnv(model="ideal")           # one robot, random targets
    obs, info = env.reset(seed=1)
    vec = stp.VecMoveEnv(64, model="wheels")    # 64 robots stepped in one call
    policy = stp.Policy.load("policies/move.ron")
    actions = policy.mean(states)               # states: n x 6
    policy, report = stp.reps_iteration(states, actions, rewards, next_states, means)
    sim = stp.Simulator(model="wheels")         # a whole field, for scripted experiments
"""

from ._native import (
    ACTION_SIZE,
    EPISODE_ENDS,
    OBSERVATION_SIZE,
    ROBOT_COLUMNS,
    STATE_NAMES,
    MoveCore,
    Policy,
    Simulator,
    VecMoveCore,
    evaluate_agent,
    reps_iteration,
)
from .envs import MoveEnv, VecMoveEnv

import gymnasium as _gym

# gymnasium.make("stp/Move-v0", model="ideal") and gymnasium.make_vec("stp/Move-v0", 64, ...)
_gym.register(
    id="stp/Move-v0",
    entry_point="stp.envs:MoveEnv",
    vector_entry_point="stp.envs:VecMoveEnv",
)

__all__ = [
    "ACTION_SIZE",
    "EPISODE_ENDS",
    "OBSERVATION_SIZE",
    "ROBOT_COLUMNS",
    "STATE_NAMES",
    "MoveCore",
    "MoveEnv",
    "Policy",
    "Simulator",
    "VecMoveCore",
    "VecMoveEnv",
    "evaluate_agent",
    "reps_iteration",
]
