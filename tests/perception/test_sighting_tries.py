"""With learned perception, a thing seen only from beyond reach draws the agent to the cells near it until it has
stood on two of them: a class map's false sighting (or a thing out of reach) walked learned episodes from one cell
near it to the next, one look-around each, into the step limit. Through ground-truth frames the rule is as before
(gt-frames lost FloorPlan20's heat task to the learned rule: its cup was seen from afar and needed more cells)."""

from __future__ import annotations

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.domains.alfred.anchors import _sighting_cells
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import relevant_classes
from egoagent.sim.api import Observation, Pose

FREE = tuple((0.25 * i, 0.0) for i in range(14))
GOAL = alfred_goal("pick_cool_then_place_in_recep", TaskParams("Apple", "CounterTop"))


def _cells(ms: MentalState, learned: bool = True) -> list[tuple[int, int]]:
    return _sighting_cells(ms, relevant_classes(GOAL), ms.graph.distances_from(ms.pose), frozenset(), learned)


def test_a_sighting_is_a_reason_to_go_until_two_cells_near_it_were_stood_on() -> None:
    ms = MentalState()
    seen = (("Fridge_1", "Fridge", 2.5, 0.0, 0.9),)  # a fridge seen from afar, never within reach
    ms.update(
        Observation(pose=Pose(0.0, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE, sighted=seen)
    )
    first = _cells(ms)
    assert first and all(abs(c[0] * 0.25 - 2.5) <= 1.0 for c in first)
    ms.update(Observation(pose=Pose(1.75, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE))
    after_one = _cells(ms)
    assert after_one and (7, 0) not in after_one  # the cell stood on is not offered again, the others are
    ms.update(Observation(pose=Pose(2.0, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE))
    assert _cells(ms) == []  # still only seen from afar after two: no longer a reason to go there
    # through ground-truth frames a sighting is a real thing: looked for until cells near it are given up
    assert (7, 0) in _cells(ms, learned=False) and len(_cells(ms, learned=False)) == len(first)
