"""Sweeps of `stp match`, `stp train` and `stp compare` as Ray tasks: seeds times configs, on a
local Ray (this machine, all its cores) by default or on a cluster given its address.

    python -m stp.sweep match --seeds 1-4 --args "--minutes 1" \\
        --config gp="--yellow configs/team_gp.ron" --config pd="--yellow configs/team_default.ron" \\
        --out target/sweep-match
    python -m stp.sweep train --seeds 1-6 --config shipped="--config configs/train.ron" --out runs/t
    python -m stp.sweep compare --seeds 1-3 --args "--moves 100" --address auto --out runs/c

Each task runs the `stp` binary (``--stp``, else ``$STP_BIN``, else ``stp`` on the PATH) in a
folder of its own on whichever machine Ray puts it, and returns the command's JSON report and
the files it wrote; the driver writes them to ``OUT/CONFIG/seed-N/`` as each task finishes. A
sweep started again with the same ``--out`` keeps every run that finished and runs the rest.
At the end every number the reports of a config have in common is summarised over the seeds
(mean, standard deviation, 95 % Student t interval) into ``OUT/summary.json`` and
``OUT/summary.md``, and the chosen metrics are printed as a table.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

# How each command is told its seed and where to write, and which file is its report.
COMMANDS = {
    "match": {"out": ["--json", "{dir}/report.json"], "report": "report.json"},
    "compare": {"out": ["--json", "{dir}/report.json"], "report": "report.json"},
    "train": {"out": ["--out", "{dir}/policy.ron"], "report": "policy.json"},
}
# The metrics printed when none are asked for (every common number goes to summary.json).
DEFAULT_METRICS = {
    "match": ["yellow.score", "blue.score", "robot_collisions", "yellow.time_to_position.median_time_to_position_s",
              "blue.time_to_position.median_time_to_position_s", "wall_seconds"],
    "compare": [],
    "train": ["base_law_reference.eval_return", "best_iteration", "wall_seconds"],
}
# Files a task sends back larger than this are left out (a policy file is about 0.5 MB).
MAX_RETURNED_BYTES = 50 * 1024 * 1024

# t_{0.975, df} for df = 1..30; beyond, the normal quantile with the first correction term.
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t975(df: int) -> float:
    """The 97.5 % quantile of Student's t with `df` degrees of freedom."""
    if df < 1:
        return math.nan
    if df <= len(_T975):
        return _T975[df - 1]
    z = 1.959964
    return z + (z**3 + z) / (4 * df)


@dataclass(frozen=True)
class Task:
    config: str
    seed: int
    args: tuple[str, ...]

    @property
    def folder(self) -> str:
        return f"{self.config}/seed-{self.seed}"


@dataclass
class Outcome:
    task: Task
    ok: bool
    report: dict | None
    files: dict[str, bytes] = field(default_factory=dict)
    stderr_tail: str = ""
    wall_seconds: float = 0.0


def parse_seeds(text: str) -> list[int]:
    """'1-4,7' -> [1, 2, 3, 4, 7]."""
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        if "-" in part:
            lo, hi = part.split("-", 1)
            if int(hi) < int(lo):
                raise ValueError(f"seeds {part!r}: the range goes down")
            seeds.extend(range(int(lo), int(hi) + 1))
        else:
            seeds.append(int(part))
    if not seeds:
        raise ValueError(f"no seeds in {text!r}")
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"a seed given twice in {text!r}")
    return seeds


def parse_configs(items: list[str]) -> dict[str, list[str]]:
    """['gp=--yellow configs/team_gp.ron', ...] -> {'gp': ['--yellow', ...]}; none: one
    config named 'default' with no arguments."""
    configs: dict[str, list[str]] = {}
    for item in items:
        name, sep, args = item.partition("=")
        name = name.strip()
        if not sep or not name or "/" in name or name.startswith("."):
            raise ValueError(f"--config {item!r}: give NAME=ARGUMENTS (a name without '/')")
        if name in configs:
            raise ValueError(f"--config {name!r} given twice")
        configs[name] = shlex.split(args)
    return configs or {"default": []}


