"""lingo inside panda_gym: the same pick-and-place controller drives panda_gym's
own PyBullet env and lingo's rapier env through the Python package, and the
two success rates agree."""

import gymnasium as gym
import panda_gym  # noqa: F401  (registers PandaPickAndPlace-v3)

import lingo
from conftest import read

EPISODES = 50


def success_rate(env_id, policy):
    env = gym.make(env_id)
    successes = 0
    for seed in range(EPISODES):
        obs, _ = env.reset(seed=seed)
        while True:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            if terminated or truncated:
                successes += bool(info["is_success"])
                break
    env.close()
    return successes / EPISODES


def test_a_lingo_controller_succeeds_on_panda_gym_as_on_lingo():
    policy = lingo.PandaPolicy(read("examples/controllers/pick_and_place.rhai"), "PandaPickAndPlace")
    on_panda_gym = success_rate("PandaPickAndPlace-v3", policy)
    on_lingo = success_rate("lingo/PandaPickAndPlace-v3", policy)
    print(f"PandaPickAndPlace over {EPISODES} seeds: panda_gym {on_panda_gym:.2f}, lingo {on_lingo:.2f}")
    assert abs(on_panda_gym - on_lingo) <= 0.10
    # Agreement of two failures would prove nothing.
    assert on_panda_gym >= 0.8
