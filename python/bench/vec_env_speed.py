"""How fast the vector environment steps from Python: robot-steps per second on one core with
10 ms steps, for the raw call (`VecMoveCore.step` into preallocated arrays), the Gymnasium
`VecMoveEnv.step` without and with copies of what it returns; and peak resident memory.

    python python/bench/vec_env_speed.py [--robots 64] [--seconds 3]

Each robot is driven towards its target (a proportional law in numpy, outside the timing of
the raw call). `cargo bench -p train --bench move_env` times the same step in Rust alone: the
difference to the raw call here is what crossing into Python costs.
"""

import argparse
import json
import resource
import time

import numpy as np

import stp


def towards_target(obs: np.ndarray, out: np.ndarray) -> None:
    np.multiply(obs[:, :3], (3.0, 3.0, 4.0), out=out)


def time_calls(step, seconds: float) -> float:
    """Seconds per call of `step`, over about `seconds`."""
    calls, started = 0, time.perf_counter()
    while True:
        for _ in range(200):
            step()
        calls += 200
        elapsed = time.perf_counter() - started
        if elapsed >= seconds:
            return elapsed / calls


def measure(model: str, robots: int, seconds: float) -> dict:
    env = stp.VecMoveEnv(robots, model=model, sample_period_s=0.01, copy=False)
    obs, _ = env.reset(seed=1)
    actions = np.zeros((robots, 3))
    core = env._core
    buffers = (env._obs, env._rewards, env._terminated, env._truncated, env._final, env._ends)

    def raw():
        core.step(actions, *buffers)

    def gym_step():
        towards_target(env._obs, actions)
        env.step(actions)

    towards_target(env._obs, actions)
    raw_s = time_calls(raw, seconds)
    gym_s = time_calls(gym_step, seconds)
    env.copy = True
    copy_s = time_calls(gym_step, seconds)
    return {
        "model": model,
        "robots": robots,
        "raw_call_us": raw_s * 1e6,
        "raw_robot_steps_per_s": robots / raw_s,
        "gym_step_us": gym_s * 1e6,
        "gym_robot_steps_per_s": robots / gym_s,
        "gym_step_with_copies_us": copy_s * 1e6,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=int, default=64)
    parser.add_argument("--seconds", type=float, default=3.0, help="per measurement")
    parser.add_argument("--json", help="also write the results here")
    args = parser.parse_args()
    results = [measure(m, args.robots, args.seconds) for m in ("ideal", "wheels")]
    for r in results:
        print(
            f"{r['model']:6} {r['robots']} robots: raw call {r['raw_call_us']:.1f} us "
            f"({r['raw_robot_steps_per_s']:,.0f} robot-steps/s), VecMoveEnv.step "
            f"{r['gym_step_us']:.1f} us ({r['gym_robot_steps_per_s']:,.0f}/s), with copies "
            f"{r['gym_step_with_copies_us']:.1f} us"
        )
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak resident memory {peak_mb:.0f} MB")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"results": results, "peak_rss_mb": peak_mb}, f, indent=2)


if __name__ == "__main__":
    main()
