"""The sweep's own overhead on a cluster engine: the same units run by
`lingo sweep` locally (one process per core, `--shard I/N`) and by the Ray
driver (`lingo.sweep_ray`, a local Ray cluster with as many CPUs), in one
run, as units per hour. Target: Ray within 10% of local. Also checks that
both recorded the same rows.

    cargo build --release
    bench/.venv/bin/pip install ./bindings/python ray
    bench/.venv/bin/python bench/sweep_ray.py [--seeds 4] [--seconds 1.0]
"""

import argparse
import json
import os
import pathlib
import subprocess
import tempfile
import time

import lingo.sweep_ray as sweep_ray

ROOT = pathlib.Path(__file__).resolve().parent.parent
LINGO = str(ROOT / "target/release/lingo")
TASKS = "face-sunrise,sit-down,touch-apple,move-apple-to-bowl"


def rows(paths):
    out = {}
    for p in paths:
        for line in pathlib.Path(p).read_text().splitlines():
            r = json.loads(line)
            r.pop("wall_s")
            out[(r["task"], r["program"], r["program_hash"], r["seed"])] = r
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--seeds", type=int, default=4)
    p.add_argument("--seconds", type=float, default=1.0)
    p.add_argument("--cpus", type=int, default=os.cpu_count())
    args = p.parse_args()
    sweep = ["--tasks", TASKS, "--seeds", str(args.seeds), "--seconds", str(args.seconds)]
    with tempfile.TemporaryDirectory() as tmp:
        n = args.cpus
        start = time.perf_counter()
        procs = [subprocess.Popen([LINGO, "sweep", *sweep, "--shard", f"{i}/{n}", "--out", f"{tmp}/local{i}.jsonl", "-q"],
                                  cwd=ROOT) for i in range(1, n + 1)]
        assert all(p.wait() == 0 for p in procs)
        local = time.perf_counter() - start
        local_rows = rows([f"{tmp}/local{i}.jsonl" for i in range(1, n + 1)])

        import ray
        ray.init(num_cpus=n, include_dashboard=False, log_to_driver=False)
        start = time.perf_counter()
        ran = sweep_ray.sweep(f"{tmp}/ray.jsonl", sweep, lingo=LINGO, cwd=str(ROOT))
        on_ray = time.perf_counter() - start
        ray.shutdown()
        assert rows([f"{tmp}/ray.jsonl"]) == local_rows, "Ray recorded other rows than the local sweep"
    units = len(local_rows)
    assert ran == units
    print(f"{units} units ({TASKS}, {args.seeds} seeds, {args.seconds} s simulated each), {n} CPUs")
    print(f"local, {n} shard processes: {local:7.1f} s  {units / local * 3600:8.0f} units/hour")
    print(f"Ray, {n} CPUs:              {on_ray:7.1f} s  {units / on_ray * 3600:8.0f} units/hour")
    print(f"Ray / local throughput: {local / on_ray:.3f} (target >= 0.90); rows identical")


if __name__ == "__main__":
    main()
