"""Env steps per second with random actions (resets included), one thread:
panda_gym 3 on PyBullet and lingo on rapier, measured in the same run,
with the ratio. lingo is built with the `release-lto` profile (see
Cargo.toml), the first run's build takes about 5 minutes.

The two are measured in turn, env by env, and the whole round is repeated
(`--rounds`), so a change in the machine's load between measurements
moves single ratios but not the median, which is what is printed (with
the range over rounds).

    bench/setup_venv.sh
    bench/.venv/bin/python bench/panda_gym_speed.py [--steps 2000] [--rounds 3]
"""

import argparse
import pathlib
import re
import statistics
import subprocess
import time

import gymnasium as gym
import numpy as np
import panda_gym  # noqa: F401

ROOT = pathlib.Path(__file__).resolve().parent.parent
ENVS = ["PandaReach", "PandaPush", "PandaSlide", "PandaPickAndPlace", "PandaStack"]


def env_rate(env, steps):
    """Steps per second of a Gymnasium env under seeded random actions,
    resets included (each episode from the next seed)."""
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    episode = 0
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        if terminated or truncated:
            episode += 1
            env.reset(seed=episode)
    return steps / (time.perf_counter() - start)


def panda_gym_rate(name, steps):
    env = gym.make(name + "-v3")
    rate = env_rate(env, steps)
    env.close()
    return rate


def lingo_rate(name, steps):
    out = subprocess.run(
        ["cargo", "bench", "--quiet", "--profile", "release-lto", "--bench", "panda", "--",
         str(steps), name, "--one-thread"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    return float(re.search(rf"^{name}\s+(\d+)", out, re.M).group(1))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args()
    rates = {name: ([], []) for name in ENVS}
    for _ in range(args.rounds):
        for name in ENVS:
            rates[name][0].append(panda_gym_rate(name, args.steps))
            rates[name][1].append(lingo_rate(name, args.steps))
    print(f"{'env':20} {'panda_gym':>10} {'lingo':>8} {'ratio':>6}  {'ratio range':>13}   "
          f"(steps/s, one thread, medians of {args.rounds} rounds)")
    for name in ENVS:
        a, b = rates[name]
        ratios = [y / x for x, y in zip(a, b)]
        print(f"{name:20} {statistics.median(a):10.0f} {statistics.median(b):8.0f} "
              f"{statistics.median(ratios):5.2f}x  {min(ratios):5.2f}–{max(ratios):.2f}x", flush=True)


if __name__ == "__main__":
    main()
