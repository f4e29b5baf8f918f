"""Where the agent stands to act on a receptacle that opens or a basin: one it faces beats a nearer one that saw it
at the frame's edge (opened from there, a door swings into the view and hides what is put in; a basin seen from its
side leaves its faucet out of view); and where on the floor plan a thing in view lies."""

from __future__ import annotations

import math

import pytest

from egoagent.domains.alfred.mental_state import MentalState, _view_cost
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


def test_an_openable_seen_ahead_beats_a_nearer_sliver_at_the_edge() -> None:
    sliver = view("Fridge", 0.9, (285, 40, 300, 260))  # its side, at the right edge
    ahead = view("Fridge", 1.2, (90, 0, 210, 300))  # its front, centred
    assert _view_cost(ahead) < _view_cost(sliver)


def test_other_things_are_chosen_by_distance_alone() -> None:
    for cls in ("CounterTop", "Apple"):
        edge, centre = view(cls, 0.9, (285, 40, 300, 260)), view(cls, 1.2, (90, 0, 210, 300))
        assert _view_cost(edge) == 0.9 and _view_cost(centre) == 1.2


def test_a_basin_seen_ahead_beats_a_nearer_one_at_the_frame_edge() -> None:
    edge, ahead = view("SinkBasin", 0.9, (250, 150, 300, 250)), view("SinkBasin", 1.2, (100, 150, 200, 250))
    assert _view_cost(ahead) < _view_cost(edge)


@pytest.mark.parametrize(("rotation", "column", "expect"), [(0, 150, (0.0, 2.0)), (90, 150, (2.0, 0.0))])
def test_whereabouts_lie_along_the_view_bearing(
    rotation: int, column: int, expect: tuple[float, float]
) -> None:
    ms = MentalState()
    ms.pose = Pose(0.0, 0.0, rotation, 30)
    x, z = ms._whereabouts(view("SinkBasin", 2.0, (column - 10, 100, column + 10, 120)))
    assert math.isclose(x, expect[0], abs_tol=1e-6) and math.isclose(z, expect[1], abs_tol=1e-6)


def test_a_thing_right_of_centre_lies_clockwise_of_the_heading() -> None:
    ms = MentalState()
    ms.pose = Pose(0.0, 0.0, 0, 30)  # facing +z; +x is to the right in the frame
    x, z = ms._whereabouts(view("SinkBasin", 1.0, (280, 100, 300, 120)))
    assert x > 0.4 and z > 0.6
