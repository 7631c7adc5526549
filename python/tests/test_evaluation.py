"""A Python agent driven through stp compare's held-out moves (stp.evaluate_agent)."""

import numpy as np
import pytest

import stp
from conftest import pd_actions


def test_an_agent_that_steers_to_the_target_arrives_and_one_that_stands_fails_every_move():
    steer = stp.evaluate_agent(pd_actions, moves=10, model="ideal", realism="none")
    assert steer["moves"] == 10 and steer["failures"] == 0
    assert steer["median_offset_m"] < 0.02 and steer["median_time_s"] > 0.0
    stand = stp.evaluate_agent(lambda obs: np.zeros(3), moves=10, model="ideal", realism="none")
    assert stand["failures"] == 10 and stand["median_time_s"] is None
    assert stand["median_offset_m"] > 0.1
    again = stp.evaluate_agent(pd_actions, moves=10, model="ideal", realism="none")
    assert again == steer, "the same seed, the same moves and measures"


def test_an_agent_that_raises_or_answers_badly_is_named_in_the_error():
    def broken(obs):
        raise RuntimeError("no policy yet")

    with pytest.raises(ValueError, match="the agent: RuntimeError: no policy yet"):
        stp.evaluate_agent(broken, moves=1, model="ideal")
    with pytest.raises(ValueError, match="not 3"):
        stp.evaluate_agent(lambda obs: [1.0, 2.0], moves=1, model="ideal")
    with pytest.raises(ValueError, match="callable"):
        stp.evaluate_agent(3, moves=1)
    with pytest.raises(ValueError, match="moves must lie"):
        stp.evaluate_agent(pd_actions, moves=10**12)
    with pytest.raises(ValueError, match="limit_s"):
        stp.evaluate_agent(pd_actions, moves=1, limit_s=float("nan"))
