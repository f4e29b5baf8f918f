"""Goal revision to a class like the one named, in a staged episode: the description names a sofa, the bedroom has
only an armchair; the parser keeps the armchair as a hypothesis (the classes' glosses are alike), and the agent,
having looked around and seen no sofa, ends with the pillow on the armchair."""

from __future__ import annotations

import json

import pytest

from egoagent.agent.episode import run_episode
from egoagent.catalogue import TaskParams
from egoagent.config import REPO_ROOT, load_config
from egoagent.language.parser import load_parser
from egoagent.sim import tasks

pytestmark = pytest.mark.slow  # loads MiniLM and runs whole episodes

FLOOR_PLAN = "FloorPlan309"  # a bedroom with an armchair and no sofa
TEXT = "Put the pillow on the sofa."


def test_the_floor_plan_is_staged_as_the_test_needs() -> None:
    d = json.loads((REPO_ROOT / "egoagent" / "data" / "scenes" / f"{FLOOR_PLAN}.json").read_text())
    classes = set(d["objects"]) | {r["class"] for r in d["receptacles"]}
    assert {"ArmChair", "Pillow"} <= classes and "Sofa" not in classes
    r = load_parser().parse(TEXT)
    assert r.params.parent_target == "Sofa"  # the top reading names the absent sofa


@pytest.mark.parametrize("revise", [True, False])
def test_the_agent_ends_with_the_class_it_has_seen(revise: bool) -> None:
    task = tasks.task_from_params(
        FLOOR_PLAN, "pick_and_place_simple", TaskParams("Pillow", "ArmChair"), seed=0
    ).model_copy(update={"description": TEXT})
    cfg = load_config(None, [f"language.revise_goal={str(revise).lower()}"])
    parsed = load_parser(cfg.language).parse(TEXT)
    doc = run_episode(task, cfg, goal_text=parsed.goal.to_pddl())
    res = doc["result"]
    if revise:
        assert res["success"], res["reason"]
        (event,) = res["goal_revisions"]
        assert event["changed"] == {"parent_target": ["Sofa", "ArmChair"]}
        assert event["not_seen"] == ["Sofa"] and "ArmChair" in event["seen"]
    else:
        assert not res["success"] and "goal_revisions" not in res
