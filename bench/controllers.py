"""Plain Python translations of the lingo controllers in
examples/controllers/, line for line, for running the same logic on
panda_gym. Vectors are numpy arrays; each function takes the inputs the
lingo program names and returns its output in metres."""

import numpy as np


def norm(v):
    return float(np.linalg.norm(v))


def normalize(v):
    n = norm(v)
    return v if n == 0.0 else v / n


def clip(x, lo, hi):
    return np.clip(x, lo, hi)


def reach(i):
    return clip(i["target_position"] - i["gripper_position"], -0.05, 0.05)


def push(i):
    g, o, t = i["gripper_position"], i["object_position"], i["target_position"]
    to_target = t - o
    flat = np.array([to_target[0], to_target[1], 0.0])
    distance = norm(flat)
    if distance < 0.01:
        return np.zeros(3)
    d = normalize(flat)
    contact = o - d * 0.035
    rel = g - o
    rel_flat = np.array([rel[0], rel[1], 0.0])
    along = float(np.dot(rel_flat, d))
    side = norm(rel_flat - d * along)
    low = g[2] < o[2] + 0.03
    if along < -0.025 and side < 0.02 and low:
        aim = contact + d * min(distance, 0.015)
        move = np.array([aim[0], aim[1], o[2]]) - g
        return clip(move, -0.015, 0.015)
    approach = o - d * 0.05
    if low and along < -0.03:
        return clip(np.array([approach[0], approach[1], o[2]]) - g, -0.03, 0.03)
    if low and norm(rel_flat) < 0.07:
        return np.array([0.0, 0.0, 0.05])
    hover = np.array([approach[0], approach[1], o[2] + 0.08])
    to_hover = hover - g
    if norm(np.array([to_hover[0], to_hover[1], 0.0])) > 0.01:
        return clip(to_hover, -0.05, 0.05)
    return clip(np.array([approach[0], approach[1], o[2]]) - g, -0.05, 0.05)


def slide(i):
    g, o, v, t = i["gripper_position"], i["object_position"], i["object_speed"], i["target_position"]
    to_target = t - o
    flat = np.array([to_target[0], to_target[1], 0.0])
    distance = norm(flat)
    d = normalize(flat)
    needed = min(float(np.sqrt(2.0 * 0.3 * distance)) + 0.05, 0.9)
    speed = norm(v)
    if distance < 0.02 or speed >= needed:
        return np.zeros(3)
    side = 1.0 if d[1] >= 0.0 else -1.0
    corner = np.array([0.011, 0.021 * side, 0.0])
    contact = o - d * 0.031 - corner
    rel = contact - g
    rel_flat = np.array([rel[0], rel[1], 0.0])
    along = float(np.dot(rel_flat, d))
    lateral = rel_flat - d * along
    height = o[2] - g[2]
    behind = -0.01 < along < 0.06 and norm(lateral) < 0.004 and height > -0.004
    if speed > 0.02 and not behind:
        return np.zeros(3)
    if behind:
        push = min(needed * 0.04 + along, 0.03)
        return d * push + lateral + np.array([0.0, 0.0, height])
    start = contact - d * 0.02
    offset = start - g
    if norm(np.array([offset[0], offset[1], 0.0])) > 0.004:
        waypoint = np.array([start[0], start[1], o[2] + 0.06])
        return clip(waypoint - g, -0.05, 0.05)
    return np.array([offset[0], offset[1], max(height, -0.02)])


def pick_and_place(i):
    g, w, o, t = i["gripper_position"], i["gripper_finger_distance"], i["object_position"], i["target_position"]
    out = np.zeros(4)
    to_object = o - g
    horizontal = norm(np.array([to_object[0], to_object[1], 0.0]))
    holding = 0.03 < w < 0.05 and norm(to_object) < 0.04
    if holding:
        out[:3] = clip(t - o, -0.05, 0.05)
        out[3] = -0.05
    elif horizontal > 0.02:
        hover = o + np.array([0.0, 0.0, 0.05])
        out[:3] = clip(hover - g, -0.05, 0.05)
        out[3] = 0.05
    elif w < 0.07 and to_object[2] < -0.01:
        out[:3] = clip(np.array([to_object[0], to_object[1], 0.0]), -0.05, 0.05)
        out[3] = 0.05
    elif to_object[2] < -0.004:
        out[:3] = clip(to_object, -0.05, 0.05)
        out[3] = 0.05
    else:
        out[3] = -0.05
    return out


