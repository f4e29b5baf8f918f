"""Shared helpers of the planning tests: minimal ALFRED problems, one per skill."""

from __future__ import annotations

from pathlib import Path

from egoagent.planning.api import ExploreSpec, ProblemSpec

DATA = Path(__file__).resolve().parent / "data"

BASE_OBJECTS = {"loc_0": "location", "loc_1": "location"}


def skill_problem(name: str) -> tuple[ProblemSpec, list[tuple[str, ...]]]:
    """A minimal problem for one skill of the ALFRED domain and the plan expected for it."""
    objs = dict(BASE_OBJECTS)
    init: set[tuple[str, ...]] = {("atLocation", "loc_0")}
    at = ("atLocation", "loc_0")
    cases: dict[str, tuple[dict[str, str], set[tuple[str, ...]], str, list[tuple[str, ...]]]] = {
        "move": ({}, set(), "(atLocation loc_1)", [("move", "loc_0", "loc_1")]),
        "pickupObject": (
            {"apple_1": "obj"},
            {("objectAtLocation", "apple_1", "loc_0"), ("pickupable", "apple_1")},
            "(holds apple_1)",
            [("pickupObject", "loc_0", "apple_1")],
        ),
        "pickupObjectFrom": (
            {"apple_1": "obj", "countertop_1": "receptacle"},
            {
                ("objectAtLocation", "apple_1", "loc_0"),
                ("pickupable", "apple_1"),
                ("inReceptacle", "apple_1", "countertop_1"),
                ("isInReceptacle", "apple_1"),
                ("receptacleAtLocation", "countertop_1", "loc_0"),
            },
            "(holds apple_1)",
            [("pickupObjectFrom", "loc_0", "apple_1", "countertop_1")],
        ),
        "pickupObjectFromObject": (
            {"apple_1": "obj", "bowl_1": "obj"},
            {
                ("objectAtLocation", "apple_1", "loc_0"),
                ("objectAtLocation", "bowl_1", "loc_0"),
                ("pickupable", "apple_1"),
                ("inReceptacleObject", "apple_1", "bowl_1"),
                ("isInReceptacle", "apple_1"),
            },
            "(holds apple_1)",
            [("pickupObjectFromObject", "loc_0", "apple_1", "bowl_1")],
        ),
        "putObject": (
            {"apple_1": "obj", "countertop_1": "receptacle"},
            {
                ("holds", "apple_1"),
                ("holdsAny",),
                ("receptacleAtLocation", "countertop_1", "loc_1"),
                ("canContain", "countertop_1", "apple_1"),
            },
            "(inReceptacle apple_1 countertop_1)",
            [("move", "loc_0", "loc_1"), ("putObject", "loc_1", "apple_1", "countertop_1")],
        ),
        "putObjectInObject": (
            {"apple_1": "obj", "bowl_1": "obj"},
            {
                ("holds", "apple_1"),
                ("holdsAny",),
                ("objectAtLocation", "bowl_1", "loc_0"),
                ("isReceptacleObject", "bowl_1"),
                ("canContainObject", "bowl_1", "apple_1"),
            },
            "(inReceptacleObject apple_1 bowl_1)",
            [("putObjectInObject", "loc_0", "apple_1", "bowl_1")],
        ),
        "openObject": (
            {"fridge_1": "receptacle"},
            {("receptacleAtLocation", "fridge_1", "loc_0"), ("openable", "fridge_1")},
            "(isOpen fridge_1)",
            [("openObject", "loc_0", "fridge_1")],
        ),
        "closeObject": (
            {"fridge_1": "receptacle"},
            {("receptacleAtLocation", "fridge_1", "loc_0"), ("openable", "fridge_1"), ("isOpen", "fridge_1")},
            "(not (isOpen fridge_1))",
            [("closeObject", "loc_0", "fridge_1")],
        ),
        "toggleOn": (
            {"desklamp_1": "obj"},
            {("objectAtLocation", "desklamp_1", "loc_0"), ("toggleable", "desklamp_1")},
            "(isToggled desklamp_1)",
            [("toggleOn", "loc_0", "desklamp_1")],
        ),
        "toggleOff": (
            {"desklamp_1": "obj"},
            {
                ("objectAtLocation", "desklamp_1", "loc_0"),
                ("toggleable", "desklamp_1"),
                ("isToggled", "desklamp_1"),
            },
            "(not (isToggled desklamp_1))",
            [("toggleOff", "loc_0", "desklamp_1")],
        ),
        "sliceObject": (
            {"apple_1": "obj", "knife_1": "obj"},
            {
                ("objectAtLocation", "apple_1", "loc_0"),
                ("sliceable", "apple_1"),
                ("holds", "knife_1"),
                ("holdsAny",),
                ("slicer", "knife_1"),
            },
            "(isSliced apple_1)",
            [("sliceObject", "loc_0", "apple_1", "knife_1")],
        ),
    }
    for skill, (pred, rec) in {
        "heatObject": ("heatable", "heater"),
        "coolObject": ("coolable", "cooler"),
        "cleanObject": ("cleanable", "cleaner"),
    }.items():
        cases[skill] = (
            {"potato_1": "obj", "appliance_1": "receptacle"},
            {
                ("holds", "potato_1"),
                ("holdsAny",),
                (pred, "potato_1"),
                (rec, "appliance_1"),
                ("receptacleAtLocation", "appliance_1", "loc_0"),
            },
            f"({'is' + pred[:-4].capitalize() + 'ed'} potato_1)",
            [(skill, "loc_0", "potato_1", "appliance_1")],
        )
    extra_objs, extra_init, goal, expected = cases[name]
    objs.update(extra_objs)
    init |= extra_init | {at}
    return ProblemSpec(f"skill-{name.lower()}", objs, init, goal), expected


SKILLS = (
    "move",
    "pickupObject",
    "pickupObjectFrom",
    "pickupObjectFromObject",
    "putObject",
    "putObjectInObject",
    "openObject",
    "closeObject",
    "toggleOn",
    "toggleOff",
    "heatObject",
    "coolObject",
    "cleanObject",
    "sliceObject",
)


def fridge_exploration() -> ProblemSpec:
    """The openObject problem with an unseen location and the closed fridge as exploration anchors."""
    spec, _ = skill_problem("openObject")
    spec.objects["loc_2"] = "location"
    spec.explore = ExploreSpec(("loc_2", "fridge_1"), {"move": "?to", "openObject": "?r"})
    return spec
