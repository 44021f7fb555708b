"""Success of a family of generated controllers on panda_gym (PyBullet)
and on lingo (rapier), from the same start states, controller by
controller. The family varies what an LLM's controller varies: the grasp
check's thresholds, the speed, the approach height, the squeeze, the
push-off distance. Each controller is a lingo program rendered from a
template and the same logic in Python; before its figures count, its
lingo run is replayed open-loop with the Python version's actions on
lingo's own observations, which must reproduce the run exactly (so the two
are the same controller).

    bench/setup_venv.sh
    bench/.venv/bin/python bench/controller_family.py [--starts 50] [--env PandaPickAndPlace]

Prints each controller's success on both and the difference, then the
mean absolute and the largest difference per task (the Panda fidelity
issue's targets: at most 0.05 and 0.15).
"""

import argparse
import itertools
import pathlib
import sys
import tempfile

import numpy as np

from controllers import action, inputs
from sims import PandaGym, build_replay, lingo_replay, lingo_run

# --- PandaPickAndPlace: a state machine whose grasp check is "the fingers
# are closed and the cube is proximal", in the words and numbers of
# RLingua's prompt, with the thresholds varied.

PICK_CHECKED = """
// Pick and place as a state machine: grasped when the fingers are closed
// (distance at most {closed} m) and the cube is proximal (within {proximal} m).
fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {{
    let out = zeros(4);
    let to_cube = object_position - gripper_position;
    let closed = gripper_finger_distance <= {closed};
    let proximal = norm(to_cube) <= {proximal};
    if closed && proximal {{
        out.xyz = clip(target_position - object_position, -{speed}, {speed});
        out[3] = -0.05;
    }} else if norm([to_cube.x, to_cube.y, 0.0]) > 0.01 {{
        let above = object_position + [0.0, 0.0, {height}];
        out.xyz = clip(above - gripper_position, -{speed}, {speed});
        out[3] = 0.05;
    }} else if to_cube.z < -0.005 && gripper_finger_distance > 0.06 {{
        out.xyz = clip(to_cube, -{speed}, {speed});
        out[3] = 0.05;
    }} else if to_cube.z < -0.005 {{
        out[3] = 0.05;
    }} else {{
        out[3] = -0.05;
    }}
    out
}}
"""


def pick_checked(p):
    c, prox, s, h = p["closed"], p["proximal"], p["speed"], p["height"]

    def f(i):
        g, w, o, t = i["gripper_position"], i["gripper_finger_distance"], i["object_position"], i["target_position"]
        out = np.zeros(4)
        to_cube = o - g
        if w <= c and np.linalg.norm(to_cube) <= prox:
            out[:3] = np.clip(t - o, -s, s)
            out[3] = -0.05
        elif np.linalg.norm([to_cube[0], to_cube[1], 0.0]) > 0.01:
            out[:3] = np.clip(o + np.array([0.0, 0.0, h]) - g, -s, s)
            out[3] = 0.05
        elif to_cube[2] < -0.005 and w > 0.06:
            out[:3] = np.clip(to_cube, -s, s)
            out[3] = 0.05
        elif to_cube[2] < -0.005:
            out[3] = 0.05
        else:
            out[3] = -0.05
        return out

    return f


# --- PandaPickAndPlace: phases read off the observation (above, descend,
# close, carry while squeezing), with the carrying speed and the squeeze
# varied.

PICK_PHASED = """
// Pick and place in phases: above the cube, down, close, then carry at
// {speed} m per step while squeezing by {squeeze} m per step.
fn controller(gripper_position, gripper_finger_distance, object_position, target_position) {{
    let out = zeros(4);
    let to_cube = object_position - gripper_position;
    let lifted = object_position.z > 0.025;
    let holding = gripper_finger_distance < 0.045 && norm(to_cube) < 0.03;
    if holding && (lifted || gripper_finger_distance < 0.041) {{
        let goal = target_position;
        if norm([goal.x - object_position.x, goal.y - object_position.y, 0.0]) > 0.03 {{
            goal = [goal.x, goal.y, max(goal.z, {height})];
        }}
        out.xyz = clip(goal - object_position, -{speed}, {speed});
        out[3] = {squeeze};
    }} else if norm([to_cube.x, to_cube.y, 0.0]) > 0.015 {{
        out.xyz = clip(object_position + [0.0, 0.0, {height}] - gripper_position, -0.05, 0.05);
        out[3] = 0.1;
    }} else if to_cube.z < -0.004 {{
        out.xyz = clip(to_cube, -0.02, 0.02);
        out[3] = 0.1;
    }} else {{
        out[3] = {squeeze};
    }}
    out
}}
"""


