"""ALFRED-style template descriptions for generated episodes (where no human-written description exists).

The phrasing follows ALFRED's templated goal descriptions ("Put a clean cloth in the bathtub."); a variant is chosen
deterministically per episode so a suite is not one sentence per task type.
"""

from __future__ import annotations

import random
import re

from egoagent.catalogue import TaskParams

# Class names as people say them (the rest: CamelCase split into lower-case words).
SPOKEN = {
    "CounterTop": "counter",
    "SinkBasin": "sink",
    "BathtubBasin": "bathtub",
    "TVStand": "TV stand",
    "CD": "CD",
    "StoveBurner": "stove",
    "GarbageCan": "trash can",
    "HandTowelHolder": "hand towel holder",
    "ToiletPaperHanger": "toilet paper hanger",
}

TEMPLATES: dict[str, tuple[str, ...]] = {
    "pick_and_place_simple": (
        "Put {a_obj} {on} the {recep}.",
        "Place {a_obj} {on} the {recep}.",
        "Move {a_obj} to the {recep}.",
    ),
    "pick_two_obj_and_place": (
        "Put two {objs} {on} the {recep}.",
        "Place two {objs} {on} the {recep}.",
        "Move two {objs} to the {recep}.",
    ),
    "look_at_obj_in_light": (
        "Examine {a_obj} by the light of the {toggle}.",
        "Look at {a_obj} under the {toggle}.",
        "Hold {a_obj} and turn on the {toggle}.",
    ),
    "pick_clean_then_place_in_recep": (
        "Put a clean {obj} {on} the {recep}.",
        "Rinse {a_obj} and put it {on} the {recep}.",
        "Wash {a_obj}, then place it {on} the {recep}.",
    ),
    "pick_heat_then_place_in_recep": (
        "Put a hot {obj} {on} the {recep}.",
        "Heat {a_obj} and put it {on} the {recep}.",
        "Warm up {a_obj} in the microwave, then place it {on} the {recep}.",
    ),
    "pick_cool_then_place_in_recep": (
        "Put a cold {obj} {on} the {recep}.",
        "Chill {a_obj} and put it {on} the {recep}.",
        "Cool {a_obj} in the fridge, then place it {on} the {recep}.",
    ),
    "pick_and_place_with_movable_recep": (
        "Put {a_obj} in {a_mrecep} and put the {mrecep} {on} the {recep}.",
        "Place {a_mrecep} with {a_obj} in it {on} the {recep}.",
        "Move {a_obj} in {a_mrecep} to the {recep}.",
    ),
    "pick_two_diff_obj_and_place": (
        "Put {a_obj} and {a_obj2} {on} the {recep}.",
        "Place {a_obj} and {a_obj2} {on} the {recep}.",
    ),
    "pick_clean_and_heat_then_place_in_recep": (
        "Put a clean, hot {obj} {on} the {recep}.",
        "Wash {a_obj}, heat it, and put it {on} the {recep}.",
    ),
    "pick_clean_and_cool_then_place_in_recep": (
        "Put a clean, cold {obj} {on} the {recep}.",
        "Rinse {a_obj}, chill it, and put it {on} the {recep}.",
    ),
    "pick_heat_and_cool_then_place_in_recep": (
        "Put {a_obj} that was heated and then cooled {on} the {recep}.",
        "Heat {a_obj}, then cool it, and put it {on} the {recep}.",
    ),
    "pick_and_place_in_drawer": (
        "Put {a_obj} in a drawer.",
        "Place {a_obj} in the drawer.",
    ),
}
INSIDE = frozenset(
    {"Fridge", "Microwave", "Drawer", "Cabinet", "Box", "Bowl", "Cup", "Mug", "Pot", "Pan", "Safe"}
)
INSIDE |= {"GarbageCan", "SinkBasin", "BathtubBasin", "Sink", "Bathtub", "LaundryHamper", "Toilet"}


def spoken(cls: str) -> str:
    """``DiningTable`` -> ``dining table``."""
    if cls in SPOKEN:
        return SPOKEN[cls]
    return " ".join(w.lower() for w in re.findall(r"[A-Z][a-z]*|[a-z]+|\d+", cls)) or cls.lower()


def _a(word: str) -> str:
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word}"


def _plural(word: str) -> str:
    if word.endswith(("s", "x", "ch", "sh")):
        return word + "es"
    if word.endswith("y") and word[-2:-1] not in "aeiou":
        return word[:-1] + "ies"
    if word.endswith("fe"):
        return word[:-2] + "ves"
    return word + "s"


def describe(task_type: str, p: TaskParams, seed: int) -> str:
    """A template description of the task (deterministic in ``seed``)."""
    obj = spoken(p.object_target or "object")
    if p.object_sliced:
        obj = f"sliced {obj}" if task_type != "pick_two_obj_and_place" else obj
    recep_cls = p.parent_target or "Drawer"
    words = {
        "obj": obj,
        "a_obj": _a(obj),
        "objs": ("sliced " if p.object_sliced else "") + _plural(spoken(p.object_target or "object")),
        "obj2": spoken(p.object2_target or ""),
        "a_obj2": _a(spoken(p.object2_target or "object")),
        "recep": spoken(recep_cls),
        "on": "in" if recep_cls in INSIDE else "on",
        "toggle": spoken(p.toggle_target or "lamp"),
        "mrecep": spoken(p.mrecep_target or ""),
        "a_mrecep": _a(spoken(p.mrecep_target or "container")),
    }
    options = TEMPLATES[task_type]
    return random.Random(f"describe/{task_type}/{seed}").choice(options).format(**words)
