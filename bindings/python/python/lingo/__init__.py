"""lingo: robot controllers and reward programs written by large language
models (or people) in a typed, sandboxed subset of Rhai — checked against the
interface of the robot they drive, compiled into native closures, and run at
every step of a simulation.

The package is the Rust runtime behind a Python face:

- ``check(source, schema)`` and ``fix(source, schema)`` do what ``lingo
  check`` and ``lingo fix`` do, with the diagnostics as objects;
- ``Schema`` is the interface a program is checked against (bundled by name,
  or from TOML), with its Markdown and its grammar for constrained decoding;
- ``Controller`` compiles a controller once and calls it each step (a
  numpy array out), or over a batch of states on Rust threads;
- ``RewardProgram`` runs a reward program into its plans, as plain data;
- ``PandaPolicy`` drives panda_gym's dict observations with a ``panda-*``
  controller;
- ``lingo.envs`` registers the five Panda tasks on rapier as Gymnasium envs,
  ``lingo/PandaReach-v3`` … ``lingo/PandaStack-v3``.

>>> import lingo
>>> c = lingo.Controller(
...     "fn controller(gripper_position, target_position) {"
...     "  clip(target_position - gripper_position, -0.05, 0.05) }",
...     "panda-reach")
>>> c(gripper_position=[0, 0, 0.1], target_position=[0.1, 0, 0.1])
array([0.05, 0.  , 0.  ])
"""

from ._lingo import (
    ActError,
    CheckError,
    CheckResult,
    Controller,
    Diagnostic,
    FixResult,
    LingoError,
    PandaPolicy,
    RewardProgram,
    Schema,
    SchemaError,
    __version__,
    check,
    fix,
)
from . import envs

__all__ = [
    "ActError",
    "CheckError",
    "CheckResult",
    "Controller",
    "Diagnostic",
    "FixResult",
    "LingoError",
    "PandaPolicy",
    "RewardProgram",
    "Schema",
    "SchemaError",
    "__version__",
    "check",
    "envs",
    "fix",
]
