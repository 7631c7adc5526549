"""The Python package against the Rust side, through `stp run` (the project's Lua scripts):
the same seed gives the same rollout, and a policy evaluates to the same actions."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import stp
from conftest import REPO, pd_actions


def stp_binary() -> pathlib.Path:
    for candidate in [os.environ.get("STP_BIN"), REPO / "target/debug/stp", REPO / "target/release/stp"]:
        if candidate and pathlib.Path(candidate).exists():
            return pathlib.Path(candidate)
    pytest.fail("no stp binary: build it (cargo build -p stp-cli) or set STP_BIN")


def run_lua(tmp_path, script: str, data) -> dict:
    (tmp_path / "in.json").write_text(json.dumps(data))
    (tmp_path / "script.lua").write_text(script)
    subprocess.run(
        [stp_binary(), "run", tmp_path / "script.lua", tmp_path / "in.json", tmp_path / "out.json"],
        cwd=REPO,
        check=True,
        capture_output=True,
    )
    return json.loads((tmp_path / "out.json").read_text())


ROLLOUT = """
local input = stp.read_json(stp.args[1])
local env = stp.move_env{ model = input.model, realism = input.realism, seed = input.seed }
local out = { observations = { env:reset(input.seed) }, rewards = {}, ends = {} }
for _, action in ipairs(input.actions) do
  local obs, reward, ended = env:step(action)
  table.insert(out.observations, obs)
  table.insert(out.rewards, reward)
  table.insert(out.ends, ended or "")
  if ended then table.insert(out.observations, env:reset()) end
end
stp.write_json(stp.args[2], out)
"""


def test_the_same_seed_gives_the_rollout_the_rust_side_gives(tmp_path):
    task = {"model": "wheels", "realism": "realistic"}
    env = stp.MoveEnv(**task)
    obs, _ = env.reset(seed=7)
    observations, rewards, ends, actions = [obs], [], [], []
    for _ in range(200):
        action = pd_actions(obs)
        actions.append(action.tolist())
        obs, reward, _, truncated, info = env.step(action)
        observations.append(obs)
        rewards.append(reward)
        ends.append(info["episode_end"])
        if truncated:
            obs, _ = env.reset()
            observations.append(obs)
    rust = run_lua(tmp_path, ROLLOUT, {**task, "seed": 7, "actions": actions})
    assert any(ends), "an episode ended on the way"
    assert rust["ends"] == ends
    np.testing.assert_array_equal(np.array(rust["rewards"]), np.array(rewards))
    np.testing.assert_array_equal(np.array(rust["observations"]), np.array(observations))


POLICY = """
local input = stp.read_json(stp.args[1])
local policy = stp.load_policy(input.policy)
local means, stds = {}, {}
for _, state in ipairs(input.states) do
  local mean, std = policy:action(state)
  table.insert(means, mean)
  table.insert(stds, std)
end
stp.write_json(stp.args[2], { means = means, stds = stds })
"""


def test_a_policy_evaluated_from_python_equals_the_rust_evaluation(tmp_path):
    path = str(REPO / "policies/move.ron")
    policy = stp.Policy.load(path)
    rng = np.random.default_rng(3)
    states = rng.uniform(-1, 1, size=(200, 6)) * np.array([3.0, 3.0, np.pi, 2.0, 2.0, 4.0])
    means, stds = policy.mean_and_std(states)
    np.testing.assert_array_equal(policy.mean(states), means)
    rust = run_lua(tmp_path, POLICY, {"policy": path, "states": states.tolist()})
    assert np.max(np.abs(np.array(rust["means"]) - means)) <= 1e-12
    assert np.max(np.abs(np.array(rust["stds"]) - stds)) <= 1e-12
    assert policy.state_dims == 6 and policy.action_dims == 3 and len(policy.checksum) == 64


def test_a_damaged_policy_file_is_refused_with_its_name(tmp_path):
    text = (REPO / "policies/move.ron").read_text()
    bad = tmp_path / "bad.ron"
    bad.write_text(text.replace("0.", "1.", 1))
    with pytest.raises(ValueError, match="bad.ron"):
        stp.Policy.load(str(bad))
    policy = stp.Policy.load(str(REPO / "policies/move.ron"))
    with pytest.raises(ValueError, match="columns"):
        policy.mean(np.zeros((2, 5)))
    with pytest.raises(ValueError, match="state 1"):
        policy.mean(np.array([[0.0] * 6, [np.nan] * 6]))
