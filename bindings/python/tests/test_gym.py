"""lingo's Panda envs as Gymnasium envs: Gymnasium's own checker passes on
every one, stable-baselines3's TD3 with a hindsight replay buffer runs on
them unchanged, and the vector env steps as N single envs do."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import lingo
from lingo.envs import TASKS, PandaVectorEnv

ENV_IDS = [f"lingo/{task}{control}{reward}-v3" for task in TASKS for control in ("", "Joints") for reward in ("", "Dense")]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env_passes(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_the_spaces_and_rewards_are_panda_gyms():
    env = gym.make("lingo/PandaStack-v3")
    obs, info = env.reset(seed=3)
    assert env.observation_space["observation"].shape == (31,)
    assert env.observation_space["desired_goal"].shape == (6,)
    assert env.action_space.shape == (4,)
    assert obs["observation"].dtype == np.float32
    # compute_reward over a batch, as hindsight relabelling calls it.
    achieved = np.stack([obs["achieved_goal"]] * 5)
    desired = np.stack([obs["desired_goal"]] * 4 + [obs["achieved_goal"]])
    rewards = env.unwrapped.compute_reward(achieved, desired, [info] * 5)
    assert rewards.shape == (5,)
    assert list(rewards) == [-1.0] * 4 + [0.0]
    assert env.spec.max_episode_steps == 100


def test_options_reach_the_env_and_rendering_is_refused_clearly():
    env = gym.make("lingo/PandaReach-v3", reward_type="dense")
    env.reset(seed=0)
    _, reward, *_ = env.step(np.zeros(3, dtype=np.float32))
    assert reward < 0 and reward != -1.0
    # Gymnasium warns first that the mode is not in the env's metadata.
    with pytest.warns(UserWarning, match="render_mode"), pytest.raises(ValueError, match="do not render"):
        gym.make("lingo/PandaReach-v3", render_mode="rgb_array")


def test_td3_with_her_runs_on_lingo_panda_reach(tmp_path):
    from stable_baselines3 import HerReplayBuffer, TD3
    from stable_baselines3.common.logger import configure

    env = gym.make("lingo/PandaReach-v3")
    model = TD3(
        "MultiInputPolicy",
        env,
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
        learning_starts=100,
        batch_size=64,
        policy_kwargs=dict(net_arch=[64, 64]),
        seed=0,
        verbose=0,
    )
    # SB3's default logger makes a folder in the system's temp directory
    # on every run; the test's own directory is removed after it.
    model.set_logger(configure(str(tmp_path), []))
    model.learn(total_timesteps=300)
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(action.astype(np.float32))


def test_the_vector_env_steps_as_single_envs_do():
    n = 4
    vec = PandaVectorEnv("PandaPush", num_envs=n)
    singles = [gym.make("lingo/PandaPush-v3").unwrapped for _ in range(n)]
    obs, _ = vec.reset(seed=10)
    single_obs = [env.reset(seed=10 + i)[0] for i, env in enumerate(singles)]
    for i in range(n):
        np.testing.assert_array_equal(obs["observation"][i], single_obs[i]["observation"])
    rng = np.random.default_rng(0)
    for _ in range(20):
        actions = rng.uniform(-1, 1, size=(n, 3)).astype(np.float32)
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        for i, env in enumerate(singles):
            o, r, t, tr, info = env.step(actions[i])
            np.testing.assert_array_equal(obs["observation"][i], o["observation"])
            assert rewards[i] == r and terminated[i] == t and infos["is_success"][i] == info["is_success"]
    assert vec.observation_space["observation"].shape == (n, 18)


def test_the_vector_env_resets_an_ended_episode_and_keeps_its_last_observation():
    vec = PandaVectorEnv("PandaReach", num_envs=2)
    obs, _ = vec.reset(seed=0)
    ended = np.zeros(2, dtype=bool)
    for step in range(50):
        goals = obs["desired_goal"].copy()
        obs, rewards, terminated, truncated, infos = vec.step(np.zeros((2, 3)))
        done = infos["_final_obs"]
        np.testing.assert_array_equal(done, terminated | truncated)
        for i in np.flatnonzero(done):
            # The ended episode's goal is in final_obs; the new one's in obs.
            np.testing.assert_array_equal(infos["final_obs"]["desired_goal"][i], goals[i])
            assert not np.array_equal(obs["desired_goal"][i], goals[i])
        ended |= done
    # Every episode ends by the 50-step limit.
    assert ended.all()
