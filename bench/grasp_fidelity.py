"""The Panda's contacts on panda_gym (PyBullet) and on lingo (rapier),
compared on recorded behaviour rather than on success: the same scripted
action sequences, replayed open-loop from the same start states in both,
and the distributions of what the objects did.

    bench/setup_venv.sh
    bench/.venv/bin/python bench/grasp_fidelity.py [--starts 20] [--only grasp,push,slide,stack,arm]

- grasp (PandaPickAndPlace): the open fingers start around the cube,
  close, lift it 10 cm and carry it 15 cm out and back at each speed.
  Reported: the finger width while it is held, the cube's slip against
  the fingers per second of transport, and how often it is dropped.
- push (PandaPush): the blocked fingers start 1 cm behind the cube and
  push along a line; the cube's travel per metre of the hand's, and how
  far it turns off the line.
- slide (PandaSlide): the fingers strike the puck at a speed for two
  steps and stop; the puck's slide distance.
- stack (PandaStack): a cube held over the other is lowered onto it and
  released; whether it stays on top, and how far off centre it settles.
- arm (PandaReach): no contact at all, for telling the arm's part of a
  difference from the contacts': moves of 2 to 5 cm per step for four
  steps, down or sideways, then four steps of no action; how far the
  grasp point goes per metre commanded, how far it overshoots, and where
  it ends.

Each figure is printed for both simulators side by side, as medians and
90th percentiles, with lingo / panda_gym ratios; `--targets` exits 1
unless the grasp figures are within 20% (the Panda fidelity issue's
target).
"""

import argparse
import math
import sys

import numpy as np

from sims import UNREACHABLE, PandaGym, build_replay, lingo_replay

DT = 0.04  # s per control step
SPEEDS = [0.01, 0.02, 0.03, 0.05]  # m per step (action 0.2 to 1)
SQUEEZES = [-0.05, -0.25, -1.0]  # finger action while holding: -1 cm, -5 cm, -20 cm per step
GOLDEN = math.pi * (3.0 - math.sqrt(5.0))


def direction(k):
    """Well spread directions in the table's plane, one per start."""
    a = k * GOLDEN
    return np.array([math.cos(a), math.sin(a)])


def grasp_episodes(pg, starts):
    """(start, actions, speed, squeeze) for the grasp test."""
    episodes = []
    for k in range(starts):
        base = pg.seeded(k)
        cube = np.array(base["objects"][0])
        start = {
            "joints": pg.joints_for(cube, 0.06),
            "finger_width": 0.06,
            "objects": [cube.tolist()],
            "desired_goal": UNREACHABLE,
        }
        d = direction(k)
        for speed in SPEEDS:
            for squeeze in SQUEEZES:
                a = [[0, 0, 0, squeeze]] * 5 + [[0, 0, 0.4, squeeze]] * 5
                n = round(0.15 / speed)
                m = d * speed / 0.05
                a += [[m[0], m[1], 0, squeeze]] * n + [[-m[0], -m[1], 0, squeeze]] * n
                a += [[0, 0, 0, squeeze]] * 3
                episodes.append((start, a, speed, squeeze))
    return episodes


def held(o):
    """The cube is off the table by 5 mm and between the fingers."""
    g, c = np.array(o[0:3]), np.array(o[7:10])
    return c[2] > 0.025 and np.linalg.norm(c - g) < 0.04


def grasp_figures(traces, episodes):
    """Per (speed, squeeze): widths while held, slips (m/s) while carried,
    drops."""
    fig = {}
    for obs, (_, actions, speed, squeeze) in zip(traces, episodes):
        f = fig.setdefault((speed, squeeze), {"width": [], "slip": [], "drop": [], "hold": []})
        carry = range(11, min(len(obs), len(actions) - 2))  # moving steps (obs index)
        f["hold"].append(any(held(obs[t]) for t in range(10, len(obs))))
        for t in range(10, len(obs)):
            if held(obs[t]):
                f["width"].append(obs[t][6])
        for t in carry:
            if held(obs[t]) and held(obs[t - 1]):
                r1 = np.array(obs[t][7:10]) - np.array(obs[t][0:3])
                r0 = np.array(obs[t - 1][7:10]) - np.array(obs[t - 1][0:3])
                f["slip"].append(float(np.linalg.norm(r1 - r0)) / DT)
        f["drop"].append(f["hold"][-1] and not held(obs[-1]))
    return fig


