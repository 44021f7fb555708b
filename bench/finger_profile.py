"""Measures the shape panda_gym's closed Franka fingers present to an
object: PyBullet's closest-point distance from a 0.5 mm probe sphere to
the finger links, marched inward, at heights from the fingertip up. The
`finger_profile` sections in src/envs/panda/panda.toml come from this
(x: across the closing direction, y: the closing direction, both halves
of the closed pair; heights relative to the grasp point).

    bench/setup_venv.sh
    bench/.venv/bin/python bench/finger_profile.py
"""

import gymnasium as gym
import numpy as np
import panda_gym  # noqa: F401  (registers the envs)

PROBE = 0.0005


def main():
    env = gym.make("PandaSlide-v3")  # fingers blocked closed
    env.reset(seed=0)
    sim = env.unwrapped.sim
    p = sim.physics_client
    panda = sim._bodies_idx["panda"]
    fingers = [j for j in range(p.getNumJoints(panda)) if b"finger" in p.getJointInfo(panda, j)[12]]
    ee = np.array(env.unwrapped.robot.get_ee_position())
    probe = p.createMultiBody(
        baseMass=0, baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_SPHERE, radius=PROBE)
    )

    def inside(point):
        p.resetBasePositionAndOrientation(probe, point, [0, 0, 0, 1])
        d = min(
            (c[8] for link in fingers for c in p.getClosestPoints(panda, probe, 0.05, linkIndexA=link)),
            default=1.0,
        )
        return d + PROBE <= 0.0

    def extent(direction, at):
        """How far from `at` the fingers reach along `direction`."""
        for r in np.arange(0.05, 0.0, -0.0002):
            if inside(at + r * direction):
                return r
        return 0.0

    tip = next(dz for dz in np.arange(0.0, 0.03, 0.0005) if not inside(ee + [0.0, 0.005, -dz]))
    print(f"fingertip {tip * 1000:.1f} mm beyond the grasp point")
    print(f"{'height (mm)':>12} {'half width x':>13} {'half pair y':>12}")
    for h in (0.0005, 0.002, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.05):
        at = ee + [0.0, 0.0, -tip + h]
        x = extent(np.array([1.0, 0.0, 0.0]), at + [0.0, 0.005, 0.0])
        y = extent(np.array([0.0, 1.0, 0.0]), at)
        print(f"{(at[2] - ee[2]) * 1000:12.1f} {x * 100:11.2f}cm {y * 100:10.2f}cm")
    env.close()


if __name__ == "__main__":
    main()
