"""Goal hypotheses revised by what was perceived: the belief moves only to a reading every class of which was seen."""

from __future__ import annotations

import pytest

from egoagent.catalogue import TaskParams
from egoagent.language.hypotheses import GoalHypotheses, may_be_hidden, needed_classes
from egoagent.language.parser import Reading

_L = "look_at_obj_in_light"
_S = "pick_and_place_simple"
FLOOR = Reading(_L, TaskParams("Book", toggle_target="FloorLamp"), 0.6)
DESK = Reading(_L, TaskParams("Book", toggle_target="DeskLamp"), 0.3)
SPOON = Reading(_S, TaskParams("Spoon", "CounterTop"), 0.7)
LADLE = Reading(_S, TaskParams("Ladle", "CounterTop"), 0.2)


def test_the_lamp_seen_replaces_the_lamp_believed() -> None:
    h = GoalHypotheses.of([FLOOR, DESK])
    rev = h.revise({"Book", "DeskLamp", "Bed", "Desk"})
    assert rev is not None and h.current == DESK
    ev = rev.to_event()
    assert ev["event"] == "goal_revised" and ev["not_seen"] == ["FloorLamp"]
    assert ev["changed"] == {"toggle_target": ["FloorLamp", "DeskLamp"]} and "DeskLamp" in ev["seen"]
    assert h.revisions == [rev]


def test_no_revision_while_the_belief_is_backed_or_nothing_better_is_seen() -> None:
    h = GoalHypotheses.of([SPOON, LADLE])
    assert h.revise({"Spoon", "Ladle", "CounterTop"}) is None and h.current == SPOON  # backed: keep it
    assert h.revise({"CounterTop", "Fridge"}) is None and h.current == SPOON  # neither seen: keep the best
    assert h.revise({"CounterTop", "Ladle"}) is not None and h.current == LADLE  # the ladle seen, no spoon


def test_a_revision_keeps_the_task_type() -> None:
    other = Reading(_S, TaskParams("Book", "Desk"), 0.1)
    h = GoalHypotheses.of([FLOOR, other])
    assert h.revise({"Book", "Desk"}) is None and h.current == FLOOR


def test_needed_classes_and_empty_hypotheses() -> None:
    assert needed_classes(FLOOR) == ("Book", "FloorLamp")
    with pytest.raises(ValueError):
        GoalHypotheses.of([])


def test_what_a_closed_receptacle_may_hide_is_not_missing_before_exploring_is_done() -> None:
    assert not may_be_hidden("FloorLamp") and not may_be_hidden("SideTable")  # never inside anything closed
    assert may_be_hidden("Cup") and may_be_hidden("Spoon")  # may be in a cabinet or drawer
    h = GoalHypotheses.of([SPOON, LADLE])
    assert h.revise({"CounterTop", "Ladle"}, exhausted=False) is None and h.current == SPOON
    assert h.revise({"CounterTop", "Ladle"}, exhausted=True) is not None and h.current == LADLE
    lamps = GoalHypotheses.of([FLOOR, DESK])
    assert lamps.revise({"Book", "DeskLamp"}, exhausted=False) is not None and lamps.current == DESK


def test_a_class_the_text_does_not_say_waits_until_all_is_explored() -> None:
    # "the sofa" where the room has an armchair: the armchair reading is one the text does not say, so a sofa not
    # seen after a while is not enough (it may be round a corner); with nothing left to explore it is
    sofa = Reading(_S, TaskParams("Pillow", "Sofa"), 0.9)
    armchair = Reading(_S, TaskParams("Pillow", "ArmChair"), 0.01, said=False)
    h = GoalHypotheses.of([sofa, armchair])
    assert h.revise({"Pillow", "ArmChair"}, exhausted=False, steps=250) is None and h.current == sofa
    assert h.revise({"Pillow", "ArmChair"}, exhausted=False) is None and h.current == sofa
    assert h.revise({"Pillow", "ArmChair"}, exhausted=True) is not None and h.current == armchair


def test_a_class_the_text_does_not_say_is_believed_after_twice_the_looking() -> None:
    from egoagent.language.hypotheses import UNSAID_AFTER_STEPS

    sofa = Reading(_S, TaskParams("Pillow", "Sofa"), 0.9)
    armchair = Reading(_S, TaskParams("Pillow", "ArmChair"), 0.01, said=False)
    h = GoalHypotheses.of([sofa, armchair])
    assert h.revise({"Pillow", "ArmChair"}, exhausted=False, steps=UNSAID_AFTER_STEPS - 1) is None
    assert h.revise({"Pillow", "ArmChair"}, exhausted=False, steps=UNSAID_AFTER_STEPS) is not None
    assert h.current == armchair