def pick_phased(p):
    s, z, h = p["speed"], p["squeeze"], p["height"]

    def f(i):
        g, w, o, t = i["gripper_position"], i["gripper_finger_distance"], i["object_position"], i["target_position"]
        out = np.zeros(4)
        to_cube = o - g
        lifted = o[2] > 0.025
        holding = w < 0.045 and np.linalg.norm(to_cube) < 0.03
        if holding and (lifted or w < 0.041):
            goal = t
            if np.linalg.norm([t[0] - o[0], t[1] - o[1], 0.0]) > 0.03:
                goal = np.array([t[0], t[1], max(t[2], h)])
            out[:3] = np.clip(goal - o, -s, s)
            out[3] = z
        elif np.linalg.norm([to_cube[0], to_cube[1], 0.0]) > 0.015:
            out[:3] = np.clip(o + np.array([0.0, 0.0, h]) - g, -0.05, 0.05)
            out[3] = 0.1
        elif to_cube[2] < -0.004:
            out[:3] = np.clip(to_cube, -0.02, 0.02)
            out[3] = 0.1
        else:
            out[3] = z
        return out

    return f


# --- PandaPush: hover behind the cube, go down, push through it toward
# the target, with the push-off distance, the height and the speed varied.

PUSH = """
// Push: come down {behind} m behind the cube (seen from the target), then
// push through it at {speed} m per step, {low} m above its centre.
fn controller(gripper_position, object_position, target_position) {{
    let to_target = target_position - object_position;
    let flat = [to_target.x, to_target.y, 0.0];
    if norm(flat) < 0.01 {{
        return zeros(3);
    }}
    let d = normalize(flat);
    let behind = object_position - d * {behind};
    let rel = gripper_position - object_position;
    let along = dot([rel.x, rel.y, 0.0], d);
    let side = norm([rel.x, rel.y, 0.0] - d * along);
    let low = gripper_position.z < object_position.z + {low} + 0.01;
    if low && side < 0.015 && along < 0.0 {{
        let aim = object_position + d * 0.05;
        return clip([aim.x, aim.y, object_position.z + {low}] - gripper_position, -{speed}, {speed});
    }}
    if low && norm([rel.x, rel.y, 0.0]) < {behind} - 0.01 {{
        return [0.0, 0.0, 0.05];
    }}
    let hover = [behind.x, behind.y, object_position.z + {height}];
    let to_hover = hover - gripper_position;
    if norm([to_hover.x, to_hover.y, 0.0]) > 0.01 {{
        return clip(to_hover, -0.05, 0.05);
    }}
    clip([behind.x, behind.y, object_position.z + {low}] - gripper_position, -0.05, 0.05)
}}
"""


def push(p):
    b, s, lo, h = p["behind"], p["speed"], p["low"], p["height"]

    def f(i):
        g, o, t = i["gripper_position"], i["object_position"], i["target_position"]
        to_target = t - o
        flat = np.array([to_target[0], to_target[1], 0.0])
        if np.linalg.norm(flat) < 0.01:
            return np.zeros(3)
        d = flat / np.linalg.norm(flat)
        behind = o - d * b
        rel = g - o
        rel_flat = np.array([rel[0], rel[1], 0.0])
        along = float(np.dot(rel_flat, d))
        side = np.linalg.norm(rel_flat - d * along)
        low = g[2] < o[2] + lo + 0.01
        if low and side < 0.015 and along < 0.0:
            aim = o + d * 0.05
            return np.clip(np.array([aim[0], aim[1], o[2] + lo]) - g, -s, s)
        if low and np.linalg.norm(rel_flat) < b - 0.01:
            return np.array([0.0, 0.0, 0.05])
        hover = np.array([behind[0], behind[1], o[2] + h])
        to_hover = hover - g
        if np.linalg.norm(to_hover[:2]) > 0.01:
            return np.clip(to_hover, -0.05, 0.05)
        return np.clip(np.array([behind[0], behind[1], o[2] + lo]) - g, -0.05, 0.05)

    return f


