"""The five Panda tasks of panda_gym 3 on lingo's rapier simulation, as
Gymnasium envs with panda_gym's dict observations, spaces and rewards:
``lingo/PandaReach-v3``, ``lingo/PandaPush-v3``, ``lingo/PandaSlide-v3``,
``lingo/PandaPickAndPlace-v3`` and ``lingo/PandaStack-v3`` (``Dense`` and
``Joints`` variants as panda_gym names them), registered when ``lingo`` is
imported. Anything written for panda_gym — a ``PandaPolicy``, a hindsight
replay buffer calling ``compute_reward`` — works on them unchanged.

>>> import gymnasium as gym, lingo
>>> env = gym.make("lingo/PandaPickAndPlace-v3")
>>> obs, info = env.reset(seed=0)
>>> sorted(obs)
['achieved_goal', 'desired_goal', 'observation']

``PandaVectorEnv`` steps N envs at once on Rust threads (the GIL released),
resetting each as its episode ends (Gymnasium's same-step autoreset).
"""

from __future__ import annotations

from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _lingo

TASKS = ("PandaReach", "PandaPush", "PandaSlide", "PandaPickAndPlace", "PandaStack")


def _spaces(native) -> tuple[spaces.Dict, spaces.Box]:
    # panda_gym's bounds and dtypes, so code written for its spaces fits.
    def box(n: int) -> spaces.Box:
        return spaces.Box(-10.0, 10.0, shape=(n,), dtype=np.float32)

    observation = spaces.Dict(
        dict(
            observation=box(native.observation_dim),
            desired_goal=box(native.goal_dim),
            achieved_goal=box(native.goal_dim),
        )
    )
    action = spaces.Box(-1.0, 1.0, shape=(native.action_dim,), dtype=np.float32)
    return observation, action


class PandaEnv(gym.Env):
    """One Panda task on rapier, as panda_gym's ``Panda*-v3`` env.

    ``task``: ``"PandaReach"``, ``"PandaPush"``, ``"PandaSlide"``,
    ``"PandaPickAndPlace"`` or ``"PandaStack"``; ``reward_type``:
    ``"sparse"`` (−1 until within the distance threshold, then 0) or
    ``"dense"`` (−distance); ``control_type``: ``"ee"`` (end-effector
    displacements, panda_gym's default) or ``"joints"``. Episodes end on
    success (``terminated``) or after the task's step limit (``truncated``,
    applied by the ``TimeLimit`` wrapper ``gymnasium.make`` adds). There
    is no rendering: ``render_mode`` must be ``None``.
    """

    metadata = {"render_modes": []}

    def __init__(self, task: str = "PandaReach", reward_type: str = "sparse", control_type: str = "ee",
                 render_mode: Optional[str] = None):
        super().__init__()
        if render_mode is not None:
            # Said at once rather than returning no frames later.
            raise ValueError(f"lingo's Panda envs do not render (render_mode={render_mode!r}); "
                             "leave render_mode unset, or render panda_gym's env from the same seed")
        self._native = _lingo.PandaEnv(task, reward_type, control_type)
        self.task = task
        self.reward_type = reward_type
        self.control_type = control_type
        self.distance_threshold = self._native.distance_threshold
        self.observation_space, self.action_space = _spaces(self._native)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        # Without a seed the episode comes from the env's own generator,
        # itself seeded by the last `reset(seed=...)`.
        episode_seed = seed if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        obs, success = self._native.reset(episode_seed)
        return obs, {"is_success": np.array(success)}

    def step(self, action):
        action = np.asarray(action, dtype=np.float64)
        obs, reward, terminated, truncated, success = self._native.step(action)
        # `gymnasium.make` adds the same limit as a TimeLimit wrapper, as
        # panda_gym registers its envs.
        return obs, float(reward), bool(terminated), bool(truncated), {"is_success": np.array(success)}

    def compute_reward(self, achieved_goal, desired_goal, info: Any = None) -> np.ndarray:
        """The reward for achieved against desired goals, one per row (as
        panda_gym's ``compute_reward``; what hindsight relabelling calls)."""
        achieved = np.asarray(achieved_goal, dtype=np.float64)
        desired = np.asarray(desired_goal, dtype=np.float64)
        shape = np.broadcast_shapes(achieved.shape, desired.shape)[:-1]
        width = achieved.shape[-1]
        rewards = self._native.compute_rewards(
            np.broadcast_to(achieved, shape + (width,)).reshape(-1, width),
            np.broadcast_to(desired, shape + (width,)).reshape(-1, width),
        )
        return rewards.reshape(shape).astype(np.float32)

    def render(self):
        return None


class PandaVectorEnv(VectorEnv):
    """``num_envs`` copies of one Panda task stepped together in Rust, on
    every core, with the GIL released. Episodes end on success or at the
    task's step limit (50 steps; 100 for Stack). Same-step autoreset: when
    an episode ends, its env is reset at once; ``infos["final_obs"]`` holds the last
    observation of each ended episode (masked by ``infos["_final_obs"]``).

    ``reset(seed=s)`` starts env ``i`` from seed ``s + i``; its ``k``-th
    later episode from ``s + i + k * num_envs``.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, task: str = "PandaReach", num_envs: int = 8, reward_type: str = "sparse",
                 control_type: str = "ee"):
        self._native = _lingo.PandaVecEnv(task, num_envs, reward_type, control_type)
        self._single = _lingo.PandaEnv(task, reward_type, control_type)
        self.num_envs = num_envs
        self.task = task
        self.single_observation_space, self.single_action_space = _spaces(self._native)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._rng = np.random.default_rng()

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        base = seed if seed is not None else int(self._rng.integers(0, 2**62))
        obs, success = self._native.reset(base)
        return obs, {"is_success": success}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64)
        obs, rewards, terminated, truncated, success, final, done = self._native.step(actions)
        infos = {"is_success": success, "final_obs": final, "_final_obs": done}
        return obs, rewards, terminated, truncated, infos

    def compute_reward(self, achieved_goal, desired_goal, info: Any = None) -> np.ndarray:
        """As ``PandaEnv.compute_reward``."""
        achieved = np.asarray(achieved_goal, dtype=np.float64)
        desired = np.asarray(desired_goal, dtype=np.float64)
        shape = achieved.shape[:-1]
        rewards = self._single.compute_rewards(achieved.reshape(-1, achieved.shape[-1]),
                                               desired.reshape(-1, desired.shape[-1]))
        return rewards.reshape(shape).astype(np.float32)


_STEPS = {"PandaReach": 50, "PandaPush": 50, "PandaSlide": 50, "PandaPickAndPlace": 50, "PandaStack": 100}


def register_envs() -> None:
    """Register ``lingo/Panda{Task}{Joints,}{Dense,}-v3`` with Gymnasium
    (done on ``import lingo``; safe to call again)."""
    for task in TASKS:
        for control, control_suffix in (("ee", ""), ("joints", "Joints")):
            for reward, reward_suffix in (("sparse", ""), ("dense", "Dense")):
                env_id = f"lingo/{task}{control_suffix}{reward_suffix}-v3"
                if env_id in gym.registry:
                    continue
                gym.register(
                    id=env_id,
                    entry_point="lingo.envs:PandaEnv",
                    kwargs=dict(task=task, reward_type=reward, control_type=control),
                    max_episode_steps=_STEPS[task],
                )


register_envs()
