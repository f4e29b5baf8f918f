"""A lamp's light is seen: the renderer draws a lit lamp's shade glowing, and ``egoagent.perception.lamps`` reads it
from the colour frame (on, off, or unknown when its top is out of sight), never wrongly, on a development floor
plan's lamps from every pose that shows them; the gt-frames agent turns off lamps it saw lit."""

from __future__ import annotations

from collections import Counter

import numpy as np

from egoagent.agent.episode import run_episode
from egoagent.config import load_config
from egoagent.evaluation.suites import instantiate, suite_episode
from egoagent.perception.lamps import lamp_lit
from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import world_coordinates
from egoagent.splits import development_floor_plans
from tests.perception.floor_views import views


def _calls(name: str, on: bool, stride: int) -> Counter[bool | None]:
    """The rule's answers for the floor plan's lamps, all on or all off, over its reachable cells (every
    ``stride``-th), four headings and three horizons."""
    calls = Counter[bool | None]()
    lamps = views(name, lambda t: t.cls in vocab.LAMPS, lambda t: setattr(t, "is_toggled", on), stride)
    for pose, fr, seen in lamps:
        xyz = world_coordinates(pose, fr.depth)
        for t, mask in seen:
            calls[lamp_lit(t.cls, pose, fr.rgb, mask, fr.depth, xyz)] += 1
    return calls


def test_the_rule_is_never_wrong_on_a_development_floor_plan() -> None:
    name = "FloorPlan319"
    assert name in development_floor_plans()
    on, off = _calls(name, True, 3), _calls(name, False, 3)
    assert on[False] == 0 and off[True] == 0, (on, off)
    # and says something most of the time: lit lamps nearly always, dark ones when their top is in sight
    assert on[True] >= 0.7 * sum(on.values()), on
    assert off[False] >= 0.3 * sum(off.values()), off


def test_a_lamp_cut_by_the_top_of_the_frame_and_dark_is_unknown() -> None:
    mask = np.zeros((300, 300), bool)
    mask[0:80, 100:140] = True
    rgb = np.full((300, 300, 3), 60, np.uint8)
    depth = np.full((300, 300), 2.0, np.float32)
    pose = Pose(0.0, 0.0, 0, 0)
    xyz = world_coordinates(pose, depth)
    assert lamp_lit("FloorLamp", pose, rgb, mask, depth, xyz) is None
    rgb[0:30, 100:140] = (255, 244, 204)  # its shade glows: on, whatever is cut
    assert lamp_lit("FloorLamp", pose, rgb, mask, depth, xyz) is True
    assert lamp_lit("Mug", pose, rgb, mask, depth, xyz) is None  # not a lamp


def test_the_gt_frames_agent_turns_off_the_lamps_it_sees_lit() -> None:
    spec = suite_episode("universal/114")
    assert spec.task_type == "turn_off_all"
    doc = run_episode(instantiate(spec), load_config(None, ["agent.perception=gt-frames"]))
    r = doc["result"]
    assert r["success"] and r["failure_mode"] is None, (r["failure_mode"], r["reason"])
    offs = [s for s in doc["steps"] if s["action"] == "ToggleObjectOff" and s["success"]]
    assert offs, "no lamp was turned off"
