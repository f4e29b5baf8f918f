"""Progress on ordered missions, judged from the agent's own events the way BabyAI's verifier judges actions:
stages in order (a later clause done early does not count), clauses of a stage latch in any order, the action that
ends a stage is judged again by the next, location words relative to the start pose and room, and objects that came
out of a box match nothing."""

from __future__ import annotations

from egoagent.domains.babyai.mission import parse_mission
from egoagent.domains.babyai.progress import candidates, replay
from egoagent.domains.babyai.state import Event, MentalState, Thing


def world() -> MentalState:
    """A 5x5 room (walls around), start at (0, 0) facing east (direction 0): a red ball ahead, a blue key behind,
    a grey door in the north wall."""
    ms = MentalState(dir=0, start_dir=0)
    for x in range(-3, 4):
        for y in range(-3, 4):
            edge = abs(x) == 3 or abs(y) == 3
            ms.cells[(x, y)] = "wall" if edge else "empty"
    for t in (
        Thing("red_ball_1", "ball", "red", (2, 0), (2, 0)),
        Thing("blue_key_1", "key", "blue", (-2, 1), (-2, 1)),
        Thing("door_1", "door", "grey", (0, -3), (0, -3), state="closed"),
        Thing("red_ball_2", "ball", "red", (1, 2), (1, 2), from_box=True),
    ):
        ms.things[t.id] = t
        ms.at[t.pos] = t.id
        ms.cells[t.pos] = t.type
    return ms


def test_then_needs_the_first_stage_first():
    ms = world()
    m = parse_mission("go to the red ball, then pick up the blue key")
    ms.events = [Event(1, picked="blue_key_1")]  # B before A: nothing
    assert replay(ms, m) == (0, frozenset())
    ms.events += [Event(2, facing="red_ball_1"), Event(3, picked="blue_key_1")]
    assert replay(ms, m)[0] == 2


def test_after_you_reverses_the_order():
    ms = world()
    m = parse_mission("go to the red ball after you open the grey door")
    ms.events = [Event(1, facing="red_ball_1"), Event(2, opened="door_1")]
    assert replay(ms, m) == (1, frozenset())
    ms.events.append(Event(3, facing="red_ball_1"))
    assert replay(ms, m)[0] == 2


def test_and_latches_in_any_order_and_the_ending_action_counts_for_the_next_stage():
    ms = world()
    m = parse_mission("pick up the blue key and go to the red ball, then go to a ball")
    ms.events = [Event(1, facing="red_ball_1")]
    assert replay(ms, m) == (0, frozenset({1}))
    ms.events.append(Event(2, facing="red_ball_1", picked="blue_key_1"))
    assert replay(ms, m)[0] == 2  # the same action faces a ball: the second stage holds too


def test_put_next_to_counts_the_drop_beside_a_matching_object():
    ms = world()
    m = parse_mission("put the blue key next to the red ball")
    ms.events = [Event(1, dropped="blue_key_1", next_to=("door_1",))]
    assert replay(ms, m)[0] == 0
    ms.events.append(Event(2, dropped="blue_key_1", next_to=("red_ball_1",)))
    assert replay(ms, m)[0] == 1


def test_locations_are_relative_to_the_start_pose_and_box_contents_never_match():
    ms = world()
    front = parse_mission("go to the ball in front of you").stages[0][0].obj
    behind = parse_mission("pick up the key behind you").stages[0][0].obj
    right = parse_mission("go to a ball on your right").stages[0][0].obj
    assert [t.id for t in candidates(ms, front)] == ["red_ball_1"]
    assert [t.id for t in candidates(ms, behind)] == ["blue_key_1"]
    assert [
        t.id for t in candidates(ms, right)
    ] == []  # red_ball_2 is right of the start, but came from a box
    ms.dir = 2  # turning later changes nothing: the words are about the start
    assert [t.id for t in candidates(ms, front)] == ["red_ball_1"]
