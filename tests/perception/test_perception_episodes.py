"""End to end in gt-frames mode: an episode of every ALFRED task type, with both planners, seen only through
rendered frames, detections and tracks (no simulator ids), acting by masks."""

from __future__ import annotations

import pytest

from egoagent.agent.episode import run_episode
from egoagent.bench.episodes import bench_tasks
from egoagent.catalogue import parse_structured_goal
from egoagent.config import load_config
from egoagent.sim import tasks
from egoagent.sim.api import TaskSpec

pytestmark = pytest.mark.slow

KITCHEN = {  # structured goals on FloorPlan1, placement seed 1
    "pick_and_place_simple": "pick_and_place_simple:Apple:CounterTop",
    "pick_heat_then_place_in_recep": "pick_heat_then_place_in_recep:Potato:CounterTop",
    "pick_cool_then_place_in_recep": "pick_cool_then_place_in_recep:Apple:CounterTop",
}
BENCH = {  # tasks of make bench-episodes, by id
    "pick_clean_then_place_in_recep": "FloorPlan406-pick_clean_then_place_in_recep-1009",
    "pick_two_obj_and_place": "FloorPlan402-pick_two_obj_and_place-1005",
    "look_at_obj_in_light": "FloorPlan319-look_at_obj_in_light-1007",
    "pick_and_place_with_movable_recep": "FloorPlan26-pick_and_place_with_movable_recep-1002",
}


def task_of(task_type: str) -> TaskSpec:
    if task_type in KITCHEN:
        t, p = parse_structured_goal(KITCHEN[task_type])
        return tasks.task_from_params("FloorPlan1", t, p, 1)
    by_id = {t.task_id: t for t in bench_tasks()}
    return by_id[BENCH[task_type]]


CASES = [pytest.param(t, planner) for t in [*KITCHEN, *BENCH] for planner in ("fast-downward", "pyperplan")]


@pytest.mark.parametrize(("task_type", "planner"), CASES)
def test_gt_frames_episode(task_type: str, planner: str) -> None:
    cfg = load_config(None, ["agent.perception=gt-frames", f"planner.name={planner}"])
    doc = run_episode(task_of(task_type), cfg)
    r = doc["result"]
    assert r["success"], (r["failure_mode"], r["reason"], r["failures"])
    # the agent named its targets by its own tracks, never by the simulator's ids
    targets = {s["target"] for s in doc["steps"] if s.get("target")}
    assert targets and not any("|" in t for t in targets)
    # the simulator's time is split into the world (with its renderer), perception and tracking, and adds up
    parts = r["simulator_parts"]
    assert min(parts.values()) > 0
    assert sum(parts.values()) == pytest.approx(r["times"]["simulator"], rel=0.1, abs=0.05)
