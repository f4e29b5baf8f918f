"""Seen through frames, a basin seen only from its side leaves its faucet out of every view: the clean routine
looks for the faucet from poses that face the basin instead of refusing ("no faucet in view at the sink")."""

from __future__ import annotations

import math

import pytest

from egoagent.agent.episode import run_episode
from egoagent.config import load_config
from egoagent.domains.alfred.mental_state import MentalState, _view_cost
from egoagent.evaluation.suites import load_suite
from egoagent.evaluation.worker import default_make_task
from egoagent.sim import vocab
from egoagent.sim.api import ObjectState, ObjectView, Pose


def view(cls: str, distance: float, bbox: tuple[int, int, int, int]) -> ObjectView:
    return ObjectView(
        object_id=f"{cls}_1",
        object_type=cls,
        distance=distance,
        bbox=bbox,
        state=ObjectState(),
        parent_id=None,
        is_receptacle=cls in vocab.STATIC_RECEPTACLES,
        properties=vocab.properties(cls),
    )


def test_a_basin_seen_ahead_beats_a_nearer_one_at_the_frame_edge() -> None:
    edge, ahead = view("SinkBasin", 0.9, (250, 150, 300, 250)), view("SinkBasin", 1.2, (100, 150, 200, 250))
    assert _view_cost(ahead) < _view_cost(edge)


@pytest.mark.parametrize(("rotation", "column", "expect"), [(0, 150, (0.0, 2.0)), (90, 150, (2.0, 0.0))])
def test_whereabouts_lie_along_the_view_bearing(rotation: int, column: int, expect: tuple[float, float]) -> None:
    ms = MentalState()
    ms.pose = Pose(0.0, 0.0, rotation, 30)
    x, z = ms._whereabouts(view("SinkBasin", 2.0, (column - 10, 100, column + 10, 120)))
    assert math.isclose(x, expect[0], abs_tol=1e-6) and math.isclose(z, expect[1], abs_tol=1e-6)


def test_a_thing_right_of_centre_lies_clockwise_of_the_heading() -> None:
    ms = MentalState()
    ms.pose = Pose(0.0, 0.0, 0, 30)  # facing +z; +x is to the right in the frame
    x, z = ms._whereabouts(view("SinkBasin", 1.0, (280, 100, 300, 120)))
    assert x > 0.4 and z > 0.6


@pytest.mark.slow
def test_the_faucet_behind_a_basin_seen_from_its_side_is_found() -> None:
    """valid_unseen 544 (FloorPlan10, clean an egg): the agent first sees the basin only from its side, where the
    faucet at the basin's back edge is out of view (before the search: "no faucet in view at the sink")."""
    spec = next(e for e in load_suite("valid_unseen") if e.episode_id == "valid_unseen/544")
    doc = run_episode(default_make_task(spec), load_config(None, ["agent.perception=gt-frames"]))
    errors = [s["error"] for s in doc["steps"] if s.get("error")]
    assert "no faucet in view at the sink" not in errors
    assert doc["result"]["success"], doc["result"]["reason"]
