#!/usr/bin/env python3
"""Soak test (make soak; not part of CI): `stp sim` in real time and two `stp ai` on a private
udpm:// group for a stated time, each process's resident memory sampled every 10 s. Passes when
every process stays within 10 % of its resident memory after the warm-up and none floods its
log (more than a few lines a minute). Prints the samples as a table; --json writes them too.

Usage: python3 tests/soak.py [--minutes 30] [--stp target/release/stp] [--json FILE]
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time


def resident_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError(f"no VmRSS for {pid}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--minutes", type=float, default=30.0)
    p.add_argument("--stp", default="target/release/stp")
    p.add_argument("--period", type=float, default=10.0, help="seconds between samples")
    p.add_argument("--warmup", type=float, default=60.0, help="seconds before the baseline")
    p.add_argument("--json", help="write the samples here")
    args = p.parse_args()
    port = random.Random(os.getpid()).randrange(20000, 60000)
    url = f"udpm://239.255.76.67:{port}?ttl=0"
    logs = tempfile.mkdtemp(prefix="stp-soak-")
    commands = {
        "sim": [args.stp, "sim", "--url", url, "--mode", "realtime", "--realism", "realistic"],
        "yellow": [args.stp, "ai", "--team", "yellow", "--url", url, "--config",
                   "configs/team_default.ron"],
        "blue": [args.stp, "ai", "--team", "blue", "--url", url, "--config",
                 "configs/team_gp.ron"],
    }
    procs = {}
    for name, cmd in commands.items():
        err = open(os.path.join(logs, f"{name}.log"), "w")
        procs[name] = (subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err), err)
    samples = []
    started = time.monotonic()
    failed = []
    try:
        while time.monotonic() - started < args.minutes * 60:
            time.sleep(args.period)
            t = time.monotonic() - started
            row = {"t_s": round(t, 1)}
            for name, (proc, _) in procs.items():
                if proc.poll() is not None:
                    failed.append(f"{name} exited with {proc.returncode} at {t:.0f} s")
                    raise StopIteration
                row[name] = resident_kb(proc.pid)
            samples.append(row)
            print("  ".join(f"{k} {v}" for k, v in row.items()), flush=True)
    except StopIteration:
        pass
    finally:
        for proc, err in procs.values():
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for proc, err in procs.values():
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
            err.close()
    base = [s for s in samples if s["t_s"] >= args.warmup] or samples
    minutes = max(args.minutes, 1e-9)
    for name in commands:
        if base:
            first, peak = base[0][name], max(s[name] for s in base)
            if peak > 1.1 * first:
                failed.append(f"{name}: resident memory {first} kB -> {peak} kB (> 10 %)")
        lines = sum(1 for _ in open(os.path.join(logs, f"{name}.log")))
        if lines > 20 + 5 * minutes:
            failed.append(f"{name}: {lines} log lines in {args.minutes} minutes (a flood)")
        print(f"{name}: {lines} log lines ({logs}/{name}.log)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"samples": samples, "failed": failed}, f, indent=1)
    if failed:
        print("soak: FAILED\n  " + "\n  ".join(failed))
        return 1
    print(f"soak: passed ({len(samples)} samples over {args.minutes} minutes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
