"""The same MuJoCo models through the `mujoco` Python package (3.17.0, the
version mujoco-rs binds): raw mj_step rate on one thread, and a batch of
rollouts with the rollout module on one thread per core, for the ratio
against lingo's planner (`cargo bench --bench mpc`).

    bench/setup_venv.sh
    bench/.venv/bin/python bench/mujoco_rollout.py

The batch matches the planner's default iteration: as many rollouts as it
samples, each as long as its horizon, every rollout from the start state,
with the planner's kind of controls (noisy spline knots around the start
controls, linearly interpolated; the first candidate unchanged).
"""

import os
import pathlib
import time

import mujoco
import numpy as np
from mujoco import rollout

ROOT = pathlib.Path(__file__).resolve().parent.parent
MODELS = {
    # name: (file, samples, knots, horizon in seconds, noise), the planner's defaults
    "quadruped": ("src/envs/quadruped/quadruped.xml", 24, 3, 0.35, 0.04),
    "manipulator": ("src/envs/manipulator/manipulator.xml", 24, 4, 0.4, 0.06),
}


def main():
    threads = os.cpu_count() or 1
    print(f"mujoco {mujoco.__version__}, {threads} thread(s)")
    print(f"{'robot':12} {'mj_step/s (1t)':>15} {'rollout steps/s':>16}")
    for name, (path, samples, knots, horizon, noise) in MODELS.items():
        model = mujoco.MjModel.from_xml_path(str(ROOT / path))
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        data.ctrl[:] = model.key_ctrl[0]
        n = 20000
        start = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(model, data)
        raw = n / (time.perf_counter() - start)

        mujoco.mj_resetDataKeyframe(model, data, 0)
        state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        state = np.zeros(mujoco.mj_stateSize(model, state_spec))
        mujoco.mj_getState(model, data, state, state_spec)
        steps = int(round(horizon / model.opt.timestep))
        lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
        rng = np.random.default_rng(0)
        # the planner's candidates: noisy knots, linearly interpolated
        knot = np.clip(model.key_ctrl[0] + noise * (hi - lo) * rng.standard_normal((samples, knots, model.nu)), lo, hi)
        knot[0] = model.key_ctrl[0]
        s_ = np.arange(1, steps + 1) * model.opt.timestep / (horizon / (knots - 1))
        k = np.minimum(np.floor(s_).astype(int), knots - 2)
        a = (s_ - k)[None, :, None]
        ctrl = np.clip(knot[:, k] + a * (knot[:, k + 1] - knot[:, k]), lo, hi)
        initial = np.tile(state, (samples, 1))
        datas = [mujoco.MjData(model) for _ in range(threads)]
        with rollout.Rollout(nthread=threads) as r:
            r.rollout(model, datas, initial, ctrl)  # warm up
            iterations = 20
            start = time.perf_counter()
            for _ in range(iterations):
                r.rollout(model, datas, initial, ctrl)
            batch = iterations * samples * steps / (time.perf_counter() - start)
        print(f"{name:12} {raw:15.0f} {batch:16.0f}")


if __name__ == "__main__":
    main()
