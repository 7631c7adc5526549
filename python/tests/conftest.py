"""Shared helpers of the Python package's tests."""

import pathlib

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]


def pd_actions(observations: np.ndarray) -> np.ndarray:
    """A proportional law on the observation (target offset, angle to turn): something that
    moves the robot towards its target, so that episodes end in every way."""
    obs = np.atleast_2d(observations)
    actions = np.stack([3.0 * obs[:, 0], 3.0 * obs[:, 1], 4.0 * obs[:, 2]], axis=1)
    return actions if observations.ndim == 2 else actions[0]
