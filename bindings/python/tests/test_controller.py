"""Controllers from Python: calls, batches, pickling into worker processes,
and every error path as a Python exception (never a crash)."""

import json
import multiprocessing
import os
import pathlib
import pickle
import subprocess
import sys

import numpy as np
import pytest

import lingo
from conftest import REPO, read

PICK = read("examples/controllers/pick_and_place.rhai")


def random_states(n, seed=0):
    rng = np.random.default_rng(seed)
    return dict(
        gripper_position=rng.uniform(-0.2, 0.2, (n, 3)),
        gripper_finger_distance=rng.uniform(0.0, 0.08, n),
        object_position=rng.uniform(-0.2, 0.2, (n, 3)),
        target_position=rng.uniform(-0.2, 0.2, (n, 3)),
    )


def row(states, i):
    return {k: v[i] for k, v in states.items()}


def test_a_call_takes_keywords_or_a_dict_and_returns_an_array():
    c = lingo.Controller(PICK, "panda-pick-and-place")
    state = row(random_states(1), 0)
    a = c(**state)
    b = c(state)
    assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (4,)
    np.testing.assert_array_equal(a, b)
    # Plain lists and Python floats do as well as arrays.
    np.testing.assert_array_equal(a, c({k: (v.tolist() if v.ndim else float(v)) for k, v in state.items()}))
    assert c.required_inputs == ["gripper_position", "gripper_finger_distance", "object_position", "target_position"]


def test_a_raw_llm_answer_in_markdown_is_accepted():
    answer = "Here is a controller:\n\n```rhai\n" + PICK + "```\nIt picks the cube up.\n"
    assert lingo.check(answer, "panda-pick-and-place").ok
    c = lingo.Controller(answer, "panda-pick-and-place")
    assert c.output_width == 4


def test_act_batch_equals_single_calls():
    c = lingo.Controller(PICK, "panda-pick-and-place")
    n = 3000
    states = random_states(n, seed=1)
    batch = c.act_batch(states)
    assert batch.shape == (n, 4)
    singles = np.stack([c(row(states, i)) for i in range(n)])
    np.testing.assert_array_equal(batch, singles)
    # The flat layout gives the same.
    flat = np.concatenate([np.atleast_2d(states[name].T).T for name in c.inputs if name in states], axis=1)
    if flat.shape[1] == c.input_width:
        np.testing.assert_array_equal(c.act_batch(flat), batch)


def _actions(controller, states):
    return controller.act_batch(states)


def _one(args):
    controller, state = args
    return controller(state)


def test_a_pickled_controller_acts_the_same_in_worker_processes():
    c = lingo.Controller(PICK, "panda-pick-and-place")
    states = random_states(200, seed=2)
    expected = np.stack([c(row(states, i)) for i in range(200)])
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(2) as pool:
        got = pool.map(_one, [(c, row(states, i)) for i in range(200)])
        batches = pool.starmap(_actions, [(c, states)] * 2)
    np.testing.assert_array_equal(np.stack(got), expected)
    for b in batches:
        np.testing.assert_array_equal(b, expected)
    assert pickle.loads(pickle.dumps(c)).source == PICK
    toml_schema = lingo.Schema.from_toml(lingo.Schema.bundled("panda-reach").to_toml())
    reach = lingo.Controller(read("examples/controllers/reach.rhai"), toml_schema)
    assert pickle.loads(pickle.dumps(reach)).schema == toml_schema


def lingo_cli():
    for candidate in (os.environ.get("LINGO_BIN"), REPO / "target/debug/lingo", REPO / "target/release/lingo"):
        if candidate and pathlib.Path(candidate).exists():
            return str(candidate)
    raise AssertionError("no lingo binary: build one with `cargo build` (or set LINGO_BIN)")


