"""Run a ``lingo sweep`` on a Ray cluster: each unit (task, program, seed)
becomes one Ray task that runs the ``lingo`` executable on that unit alone,
and the driver appends each result line to the same results file a local
``lingo sweep`` writes, in the same format. A rerun skips the units the
file already holds, as a local rerun does. Units are deterministic, so a
Ray sweep and a local one record the same rows (wall times aside).

    python -m lingo.sweep_ray [--address ADDR] [--lingo PATH] --out runs/sweep.jsonl -- \\
        --programs answers/ --seeds 50

Everything after ``--`` is ``lingo sweep``'s own arguments (not ``--out``,
``--shard`` or ``--list-units``, which the driver sets). Without
``--address`` a local cluster is started (``ray.init``); with one, the
workers need the same ``lingo`` executable and program files at the same
paths (a shared file system or a container image). ``lingo sweep report``
reads the results.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
from typing import Optional, Sequence

_DRIVER_FLAGS = ("--out", "--shard", "--list-units", "--emit")


def list_units(lingo: str, sweep_args: Sequence[str], out: str, cwd: str) -> list[dict]:
    """The sweep's units, each with ``done`` saying whether ``out`` holds it."""
    done = subprocess.run([lingo, "sweep", *sweep_args, "--out", out, "--list-units", "--quiet"],
                          cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"lingo sweep --list-units failed:\n{done.stderr}")
    return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]


def run_unit(lingo: str, sweep_args: Sequence[str], unit: int, units: int, cwd: str) -> str:
    """Run unit ``unit`` of ``units`` (1-based) alone; its result line."""
    with tempfile.TemporaryDirectory(prefix="lingo-unit-") as tmp:
        out = os.path.join(tmp, "unit.jsonl")
        done = subprocess.run([lingo, "sweep", *sweep_args, "--shard", f"{unit}/{units}", "--out", out, "--quiet"],
                              cwd=cwd, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"unit {unit}/{units} failed (exit {done.returncode}):\n{done.stderr}")
        lines = [line for line in pathlib.Path(out).read_text().splitlines() if line.strip()]
        if len(lines) != 1:
            raise RuntimeError(f"unit {unit}/{units} wrote {len(lines)} results, not one")
        return lines[0]


def append(path: str, line: str) -> None:
    """Append one result line as ``lingo sweep`` does: one write on a file
    opened for appending, flushed to disk, after ending a line a killed
    writer may have left cut short."""
    with open(path, "a+b") as f:
        f.seek(0, os.SEEK_END)
        prefix = b""
        if f.tell() > 0:
            f.seek(-1, os.SEEK_END)
            if f.read(1) != b"\n":
                prefix = b"\n"
        f.write(prefix + line.encode() + b"\n")
        f.flush()
        os.fsync(f.fileno())


def sweep(out: str, sweep_args: Sequence[str], lingo: Optional[str] = None, address: Optional[str] = None,
          num_cpus: Optional[int] = None, cwd: Optional[str] = None) -> int:
    """Run the sweep's missing units on Ray; how many ran."""
    import ray

    for flag in sweep_args:
        if flag.split("=")[0] in _DRIVER_FLAGS:
            raise ValueError(f"{flag} is set by the driver; give --out to the driver, not to lingo sweep")
    lingo = lingo or shutil.which("lingo")
    if not lingo:
        raise FileNotFoundError("no `lingo` on PATH; pass lingo=/path/to/lingo (or --lingo)")
    lingo = os.path.abspath(lingo)
    cwd = os.path.abspath(cwd or os.getcwd())
    out_path = os.path.join(cwd, out)
    os.makedirs(os.path.dirname(out_path) or ".", exist_ok=True)
    todo = [u for u in list_units(lingo, sweep_args, out_path, cwd) if not u["done"]]
    if not todo:
        return 0
    started = not ray.is_initialized()
    if started:
        ray.init(address=address, num_cpus=num_cpus, include_dashboard=False, log_to_driver=False)
    try:
        task = ray.remote(num_cpus=1, max_retries=2)(run_unit)
        pending = [task.remote(lingo, list(sweep_args), u["unit"], u["units"], cwd) for u in todo]
        ran = 0
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            append(out_path, ray.get(ready[0]))
            ran += 1
        return ran
    finally:
        if started:
            ray.shutdown()


def main(argv: Optional[Sequence[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--" in argv:
        i = argv.index("--")
        own, sweep_args = argv[:i], argv[i + 1:]
    else:
        own, sweep_args = argv, []
    p = argparse.ArgumentParser(prog="python -m lingo.sweep_ray", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, help="the results file (JSON lines, appended to)")
    p.add_argument("--lingo", help="the lingo executable (default: `lingo` on PATH)")
    p.add_argument("--address", help="a Ray cluster's address (default: start a local cluster)")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local cluster (default: all)")
    args = p.parse_args(own)
    ran = sweep(args.out, sweep_args, lingo=args.lingo, address=args.address, num_cpus=args.num_cpus)
    print(f"ran {ran} unit(s) on Ray into {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