def tasks_of(command: str, seeds: list[int], configs: dict[str, list[str]], common: list[str]) -> list[Task]:
    return [Task(name, seed, tuple(common + args)) for name, args in configs.items() for seed in seeds]


def run_one(stp: str, command: str, task: Task, cwd: str, timeout_s: float) -> Outcome:
    """Runs one task where it is (the Ray task's body)."""
    spec = COMMANDS[command]
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="stp-sweep-") as folder:
        out_args = [a.format(dir=folder) for a in spec["out"]]
        argv = [stp, command, *task.args, "--seed", str(task.seed), *out_args]
        try:
            done = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return Outcome(task, False, None, stderr_tail=f"timed out after {timeout_s:.0f} s",
                           wall_seconds=time.monotonic() - started)
        except OSError as e:
            return Outcome(task, False, None, stderr_tail=f"{argv[0]}: {e}")
        wall = time.monotonic() - started
        tail = "\n".join((done.stderr or done.stdout).strip().splitlines()[-5:])
        report_path = pathlib.Path(folder) / spec["report"]
        if done.returncode != 0 or not report_path.exists():
            return Outcome(task, False, None, stderr_tail=tail or f"exit {done.returncode}", wall_seconds=wall)
        try:
            report = json.loads(report_path.read_text())
        except (OSError, ValueError) as e:
            return Outcome(task, False, None, stderr_tail=f"{spec['report']}: {e}", wall_seconds=wall)
        files = {}
        for path in sorted(pathlib.Path(folder).iterdir()):
            if path.is_file() and path.stat().st_size <= MAX_RETURNED_BYTES:
                files[path.name] = path.read_bytes()
        return Outcome(task, True, report, files, tail, wall)


def finished(out: pathlib.Path, task: Task, command: str) -> bool:
    return (out / task.folder / COMMANDS[command]["report"]).exists()


def keep(out: pathlib.Path, command: str, outcome: Outcome) -> None:
    """Writes a finished task's files, the report last and by rename, so that a report on disk
    means the whole run is there."""
    folder = out / outcome.task.folder
    folder.mkdir(parents=True, exist_ok=True)
    report_name = COMMANDS[command]["report"]
    for name, data in outcome.files.items():
        if name != report_name:
            (folder / name).write_bytes(data)
    meta = {"seed": outcome.task.seed, "config": outcome.task.config, "args": list(outcome.task.args),
            "wall_seconds": outcome.wall_seconds}
    (folder / "task.json").write_text(json.dumps(meta, indent=2))
    tmp = folder / (report_name + ".partial")
    tmp.write_text(json.dumps(outcome.report, indent=2))
    tmp.replace(folder / report_name)


def numbers(obj, prefix: str = "") -> dict[str, float]:
    """The numeric leaves of a JSON value by dotted path (lists by index)."""
    out: dict[str, float] = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.update(numbers(v, f"{prefix}{k}."))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out.update(numbers(v, f"{prefix}{i}."))
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool) and math.isfinite(obj):
        out[prefix[:-1]] = float(obj)
    return out


def summarise(values: list[float]) -> dict[str, float]:
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else math.nan
    half = t975(n - 1) * sd / math.sqrt(n) if n > 1 else math.nan
    return {"n": n, "mean": mean, "sd": sd, "ci95": half, "min": min(values), "max": max(values)}


def gather(out: pathlib.Path, command: str, tasks: list[Task]) -> dict:
    configs: dict[str, dict] = {}
    for name in dict.fromkeys(t.config for t in tasks):
        reports = []
        for task in (t for t in tasks if t.config == name):
            path = out / task.folder / COMMANDS[command]["report"]
            if path.exists():
                leaves = numbers(json.loads(path.read_text()))
                meta = out / task.folder / "task.json"
                if meta.exists():
                    leaves["wall_seconds"] = json.loads(meta.read_text()).get("wall_seconds", math.nan)
                reports.append(leaves)
        common = set.intersection(*(set(r) for r in reports)) if reports else set()
        configs[name] = {
            "runs": len(reports),
            "metrics": {k: summarise([r[k] for r in reports]) for k in sorted(common)},
        }
    return {"command": command, "configs": configs}


