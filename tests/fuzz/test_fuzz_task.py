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

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-a")

DOMAIN = load_domain(DEFAULT_DOMAIN)
PREDICATES = sorted(DOMAIN.predicates)
CLASSES = sorted(vocab.PICKUPABLE | vocab.STATIC_RECEPTACLES)[:80]
TYPES = ("obj", "receptacle", "location", "itemtype", "rtype", "object", "nosuchtype")
SCENES = ("FloorPlan1", "FloorPlan1", "FloorPlan201", "FloorPlan301", "FloorPlan999", "floorplan1", "")
TASK = json.loads(sample_task("FloorPlan1", "pick_heat_then_place_in_recep", 0).model_dump_json())

variables = st.sampled_from(("?o", "?r", "?x", "?unbound", "o", "Apple_1"))
constants = st.one_of(st.sampled_from(CLASSES).map(lambda c: f"{c}Type"), st.sampled_from(CLASSES), text)


# Strategies are built once, at import: one built inside a draw is validated again on every input.
_PREDICATE = st.one_of(st.sampled_from(PREDICATES), st.sampled_from(("nosuchpredicate", "and", "=")))
_ARITY_OFF = st.sampled_from((0, 0, 0, 1, -1))
_TERM = st.one_of(variables, constants)


@st.composite
def atom(draw: st.DrawFn) -> str:
    pred = draw(_PREDICATE)
    arity = len(DOMAIN.predicates.get(pred, [])) + draw(_ARITY_OFF)
    args = [draw(_TERM) for _ in range(max(0, arity))]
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


FORMULAS = formulas()
GOALS = (TASK["goal"], "(exists (?o - obj) (and (objectType ?o AppleType) (isCooled ?o)))")
_GOAL_INDEX = st.integers(0, len(GOALS) - 1)
_DAMAGED_GOALS = [damaged_text(g) for g in GOALS]
_GOAL_HOW = st.sampled_from(("generated", "generated", "generated", "damaged", "deep", "real"))
_GOAL_DEPTHS = st.sampled_from((50, 500, 50_000))


@st.composite
def pddl_goal(draw: st.DrawFn) -> str:
    i = draw(_GOAL_INDEX)
    how = draw(_GOAL_HOW)
    if how == "generated":
        return draw(FORMULAS)
    if how == "damaged":
        out = draw(_DAMAGED_GOALS[i])
        return out.decode(errors="replace") if isinstance(out, bytes) else out
    if how == "deep":
        return nested("(and ", ")", draw(_GOAL_DEPTHS), "(isCooled ?o)")
    return GOALS[i]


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


_ROUNDS = st.integers(1, 3)
_PLACE_HOW = st.sampled_from(("parent", "parent", "cycle", "class", "held", "fixture", "lists"))
_PARENT = st.one_of(
    st.sampled_from(OBJECT_IDS),
    st.tuples(st.sampled_from(RECEPTACLE_IDS), st.sampled_from(("", "x", "|"))).map("".join),
    st.none(),
    text,
    json_values,
)
_RING = st.lists(st.integers(0, len(OBJECT_IDS) - 1), min_size=1, max_size=4, unique=True)
_CLASS = st.one_of(st.sampled_from(CLASSES), text, json_values)
_HELD = st.one_of(st.sampled_from(OBJECT_IDS), text, json_values)
_FIXTURE_KEY = st.sampled_from(("host", "class", "id"))
_FIXTURE_VALUE = st.one_of(st.sampled_from(RECEPTACLE_IDS), text, json_values)
_WORLD_KEY = st.sampled_from(("open", "toggled", "objects", "fixtures"))
_WORLD_VALUE = st.one_of(st.lists(st.sampled_from(OBJECT_IDS + RECEPTACLE_IDS), max_size=3), json_values)


@st.composite
def damaged_placement(draw: st.DrawFn) -> dict[str, Any]:
    """The sampled task's placement with its links broken: parents that name nothing, parent cycles (an object
    its own parent, or a ring of objects), an unknown or misspelt class, a held object that is also placed."""
    world = copy.deepcopy(TASK["world"])
    objs = world["objects"]
    for _ in range(draw(_ROUNDS)):
        how = draw(_PLACE_HOW)
        i = draw(st.integers(0, len(objs) - 1))
        if how == "parent":
            objs[i]["parent"] = draw(_PARENT)
        elif how == "cycle":
            ring = draw(_RING)
            for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
                objs[a]["parent"] = objs[b]["id"]
        elif how == "class":
            objs[i]["class"] = draw(_CLASS)
        elif how == "held":
            world["held"] = draw(_HELD)
        elif how == "fixture":
            fixtures = world["fixtures"]  # a list of objects unless an earlier round replaced it ("lists")
            if isinstance(fixtures, list) and fixtures and isinstance(fixtures[0], dict):
                fixtures[0][draw(_FIXTURE_KEY)] = draw(_FIXTURE_VALUE)
        else:
            world[draw(_WORLD_KEY)] = draw(_WORLD_VALUE)
    return world


