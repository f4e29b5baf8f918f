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


def test_cells_looked_around_from_before_a_thing_was_sighted_are_no_tries_for_it() -> None:
    """Through ground-truth frames: two cells near a cabinet were looked around from and given up while a cloth in
    it was out of sight; the cloth, seen later from afar, is still a reason to go near it (universal/73: the agent
    believed every cloth washed with one only ever seen from across the room). Two cells given up after it was
    sighted are tries, and then it is not."""
    ms = MentalState()
    for x in (1.75, 2.0):  # stood on, looked around from, given up: nothing of the goal's classes seen
        ms.update(
            Observation(pose=Pose(x, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE, step=5)
        )
    given_up = frozenset({"c_7_0", "c_8_0"})
    seen = (("Apple_1", "Apple", 2.5, 0.0, 0.9),)
    ms.update(
        Observation(
            pose=Pose(0.0, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE, sighted=seen, step=9
        )
    )
    dist = ms.graph.distances_from(ms.pose)
    cells = _sighting_cells(ms, relevant_classes(GOAL), dist, given_up, False)
    assert cells and not {(7, 0), (8, 0)} & set(cells)  # the others near it, not the ones given up
    for x in (2.25, 2.5):  # then two more, stood on and given up since: tries
        ms.update(
            Observation(pose=Pose(x, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE, step=12)
        )
    ms.update(Observation(pose=Pose(0.0, 0.0, 90, 30), held_object=None, objects=(), navigable=FREE, step=13))
    assert _sighting_cells(ms, relevant_classes(GOAL), dist, given_up | {"c_9_0", "c_10_0"}, False) == []
