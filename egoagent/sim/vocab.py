"""ALFRED's vocabulary: object and receptacle classes, their affordances, and the task-to-room table.

The facts come from ALFRED's own constants (``alfworld/gen/constants.py`` of the alfworld 0.4.2 wheel, MIT),
extracted by ``scripts/convert_alfred.py`` into ``egoagent/data/alfred_constants.json`` and loaded once here.
Sliced pieces (``AppleSliced``) have their own rules (``SLICED_RECEPTACLE_OBJECTS``, ``PIECES``): slicing marks
``isSliced`` on the whole object and spawns pieces of ``<Class>Sliced`` as objects of their own.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from egoagent.errors import UserError

DATA_FILE = Path(__file__).resolve().parent.parent / "data" / "alfred_constants.json"


def _load() -> dict[str, Any]:
    return json.loads(DATA_FILE.read_text())


_C = _load()

OBJECT_CLASSES: tuple[str, ...] = tuple(_C["object_classes"])
RECEPTACLE_CLASSES: frozenset[str] = frozenset(_C["receptacle_classes"])
MOVABLE_RECEPTACLES: frozenset[str] = frozenset(_C["movable_receptacles"])
STATIC_RECEPTACLES: frozenset[str] = RECEPTACLE_CLASSES - MOVABLE_RECEPTACLES
OPENABLE: frozenset[str] = frozenset(_C["openable"])
# VAL_RECEPTACLE_OBJECTS: receptacle class -> the object classes it accepts.
RECEPTACLE_OBJECTS: dict[str, frozenset[str]] = {r: frozenset(o) for r, o in _C["receptacle_objects"].items()}
PICKUPABLE: frozenset[str] = frozenset(_C["pickupable"])
TOGGLEABLE: frozenset[str] = frozenset(_C["toggleable"])
SLICEABLE: frozenset[str] = frozenset(_C["sliceable"])
HEATABLE: frozenset[str] = frozenset(_C["heatable"])
COOLABLE: frozenset[str] = frozenset(_C["coolable"])
CLEANABLE: frozenset[str] = frozenset(_C["cleanable"])
SLICERS: frozenset[str] = frozenset(_C["slicers"])
LAMPS: frozenset[str] = frozenset({"DeskLamp", "FloorLamp"})
# Sliced pieces: receptacle class -> the piece classes it accepts; the pieces' affordances.
SLICED_RECEPTACLE_OBJECTS: dict[str, frozenset[str]] = {
    r: frozenset(o) for r, o in _C.get("receptacle_objects_sliced", {}).items()
}
PIECES: frozenset[str] = frozenset(f"{c}Sliced" for c in SLICEABLE)
HEATABLE_PIECES: frozenset[str] = frozenset(_C.get("heatable_sliced", ()))
COOLABLE_PIECES: frozenset[str] = frozenset(_C.get("coolable_sliced", ()))
CLEANABLE_PIECES: frozenset[str] = frozenset(_C.get("cleanable_sliced", ()))
PIECES_PER_SLICE = (
    3  # egoagent's choice (AI2-THOR cuts 7 to 10); enough for a piece to be placed and one to remain
)
# GOALS_VALID: ALFRED task type -> the room types it is generated in.
GOALS_VALID: dict[str, frozenset[str]] = {g: frozenset(r) for g, r in _C["goals_valid"].items()}
ROOM_TYPES: tuple[str, ...] = tuple(_C["scene_types"])
SCENE_RANGES: dict[str, tuple[int, int]] = {k: (v[0], v[1]) for k, v in _C["scene_types"].items()}
TRAIN_SCENES: tuple[int, ...] = tuple(_C["train_scenes"])
TEST_SCENES: tuple[int, ...] = tuple(_C["test_scenes"])
PROVENANCE: str = f"{_C['source']}; {_C['licence']}"

# Rooms of the paper's new task types (not in ALFRED's table): as their nearest ALFRED type allows.
NEW_GOALS_VALID: dict[str, frozenset[str]] = {
    "pick_two_diff_obj_and_place": GOALS_VALID["pick_two_obj_and_place"],
    "pick_clean_and_heat_then_place_in_recep": GOALS_VALID["pick_heat_then_place_in_recep"],
    "pick_clean_and_cool_then_place_in_recep": GOALS_VALID["pick_cool_then_place_in_recep"],
    "pick_heat_and_cool_then_place_in_recep": GOALS_VALID["pick_heat_then_place_in_recep"],
    "pick_and_place_in_drawer": GOALS_VALID["pick_and_place_simple"],
}
ALL_GOALS_VALID: dict[str, frozenset[str]] = {**GOALS_VALID, **NEW_GOALS_VALID}


def room_of(floor_plan: str | int) -> str:
    """The room type of a floor plan: ``FloorPlan12`` (or ``12``) -> ``Kitchen``."""
    text = str(floor_plan)
    digits = text.removeprefix("FloorPlan")
    if digits.isdigit():
        n = int(digits)
        for room, (lo, hi) in SCENE_RANGES.items():
            if lo <= n <= hi:
                return room
    raise UserError(
        f"unknown floor plan {floor_plan!r}",
        "use FloorPlan1-30 (kitchens), 201-230 (living rooms), 301-330 (bedrooms) or 401-430 (bathrooms)",
    )


def holders(object_classes: Iterable[str]) -> set[str]:
    """The receptacle classes ALFRED lets hold an object of any of ``object_classes`` (``RECEPTACLE_OBJECTS``)."""
    want = frozenset(object_classes)
    return {r for r, objs in RECEPTACLE_OBJECTS.items() if objs & want}


def accepts(receptacle_class: str, object_class: str) -> bool:
    """Whether ALFRED lets an object of ``object_class`` be put in/on a ``receptacle_class``."""
    return object_class in RECEPTACLE_OBJECTS.get(receptacle_class, frozenset()) or (
        object_class in SLICED_RECEPTACLE_OBJECTS.get(receptacle_class, frozenset())
    )


def piece_of(cls: str) -> str:
    """The class of the pieces slicing ``cls`` gives: ``Apple`` -> ``AppleSliced``."""
    return f"{cls}Sliced"


def pickupable(cls: str) -> bool:
    return cls in PICKUPABLE or cls in PIECES


def properties(cls: str) -> frozenset[str]:
    """The affordances of a class: pickupable, openable, toggleable, sliceable, heatable, coolable, cleanable, receptacle."""
    props = set()
    for name, members in (
        ("pickupable", PICKUPABLE | PIECES),
        ("openable", OPENABLE),
        ("toggleable", TOGGLEABLE),
        ("sliceable", SLICEABLE),
        ("heatable", HEATABLE | HEATABLE_PIECES),
        ("coolable", COOLABLE | COOLABLE_PIECES),
        ("cleanable", CLEANABLE | CLEANABLE_PIECES),
    ):
        if cls in members:
            props.add(name)
    if cls in RECEPTACLE_OBJECTS:
        props.add("receptacle")
    return frozenset(props)
