"""The public Python API (``egoagent/__init__.py``): the quick start runs as written, ``egoagent.make`` makes an
environment by id, ``import egoagent`` stays cheap, and bad input is refused before any model loads."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import egoagent
from egoagent.errors import UserError

ROOT = Path(__file__).resolve().parents[2]

# The README's and the docs' quick start, as a user types it.
QUICK_START = """\
import egoagent

config = egoagent.load_config(overrides=["planner.name=fast-downward"])
task = egoagent.make_task("pick_heat_then_place_in_recep:Potato:CounterTop", scene="FloorPlan1", seed=1)
trace = egoagent.run_episode(task, config)
print(trace["result"]["success"], trace["result"]["path_length"])
"""


def _python(code: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT, timeout=300
    )


@pytest.mark.slow
def test_the_quick_start_solves_its_episode(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert len([line for line in QUICK_START.splitlines() if line.strip()]) <= 5
    exec(compile(QUICK_START, "quick_start", "exec"), {})
    success, path_length = capsys.readouterr().out.split()
    assert success == "True" and int(path_length) > 0


def test_make_builds_an_environment_by_id() -> None:
    from egoagent.agent.domain import Environment, Feedback
    from egoagent.sim.env import HouseholdEnv

    env = egoagent.make("alfred")
    assert isinstance(env, Environment) and isinstance(env.unwrapped, HouseholdEnv)
    task = egoagent.make_task("pick_and_place_simple:Apple:CounterTop", scene="FloorPlan1", seed=0)
    obs, fb = env.reset(task)
    assert isinstance(fb, Feedback) and fb.step == 0 and fb.goal_total > 0 and obs.navigable
    with pytest.raises(UserError, match="unknown environment 'atari'") as e:
        egoagent.make("atari")
    assert "alfred, babyai" in str(e.value)
    # the perception mode is checked against what the environment supports
    learned = egoagent.load_config(overrides=["agent.perception=learned"])
    with pytest.raises(UserError, match="environment 'babyai' has no perception mode 'learned'"):
        egoagent.make("babyai", learned)


def test_make_task_reads_every_form_run_accepts(tmp_path: Path) -> None:
    structured = egoagent.make_task(
        "pick_heat_then_place_in_recep:Potato:CounterTop", scene="FloorPlan1", seed=1
    )
    assert isinstance(structured, egoagent.TaskSpec) and structured.floor_plan == "FloorPlan1"
    suite = egoagent.make_task("smoke/3")
    assert suite.task_id and suite.goal
    pddl = egoagent.make_task(structured.goal, scene="FloorPlan1", seed=1)
    assert pddl.goal == structured.goal
    f = tmp_path / "task.json"
    f.write_text(structured.model_dump_json())
    assert egoagent.make_task(str(f)) == structured
    level = egoagent.make_task(
        "BabyAI-GoToObj-v0", seed=2, config=egoagent.load_config(overrides=["env.name=babyai"])
    )
    assert level.level == "BabyAI-GoToObj-v0" and level.seed == 2
    with pytest.raises(UserError, match="a PDDL goal needs --scene"):
        egoagent.make_task(structured.goal)


@pytest.mark.slow
def test_a_description_becomes_a_task_whose_goal_is_the_parsed_one() -> None:
    text = "Put a heated potato on the counter."
    task = egoagent.make_task(text, scene="FloorPlan1", seed=1)
    assert task.description == text and task.task_type == "pick_heat_then_place_in_recep"
    assert "PotatoType" in task.goal and "isHeated" in task.goal


def test_the_api_is_declared_and_documented() -> None:
    assert set(egoagent.__all__) >= {
        "load_config",
        "make_task",
        "run_episode",
        "make",
        "TaskSpec",
        "Trace",
        "Config",
        "UserError",
    }
    for name in egoagent.__all__:
        obj = getattr(egoagent, name)
        assert name == "__version__" or obj.__doc__, name
    packages = sorted(p.parent.name for p in (ROOT / "egoagent").glob("*/__init__.py"))
    doc = egoagent.__doc__ or ""
    assert all(f"{p}/" in doc for p in packages), [p for p in packages if f"{p}/" not in doc]


def test_the_trace_type_names_the_schemas_sections() -> None:
    schema = json.loads((ROOT / "egoagent" / "schemas" / "trace.schema.json").read_text())
    assert set(schema["required"]) <= set(egoagent.Trace.__annotations__)


def test_import_egoagent_loads_nothing_else() -> None:
    r = _python(
        "import sys, egoagent; print(json.dumps(sorted(m for m in sys.modules if m.startswith(('egoagent', 'pydantic', 'numpy', 'torch', 'gymnasium')))))".replace(
            "json.dumps", "__import__('json').dumps"
        )
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == ["egoagent"]


REFUSED = [
    # the input: the scene is checked before the description is read (83 s to refuse it before)
    ["--task", "Glassbottle:Cart:pick_heat_and_cool_then_place_in_recep:sliced", "--scene", "FloorPlan999"],
    # a description the parser would refuse anyway (no object it knows) is refused before the model loads
    ["--task", "[bold]", "--scene", "FloorPlan1"],
    ["--task", "put a mug in the sink", "--planner", "no-such-planner"],
    ["--task", "put a mug in the sink", "--perception", "pixels"],
    ["--task", "put a mug in the sink", "--env", "atari"],
    ["--task", "put a mug in the sink", "--env", "babyai", "--perception", "learned"],
    ["--task", "put a mug in the sink", "--set", "agent.no_such_key=1"],
    ["--task", "put a mug in the sink", "--config", "no/such/config.yaml"],
]


def test_bad_input_is_refused_before_any_model_loads() -> None:
    code = textwrap.dedent(
        f"""
        import contextlib, io, json, sys
        from egoagent.cli import main
        out = []
        for argv in {REFUSED!r}:
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                out.append([main(["run", *argv]), err.getvalue().strip()])
        heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("torch", "transformers")
                       or m.startswith(("egoagent.language.", "unified_planning.engines")))
        print(json.dumps({{"out": out, "heavy": heavy}}))
        """
    )
    r = _python(code)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout.strip().splitlines()[-1])
    for argv, (rc, err) in zip(REFUSED, doc["out"], strict=True):
        assert rc == 2 and err.startswith("error: ") and len(err.splitlines()) == 1, (argv, err)
    assert "unknown scene 'FloorPlan999'" in doc["out"][0][1]
    assert "names no object the vocabulary knows" in doc["out"][1][1]
    light = ("egoagent.language.config", "egoagent.language.precheck", "egoagent.language.vocab")
    assert [m for m in doc["heavy"] if m not in light] == []


def test_babyai_environment_exposes_the_level_under_its_wrappers() -> None:
    pytest.importorskip("minigrid")
    from minigrid.minigrid_env import MiniGridEnv

    env = egoagent.make("babyai")
    assert env.unwrapped is None  # no level before the first reset
    env.reset(
        egoagent.make_task(
            "BabyAI-GoToObj-v0", seed=3, config=egoagent.load_config(overrides=["env.name=babyai"])
        )
    )
    assert isinstance(env.unwrapped, MiniGridEnv)
