"""`lingo sweep` on a Ray cluster started here (head on 127.0.0.1, 2 CPUs):
the driver in lingo.sweep_ray records the same rows as a local sweep, and
resumes the same way."""

import json
import shutil
import subprocess

import pytest

from conftest import REPO
from test_controller import lingo_cli

import lingo.sweep_ray as sweep_ray

SWEEP = ["--programs", "programs", "--seeds", "2", "--seconds", "0.2"]


@pytest.fixture
def programs(tmp_path):
    for task in ("face-sunrise", "touch-apple"):
        (tmp_path / "programs" / task).mkdir(parents=True)
    shutil.copy(REPO / "examples/rewards/quadruped_face_sunrise.rhai", tmp_path / "programs/face-sunrise/a.rhai")
    shutil.copy(REPO / "examples/rewards/manipulator_touch_apple.rhai", tmp_path / "programs/touch-apple/a.rhai")
    (tmp_path / "programs/face-sunrise/b.md").write_text(
        "```python\nreset_reward()\nset_torso_targets(0.3, 0.0, 0.0, None, [0.0, 0.0], 0.0, None)\nexecute_plan(4)\n```\n")
    return tmp_path


def rows(path):
    out = {}
    for line in path.read_text().splitlines():
        r = json.loads(line)
        r.pop("wall_s")
        out[(r["task"], r["program"], r["program_hash"], r["seed"])] = r
    return out


def test_a_ray_sweep_records_what_a_local_sweep_records_and_resumes(programs):
    import ray

    lingo = lingo_cli()
    local = subprocess.run([lingo, "sweep", *SWEEP, "--out", "local.jsonl", "--quiet"], cwd=programs,
                           capture_output=True, text=True)
    assert local.returncode == 0, local.stderr
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, _node_ip_address="127.0.0.1")
    try:
        ran = sweep_ray.sweep("ray.jsonl", SWEEP, lingo=lingo, cwd=str(programs))
        assert ran == 6
        assert rows(programs / "ray.jsonl") == rows(programs / "local.jsonl")
        # Resumes as a local sweep does: nothing to do, then only what a
        # kill lost.
        assert sweep_ray.sweep("ray.jsonl", SWEEP, lingo=lingo, cwd=str(programs)) == 0
        lines = (programs / "ray.jsonl").read_text().splitlines()
        (programs / "ray.jsonl").write_text("\n".join(lines[:4]) + '\n{"task": "face-')
        assert sweep_ray.sweep("ray.jsonl", SWEEP, lingo=lingo, cwd=str(programs)) == 2
        assert rows_skipping_torn(programs / "ray.jsonl") == rows(programs / "local.jsonl")
    finally:
        ray.shutdown()
    with pytest.raises(ValueError, match="--out"):
        sweep_ray.sweep("x.jsonl", [*SWEEP, "--out", "y.jsonl"], lingo=lingo, cwd=str(programs))


def rows_skipping_torn(path):
    out = {}
    for line in path.read_text().splitlines():
        try:
            r = json.loads(line)
        except json.JSONDecodeError:
            continue
        r.pop("wall_s")
        out[(r["task"], r["program"], r["program_hash"], r["seed"])] = r
    return out
