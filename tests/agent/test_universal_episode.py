"""A goal over every object of a class under partial observability (issue 28): one spoon is inside a closed drawer,
and the agent opens the drawer before it believes "every spoon is in the sink"; with the loop's check switched off
it claims success too early, and the failure table says so.

The issue's example hides an egg in a drawer, but ALFRED's placement rules (``vocab.RECEPTACLE_OBJECTS``, which the
agent's check follows) never put an egg in a drawer or a cabinet: the egg's case here is an egg in the closed
fridge."""

from __future__ import annotations

from typing import Any

import pytest

from egoagent.agent.episode import run_episode
from egoagent.config import load_config
from egoagent.evaluation.metrics import failure_breakdown
from egoagent.evaluation.report import tables
from egoagent.sim.api import TaskSpec
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.geometry import geometry
from egoagent.sim.tasks import task_from_params

FLOOR_PLAN = "FloorPlan25"  # the smallest kitchen with a drawer and a fridge


def hidden_task(cls: str = "Spoon", hide_in: str = "Drawer") -> tuple[TaskSpec, str]:
    """Every ``cls`` in the sink, with exactly one inside a closed ``hide_in`` and the others on a counter."""
    task = task_from_params(
        FLOOR_PLAN, "put_all_in_recep", {"object_target": cls, "parent_target": "SinkBasin"}, seed=2
    )
    world: dict[str, Any] = {**task.world, "objects": [dict(o) for o in task.world["objects"]]}
    reach = geometry(FLOOR_PLAN).reachable_receptacles()
    drawer = sorted(r.id for r in reach if r.cls == hide_in)[-1]
    counter = sorted(r.id for r in reach if r.cls == "CounterTop")[0]
    eggs = [o for o in world["objects"] if o["class"] == cls]
    assert len(eggs) >= 2
    for k, o in enumerate(eggs):
        o["parent"] = drawer if k == 0 else counter
    world["open"] = []
    task = task.model_copy(update={"world": world})
    env = HouseholdEnv()
    env.reset(task)
    assert env.world is not None and env.world.enclosed(eggs[0]["id"])
    return task, drawer


def _run(task: TaskSpec, perception: str = "oracle") -> dict[str, Any]:
    cfg = load_config(None, [f"agent.perception={perception}"] if perception != "oracle" else [])
    return run_episode(task, cfg)


@pytest.mark.slow
@pytest.mark.parametrize(("cls", "hide_in"), [("Spoon", "Drawer"), ("Egg", "Fridge")])
def test_the_agent_opens_the_drawer_before_it_claims_every_spoon_is_in_the_sink(
    cls: str, hide_in: str
) -> None:
    task, drawer = hidden_task(cls, hide_in)
    doc = _run(task)
    r = doc["result"]
    assert r["success"], r["reason"]
    opened = [s["index"] for s in doc["steps"] if s["action"] == "OpenObject" and s["target"] == drawer]
    assert opened, f"the {hide_in} with the hidden {cls} was never opened"
    egg = next(o["id"] for o in task.world["objects"] if o["parent"] == drawer and o["class"] == cls)
    picked = [s["index"] for s in doc["steps"] if s["action"] == "PickupObject" and s["target"] == egg]
    assert picked and opened[0] < picked[0] <= r["path_length"]
    assert r["checks"] >= 1


@pytest.mark.slow
def test_through_rendered_frames_the_agent_also_finds_the_spoon_in_the_drawer() -> None:
    # gt-frames names things by its own track ids, so the trace cannot be matched to the drawer's id: success
    # itself says the hidden spoon was found (it is in the sink at the end), and the check ran
    task, _ = hidden_task()
    r = _run(task, "gt-frames")["result"]
    assert r["success"], (r["failure_mode"], r["reason"])
    assert r["checks"] >= 1


@pytest.mark.slow
def test_without_the_check_the_claim_is_premature_and_the_failure_table_says_so(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from egoagent.domains.alfred.domain import AlfredDomain

    monkeypatch.setattr(AlfredDomain, "hiding_anchors", lambda self, ms, stage, given_up: [])
    task, _ = hidden_task()
    doc = _run(task)
    r = doc["result"]
    assert not r["success"]
    assert r["failure_mode"] == "premature_success"
    record = {"success": r["success"], "failure_mode": r["failure_mode"]}
    fails = failure_breakdown([record])
    assert fails["counts"]["premature_success"] == 1
    metrics = {
        "failures": fails,
        "per_type": {},
        "episodes": 1,
        **{c: 0.0 for c in ("SR", "GC", "PLWSR", "PLWGC")},
    }
    rows = tables(metrics, "check off")["failures"][1]
    assert ["Claimed a universal goal with a matching object unseen", 100.0, 1] in rows
