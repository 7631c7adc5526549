"""Sweeps on a local Ray: four short matches, gathered with 95 % intervals, and a sweep
stopped halfway resumes keeping what finished."""

import json
import math
import shutil
import subprocess
import sys

import pytest

from conftest import REPO
from stp import sweep
from test_rust_side import stp_binary


def test_seeds_configs_and_intervals_are_read_and_computed_as_said():
    assert sweep.parse_seeds("1-4,7") == [1, 2, 3, 4, 7]
    for bad in ["", "3-1", "1,1"]:
        with pytest.raises(ValueError):
            sweep.parse_seeds(bad)
    assert sweep.parse_configs(["gp=--yellow configs/team_gp.ron"]) == {"gp": ["--yellow", "configs/team_gp.ron"]}
    assert sweep.parse_configs([]) == {"default": []}
    for bad in [["noequals"], ["a/b=--x"], ["a=1", "a=2"]]:
        with pytest.raises(ValueError):
            sweep.parse_configs(bad)
    assert sweep.t975(5) == 2.571 and abs(sweep.t975(1000) - 1.962) < 1e-3
    s = sweep.summarise([1.0, 2.0, 3.0, 4.0])
    assert s["mean"] == 2.5 and abs(s["ci95"] - 3.182 * math.sqrt(5 / 3) / 2) < 1e-12
    assert sweep.numbers({"a": {"b": 1, "c": [2, True]}, "d": "x"}) == {"a.b": 1.0, "a.c.0": 2.0}


def run_sweep(out, *extra):
    return subprocess.run(
        [sys.executable, "-m", "stp.sweep", "match", "--seeds", "1-2", "--args", "--minutes 0.2",
         "--config", "gp=--yellow configs/team_gp.ron", "--config", "pd=--yellow configs/team_default.ron",
         "--cpus", "2", "--stp", str(stp_binary()), "--cwd", str(REPO), "--out", str(out), *extra],
        capture_output=True, text=True, timeout=300,
    )


def test_four_matches_on_a_local_ray_are_gathered_and_a_stopped_sweep_resumes(tmp_path):
    out = tmp_path / "sweep"
    first = run_sweep(out)
    assert first.returncode == 0, first.stdout + first.stderr
    assert "0 kept from before, 4 to run" in first.stdout
    for config in ("gp", "pd"):
        for seed in (1, 2):
            report = json.loads((out / config / f"seed-{seed}" / "report.json").read_text())
            assert report["seed"] == seed and report["minutes"] == 0.2
    summary = json.loads((out / "summary.json").read_text())
    score = summary["configs"]["gp"]["metrics"]["yellow.score"]
    assert summary["configs"]["gp"]["runs"] == 2 and score["n"] == 2 and math.isfinite(score["ci95"])
    assert "| gp | 2 |" in (out / "summary.md").read_text()

    # Halfway: one run's results gone (as if the sweep had been stopped before it finished).
    shutil.rmtree(out / "pd" / "seed-2")
    again = run_sweep(out)
    assert again.returncode == 0, again.stdout + again.stderr
    assert "3 kept from before, 1 to run" in again.stdout
    resumed = json.loads((out / "summary.json").read_text())
    for config in ("gp", "pd"):
        for name, s in summary["configs"][config]["metrics"].items():
            if name != "wall_seconds":
                assert resumed["configs"][config]["metrics"][name]["mean"] == s["mean"], name


def test_a_failing_run_is_reported_and_the_sweep_says_so(tmp_path):
    out = tmp_path / "sweep"
    done = run_sweep(out, "--config", "bad=--yellow no-such-team.ron")
    assert done.returncode == 1
    assert "bad seed 1: FAILED" in done.stdout and "no-such-team.ron" in done.stdout
    assert not (out / "bad").exists() or not any((out / "bad").rglob("report.json"))