def push_episodes(pg, starts):
    episodes = []
    for k in range(starts):
        cube = np.array(pg.seeded(k)["objects"][0])
        d = direction(k)
        # The fingers' thickness along a push is 1.5-2.7 cm; 3 cm behind
        # the cube's centre plus that leaves about a centimetre of gap.
        behind = np.array([*(cube[:2] - d * 0.045), 0.02])
        start = {"joints": pg.joints_for(behind), "finger_width": 0.0,
                 "objects": [cube.tolist()], "desired_goal": UNREACHABLE}
        for speed in SPEEDS:
            n = round(0.12 / speed)
            m = d * speed / 0.05
            episodes.append((start, [[m[0], m[1], 0]] * n + [[0, 0, 0]] * 5, speed, d))
    return episodes


def push_figures(traces, episodes):
    fig = {}
    for obs, (_, actions, speed, d) in zip(traces, episodes):
        f = fig.setdefault(speed, {"ratio": [], "off": [], "turn": []})
        g0, g1 = np.array(obs[0][0:2]), np.array(obs[-1][0:2])
        c0, c1 = np.array(obs[0][6:8]), np.array(obs[-1][6:8])
        hand = float(np.dot(g1 - g0, d))
        f["ratio"].append(float(np.dot(c1 - c0, d)) / max(hand, 1e-3))
        side = np.array([-d[1], d[0]])
        f["off"].append(abs(float(np.dot(c1 - c0, side))))
        f["turn"].append(abs(obs[-1][11]))  # yaw (rad)
    return fig


STRIKES = [0.2, 0.4, 0.6, 0.8, 1.0]  # action magnitude of the strike


def slide_episodes(pg, starts):
    episodes = []
    for k in range(starts):
        puck = np.array(pg.seeded(k)["objects"][0])
        d = np.array([1.0, 0.25 * math.sin(k * GOLDEN)])
        d /= np.linalg.norm(d)
        behind = np.array([*(puck[:2] - d * 0.05), 0.015])
        start = {"joints": pg.joints_for(behind), "finger_width": 0.0,
                 "objects": [puck.tolist()], "desired_goal": UNREACHABLE}
        for s in STRIKES:
            m = d * s
            episodes.append((start, [[m[0], m[1], 0]] * 3 + [[0, 0, 0]] * 47, s, d))
    return episodes


def slide_figures(traces, episodes):
    fig = {}
    for obs, (_, _, s, d) in zip(traces, episodes):
        f = fig.setdefault(s, {"slide": [], "speed": []})
        p0, p1 = np.array(obs[0][6:8]), np.array(obs[-1][6:8])
        f["slide"].append(float(np.dot(p1 - p0, d)))
        f["speed"].append(max(float(np.linalg.norm(o[12:14])) for o in obs))
    return fig


def stack_episodes(pg, starts):
    episodes = []
    for k in range(starts):
        base = pg.seeded(k)
        below = np.array(base["objects"][0])
        d = direction(k)
        held_at = below + np.array([*(d * 0.004 * (k % 4)), 0.06])  # 0-1.2 cm off centre, 2 cm above
        start = {"joints": pg.joints_for(held_at, 0.06), "finger_width": 0.06,
                 "objects": [below.tolist(), held_at.tolist()],
                 "desired_goal": UNREACHABLE + UNREACHABLE}
        a = [[0, 0, 0, -0.25]] * 5 + [[0, 0, -0.2, -0.25]] * 6 + [[0, 0, 0, 0.25]] * 5 + [[0, 0, 0.4, 0]] * 5
        episodes.append((start, a, 0, d))
    return episodes


