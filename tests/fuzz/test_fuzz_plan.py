"""Fuzz `egoagent plan DOMAIN PROBLEM` with generated PDDL: the real planners behind it, in the planner server.

Real domains and problems, then damaged: truncated, brackets unbalanced, tokens swapped, deeply nested goals, huge
object lists and names, unknown requirements, unicode and binary. The planner is mostly Fast Downward (the
default), sometimes pyperplan or blind search; the timeout is sometimes odd too.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from egoagent.planning import client
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.pddl import load_domain
from egoagent.planning.write import write_pddl
from tests.planning.conftest import DATA, skill_problem

from .harness import fuzz, surface
from .strategies import damaged_text, nested, text

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-a")

ALFRED = DEFAULT_DOMAIN.read_text()
GRIPPER = (DATA / "gripper_rooms.pddl").read_text()
GRIPPER_PROBLEM = """(define (problem rooms) (:domain gripper-rooms)
  (:objects room_a room_b - room ball_1 - ball)
  (:init (at-robby room_a) (connected room_a room_b) (at ball_1 room_a))
  (:goal (and (at ball_1 room_b))))
"""


def _problems() -> list[str]:
    dom = load_domain(DEFAULT_DOMAIN)
    out = []
    for name in ("move", "putObject", "heatObject", "openObject", "sliceObject"):
        spec, _ = skill_problem(name)
        out.append(write_pddl(dom, spec.name, spec.objects, spec.init, spec.goal, with_domain=False)[1])
    return out


PROBLEMS = _problems()
TOKEN = re.compile(r"\(|\)|[^\s()]+")
KEYWORDS = (
    ":requirements",
    ":types",
    ":objects",
    ":init",
    ":goal",
    ":action",
    ":parameters",
    ":precondition",
)
KEYWORDS += (
    ":effect",
    "and",
    "or",
    "not",
    "forall",
    "exists",
    "when",
    "=",
    "-",
    "?x",
    "object",
    "either",
    "define",
)
REQUIREMENTS = (
    ":strips",
    ":typing",
    ":adl",
    ":fluents",
    ":durative-actions",
    ":numeric-fluents",
    ":foo",
    ":x",
)


# Strategies are built once, at import: one built inside a draw is validated again on every input.
_ONE_TO_FOUR = st.integers(1, 4)
_SWAP_HOW = st.sampled_from(("keyword", "other", "text", "drop", "dup"))
_KEYWORD = st.sampled_from(KEYWORDS)
_DEPTHS = st.sampled_from((3, 100, 1_000, 20_000, 200_000))
_OPS = st.sampled_from(("(and ", "(not ", "(or ", "(", "(exists (?x - location) "))
_HUGE_HOW = st.sampled_from(("objects", "places", "name"))
_COUNTS = st.sampled_from((200, 2_000, 20_000))
_KINDS = st.sampled_from(("obj", "receptacle", "itemtype"))
_EVERY = st.sampled_from((7, 13))
_NAME_LENGTHS = st.sampled_from((1_000, 100_000))
_REQUIREMENTS = st.lists(st.sampled_from(REQUIREMENTS), min_size=1, max_size=4)
_NAME = st.text(min_size=1, max_size=12).filter(lambda s: s.strip())
_TENTH = st.integers(0, 9)
_PROBLEM = st.sampled_from(PROBLEMS)
_WHICH = st.sampled_from(("problem", "problem", "problem", "domain", "both"))


@functools.cache
def _tokens(base: str) -> tuple[str, ...]:
    return tuple(TOKEN.findall(base))


@st.composite
def token_swap(draw: st.DrawFn, base: str) -> str:
    tokens = list(_tokens(base))
    for _ in range(draw(_ONE_TO_FOUR)):
        i = draw(st.integers(0, len(tokens) - 1))
        how = draw(_SWAP_HOW)
        if how == "keyword":
            tokens[i] = draw(_KEYWORD)
        elif how == "other":
            tokens[i] = tokens[draw(st.integers(0, len(tokens) - 1))]
        elif how == "text":
            tokens[i] = draw(text) or "x"
        elif how == "drop":
            tokens[i] = ""
        else:
            tokens[i] = tokens[i] + " " + tokens[i]
    return " ".join(tokens)


@st.composite
def deep_goal(draw: st.DrawFn, base: str) -> str:
    depth = draw(_DEPTHS)
    op = draw(_OPS)
    goal = nested(op, ")", depth, "(atLocation loc_1)")
    return re.sub(r"\(:goal .*\)\s*\)\s*$", lambda m: f"(:goal {goal}))", base, flags=re.S)


@st.composite
def huge(draw: st.DrawFn, base: str) -> str:
    """Big inputs, sized so that each costs the planner little: thousands of objects (pruned before planning),
    a floor plan of 100 places, or one name of 100,000 characters. (Thousands of places cost the search seconds
    each: a timeout, which the odd ``--timeout`` values reach at no cost.)"""
    how = draw(_HUGE_HOW)
    if how == "objects":
        n = draw(_COUNTS)
        objs = " ".join(f"thing_x{i}" for i in range(n))
        kind = draw(_KINDS)
        return base.replace("(:objects", f"(:objects {objs} - {kind}", 1)
    if how == "places":
        objs = " ".join(f"loc_x{i}" for i in range(100))
        facts = " ".join(f"(atLocation loc_x{i})" for i in range(0, 100, draw(_EVERY)))
        base = base.replace("(:objects", f"(:objects {objs} - location", 1)
        return base.replace("(:init", f"(:init {facts}", 1)
    name = "l" * draw(_NAME_LENGTHS)
    return base.replace("loc_1", name)


@st.composite
def requirements(draw: st.DrawFn, base: str) -> str:
    reqs = " ".join(draw(_REQUIREMENTS))
    out = re.sub(r"\(:requirements[^)]*\)", f"(:requirements {reqs})", base, count=1)
    return out if out != base else base.replace("(:domain", f"(:requirements {reqs}) (:domain", 1)


@st.composite
def unicode_names(draw: st.DrawFn, base: str) -> str:
    return base.replace("loc_1", draw(_NAME))


@functools.cache  # one strategy per base text (there are seven)
def damage(base: str) -> st.SearchStrategy[str | bytes]:
    return st.one_of(
        damaged_text(base),
        token_swap(base),
        deep_goal(base),
        huge(base),
        requirements(base),
        unicode_names(base),
        st.just(base),
    )


@st.composite
def pddl_pair(draw: st.DrawFn) -> tuple[str | bytes, str | bytes]:
    if draw(_TENTH) == 0:
        domain, problem = GRIPPER, GRIPPER_PROBLEM
    else:
        domain, problem = ALFRED, draw(_PROBLEM)
    # both whole only through damage() leaving them so (about one pair in eight): solving the same few problems
    # thousands of times would add nothing
    which = draw(_WHICH)
    d = draw(damage(domain)) if which in ("domain", "both") else domain
    p = draw(damage(problem)) if which in ("problem", "both") else problem
    return d, p


planners = st.sampled_from(("fast-downward",) * 8 + ("pyperplan", "blind-bfs"))
# a short limit: a valid input here solves in about 0.03 s, and a hard one should cost at most this
timeouts = st.one_of(
    st.just("1"), st.just("1"), st.just("1"), st.sampled_from(("0", "-1", "nan", "inf", "1e-9", "x"))
)
LONG_NAME = "x" * 300  # longer than a file name may be (255 bytes)


def test_plan_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    client.SERVER.close()  # the server of this surface runs with its TMPDIR, so that its files are watched
    with surface("plan", capsys, tmp_path) as s:

        @fuzz()
        @given(
            pair=pddl_pair(),
            planner=planners,
            timeout=timeouts,
            as_json=st.booleans(),
            save=st.booleans(),
            odd_path=st.integers(0, 99),
        )
        def one(
            pair: tuple[str | bytes, str | bytes],
            planner: str,
            timeout: str,
            as_json: bool,
            save: bool,
            odd_path: int,
        ) -> None:
            s.fresh_inputs()
            dom, prob = s.write("domain.pddl", pair[0]), s.write("problem.pddl", pair[1])
            if odd_path == 0:  # a name no file system takes, or a directory
                dom = s.inputs / LONG_NAME
            elif odd_path == 1:
                prob = s.inputs
            argv = ["plan", str(dom), str(prob), "--planner", planner, "--timeout", timeout]
            argv += ["--json"] if as_json else []
            argv += ["--save-pddl", str(s.inputs / "saved")] if save else []
            s.call(argv, codes=(0, 1, 2), leaves=("saved",))

        one()
        client.SERVER.close()
        assert [p.name for p in s.tmp.iterdir() if p.name.startswith("egoplanner-")] == []
