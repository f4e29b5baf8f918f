"""An open receptacle shows a hollow in its depth and a closed one never does (``egoagent.perception.openness``): on
a development floor plan's openable receptacles from every pose that shows them, all closed and then all open; and
the gt-frames agent closes the open cabinets it sees, where it believed every unseen-inside cabinet closed before."""

from __future__ import annotations

from collections import Counter

import numpy as np

from egoagent.agent.episode import run_episode
from egoagent.config import load_config
from egoagent.evaluation.suites import instantiate, suite_episode
from egoagent.perception.openness import shows_open
from egoagent.sim import vocab
from egoagent.splits import development_floor_plans
from tests.perception.floor_views import views


def _calls(name: str, is_open: bool, stride: int) -> Counter[bool]:
    """The rule's answers for the floor plan's openable receptacles, all open or all closed, over its reachable
    cells (every ``stride``-th), four headings and three horizons."""
    calls = Counter[bool]()
    openables = views(
        name,
        lambda t: t.cls in vocab.OPENABLE and t.kind == "receptacle",
        lambda t: setattr(t, "is_open", is_open),
        stride,
    )
    for _pose, fr, seen in openables:
        for _t, mask in seen:
            calls[shows_open(mask, fr.depth)] += 1
    return calls


def test_no_closed_receptacle_shows_a_hollow_on_a_development_floor_plan() -> None:
    name = "FloorPlan418"
    assert name in development_floor_plans()
    closed, opened = _calls(name, False, 2), _calls(name, True, 2)
    assert closed[True] == 0, closed
    assert opened[True] >= 0.3 * sum(opened.values()), opened


def test_a_box_has_no_hollow_and_a_box_open_at_the_front_has_one() -> None:
    mask = np.zeros((300, 300), bool)
    mask[100:200, 100:200] = True
    cols = np.arange(300, dtype=np.float32)
    depth = np.broadcast_to(
        1.5 + 0.004 * np.abs(cols - 150), (300, 300)
    ).copy()  # two faces meeting at a corner
    assert not shows_open(mask, depth)
    depth[120:190, 115:185] += 0.4  # its inside, behind its rims
    assert shows_open(mask, depth)


def test_the_gt_frames_agent_closes_the_open_cabinets_it_sees() -> None:
    spec = suite_episode("universal/96")
    assert spec.task_type == "close_all_recep"
    doc = run_episode(instantiate(spec), load_config(None, ["agent.perception=gt-frames"]))
    r = doc["result"]
    assert r["success"] and r["failure_mode"] is None, (r["failure_mode"], r["reason"])
    assert any(s["action"] == "CloseObject" and s["success"] for s in doc["steps"])