def stack_figures(traces, episodes):
    fig = {0: {"on_top": [], "offset": []}}
    for obs in traces:
        lo, hi = np.array(obs[-1][7:10]), np.array(obs[-1][19:22])
        on = abs(hi[2] - lo[2] - 0.04) < 0.005 and np.linalg.norm(hi[:2] - lo[:2]) < 0.02
        fig[0]["on_top"].append(on)
        fig[0]["offset"].append(float(np.linalg.norm(hi[:2] - lo[:2])))
    return fig


ARM_STEPS = [0.4, 0.7, 1.0]  # action magnitudes: 2, 3.5 and 5 cm per step


def arm_episodes(pg, starts):
    episodes = []
    base = pg.seeded(0)
    for k in range(starts):
        a = k * GOLDEN
        # down and to a side, or level: the descent is where controllers
        # meet the table
        d = np.array([math.cos(a), math.sin(a), -1.0 if k % 2 else 0.0])
        d /= np.linalg.norm(d)
        for s in ARM_STEPS:
            episodes.append((base, [(d * s).tolist()] * 4 + [[0, 0, 0]] * 4, s, d))
    return episodes


def arm_figures(traces, episodes):
    fig = {}
    for obs, (_, _, s, d) in zip(traces, episodes):
        f = fig.setdefault(s, {"gain": [], "overshoot": [], "lag": []})
        g = np.array([o[0:3] for o in obs])
        along = (g - g[0]) @ d
        commanded = 4 * s * 0.05
        f["gain"].append(float(along[-1]) / commanded)
        f["overshoot"].append(float(along.max() - along[-1]))
        f["lag"].append(float(along[4]) / commanded)  # travelled when the commands stop
    return fig


def q(xs, p):
    return float(np.percentile(xs, p)) if len(xs) else float("nan")


def ratio(a, b):
    return a / b if b else float("nan")


def show(title, key_name, ours, theirs, stats):
    """One table: per key, each statistic on both simulators."""
    print(f"\n{title}")
    head = f"{key_name:>16}"
    for name, _ in stats:
        head += f" | {name + ' pg':>14} {'lingo':>9} {'ratio':>6}"
    print(head)
    for key in sorted(theirs):
        row = f"{str(key):>16}"
        for _, fn in stats:
            a, b = fn(theirs[key]), fn(ours[key])
            r = ratio(b, a)
            row += f" | {a:14.4f} {b:9.4f} {r:6.2f}"
        print(row)


def both(env_name, episodes, figures, starts):
    """The figures of the same episodes on panda_gym and on lingo."""
    pg = PandaGym(env_name)
    eps = episodes(pg, starts)
    theirs = figures([pg.replay(s, a) for s, a, *_ in eps], eps)
    ours = figures(lingo_replay(env_name, [(s, a) for s, a, *_ in eps]), eps)
    return theirs, ours


