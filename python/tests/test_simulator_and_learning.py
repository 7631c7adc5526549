"""The simulator for scripted experiments, and a REPS iteration on numpy samples."""

import numpy as np
import pytest

import stp
from conftest import pd_actions


def test_a_teleported_robot_driven_forward_moves_forward_and_a_reset_lines_it_up_again():
    sim = stp.Simulator(model="ideal", yellow=2, blue=1)
    truth = sim.truth()
    assert truth.shape == (3, len(stp.ROBOT_COLUMNS))
    start = truth[0, 3:5].copy()
    sim.teleport("yellow", 0, 0.0, 0.0, np.pi / 2)
    for _ in range(100):
        sim.command("yellow", np.array([0]), np.array([[1.0, 0.0, 0.0]]))
        sim.step()
    assert sim.time == pytest.approx(1.0)
    x, y, theta = sim.truth()[0, 3:6]
    # Facing +y, robot-frame forward is field +y: about 0.8 m in 1 s from rest at 3 m/s^2.
    assert abs(x) < 0.02 and 0.6 < y < 1.0 and theta == pytest.approx(np.pi / 2, abs=0.02)
    frame = sim.frame()
    assert frame["robots"].shape[0] == 3 and frame["sim_time"] == pytest.approx(1.0)
    seen = frame["robots"][(frame["robots"][:, 0] == 0) & (frame["robots"][:, 1] == 0)][0]
    assert seen[4] == pytest.approx(y, abs=1e-9)
    sim.reset()
    assert sim.time == 0.0
    np.testing.assert_allclose(sim.truth()[0, 3:5], start)


def test_the_simulator_refuses_what_it_cannot_do_and_names_it():
    with pytest.raises(ValueError, match="tracked"):
        stp.Simulator(model="tracked")
    sim = stp.Simulator(yellow=1, blue=0)
    with pytest.raises(ValueError, match="green"):
        sim.teleport("green", 0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="outside the field"):
        sim.teleport("yellow", 0, 100.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="shape"):
        sim.command("yellow", np.array([0, 1]), np.zeros((1, 3)))


def samples(count, seed):
    """Samples as the trainer takes them: the PD law with noise, held one step each."""
    env = stp.MoveEnv(model="ideal")
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    rows = {"states": [], "actions": [], "rewards": [], "next_states": [], "means": []}
    while len(rows["rewards"]) < count:
        mean = np.clip(pd_actions(obs), env.action_space.low, env.action_space.high)
        action = mean + rng.normal(0.0, [0.4, 0.4, 1.0])
        nxt, reward, _, truncated, _ = env.step(action)
        for key, value in zip(rows, (obs, action, reward, nxt, mean)):
            rows[key].append(value)
        obs = env.reset()[0] if truncated else nxt
    return {k: np.array(v) for k, v in rows.items()}


def test_a_reps_iteration_on_numpy_samples_gives_a_policy_that_saves_and_loads(tmp_path):
    s = samples(400, 3)
    policy, report = stp.reps_iteration(
        s["states"], s["actions"], s["rewards"], s["next_states"], s["means"], seed=1
    )
    assert report["converged"] and report["kl"] > 0 and len(report["weights"]) == 400
    actions = policy.mean(s["states"][:50])
    assert actions.shape == (50, 3) and np.all(np.isfinite(actions))
    path = tmp_path / "policy.ron"
    policy.save(str(path))
    again = stp.Policy.load(str(path))
    assert again.checksum == policy.checksum
    np.testing.assert_array_equal(again.mean(s["states"][:50]), actions)
    with pytest.raises(ValueError, match="actions has shape"):
        stp.reps_iteration(s["states"], s["actions"][:10], s["rewards"], s["next_states"])
