"""Where the agent stands to act on a receptacle that opens: one it faces beats a nearer one that saw it at the
frame's edge (opened from there, its door swings into the view and hides what is put in)."""

from __future__ import annotations

from egoagent.domains.alfred.mental_state import _view_cost
from egoagent.sim import vocab
from egoagent.sim.api import ObjectState, ObjectView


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