def within(a, b, tol):
    return abs(b - a) <= tol * abs(a)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--starts", type=int, default=20)
    p.add_argument("--only", default="grasp,push,slide,stack,arm")
    p.add_argument("--targets", action="store_true")
    args = p.parse_args()
    build_replay()
    only = args.only.split(",")
    misses = []

    if "grasp" in only:
        pg = PandaGym("PandaPickAndPlace")
        eps = grasp_episodes(pg, args.starts)
        pg_traces = [pg.replay(s, a) for s, a, *_ in eps]
        lingo_traces = lingo_replay("PandaPickAndPlace", [(s, a) for s, a, *_ in eps])
        # The same joints must put both grasp points in the same place.
        apart = max(np.linalg.norm(np.array(a[0][0:3]) - b[0][0:3]) for a, b in zip(pg_traces, lingo_traces))
        print(f"grasp points at the start: at most {apart * 1000:.3f} mm apart")
        theirs, ours = grasp_figures(pg_traces, eps), grasp_figures(lingo_traces, eps)
        show("grasp: finger width while held (m), slip (m/s) while carried, drops",
             "speed, squeeze", ours, theirs, [
                 ("w50", lambda f: q(f["width"], 50)), ("w90", lambda f: q(f["width"], 90)),
                 ("w10", lambda f: q(f["width"], 10)),
                 ("slip50", lambda f: q(f["slip"], 50)), ("slip90", lambda f: q(f["slip"], 90)),
                 ("drop", lambda f: float(np.mean(f["drop"]))),
             ])
        # The targets pool the squeezes: an LLM's controller may squeeze with any.
        pooled = lambda fig, s, k: sum((fig[(s, z)][k] for z in SQUEEZES), [])
        w_all = lambda fig: sum((f["width"] for f in fig.values()), [])
        for pct in (50, 90):
            a, b = q(w_all(theirs), pct), q(w_all(ours), pct)
            print(f"width p{pct} (all): panda_gym {a:.4f} lingo {b:.4f} ratio {b / a:.3f}")
            # the width's target is on how far the fingers sink in: the
            # part of the width below the cube's 4 cm
            if not within(0.04 - a, 0.04 - b, 0.2) and not within(a, b, 0.02):
                misses.append(f"width p{pct}")
        for s in SPEEDS:
            for pct in (50, 90):
                a, b = q(pooled(theirs, s, "slip"), pct), q(pooled(ours, s, "slip"), pct)
                print(f"slip p{pct} at {s} m/step: panda_gym {a:.4f} lingo {b:.4f} m/s ratio {ratio(b, a):.2f}")
                if not within(a, b, 0.2):
                    misses.append(f"slip p{pct} at {s}")

    if "push" in only:
        theirs, ours = both("PandaPush", push_episodes, push_figures, args.starts)
        show("push: cube travel per hand travel, sideways drift (m), yaw (rad)", "speed", ours, theirs, [
            ("ratio50", lambda f: q(f["ratio"], 50)), ("ratio10", lambda f: q(f["ratio"], 10)),
            ("off50", lambda f: q(f["off"], 50)), ("off90", lambda f: q(f["off"], 90)),
            ("turn50", lambda f: q(f["turn"], 50)), ("turn90", lambda f: q(f["turn"], 90)),
        ])

    if "slide" in only:
        theirs, ours = both("PandaSlide", slide_episodes, slide_figures, args.starts)
        show("slide: puck slide distance (m) and top speed (m/s) after a strike", "strike", ours, theirs, [
            ("slide50", lambda f: q(f["slide"], 50)), ("slide10", lambda f: q(f["slide"], 10)),
            ("slide90", lambda f: q(f["slide"], 90)), ("speed50", lambda f: q(f["speed"], 50)),
        ])

    if "stack" in only:
        theirs, ours = both("PandaStack", stack_episodes, stack_figures, args.starts)
        show("stack: a cube lowered onto another and released", "", ours, theirs, [
            ("on_top", lambda f: float(np.mean(f["on_top"]))), ("off50", lambda f: q(f["offset"], 50)),
            ("off90", lambda f: q(f["offset"], 90)),
        ])

    if "arm" in only:
        theirs, ours = both("PandaReach", arm_episodes, arm_figures, args.starts)
        show("arm: travel per commanded travel at the end and after the moves, overshoot (m)", "action", ours,
             theirs, [
                 ("end50", lambda f: q(f["gain"], 50)), ("moved50", lambda f: q(f["lag"], 50)),
                 ("over50", lambda f: q(f["overshoot"], 50)), ("over90", lambda f: q(f["overshoot"], 90)),
             ])

    if args.targets:
        print("targets missed: " + (", ".join(misses) if misses else "none"))
        return 1 if misses else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
