"""The deep-RL baseline's smoke test: PPO and SAC (Stable-Baselines3, CPU torch) train for a
few steps on stp.VecMoveEnv through its Stable-Baselines3 adapter and are driven through two
held-out moves. Runs in the baseline's venv (torch), which `make python-test` names."""

import json
import os
import subprocess

import pytest

from conftest import REPO


def test_ppo_and_sac_train_a_few_steps_and_are_evaluated_on_held_out_moves(tmp_path):
    python = os.environ.get("STP_BASELINE_PYTHON")
    if not python:
        pytest.skip("no baseline venv: make python-test sets STP_BASELINE_PYTHON")
    out = tmp_path / "smoke.json"
    done = subprocess.run(
        [python, str(REPO / "python/baseline/sb3_move.py"), "--smoke", "--json", str(out)],
        capture_output=True, text=True, timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    rows = json.loads(out.read_text())["rows"]
    assert [r["skill"] for r in rows] == ["ppo (Stable-Baselines3)", "sac (Stable-Baselines3)"]
    for r in rows:
        assert r["moves"] == 2 and r["robot_seconds_trained"] == pytest.approx(64.0)
        assert r["median_offset_m"] >= 0.0 and r["robot_seconds"] > 0.0