BAD_PROGRAMS = {
    "python_none": "fn controller(gripper_position) { None }",
    "missing_semicolon": "fn controller(gripper_position) {\n    let d = gripper_position\n    d\n}",
    "unknown_input": "fn controller(hand_position) { hand_position }",
    "wrong_output": "fn controller(gripper_position) { 1.0 }",
    "unbounded_loop": "fn controller(gripper_position) { let x = 0.0; while true { x += 1.0; } gripper_position }",
    "recursion": "fn f(x) { f(x) }\nfn controller(gripper_position) { f(gripper_position) }",
    "python": "def controller(gripper_position):\n    return gripper_position * 2\n",
}


@pytest.mark.parametrize("name", sorted(BAD_PROGRAMS))
def test_invalid_programs_raise_check_error_with_the_clis_codes(name, tmp_path):
    source = BAD_PROGRAMS[name]
    path = tmp_path / f"{name}.rhai"
    path.write_text(source)
    cli = subprocess.run([lingo_cli(), "check", str(path), "--schema", "panda-reach", "--format", "json"],
                         capture_output=True, text=True)
    cli_codes = [d["code"] for d in json.loads(cli.stdout)["diagnostics"] if d["severity"] == "error"]
    assert cli_codes, cli.stdout
    with pytest.raises(lingo.CheckError) as e:
        lingo.Controller(source, "panda-reach")
    assert e.value.error_codes == cli_codes
    assert [d.code for d in e.value.diagnostics if d.is_error] == cli_codes
    assert e.value.rendered == lingo.check(source, "panda-reach").render()
    first = e.value.diagnostics[0]
    assert first.line >= 1 and first.column >= 1 and first.message


def test_runtime_errors_are_act_errors():
    reach = lingo.Controller(read("examples/controllers/reach.rhai"), "panda-reach")
    with pytest.raises(lingo.ActError, match="missing input") as e:
        reach(gripper_position=[0, 0, 0])
    assert e.value.kind == "missing_input"
    with pytest.raises(lingo.ActError) as e:
        reach(gripper_position=[0, 0], target_position=[0, 0, 0])
    assert e.value.kind == "width"
    with pytest.raises(lingo.ActError) as e:
        reach(gripper_position=[0, 0, 0], target_position=[0, 0, 0], tool="hammer")
    assert e.value.kind == "unknown_input"
    nan = lingo.Controller("fn controller(gripper_position) { sqrt(gripper_position - [1.0, 1.0, 1.0]) }", "panda-reach")
    with pytest.raises(lingo.ActError, match="not finite") as e:
        nan(gripper_position=[0, 0, 0])
    assert e.value.kind == "non_finite"
    with pytest.raises(lingo.ActError, match="state 1") as e:
        nan.act_batch(gripper_position=np.array([[2.0, 2, 2], [0, 0, 0]]))
    assert e.value.kind == "non_finite"
    with pytest.raises(lingo.ActError):
        reach.act_batch(gripper_position=np.zeros((3, 3)), target_position=np.zeros((2, 3)))
    with pytest.raises(lingo.ActError):
        reach.act_flat(np.zeros(4))
    with pytest.raises(lingo.SchemaError, match="panda-reach"):
        lingo.Controller("fn controller() { 0.0 }", "no-such-robot")
    with pytest.raises(lingo.ActError) as e:
        lingo.Controller("fn controller(gripper_position) { gripper_position }", "manipulator-reward")
    assert e.value.kind == "kind"
    # None, text and arrays of the wrong shape are refused, not made NaN
    # or flattened.
    for bad in (None, "0.1", "abc", np.zeros((1, 3)), [[0.0, 0.0, 0.0]]):
        with pytest.raises(lingo.ActError) as e:
            reach(gripper_position=bad, target_position=[0, 0, 0])
        assert e.value.kind == "width" and "gripper_position" in str(e.value)
    # Numbers of any numeric type and layout are taken.
    for good in (np.zeros(6)[::2], np.zeros(3, dtype=np.int32), np.zeros(3, dtype=np.float32), (0, 0, 0)):
        np.testing.assert_array_equal(reach(gripper_position=good, target_position=[0.01, 0, 0]), [0.01, 0, 0])
    # Every lingo error is a LingoError.
    assert issubclass(lingo.CheckError, lingo.LingoError) and issubclass(lingo.ActError, lingo.LingoError)


