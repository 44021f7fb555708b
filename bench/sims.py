"""The two Panda simulators behind one interface, for the fidelity
scripts: panda_gym 3 on PyBullet, driven in this process, and lingo on
rapier, driven through `examples/panda_replay.rs`. Both start from the
same state (the arm's joints, the finger width, the objects' centres,
the goal) and take the same actions; each returns the observation at the
start and after every action, in panda_gym's layout (lingo's is the
same)."""

import json
import os
import pathlib
import subprocess

import gymnasium as gym
import numpy as np
import panda_gym  # noqa: F401  (registers the envs)

ROOT = pathlib.Path(__file__).resolve().parent.parent
# LINGO_REPLAY names another build of the replay tool (say, of another
# commit, to compare two physics in one run).
REPLAY = os.environ.get("LINGO_REPLAY", ROOT / "target/release/examples/panda_replay")
DOWN = np.array([1.0, 0.0, 0.0, 0.0])  # panda_gym's gripper-down orientation
OBJECTS = {"PandaStack": ["object1", "object2"], "PandaReach": []}
# A goal no episode reaches, so that neither simulator ends a scripted
# episode early on success.
UNREACHABLE = [10.0, 10.0, 10.0]


def build_replay():
    if "LINGO_REPLAY" in os.environ:
        return
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--example", "panda_replay"],
        cwd=ROOT, check=True,
    )


class PandaGym:
    """panda_gym's env, reset to given states."""

    def __init__(self, env_name):
        self.name = env_name
        self.env = gym.make(env_name + "-v3").unwrapped
        self.robot, self.sim, self.task = self.env.robot, self.env.sim, self.env.task
        self.objects = OBJECTS.get(env_name, ["object"])

    def seeded(self, seed):
        """The start state of the seed's episode."""
        obs, _ = self.env.reset(seed=seed)
        return {
            "joints": [float(x) for x in self.robot.neutral_joint_values[:7]],
            "finger_width": 0.0,
            "objects": [list(map(float, self.sim.get_base_position(o))) for o in self.objects],
            "desired_goal": [float(x) for x in obs["desired_goal"]],
        }

    def joints_for(self, grasp_point, finger_width=0.0):
        """Arm joints that put the grasp point at `grasp_point`, gripper down
        (PyBullet's IK, iterated from the neutral pose to convergence)."""
        self.env.reset(seed=0)
        q = None
        for _ in range(50):
            q = self.robot.inverse_kinematics(link=self.robot.ee_link, position=np.asarray(grasp_point),
                                              orientation=DOWN)
            q = np.concatenate([q[:7], [finger_width / 2] * 2])
            self.robot.set_joint_angles(q)
            if np.linalg.norm(self.robot.get_ee_position() - grasp_point) < 1e-5:
                break
        return [float(x) for x in q[:7]]

    def reset_to(self, start):
        self.env.reset(seed=0)
        q = np.concatenate([start["joints"], [start["finger_width"] / 2] * 2])
        self.robot.set_joint_angles(q)
        for name, p in zip(self.objects, start["objects"]):
            self.sim.set_base_pose(name, np.asarray(p), np.array([0.0, 0.0, 0.0, 1.0]))
        self.task.goal = np.asarray(start["desired_goal"], dtype=float)
        return self.env._get_obs()

    def max_steps(self):
        return 100 if self.name == "PandaStack" else 50

    def run(self, start, controller):
        """A closed-loop episode of a Python controller (inputs -> output
        in metres) from `start`; whether it succeeded."""
        from controllers import action, inputs

        obs = self.reset_to(start)
        for _ in range(self.max_steps()):
            obs, _, terminated, _, info = self.env.step(action(self.name, controller(inputs(self.name, obs))))
            if terminated:
                return True
        return False

    def replay(self, start, actions):
        obs = self.reset_to(start)
        out = [obs["observation"].tolist()]
        for t, a in enumerate(actions):
            obs, _, terminated, _, _ = self.env.step(np.asarray(a, dtype=np.float32))
            out.append(obs["observation"].tolist())
            if terminated or t + 1 >= self.max_steps():
                break
        return out


def _lingo(episodes, what):
    """Each episode (a dict of the replay tool's fields) on lingo; its result."""
    lines = "".join(json.dumps(e) + "\n" for e in episodes)
    out = subprocess.run([str(REPLAY)], input=lines, capture_output=True, text=True, check=True).stdout
    results = [json.loads(line) for line in out.splitlines()]
    for r in results:
        if r.get("error"):
            raise RuntimeError(f"{what}: {r['error']}")
    return results


def lingo_run(env_name, program, starts):
    """A lingo program run closed-loop from each start: per start, the
    observations, the desired goal and the success."""
    return _lingo([{"env": env_name, "start": s, "program": program} for s in starts], f"lingo run of {program}")


def lingo_replay(env_name, episodes):
    """Each (start, actions) on lingo; the observations of each."""
    results = _lingo([{"env": env_name, "start": s, "actions": a} for s, a in episodes], "lingo replay")
    return [r["observations"] for r in results]
