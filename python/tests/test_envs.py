"""The Gymnasium environments: the checker, determinism, the vector against single ones."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import stp
from conftest import REPO, pd_actions

TASKS = [
    {"model": "ideal"},
    {"model": "wheels"},
    {"model": "wheels", "realism": "realistic"},
    {"model": "wheels", "realism": "slow_radio", "robot": str(REPO / "configs/robots/heavy.ron")},
    {"model": "ideal", "sample_period_s": 0.01, "reset_probability": 0.0, "max_episode_s": 3.0},
]


@pytest.mark.parametrize("task", TASKS, ids=lambda t: "-".join(str(v).split("/")[-1] for v in t.values()))
def test_gymnasiums_checker_passes(task):
    check_env(stp.MoveEnv(**task), skip_render_check=True)


def test_gymnasium_make_and_make_vec_build_the_environments():
    env = gym.make("stp/Move-v0", model="ideal")
    check_env(env.unwrapped, skip_render_check=True)
    vec = gym.make_vec("stp/Move-v0", num_envs=3, vectorization_mode="vector_entry_point", model="ideal")
    obs, _ = vec.reset(seed=2)
    assert obs.shape == (3, stp.OBSERVATION_SIZE)


def rollout(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(pd_actions(obs))
        trace += [obs, [reward]]
        if terminated or truncated:
            obs, _ = env.reset()
            trace.append(obs)
    return np.concatenate(trace)


def test_the_same_seed_gives_the_same_rollout_and_another_another():
    a = rollout(stp.MoveEnv(model="wheels", realism="realistic"), 5, 300)
    b = rollout(stp.MoveEnv(model="wheels", realism="realistic"), 5, 300)
    c = rollout(stp.MoveEnv(model="wheels", realism="realistic"), 6, 300)
    assert np.array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_the_vector_equals_single_environments_step_for_step():
    n, seed = 5, 20
    task = {"model": "wheels", "realism": "realistic", "reset_probability": 0.1}
    vec = stp.VecMoveEnv(n, **task)
    singles = [stp.MoveEnv(**task) for _ in range(n)]
    obs, _ = vec.reset(seed=seed)
    for k, env in enumerate(singles):
        o, _ = env.reset(seed=seed + k)
        assert np.array_equal(o, obs[k])
    ended = 0
    for _ in range(300):
        actions = pd_actions(obs)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        for k, env in enumerate(singles):
            o, r, term, trunc, info = env.step(actions[k])
            assert r == rewards[k] and term == terminated[k] and trunc == truncated[k]
            assert stp.VecMoveEnv.end_name(infos["episode_end"][k]) == info["episode_end"]
            if term or trunc:
                ended += 1
                assert infos["_final_obs"][k]
                assert np.array_equal(infos["final_obs"][k], o)
                o, _ = env.reset()
            assert np.array_equal(o, obs[k])
    assert ended > 10


def test_the_vector_keeps_to_its_spaces_and_does_not_reuse_what_it_returned():
    vec = stp.VecMoveEnv(4, model="ideal")
    obs, _ = vec.reset(seed=1)
    assert obs in vec.observation_space
    kept = obs.copy()
    out = vec.step(vec.action_space.sample())
    assert np.array_equal(obs, kept), "copy=True: a step leaves the last arrays alone"
    assert out[0] in vec.observation_space and out[0].dtype == np.float64
    assert out[1].shape == (4,) and out[2].dtype == bool and out[3].dtype == bool


def test_bad_options_and_arrays_are_refused_with_their_names():
    with pytest.raises(ValueError, match="unknown option \"modle\""):
        stp.MoveEnv(modle="ideal")
    with pytest.raises(ValueError, match="max_episode_s must be a number"):
        stp.MoveEnv(max_episode_s="long")
    with pytest.raises(ValueError, match="unknown robot model"):
        stp.MoveEnv(model="tracked")
    with pytest.raises(ValueError, match="reset_probability"):
        stp.MoveEnv(reset_probability=1.5)
    with pytest.raises(ValueError, match="no-such.ron"):
        stp.MoveEnv(config="no-such.ron")
    with pytest.raises(ValueError, match="realism"):
        stp.MoveEnv(realism="no-such-profile")
    env = stp.MoveEnv()
    env.reset(seed=1)
    with pytest.raises(ValueError, match="action has 2 numbers"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="1 to 65536 environments"):
        stp.VecMoveCore(10**9)
    core = stp.VecMoveCore(2)
    with pytest.raises(ValueError, match="observations has 6 numbers"):
        core.reset(np.zeros((1, 6)))