def table(summary: dict, metrics: list[str]) -> str:
    configs = summary["configs"]
    if not metrics:
        shared = set.intersection(*(set(c["metrics"]) for c in configs.values())) if configs else set()
        metrics = sorted(shared)[:8]
    head = "| config | runs | " + " | ".join(metrics) + " |"
    lines = [head, "|" + "---|" * (len(metrics) + 2)]
    for name, c in configs.items():
        cells = []
        for m in metrics:
            s = c["metrics"].get(m)
            cells.append("-" if s is None else (f"{s['mean']:.4g}" if s["n"] < 2 else f"{s['mean']:.4g} +- {s['ci95']:.2g}"))
        lines.append(f"| {name} | {c['runs']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def start_ray(address: str | None, cpus: int | None):
    import ray

    if address:
        ray.init(address=address, log_to_driver=False)
    else:
        # This machine only, its services on the loopback interface.
        ray.init(num_cpus=cpus, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False)
    return ray


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m stp.sweep", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    parser.add_argument("command", choices=sorted(COMMANDS))
    parser.add_argument("--seeds", default="1-4", help="e.g. 1-6 or 1,3,5 (default 1-4)")
    parser.add_argument("--config", action="append", default=[], metavar="NAME=ARGS",
                        help="a config of the sweep: its name and the arguments it adds (repeat)")
    parser.add_argument("--args", default="", help="arguments every run gets")
    parser.add_argument("--out", required=True, help="folder of the results (a sweep there resumes)")
    parser.add_argument("--address", help="a Ray cluster ('auto', 'ray://HOST:10001', HOST:6379); default: a local Ray")
    parser.add_argument("--cpus", type=int, help="local Ray: CPUs to use (default: all)")
    parser.add_argument("--task-cpus", type=float, default=1.0, help="CPUs each run reserves (default 1)")
    parser.add_argument("--stp", default=os.environ.get("STP_BIN", "stp"), help="the stp binary on every machine")
    parser.add_argument("--cwd", default=os.getcwd(), help="where each run starts (relative config paths; default here)")
    parser.add_argument("--timeout", type=float, default=3600.0, help="seconds a run may take (default 3600)")
    parser.add_argument("--metrics", default="", help="comma-separated metrics to print (all go to summary.json)")
    args = parser.parse_args(argv)
    try:
        seeds = parse_seeds(args.seeds)
        configs = parse_configs(args.config)
    except ValueError as e:
        parser.error(str(e))
    stp = args.stp if os.sep in args.stp else (shutil.which(args.stp) or args.stp)
    if os.sep in stp:
        stp = str(pathlib.Path(stp).resolve())
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    tasks = tasks_of(args.command, seeds, configs, shlex.split(args.args))
    todo = [t for t in tasks if not finished(out, t, args.command)]
    print(f"sweep: {len(tasks)} runs of stp {args.command} ({len(configs)} config{'s' if len(configs) != 1 else ''} x {len(seeds)} seeds); "
          f"{len(tasks) - len(todo)} kept from before, {len(todo)} to run", flush=True)
    failures = 0
    if todo:
        ray = start_ray(args.address, args.cpus)
        remote = ray.remote(num_cpus=args.task_cpus)(run_one)
        pending = {remote.remote(stp, args.command, t, args.cwd, args.timeout): t for t in todo}
        done_count = 0
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                task = pending.pop(ready[0])
                outcome = ray.get(ready[0])
                done_count += 1
                if outcome.ok:
                    keep(out, args.command, outcome)
                    status = f"{outcome.wall_seconds:.1f} s"
                else:
                    failures += 1
                    status = f"FAILED: {outcome.stderr_tail}"
                print(f"  {done_count}/{len(todo)} {task.config} seed {task.seed}: {status}", flush=True)
        finally:
            ray.shutdown()
    summary = gather(out, args.command, tasks)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    metrics = [m for m in args.metrics.split(",") if m] or DEFAULT_METRICS[args.command]
    text = table(summary, metrics)
    (out / "summary.md").write_text(text + "\n")
    print(text)
    print(f"sweep: summary in {out / 'summary.json'} and {out / 'summary.md'}"
          + (f"; {failures} runs failed (run the sweep again to retry them)" if failures else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
