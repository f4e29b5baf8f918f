"""The benchmark's screen for human descriptions that cannot yield their record's goal."""

from __future__ import annotations

from typing import Any

import pytest

from egoagent.bench.language_screen import screen


def rec(task_type: str, obj: str, parent: str, mrecep: str | None = None) -> dict[str, Any]:
    return {
        "task_type": task_type,
        "pddl_params": {
            "object_target": obj,
            "parent_target": parent,
            "mrecep_target": mrecep,
            "toggle_target": None,
            "object_sliced": False,
        },
    }


HEAT = rec("pick_heat_then_place_in_recep", "Apple", "GarbageCan")
SLICED = rec("pick_and_place_simple", "Apple", "Fridge")
SLICED["pddl_params"] = dict(SLICED["pddl_params"], object_sliced=True)
MOV = rec("pick_and_place_with_movable_recep", "Pencil", "Desk", "Mug")


@pytest.mark.parametrize(
    ("text", "record", "reason"),
    [
        ("Put a heated apple in the garbage can.", HEAT, None),
        ("Microwave an apple, then put it in the trash.", HEAT, None),  # the appliance says it
        ("Put an apple in the garbage can.", HEAT, "type_unsaid"),
        ("Put a heated potato in the garbage can.", HEAT, "argument_unnamed"),
        ("Put a pencil in a mug and the mug on the desk.", MOV, None),
        ("Put a pencil on the desk.", MOV, "type_unsaid"),
        (
            "Put a pencil in a cup on the shelf.",
            MOV,
            "argument_unnamed",
        ),  # a cup may be a Mug; the shelf is not
        (
            "Put a cup with a knife in it in the sink.",
            rec("pick_and_place_with_movable_recep", "Cup", "Cup", "SinkBasin"),
            "gt_malformed",
        ),
        ("Put an apple slice in the fridge.", dict(SLICED), None),
        ("Put an apple in the fridge.", dict(SLICED), "sliced_unsaid"),
        ("Put two pencils in the drawer.", rec("pick_two_obj_and_place", "Pencil", "Drawer"), None),
        ("Put a pencil in the drawer.", rec("pick_two_obj_and_place", "Pencil", "Drawer"), "type_unsaid"),
    ],
)
def test_screen(text: str, record: dict[str, Any], reason: str | None) -> None:
    assert screen(text, record) == reason
