"""lingo embedded in Python, against the anchors it replaces, in one run:

1. One controller call from Python: `lingo.Controller` (keywords, a dict,
   the flat layout, and as a `PandaPolicy` on a panda_gym observation)
   against the same controller written in Python with numpy (the line-for-
   line translation in controllers.py), the way the published systems run
   LLM code. Target: at least 10x faster per call.
2. `Controller.act_batch`: states per second over 2 million states on all
   cores (target: at least 5 million on 2 cores).
3. `lingo/PandaPickAndPlace-v3` env steps per second from Python (random
   actions, resets included) against panda_gym's `PandaPickAndPlace-v3`
   (target: keep at least 3x), and `lingo.envs.PandaVectorEnv`.

    bench/setup_venv.sh
    bench/.venv/bin/pip install ./bindings/python
    bench/.venv/bin/python bench/python_embedding.py [--calls 100000] [--steps 3000]
"""

import argparse
import os
import pathlib
import statistics
import time

import gymnasium as gym
import numpy as np
import panda_gym  # noqa: F401

import lingo
from controllers import action, inputs, pick_and_place
from panda_gym_speed import env_rate

ROOT = pathlib.Path(__file__).resolve().parent.parent


def per_call(f, states, rounds=5, keywords=False):
    """Median over rounds of the mean time per call (µs), each call made
    from a plain loop as a user's step loop makes it."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        if keywords:
            for s in states:
                f(**s)
        else:
            for s in states:
                f(s)
        times.append((time.perf_counter() - start) / len(states) * 1e6)
    return statistics.median(times)


def states(n, seed=0):
    rng = np.random.default_rng(seed)
    return [
        dict(
            gripper_position=rng.uniform(-0.2, 0.2, 3),
            gripper_finger_distance=float(rng.uniform(0.0, 0.08)),
            object_position=rng.uniform(-0.2, 0.2, 3),
            target_position=rng.uniform(-0.2, 0.2, 3),
        )
        for _ in range(n)
    ]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--calls", type=int, default=100_000)
    p.add_argument("--batch", type=int, default=2_000_000)
    p.add_argument("--steps", type=int, default=3000)
    args = p.parse_args()
    source = (ROOT / "examples/controllers/pick_and_place.rhai").read_text()
    c = lingo.Controller(source, "panda-pick-and-place")
    xs = states(args.calls)

    print(f"lingo {lingo.__version__}, {os.cpu_count()} cores; pick_and_place controller, {args.calls} calls")
    numpy_us = per_call(pick_and_place, xs)
    kw_us = per_call(c, xs, keywords=True)
    dict_us = per_call(c, xs)
    flat = [np.concatenate([s["gripper_position"], [0, 0, 0], [s["gripper_finger_distance"]],
                            s["object_position"], np.zeros(9), s["target_position"]]) for s in xs]
    assert flat[0].shape == (c.input_width,), c.inputs
    flat_us = per_call(c.act_flat, flat)
    env = gym.make("PandaPickAndPlace-v3")
    obs, _ = env.reset(seed=0)
    policy = lingo.PandaPolicy(c, "PandaPickAndPlace")
    observations = [obs] * min(args.calls, 20_000)
    policy_us = per_call(policy, observations)
    numpy_obs_us = per_call(lambda o: action("PandaPickAndPlace", pick_and_place(inputs("PandaPickAndPlace", o))),
                            observations)
    print(f"{'one call':34} {'µs':>8} {'vs numpy':>9}")
    print(f"{'Python + numpy (the translation)':34} {numpy_us:8.2f} {1.0:8.1f}x")
    for name, us in [("Controller(**inputs)", kw_us), ("Controller(dict)", dict_us),
                     ("Controller.act_flat(array)", flat_us)]:
        print(f"{name:34} {us:8.2f} {numpy_us / us:8.1f}x")
    print(f"{'observation to action:':34}")
    print(f"{'  Python + numpy (the translation)':34} {numpy_obs_us:8.2f} {1.0:8.1f}x")
    print(f"{'  PandaPolicy(obs)':34} {policy_us:8.2f} {numpy_obs_us / policy_us:8.1f}x")

    rng = np.random.default_rng(1)
    n = args.batch
    batch = dict(
        gripper_position=rng.uniform(-0.2, 0.2, (n, 3)),
        gripper_finger_distance=rng.uniform(0.0, 0.08, n),
        object_position=rng.uniform(-0.2, 0.2, (n, 3)),
        target_position=rng.uniform(-0.2, 0.2, (n, 3)),
    )
    flat_batch = np.zeros((n, c.input_width))
    flat_batch[:, 0:3] = batch["gripper_position"]
    flat_batch[:, 6] = batch["gripper_finger_distance"]
    flat_batch[:, 7:10] = batch["object_position"]
    flat_batch[:, 19:22] = batch["target_position"]
    for name, call in [("act_batch(dict of arrays)", lambda: c.act_batch(batch)),
                       ("act_batch((N, width) array)", lambda: c.act_batch(flat_batch))]:
        call()
        times = []
        for _ in range(3):
            start = time.perf_counter()
            call()
            times.append(time.perf_counter() - start)
        print(f"{name:34} {n / statistics.median(times) / 1e6:8.2f} million states/s")

    pg = env_rate(gym.make("PandaPickAndPlace-v3"), args.steps)
    ours = env_rate(gym.make("lingo/PandaPickAndPlace-v3"), args.steps)
    print(f"{'PandaPickAndPlace-v3 steps/s':34} panda_gym {pg:8.0f}  lingo {ours:8.0f}  {ours / pg:5.2f}x")
    vec = lingo.envs.PandaVectorEnv("PandaPickAndPlace", num_envs=8)
    vec.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (8, 4))
    start = time.perf_counter()
    steps = max(args.steps // 8, 50)
    for _ in range(steps):
        vec.step(actions)
    rate = steps * 8 / (time.perf_counter() - start)
    print(f"{'PandaVectorEnv x8 steps/s':34} {rate:8.0f}  {rate / pg:5.2f}x panda_gym")


if __name__ == "__main__":
    main()