def test_garbage_never_crashes_the_interpreter():
    # In a child interpreter, so a crash would fail this test rather than
    # end the run.
    script = r"""
import numpy as np, lingo
reach = lingo.Controller(open("examples/controllers/reach.rhai").read(), "panda-reach")
values = [None, "x", b"\xff", [], [1], [1, 2, 3, 4], np.zeros((2, 3)), np.array(["a", "b", "c"]),
          np.zeros(3, dtype=np.int64), np.full(3, np.nan), object(), {1: 2}, 1e308, -0.0, True]
raised = 0
for a in values:
    for b in values:
        try:
            reach(gripper_position=a, target_position=b)
        except (lingo.LingoError, TypeError, ValueError):
            raised += 1
for text in ["", "\x00", "fn", "fn controller(", "}" * 10000, "fn controller(gripper_position) {" * 500, "\ud800"[:0] + "é" * 70000]:
    try:
        lingo.Controller(text, "panda-reach")
    except lingo.LingoError:
        raised += 1
for schema in [None, 3, "", "x" * 10000]:
    try:
        lingo.check("fn controller() { 0.0 }", schema)
    except (lingo.LingoError, TypeError):
        raised += 1
print("raised", raised)
"""
    done = subprocess.run([sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert int(done.stdout.split()[-1]) > 200


def test_schemas_give_their_toml_markdown_and_grammars():
    s = lingo.Schema.bundled("panda-reach")
    assert s.name == "panda-reach" and s.kind == "controller"
    again = lingo.Schema.from_toml(s.to_toml())
    assert again == s
    assert "gripper_position" in s.to_markdown()
    assert "start" in s.grammar("lark") and "root" in s.grammar("gbnf")
    with pytest.raises(ValueError):
        s.grammar("ebnf")
    with pytest.raises(lingo.SchemaError):
        lingo.Schema.from_toml("kind = 'spaceship'")
    assert "manipulator-reward" in lingo.Schema.names()


def test_fix_applies_the_machine_fixes():
    fixed = lingo.fix("fn controller(gripper_position) {\n    let d = gripper_position\n    None\n}", "panda-reach")
    assert fixed.applied == 2
    assert fixed.text == "fn controller(gripper_position) {\n    let d = gripper_position;\n    ()\n}"
    # What no machine can fix (the output is `()`, not a vec3) is left,
    # with its diagnostic.
    assert fixed.check.error_codes == ["E0206"]


def test_reward_programs_give_their_plans_as_plain_data():
    r = lingo.RewardProgram(read("examples/rewards/manipulator_lift_apple.rhai"), "manipulator-reward")
    plans = r.plans()
    assert [p["duration"] for p in plans] == [2.0, 4.0]
    functions = [t["function"] for t in plans[1]["terms"]]
    assert "set_obj_z_position_reward" in functions
    lift = next(t for t in plans[1]["terms"] if t["function"] == "set_obj_z_position_reward")
    assert lift["args"]["name_obj"] == "apple" and lift["args"]["z_height"] == 0.5
    assert pickle.loads(pickle.dumps(r)).plans() == plans
    with pytest.raises(lingo.CheckError):
        lingo.RewardProgram("execute_plan(1000);", "manipulator-reward")


def test_help_is_useful():
    assert "act_batch" in lingo.Controller.__doc__
    assert lingo.Controller.act_batch.__doc__
    assert lingo.check.__doc__ and lingo.RewardProgram.plans.__doc__


def test_the_docstring_examples_run(monkeypatch):
    import doctest

    monkeypatch.chdir(REPO)
    attempted = 0
    for obj in [lingo, lingo.envs, lingo.Controller, lingo.PandaPolicy, lingo.RewardProgram, lingo.Schema,
                lingo.check, lingo.fix]:
        runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
        for test in doctest.DocTestFinder(recurse=False).find(obj, globs={"lingo": lingo}):
            runner.run(test)
        result = runner.summarize(verbose=False)
        assert result.failed == 0, f"{obj!r}: {result}"
        assert result.attempted > 0, f"{obj!r} has no example"
        attempted += result.attempted
    assert attempted >= 15