_FILE_HOW = st.sampled_from(("mutated", "mutated", "placement", "placement", "damaged", "real", "known"))
_MUTATED_TASK = mutated(TASK)
_PLACEMENT = damaged_placement()
_DAMAGED_TASK = damaged_text(json.dumps(TASK))
_KNOWN_FILES = st.sampled_from(("", "{}", "[]", "null", '{"task_id": 1}', "{" * 100_000))


@st.composite
def task_file(draw: st.DrawFn) -> str | bytes:
    how = draw(_FILE_HOW)
    if how == "mutated":  # any field at any depth, the placement ("world") included
        return dumps(draw(_MUTATED_TASK), draw)
    if how == "placement":  # the rest whole, so that the placement is what is read
        return json.dumps({**TASK, "world": draw(_PLACEMENT)})
    if how == "damaged":
        return draw(_DAMAGED_TASK)
    if how == "real":
        return json.dumps(TASK)
    return draw(_KNOWN_FILES)


_TASK_KIND = st.sampled_from(("pddl", "pddl", "structured", "structured", "suite", "file", "file", "odd"))
_SCENE = st.one_of(st.none(), st.sampled_from(SCENES), text)
_BOOL = st.booleans()
_PDDL_GOAL = pddl_goal()
_FILE_NAME = st.sampled_from(("task.json", "task.json", "missing.json", "dir.json", "x" * 300 + ".json"))
_TASK_FILE = task_file()
_ODD = st.sampled_from(("", " ", "(", ":", "/", "/1", ".json", *NASTY))


@st.composite
def tasks(draw: st.DrawFn) -> tuple[str, str | bytes | None, str | None]:
    """``(--task text, a task file's contents or None, --scene or None)``."""
    kind = draw(_TASK_KIND)
    scene = draw(_SCENE) if kind != "pddl" or draw(_BOOL) else None
    if kind == "pddl":
        return draw(_PDDL_GOAL), None, draw(_SCENE)
    if kind == "structured":
        return draw(structured), None, scene
    if kind == "suite":
        return draw(suite_ids), None, scene
    if kind == "file":
        return draw(_FILE_NAME), draw(_TASK_FILE), scene
    return draw(_ODD), None, scene


def _warm_language_model() -> None:
    """Load the language model and read one description before the bounded calls: the first description a process
    reads costs about 12 s of CPU (the encoder, then its first parse), a cost of the process, not of the input,
    which on a loaded machine alone took the 30 s bound. Bad input is refused before the model loads
    (``egoagent.tasks``; tests/core/test_api.py checks it)."""
    from egoagent.config import load_config
    from egoagent.language.parser import load_parser

    load_parser(load_config().language).parse("put a clean mug in the coffee machine")


def test_task_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    _warm_language_model()
    with surface("task", capsys, tmp_path) as s:

        @fuzz()
        @given(task=tasks(), seed=st.sampled_from(("0", "1", "-1", "99999999999")), long=st.integers(0, 49))
        def one(task: tuple[str, str | bytes | None, str | None], seed: str, long: int) -> None:
            s.fresh_inputs()
            goal, contents, scene = task
            if contents is not None:
                s.write("task.json", contents)
                s.fixture("dir.json", None)
                goal = str(s.inputs / goal)
            argv = ["run", "--task", goal, "--seed", seed, "--trace", str(s.inputs / "trace.json")]
            argv += ["--scene", scene] if scene is not None else []
            # one in fifty runs 40 steps with short cut-offs, so that accepted goals reach the planner (a planner
            # call here takes about 0.03 s; the cut-offs bound the few that would search for long)
            steps = "40" if long == 0 else "1"
            argv += [
                "--max-steps",
                steps,
                "--set",
                "planner.timeout_s=1",
                "--set",
                "agent.episode_timeout_s=5",
            ]
            r = s.call(argv, codes=(0, 1, 2), leaves=("trace.json",))
            if r.code in (0, 1):
                doc: dict[str, Any] = json.loads((s.inputs / "trace.json").read_text())
                assert doc["result"]["path_length"] <= int(steps)

        one()