def grid(**axes):
    keys = list(axes)
    return [dict(zip(keys, values)) for values in itertools.product(*axes.values())]


FAMILIES = {
    "PandaPickAndPlace": [
        (PICK_CHECKED, pick_checked, grid(closed=[0.035, 0.04, 0.045], proximal=[0.01, 0.02, 0.03],
                                          speed=[0.02, 0.05], height=[0.03, 0.06, 0.1])),
        (PICK_PHASED, pick_phased, grid(speed=[0.02, 0.03, 0.05], squeeze=[-0.01, -0.05, -0.2],
                                        height=[0.04, 0.08])),
    ],
    "PandaPush": [
        (PUSH, push, grid(behind=[0.04, 0.05, 0.06], speed=[0.01, 0.02, 0.03], low=[0.0, 0.01],
                          height=[0.05, 0.1])),
    ],
}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--starts", type=int, default=50)
    p.add_argument("--env", action="append")
    p.add_argument("--check", type=int, default=3, help="episodes per controller replayed for the translation check")
    args = p.parse_args()
    build_replay()
    worst_task = {}
    with tempfile.TemporaryDirectory() as tmp:
        for env_name, families in FAMILIES.items():
            if args.env and env_name not in args.env:
                continue
            pg = PandaGym(env_name)
            starts = [pg.seeded(k) for k in range(args.starts)]
            diffs = []
            print(f"\n{env_name}: {sum(len(g) for _, _, g in families)} controllers, {args.starts} starts each")
            print(f"{'controller':60} {'panda_gym':>9} {'lingo':>6} {'diff':>6}")
            for n, (template, python, params) in enumerate(families):
                for k, prm in enumerate(params):
                    path = pathlib.Path(tmp) / f"{env_name}_{n}_{k}.rhai"
                    path.write_text(template.format(**prm))
                    ctrl = python(prm)
                    runs = lingo_run(env_name, str(path), starts)
                    for s, r in list(zip(starts, runs))[:args.check]:
                        acts = [action(env_name, ctrl(inputs(env_name, {"observation": np.array(o),
                                                                     "desired_goal": np.array(r["desired_goal"])})),
                                       np.float64)
                                .tolist() for o in r["observations"][:-1]]
                        again = lingo_replay(env_name, [(s, acts)])[0]
                        if not np.allclose(again, r["observations"], atol=1e-9):
                            sys.exit(f"{path.name}: the Python translation of {prm} is not the lingo program")
                    a = np.mean([pg.run(s, ctrl) for s in starts])
                    b = np.mean([r["success"] for r in runs])
                    diffs.append(b - a)
                    name = f"{n}:" + ",".join(f"{key}={v}" for key, v in prm.items())
                    print(f"{name:60} {a:9.2f} {b:6.2f} {b - a:+6.2f}", flush=True)
            d = np.abs(diffs)
            worst_task[env_name] = (float(d.mean()), float(d.max()))
            print(f"{env_name}: mean |diff| {d.mean():.3f}, largest {d.max():.2f}")
    print("\nper task: mean |diff| (target <= 0.05), largest (target <= 0.15)")
    for env_name, (m, x) in worst_task.items():
        print(f"{env_name:20} {m:.3f} {x:.2f}{'' if m <= 0.05 and x <= 0.15 else '  target missed'}")
    return 0 if all(m <= 0.05 and x <= 0.15 for m, x in worst_task.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
