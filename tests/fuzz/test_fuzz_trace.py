"""Fuzz `egoagent trace show` and `egoagent trace validate` with generated trace files.

Valid traces damaged at any depth, JSON that is no trace, deep nesting, huge numbers, markup and control text,
binary, truncated and re-encoded files. Both commands agree: a file is a trace for both (exit 0) or for neither
(exit 2, one line).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from egoagent.agent.trace import validation_errors

from .harness import fuzz, surface
from .strategies import NASTY, damaged_text, dumps, mutated, nested

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-b")

VALID: dict[str, Any] = {
    "schema_version": 1,
    "task": {
        "task_id": "t-1",
        "task_type": "pick_and_place_simple",
        "floor_plan": "FloorPlan1",
        "seed": 0,
        "goal": "(and)",
    },
    "goal": "(exists (?o - obj) (objectType ?o AppleType))",
    "config": {"sim": {}, "planner": {"name": "fast-downward"}, "agent": {}},
    "seed": 0,
    "iterations": [
        {
            "index": 0,
            "mode": "solve",
            "plan": ["move loc_0 loc_1", "pickupObject loc_1 apple_1"],
            "call": {"planner": "fast-downward", "status": "solved", "reason": "", "times": {"total": 0.02}},
            "steps_before": 0,
        },
        {
            "index": 1,
            "mode": "explore",
            "plan": [],
            "call": {
                "planner": "fast-downward",
                "status": "error",
                "reason": "plan failed validation",
                "times": {},
            },
        },
    ],
    "steps": [
        {
            "index": 1,
            "plan_step": "move loc_0 loc_1",
            "action": "MoveAhead",
            "target": None,
            "success": True,
            "error": None,
        },
        {
            "index": 2,
            "plan_step": None,
            "action": "PickupObject",
            "target": "Apple_1",
            "success": False,
            "error": "x",
        },
    ],
    "result": {
        "success": True,
        "goal_conditions": {"met": 1, "total": 1},
        "path_length": 2,
        "expert_path_length": None,
        "failures": 1,
        "failure_mode": None,
        "reason": "",
        "times": {"simulator": 0.0, "planning": 0.02, "agent": 0.0, "total": 0.03},
    },
}


_KINDS = st.sampled_from(
    ("mutated", "mutated", "mutated", "valid_text", "damaged", "deep", "number", "known")
)
_MUTATED = mutated(VALID)  # mutated() copies what it changes
_NASTY = st.sampled_from(NASTY)
_SHORT_TEXT = st.text(max_size=50)
_DAMAGED = damaged_text(json.dumps(VALID))
_DEPTHS = st.sampled_from((10, 500, 5_000, 100_000))
_INNER = st.sampled_from(("", "1", '"x"', "[]"))
_BOOL = st.booleans()
_DIGITS = st.integers(1, 20_000)
_KNOWN = st.sampled_from(('{"schema_version": 1, "steps": "x"}', "[]", "null", "1", '"trace"', "{}", "{"))


@st.composite
def trace_files(draw: st.DrawFn) -> str | bytes:
    kind = draw(_KINDS)
    if kind == "mutated":
        return dumps(draw(_MUTATED), draw)
    if kind == "valid_text":  # valid, with nasty strings where the schema allows any string
        doc = copy.deepcopy(VALID)
        doc["task"]["task_id"] = draw(_NASTY)
        doc["goal"] = draw(_SHORT_TEXT) + draw(_NASTY)
        doc["iterations"][0]["plan"] = [draw(_NASTY)]
        doc["steps"][1]["error"] = draw(_NASTY)
        return dumps(doc, draw)
    if kind == "damaged":
        return draw(_DAMAGED)
    if kind == "deep":
        depth, inner = draw(_DEPTHS), draw(_INNER)
        if draw(_BOOL):
            return '{"schema_version": 1, "steps": ' + nested("[", "]", depth, inner) + "}"
        return nested('{"a": ', "}", depth, "1")
    if kind == "number":
        return '{"schema_version": 1, "seed": ' + "9" * draw(_DIGITS) + "}"
    return draw(_KNOWN)


def test_trace_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert validation_errors(VALID) == []  # the base is a trace, so damage to it is what the surface sees
    with surface("trace", capsys, tmp_path) as s:

        @fuzz()
        @given(data=trace_files(), steps=st.booleans(), odd_path=st.integers(0, 99))
        def one(data: str | bytes, steps: bool, odd_path: int) -> None:
            s.fresh_inputs()
            p = s.write("trace.json", data)
            if odd_path < 2:  # a name no file system takes (255 bytes at most), or a directory
                p = s.inputs / ("x" * 300) if odd_path == 0 else s.inputs
            shown = s.call(["trace", "show", str(p), *(["--steps"] if steps else [])], codes=(0, 2))
            checked = s.call(["trace", "validate", str(p)], codes=(0, 2))
            assert shown.code == checked.code, (shown, checked)
            if shown.code == 0:
                assert "valid" in checked.out and shown.out.strip()

        one()


def test_the_known_case_of_issue_17(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`trace show` on {"schema_version": 1, "steps": "x"} printed {} and exited 0."""
    from egoagent.cli import main

    p = tmp_path / "t.json"
    p.write_text('{"schema_version": 1, "steps": "x"}')
    assert main(["trace", "show", str(p)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is not a valid trace" in err[0]