def pick_and_place_llm(i):
    g, w, o, t = i["gripper_position"], i["gripper_finger_distance"], i["object_position"], i["target_position"]
    out = np.zeros(4)
    to_object = o - g
    horizontal = norm(np.array([to_object[0], to_object[1], 0.0]))
    if w < 0.06 and norm(to_object) < 0.007:
        out[:3] = clip(t - o, -0.05, 0.05)
        out[3] = -0.05
    elif horizontal > 0.02:
        out[:3] = clip(o + np.array([0.0, 0.0, 0.05]) - g, -0.05, 0.05)
        out[3] = 0.05
    elif to_object[2] < -0.01:
        out[:3] = clip(to_object, -0.05, 0.05)
        out[3] = 0.05
    else:
        out[3] = -0.05
    return out


def _carry(g, w, cube, target):
    out = np.zeros(4)
    opening = 0.055 - w
    to_cube = cube - g
    horizontal = norm(np.array([to_cube[0], to_cube[1], 0.0]))
    holding = 0.03 < w < 0.05 and norm(to_cube) < 0.04
    if holding:
        away = norm(np.array([target[0] - cube[0], target[1] - cube[1], 0.0]))
        goal = np.array([target[0], target[1], max(target[2], 0.12)]) if away > 0.015 else target
        step = 0.05 if away > 0.05 else 0.02
        out[:3] = clip(goal - cube, -step, step)
        out[3] = -0.05
    elif horizontal > 0.02 and g[2] < 0.065:
        out[:3] = np.array([0.0, 0.0, 0.0 if w < 0.05 else 0.05])
        out[3] = opening
    elif horizontal > 0.02:
        out[:3] = clip(cube + np.array([0.0, 0.0, 0.09]) - g, -0.05, 0.05)
        out[3] = opening
    elif w < 0.05 and to_cube[2] < -0.01:
        out[:3] = clip(np.array([to_cube[0], to_cube[1], 0.0]), -0.05, 0.05)
        out[3] = opening
    elif to_cube[2] < -0.004:
        out[:3] = clip(to_cube, -0.02, 0.02)
        out[3] = opening
    else:
        out[3] = -0.05
    return out


def stack(i):
    g, w = i["gripper_position"], i["gripper_finger_distance"]
    o1, o2, t1, t2 = i["object1_position"], i["object2_position"], i["target1_position"], i["target2_position"]
    if norm(o1 - t1) > 0.02:
        return _carry(g, w, o1, t1)
    return _carry(g, w, o2, t2)


CONTROLLERS = {
    "PandaReach": ("reach.rhai", reach),
    "PandaPush": ("push.rhai", push),
    "PandaSlide": ("slide.rhai", slide),
    "PandaPickAndPlace": ("pick_and_place.rhai", pick_and_place),
    "PandaStack": ("stack.rhai", stack),
}


def inputs(env_name, obs):
    """The schema inputs from a panda_gym observation (lingo's binding)."""
    o, goal = obs["observation"], obs["desired_goal"]
    i = {"gripper_position": o[0:3], "gripper_speed": o[3:6]}
    at = 6
    if env_name in ("PandaPickAndPlace", "PandaStack"):
        i["gripper_finger_distance"] = float(o[6])
        at = 7
    prefixes = {"PandaReach": [], "PandaStack": ["object1", "object2"]}.get(env_name, ["object"])
    for p in prefixes:
        i[p + "_position"] = o[at:at + 3]
        i[p + "_orientation"] = o[at + 3:at + 6]
        i[p + "_speed"] = o[at + 6:at + 9]
        i[p + "_rotational_speed"] = o[at + 9:at + 12]
        at += 12
    if env_name == "PandaStack":
        i["target1_position"], i["target2_position"] = goal[0:3], goal[3:6]
    else:
        i["target_position"] = goal[0:3]
    return i


def action(env_name, out, dtype=np.float32):
    """Displacement / 0.05 m; finger-distance change / 0.2 m, as panda_gym maps it
    (in float32, as panda_gym's action space is; float64 replays lingo's exactly)."""
    a = list(np.clip(np.asarray(out[:3]) / 0.05, -1.0, 1.0))
    if env_name in ("PandaPickAndPlace", "PandaStack"):
        a.append(float(np.clip(out[3] / 0.2, -1.0, 1.0)))
    return np.array(a, dtype=dtype)
