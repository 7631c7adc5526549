"""Deep RL against the paper's REPS-GP: PPO or SAC (Stable-Baselines3, CPU torch) trained on
`stp.VecMoveEnv` with the robot-seconds of experience the shipped REPS training used, then
driven through `stp compare`'s held-out moves beside the shipped `gp_move` and `pd_move`.

    python python/baseline/sb3_move.py --algo ppo --json target/baseline-ppo.json
    python python/baseline/sb3_move.py --algo sac --robot-seconds 6000
    python python/baseline/sb3_move.py --smoke        # a few steps of each, for the tests

The task is the shipped training's (`configs/train.ron`: the wheeled robot, the realistic
profile, 0.1 s steps, its reward, targets and reset probability). The agent acts in [-1, 1]^3,
scaled to the robot's speed limits. The reference rows come from `stp compare` on the same
moves (`--stp`, else $STP_BIN, else `stp` on the PATH).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

import stp

# The shipped REPS training's robot time: the law search and the GP stage, 423 robot-minutes
# (docs/training.md, "What learning costs in robot time").
SHIPPED_ROBOT_SECONDS = 423 * 60.0
# Of which the law search (what base_law, the law alone, learned from): 333 robot-minutes.
LAW_SEARCH_ROBOT_SECONDS = 333 * 60.0
LEARNED = {"gp_move": SHIPPED_ROBOT_SECONDS, "base_law": LAW_SEARCH_ROBOT_SECONDS, "pd_move": 0.0}


def make_vec_env(num_envs: int, seed: int, task: dict):
    """`stp.VecMoveEnv` behind Stable-Baselines3's VecEnv interface, actions in [-1, 1]."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import VecEnv

    class StpVecEnv(VecEnv):
        def __init__(self):
            self.env = stp.VecMoveEnv(num_envs, seed=seed, copy=False, **task)
            self.scale = self.env.single_action_space.high.astype(np.float64)
            unit = gym.spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
            obs_space = gym.spaces.Box(-np.inf, np.inf, shape=(stp.OBSERVATION_SIZE,), dtype=np.float32)
            super().__init__(num_envs, obs_space, unit)
            self._actions = np.zeros((num_envs, 3))
            self._seed = seed

        def reset(self):
            obs, _ = self.env.reset(seed=self._seed)
            return obs.astype(np.float32)

        def step_async(self, actions):
            np.multiply(np.clip(actions, -1.0, 1.0), self.scale, out=self._actions)

        def step_wait(self):
            obs, rewards, terminated, truncated, infos = self.env.step(self._actions)
            dones = terminated | truncated
            out = [{} for _ in range(self.num_envs)]
            for k in np.flatnonzero(dones):
                out[k]["terminal_observation"] = infos["final_obs"][k].astype(np.float32)
                out[k]["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
            return obs.astype(np.float32), rewards.astype(np.float32), dones.copy(), out

        def close(self):
            pass

        def get_attr(self, attr_name, indices=None):
            return [getattr(self, attr_name)] * self.num_envs

        def set_attr(self, attr_name, value, indices=None):
            setattr(self, attr_name, value)

        def env_method(self, method_name, *args, indices=None, **kwargs):
            return [getattr(self, method_name)(*args, **kwargs)] * self.num_envs

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * self.num_envs

    return StpVecEnv()


def train(algo: str, robot_seconds: float, num_envs: int, seed: int, task: dict, log):
    import torch
    from stable_baselines3 import PPO, SAC

    torch.set_num_threads(1)
    env = make_vec_env(num_envs, seed, task)
    steps = max(int(robot_seconds / env.env.step_seconds), num_envs)
    if algo == "ppo":
        n_steps = max(8, min(1024, steps // num_envs))
        model = PPO("MlpPolicy", env, n_steps=n_steps, batch_size=min(256, n_steps * num_envs),
                    gamma=0.98, seed=seed, device="cpu", verbose=0)
    else:
        model = SAC("MlpPolicy", env, learning_starts=min(1000, steps // 2), gamma=0.98,
                    seed=seed, device="cpu", verbose=0, train_freq=1, gradient_steps=1)
    log(f"{algo}: {steps} steps of {env.env.step_seconds} s over {num_envs} robots "
        f"({steps * env.env.step_seconds:.0f} robot-seconds)")
    started = time.monotonic()
    model.learn(total_timesteps=steps)
    return model, env.scale, steps * env.env.step_seconds, time.monotonic() - started


def agent_of(model, scale):
    def act(obs: np.ndarray) -> np.ndarray:
        action, _ = model.predict(obs.astype(np.float32), deterministic=True)
        return np.clip(action, -1.0, 1.0) * scale

    return act


def reference_rows(stp_bin: str, moves: int, seed: int, realism: str) -> list[dict]:
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "compare.json")
        subprocess.run([stp_bin, "compare", "--moves", str(moves), "--seed", str(seed), "--matches", "0",
                        "--models", "wheels", "--realism", realism, "--skills", "pd_move,gp_move",
                        "--json", out], check=True, capture_output=True)
        with open(out) as f:
            report = json.load(f)
    rows = report["results"]
    return [r for r in rows if isinstance(r, dict) and r.get("skill") in ("pd_move", "gp_move", "base_law")]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", choices=["ppo", "sac"], default="ppo")
    parser.add_argument("--robot-seconds", type=float, default=SHIPPED_ROBOT_SECONDS,
                        help=f"experience to train with (default: the shipped REPS training's {SHIPPED_ROBOT_SECONDS:.0f})")
    parser.add_argument("--envs", type=int, default=8, help="robots stepped together (default 8)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--moves", type=int, default=200, help="held-out moves (stp compare's: 200)")
    parser.add_argument("--move-seed", type=int, default=7, help="stp compare's seed of the moves")
    parser.add_argument("--realism", default="realistic")
    parser.add_argument("--stp", default=os.environ.get("STP_BIN", "stp"))
    parser.add_argument("--no-reference", action="store_true", help="skip the stp compare rows")
    parser.add_argument("--smoke", action="store_true", help="a few steps of PPO and SAC and 2 moves: the test")
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args(argv)

    def log(text):
        print(text, file=sys.stderr, flush=True)

    task = {"model": "wheels", "realism": args.realism}
    runs = [("ppo", 64.0), ("sac", 64.0)] if args.smoke else [(args.algo, args.robot_seconds)]
    moves = 2 if args.smoke else args.moves
    rows = []
    for algo, robot_seconds in runs:
        model, scale, used, wall = train(algo, robot_seconds, 2 if args.smoke else args.envs, args.seed, task, log)
        result = stp.evaluate_agent(agent_of(model, scale), moves=moves, seed=args.move_seed,
                                    model="wheels", realism=args.realism)
        rows.append({"skill": f"{algo} (Stable-Baselines3)", "robot_seconds_trained": used,
                     "training_wall_s": wall, **result})
        log(f"{algo}: trained in {wall:.0f} s; median time {result['median_time_s']}, "
            f"median offset {result['median_offset_m']:.4f} m, {result['failures']} failures")
    if not (args.smoke or args.no_reference):
        for r in reference_rows(args.stp, moves, args.move_seed, args.realism):
            rows.append({"skill": r["skill"], "robot_seconds_trained": LEARNED[r["skill"]],
                         **{k: r.get(k) for k in ("median_time_s", "median_offset_m", "failures", "moves")}})
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print("| skill | robot-seconds of training | median time (s) | median offset (m) | failures |")
    print("|---|---|---|---|---|")
    for r in rows:
        t = r.get("median_time_s")
        print(f"| {r['skill']} | {r['robot_seconds_trained']:.0f} | {'-' if t is None else f'{t:.2f}'} "
              f"| {r['median_offset_m']:.4f} | {r['failures']} of {r['moves']} |")
    print(f"peak resident memory {peak_mb:.0f} MB")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "peak_rss_mb": peak_mb, "task": task, "seed": args.seed}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
