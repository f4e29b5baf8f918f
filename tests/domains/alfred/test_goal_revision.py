"""Goal revision in a staged episode: the parser's top reading names a lamp the floor plan lacks, an alternative
reading names the one it has, and the agent, having looked everywhere, ends with the alternative."""

from __future__ import annotations

import json

import pytest

from egoagent.agent.episode import run_episode
from egoagent.catalogue import TaskParams
from egoagent.config import REPO_ROOT, load_config
from egoagent.language.parser import load_parser
from egoagent.sim import tasks

pytestmark = pytest.mark.slow  # loads MiniLM and runs whole episodes

FLOOR_PLAN = "FloorPlan201"  # a living room with a floor lamp and no desk lamp
TEXT = "Examine the book under the lamp."


def test_the_floor_plan_is_staged_as_the_test_needs() -> None:
    d = json.loads((REPO_ROOT / "egoagent" / "data" / "scenes" / f"{FLOOR_PLAN}.json").read_text())
    classes = set(d["objects"]) | {r["class"] for r in d["receptacles"]}
    assert {"FloorLamp", "Book"} <= classes and "DeskLamp" not in classes
    r = load_parser().parse(TEXT)
    assert r.params.toggle_target == "DeskLamp"  # the top reading names the absent lamp
    assert any(a.params.toggle_target == "FloorLamp" for a in r.alternatives)


@pytest.mark.parametrize("revise", [True, False])
def test_the_agent_ends_with_the_reading_it_has_seen(revise: bool) -> None:
    task = tasks.task_from_params(
        FLOOR_PLAN, "look_at_obj_in_light", TaskParams("Book", toggle_target="FloorLamp"), seed=0
    ).model_copy(update={"description": TEXT})
    cfg = load_config(None, [f"language.revise_goal={str(revise).lower()}"])
    parsed = load_parser(cfg.language).parse(TEXT)
    doc = run_episode(task, cfg, goal_text=parsed.goal.to_pddl())
    res = doc["result"]
    if revise:
        assert res["success"], res["reason"]
        (event,) = res["goal_revisions"]
        assert event["changed"] == {"toggle_target": ["DeskLamp", "FloorLamp"]}
        assert event["not_seen"] == ["DeskLamp"] and "FloorLamp" in event["seen"]
        assert "FloorLampType" in doc["goal"]
    else:
        assert not res["success"] and "goal_revisions" not in res
