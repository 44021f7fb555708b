#!/usr/bin/env python3
"""Run `lingo mpc --task` over tasks and seeds and write one CSV row per run.

    bench/mpc_tasks.py --out FILE.csv [--tasks a,b | --robot quadruped]
                       [--seeds 0-9] [--planner FILE.toml] [--jobs 2]
                       [--realtime] [--lingo target/release/lingo]

With --jobs above 1 every run gets `threads = 1` on top of its planner
settings, so runs side by side do not compete for cores; in the offline mode
that gives the same trajectories as any other thread count (a test checks
it). Real-time runs are timed by the wall clock, so they always run one at a
time with every core. Standard library only.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def seeds_of(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-")
            out.extend(range(int(lo), int(hi) + 1))
        else:
            out.append(int(part))
    return out


def tasks_of(lingo, robot):
    listing = subprocess.run(
        [lingo, "mpc", "--list-tasks"], capture_output=True, text=True, check=True
    ).stdout
    rows = [line.split() for line in listing.splitlines() if line.strip()]
    return [r[0] for r in rows if robot is None or r[1] == robot]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--tasks")
    ap.add_argument("--robot")
    ap.add_argument("--seeds", default="0-9")
    ap.add_argument("--planner")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--realtime", action="store_true")
    ap.add_argument("--lingo", default="target/release/lingo")
    a = ap.parse_args()

    tasks = a.tasks.split(",") if a.tasks else tasks_of(a.lingo, a.robot)
    jobs = 1 if a.realtime else a.jobs
    settings = open(a.planner).read() if a.planner else ""
    if jobs > 1:
        settings += "\nthreads = 1\n"
    scratch = tempfile.mkdtemp(prefix="mpc_tasks_")
    planner = os.path.join(scratch, "planner.toml")
    with open(planner, "w") as f:
        f.write(settings)

    def run(job):
        task, seed = job
        out = os.path.join(scratch, f"{task}_{seed}")
        cmd = [a.lingo, "--quiet", "mpc", "--task", task, "--seed", str(seed),
               "--planner", planner, "--out", out, "--format", "json"]
        if a.realtime:
            cmd.append("--realtime")
        p = subprocess.run(cmd, capture_output=True, text=True)
        try:
            r = json.loads(p.stdout)
        except json.JSONDecodeError:
            err = p.stderr.strip().splitlines()
            return [task, seed, "error", err[-1] if err else f"exit {p.returncode}",
                    "", "", "", ""]
        t = r["task"] or {}
        return [task, seed, "yes" if t.get("success") else "no", t.get("measured", ""),
                f'{r["simulated_s"]:.2f}', f'{r["wall_s"]:.1f}',
                f'{r["real_time_factor"]:.3f}', f'{r["iterations_per_simulated_s"]:.1f}']

    grid = [(t, s) for t in tasks for s in seeds_of(a.seeds)]
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", "seed", "success", "measured", "simulated_s", "wall_s",
                    "real_time_factor", "iterations_per_simulated_s"])
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            for row in pool.map(run, grid):
                w.writerow(row)
                f.flush()
                print(",".join(str(x) for x in row[:3]), row[6], file=sys.stderr)

    # One line per task: successes out of runs.
    with open(a.out) as f:
        rows = list(csv.DictReader(f))
    for task in tasks:
        mine = [r for r in rows if r["task"] == task]
        wins = sum(r["success"] == "yes" for r in mine)
        rtf = [float(r["real_time_factor"]) for r in mine if r["real_time_factor"]]
        mean = sum(rtf) / len(rtf) if rtf else float("nan")
        print(f"{task:24} {wins}/{len(mine)}  mean real-time factor {mean:.2f}")


if __name__ == "__main__":
    main()
