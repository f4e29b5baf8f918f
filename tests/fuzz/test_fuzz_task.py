"""Fuzz `egoagent run --task` with generated goals: PDDL goals, structured goals, suite ids and task JSON files.

PDDL goals are built from the domain's predicates and ALFRED's classes, with unknown names, wrong arities, free
variables, quantifiers, deep nesting and damage; structured goals from the task types and classes with odd
parts; suite ids from the suites and odd numbers; task files from a sampled task, damaged at any depth, its
placement too (parents that name nothing, parent cycles, unknown classes, wrong types). Most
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
from .strategies import NASTY, damaged_text, dumps, json_values, mutated, nested, text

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


OBJECT_IDS = [o["id"] for o in TASK["world"]["objects"]]
RECEPTACLE_IDS = sorted({o["parent"] for o in TASK["world"]["objects"] if o["parent"] not in OBJECT_IDS})


@st.composite
def damaged_placement(draw: st.DrawFn) -> dict[str, Any]:
    """The sampled task's placement with its links broken: parents that name nothing, parent cycles (an object
    its own parent, or a ring of objects), an unknown or misspelt class, a held object that is also placed."""
    world = copy.deepcopy(TASK["world"])
    objs = world["objects"]
    for _ in range(draw(st.integers(1, 3))):
        how = draw(st.sampled_from(("parent", "parent", "cycle", "class", "held", "fixture", "lists")))
        i = draw(st.integers(0, len(objs) - 1))
        if how == "parent":
            objs[i]["parent"] = draw(
                st.one_of(
                    st.sampled_from(OBJECT_IDS),
                    st.tuples(st.sampled_from(RECEPTACLE_IDS), st.sampled_from(("", "x", "|"))).map("".join),
                    st.none(),
                    text,
                    json_values,
                )
            )
        elif how == "cycle":
            ring = draw(st.lists(st.integers(0, len(objs) - 1), min_size=1, max_size=4, unique=True))
            for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
                objs[a]["parent"] = objs[b]["id"]
        elif how == "class":
            objs[i]["class"] = draw(st.one_of(st.sampled_from(CLASSES), text, json_values))
        elif how == "held":
            world["held"] = draw(st.one_of(st.sampled_from(OBJECT_IDS), text, json_values))
        elif how == "fixture":
            fixtures = world["fixtures"]  # a list of objects unless an earlier round replaced it ("lists")
            if isinstance(fixtures, list) and fixtures and isinstance(fixtures[0], dict):
                fixtures[0][draw(st.sampled_from(("host", "class", "id")))] = draw(
                    st.one_of(st.sampled_from(RECEPTACLE_IDS), text, json_values)
                )
        else:
            world[draw(st.sampled_from(("open", "toggled", "objects", "fixtures")))] = draw(
                st.one_of(st.lists(st.sampled_from(OBJECT_IDS + RECEPTACLE_IDS), max_size=3), json_values)
            )
    return world


@st.composite
def task_file(draw: st.DrawFn) -> str | bytes:
    how = draw(st.sampled_from(("mutated", "mutated", "placement", "placement", "damaged", "real", "known")))
    if how == "mutated":  # any field at any depth, the placement ("world") included
        return dumps(draw(mutated(TASK)), draw)
    if how == "placement":  # the rest whole, so that the placement is what is read
        return json.dumps({**TASK, "world": draw(damaged_placement())})
    if how == "damaged":
        return draw(damaged_text(json.dumps(TASK)))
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
