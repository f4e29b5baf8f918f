"""Injected faults in the run's figures (the table by fault mode) and in the trace schema."""

from __future__ import annotations

import json
import random
from pathlib import Path

import jsonschema

from egoagent.evaluation.metrics import FAULT_LABELS, aggregate
from egoagent.evaluation.report import markdown_report, tables
from egoagent.sim.api import NAV_ACTIONS, Action
from egoagent.sim.config import FAULT_MODES, FaultConfig
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.faults import FaultyEnv
from tests.sim.conftest import kitchen_task

SCHEMA = Path(__file__).resolve().parents[2] / "egoagent" / "schemas" / "trace.schema.json"


def rec(success: bool, faults: dict[str, int] | None, mode: str | None = None) -> dict:
    r = {
        "success": success,
        "gc_met": int(success),
        "gc_total": 1,
        "path_length": 10,
        "expert_path_length": 10,
        "task_type": "t",
        "failure_mode": mode,
    }
    return r if faults is None else r | {"faults": faults}


def test_the_fault_table_counts_by_mode_and_says_which_episodes_failed() -> None:
    records = [
        rec(True, {"move_blocked": 3, "detection_missed": 7}),
        rec(False, {"interaction_failed": 1, "move_blocked": 1}, "interaction_failed"),
        rec(False, {}, "object_not_found"),
        rec(True, {"object_moved": 2}),
    ]
    m = aggregate(records)
    f = m["faults"]
    assert f["episodes_with_faults"] == 3 and f["failed_with_faults"] == 1
    assert f["modes"]["move_blocked"] == {"injected": 4, "episodes": 2, "failed": 1}
    assert f["modes"]["interaction_failed"] == {"injected": 1, "episodes": 1, "failed": 1}
    assert f["modes"]["contents_changed"] == {"injected": 0, "episodes": 0, "failed": 0}
    header, rows = tables(m, "run")["faults"]
    assert header[0] == "Fault mode" and len(rows) == len(FAULT_MODES)
    md = markdown_report(m, "run")
    assert "### Injected faults (3 episodes hit, 1 of them failed)" in md
    assert "| MoveAhead blocked (injected) | 4 | 2 | 1 |" in md


def test_a_run_without_faults_has_no_fault_table() -> None:
    m = aggregate([rec(True, None), rec(False, None, "other")])
    assert "faults" not in m and "faults" not in tables(m, "run")
    assert "Injected faults" not in markdown_report(m, "run")


def test_labels_cover_the_simulators_fault_modes() -> None:
    assert tuple(FAULT_LABELS) == FAULT_MODES


def test_the_trace_section_of_a_real_episode_follows_the_schema() -> None:
    env = FaultyEnv(HouseholdEnv(), FaultConfig(enabled=True, rate=0.3))
    env.reset(kitchen_task())
    rng = random.Random(0)
    for _ in range(120):
        env.step(Action(rng.choice(NAV_ACTIONS)))
    section = env.trace_section()
    assert section["events"]
    trace = {
        "schema_version": 1,
        "task": {"task_id": "t", "task_type": "custom", "floor_plan": "FloorPlan1", "seed": 0, "goal": ""},
        "config": {"sim": {}, "planner": {}, "agent": {}},
        "seed": 0,
        "faults": section,
        "iterations": [],
        "steps": [],
        "result": {
            "success": False,
            "goal_conditions": {"met": 0, "total": 1},
            "path_length": 120,
            "expert_path_length": None,
            "failures": 3,
            "faults": section["counts"],
            "failure_mode": "collision",
            "times": {"simulator": 0.1, "planning": 0.0, "agent": 0.0, "total": 0.1},
        },
    }
    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA.read_text()))
    assert [e.message for e in validator.iter_errors(trace)] == []
    trace["faults"]["events"][0]["mode"] = "gremlins"
    assert any("gremlins" in e.message for e in validator.iter_errors(trace))


def test_the_episode_record_carries_the_traces_fault_counts() -> None:
    from egoagent.evaluation.worker import make_record
    from tests.evaluation.eval_fakes import episodes

    spec = episodes(1)[0]
    trace = {
        "result": {"success": True, "goal_conditions": {"met": 1, "total": 1}, "faults": {"move_blocked": 2}}
    }
    assert make_record(spec, trace, {}, None, 0.1)["faults"] == {"move_blocked": 2}
    assert "faults" not in make_record(spec, {"result": {"success": True}}, {}, None, 0.1)
