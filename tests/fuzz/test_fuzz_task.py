"""Fuzz `egoagent run --task` with generated goals: PDDL goals, structured goals, suite ids and task JSON files.

PDDL goals are built from the domain's predicates and ALFRED's classes, with unknown names, wrong arities, free
variables, quantifiers, deep nesting and damage; structured goals from the task types and classes with odd
parts; suite ids from the suites and odd numbers; task files from a sampled task, damaged at any depth. Most
episodes stop after one primitive step (the surface is the goal, not the episode); a few run 40 steps, so that
the accepted goals also reach the planner.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from egoagent.evaluation.suites import DERIVED, SUITES
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.pddl import load_domain
from egoagent.sim import vocab
from egoagent.sim.tasks import TASK_TYPES, sample_task

from .harness import fuzz, surface
from .strategies import NASTY, damaged_text, dumps, mutated, nested, text

DOMAIN = load_domain(DEFAULT_DOMAIN)
PREDICATES = sorted(DOMAIN.predicates)
CLASSES = sorted(vocab.PICKUPABLE | vocab.STATIC_RECEPTACLES)[:80]
TYPES = ("obj", "receptacle", "location", "itemtype", "rtype", "object", "nosuchtype")
SCENES = ("FloorPlan1", "FloorPlan1", "FloorPlan201", "FloorPlan301", "FloorPlan999", "floorplan1", "")
TASK = json.loads(sample_task("FloorPlan1", "pick_heat_then_place_in_recep", 0).model_dump_json())

variables = st.sampled_from(("?o", "?r", "?x", "?unbound", "o", "Apple_1"))
constants = st.one_of(st.sampled_from(CLASSES).map(lambda c: f"{c}Type"), st.sampled_from(CLASSES), text)


@st.composite
def atom(draw: st.DrawFn) -> str:
    pred = draw(st.one_of(st.sampled_from(PREDICATES), st.sampled_from(("nosuchpredicate", "and", "="))))
    arity = len(DOMAIN.predicates.get(pred, [])) + draw(st.sampled_from((0, 0, 0, 1, -1)))
    args = [draw(st.one_of(variables, constants)) for _ in range(max(0, arity))]
    return f"({' '.join([pred, *args])})"


def formulas() -> st.SearchStrategy[str]:
    def extend(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        return st.one_of(
            st.lists(inner, max_size=4).map(lambda fs: f"(and {' '.join(fs)})"),
            st.lists(inner, min_size=1, max_size=3).map(lambda fs: f"(or {' '.join(fs)})"),
            inner.map(lambda f: f"(not {f})"),
            st.tuples(variables, st.sampled_from(TYPES), inner).map(
                lambda t: f"(exists ({t[0]} - {t[1]}) {t[2]})"
            ),
            st.tuples(variables, st.sampled_from(TYPES), inner).map(
                lambda t: f"(forall ({t[0]} - {t[1]}) {t[2]})"
            ),
        )

    return st.recursive(atom(), extend, max_leaves=6)


@st.composite
def pddl_goal(draw: st.DrawFn) -> str:
    base = draw(
        st.sampled_from((TASK["goal"], "(exists (?o - obj) (and (objectType ?o AppleType) (isCooled ?o)))"))
    )
    how = draw(st.sampled_from(("generated", "generated", "generated", "damaged", "deep", "real")))
    if how == "generated":
        return draw(formulas())
    if how == "damaged":
        out = draw(damaged_text(base))
        return out.decode(errors="replace") if isinstance(out, bytes) else out
    if how == "deep":
        return nested("(and ", ")", draw(st.sampled_from((50, 500, 50_000))), "(isCooled ?o)")
    return base


structured = st.builds(
    lambda parts: ":".join(parts),
    st.lists(
        st.one_of(
            st.sampled_from(TASK_TYPES), st.sampled_from(CLASSES), st.sampled_from(("sliced", "", "1"))
        ),
        min_size=1,
        max_size=5,
    ),
).map(lambda s: s if ":" in s else s + ":Apple")
suite_ids = st.builds(
    "{}/{}".format,
    st.one_of(
        st.sampled_from((*SUITES, *DERIVED)), st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1)
    ),
    st.one_of(st.integers(0, 900).map(str), st.sampled_from(("1000000", "9" * 30, "9" * 5000, "007"))),
)


@st.composite
def task_file(draw: st.DrawFn) -> str | bytes:
    how = draw(st.sampled_from(("mutated", "mutated", "mutated", "damaged", "real", "known")))
    if how == "mutated":
        # The placement ("world") is left whole: TaskSpec does not check it, and the simulator trusts it (a missing
        # id raises KeyError in World, a parent cycle would loop in World.anchor). Reported to the sim's owner.
        doc = draw(mutated({k: v for k, v in TASK.items() if k != "world"}))
        if isinstance(doc, dict) and draw(st.integers(0, 9)) > 0:
            doc["world"] = copy.deepcopy(TASK["world"])
        return dumps(doc, draw)
    if how == "damaged":  # the text around the placement, which stays whole (see above)
        out = draw(damaged_text(json.dumps({k: v for k, v in TASK.items() if k != "world"})))
        try:
            doc = json.loads(out)
        except ValueError:
            return out
        return json.dumps({**doc, "world": TASK["world"]}) if isinstance(doc, dict) else out
    if how == "real":
        return json.dumps(TASK)
    return draw(st.sampled_from(("", "{}", "[]", "null", '{"task_id": 1}', "{" * 100_000)))


@st.composite
def tasks(draw: st.DrawFn) -> tuple[str, str | bytes | None, str | None]:
    """``(--task text, a task file's contents or None, --scene or None)``."""
    kind = draw(st.sampled_from(("pddl", "pddl", "structured", "structured", "suite", "file", "file", "odd")))
    scene = (
        draw(st.one_of(st.none(), st.sampled_from(SCENES), text))
        if kind != "pddl" or draw(st.booleans())
        else None
    )
    if kind == "pddl":
        return draw(pddl_goal()), None, draw(st.one_of(st.sampled_from(SCENES), st.none(), text))
    if kind == "structured":
        return draw(structured), None, scene
    if kind == "suite":
        return draw(suite_ids), None, scene
    if kind == "file":
        name = draw(st.sampled_from(("task.json", "missing.json", "dir.json")))
        return name, draw(task_file()), scene
    return draw(st.sampled_from(("", " ", "(", ":", "/", "/1", ".json", *NASTY))), None, scene


def test_task_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with surface("task", capsys, tmp_path) as s:

        @fuzz()
        @given(task=tasks(), seed=st.sampled_from(("0", "1", "-1", "99999999999")), long=st.integers(0, 49))
        def one(task: tuple[str, str | bytes | None, str | None], seed: str, long: int) -> None:
            s.fresh_inputs()
            goal, contents, scene = task
            if contents is not None:
                s.write("task.json", contents)
                (s.inputs / "dir.json").mkdir()
                goal = str(s.inputs / goal)
            argv = ["run", "--task", goal, "--seed", seed, "--trace", str(s.inputs / "trace.json")]
            argv += ["--scene", scene] if scene is not None else []
            # one in fifty runs 40 steps with short cut-offs, so that accepted goals reach the planner
            steps = "40" if long == 0 else "1"
            argv += [
                "--max-steps",
                steps,
                "--set",
                "planner.timeout_s=3",
                "--set",
                "agent.episode_timeout_s=20",
            ]
            r = s.call(argv, codes=(0, 1, 2), leaves=("trace.json", "dir.json"))
            if r.code in (0, 1):
                doc: dict[str, Any] = json.loads((s.inputs / "trace.json").read_text())
                assert doc["result"]["path_length"] <= int(steps)

        one()
