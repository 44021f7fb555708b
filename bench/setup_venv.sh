#!/usr/bin/env bash
# Creates bench/.venv with panda-gym 3 (PyBullet) and mujoco 3.17.0 (the
# version mujoco-rs binds) for the comparison scripts. Nothing is installed
# system-wide.
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/pip install --quiet "panda-gym==3.0.7" "mujoco==3.17.0"
.venv/bin/python -c "import panda_gym, pybullet, mujoco" 2>/dev/null
echo "bench/.venv ready: panda-gym $(.venv/bin/python -c 'import importlib.metadata as m; print(m.version("panda-gym"))')"
