"""A plain keyword-matching parser, the baseline the language benchmark compares the model with."""

from __future__ import annotations

import re

from egoagent.catalogue import TaskParams
from egoagent.language.vocab import LAMPS, MOVABLE_RECEPTACLES, PICKUPABLE, RECEPTACLES, find_mentions


def keyword_parse(text: str) -> tuple[str, TaskParams]:
    """Task type from cue words; the first pickable name is the object, the last receptacle name the target."""
    low = text.lower()
    ms = find_mentions(text)
    objs = [m.cls for m in ms if m.cls in PICKUPABLE]
    receps = [m.cls for m in ms if m.cls in RECEPTACLES]
    lamps = [m.cls for m in ms if m.cls in LAMPS]
    obj = objs[0] if objs else None
    movable = [c for c in objs[1:] if c in MOVABLE_RECEPTACLES and c != obj]
    if lamps or re.search(r"\b(lamp|light)\b", low):
        task = "look_at_obj_in_light"
    elif re.search(r"\b(heat\w*|hot|warm\w*|microwav\w*|cook\w*)\b", low):
        task = "pick_heat_then_place_in_recep"
    elif re.search(r"\b(cool\w*|cold|chill\w*|refrigerat\w*)\b", low):
        task = "pick_cool_then_place_in_recep"
    elif re.search(r"\b(clean\w*|wash\w*|rins\w*)\b", low):
        task = "pick_clean_then_place_in_recep"
    elif re.search(r"\b(two|both|pair)\b", low):
        task = "pick_two_obj_and_place"
    elif movable:
        task = "pick_and_place_with_movable_recep"
    else:
        task = "pick_and_place_simple"
    sliced = bool(re.search(r"\b(slice\w*|piece|cut)\b", low))
    if task == "look_at_obj_in_light":
        return task, TaskParams(obj, toggle_target=lamps[0] if lamps else "DeskLamp")
    parent = next((c for c in reversed(receps) if c != obj), None)
    mrecep = movable[0] if task == "pick_and_place_with_movable_recep" else None
    return task, TaskParams(obj, parent, mrecep_target=mrecep, object_sliced=sliced)
