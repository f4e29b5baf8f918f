"""Which human descriptions cannot be read to their record's goal by any parser: a mechanical screen.

The ground truth of ``valid_seen.jsonl`` was recovered from expert plans, and people wrote the descriptions
without seeing those plans' class names, so some pairs disagree. ``screen(text, record)`` names the first reason
a description could not yield its record's exact goal, or None:

- ``gt_malformed``: the record's parameters are impossible for its task type (a movable-receptacle task whose
  movable receptacle is not one of ALFRED's movable classes, or equals the final receptacle or the object);
- ``type_unsaid``: the text has no word for the step that sets the task type apart (heating and no heat word nor
  microwave or stove; two objects and no count word nor plural; a movable-receptacle task and no container named);
- ``sliced_unsaid``: the goal wants the object sliced and the text has no word of cutting ("slice", "piece");
- ``argument_unnamed``: some goal argument's class is named by none of the text's names, as the lexicon
  (``egoagent/language/vocab.py``) reads them ("spoon" for a Ladle, "rack" for a Shelf). This depends on the
  lexicon: a name it lacks counts here too, so the benchmark lists every screened description for a reader.

It reads nothing but the text and the record, and no parser output; the parser never reads it.
"""

from __future__ import annotations

import re
from typing import Any

from egoagent.language.model import CUES, STATE_WORDS
from egoagent.language.vocab import LAMPS, MOVABLE_RECEPTACLES, Mention, find_mentions, without_names

REASONS = ("gt_malformed", "type_unsaid", "sliced_unsaid", "argument_unnamed")
_SAYS = {k: re.compile(v) for k, v in CUES.items()}
_APPLIANCE = {
    "heat": {"Microwave", "StoveBurner"},
    "cool": {"Fridge"},
    "clean": {"SinkBasin", "BathtubBasin"},
}
_STEP = {
    "pick_heat_then_place_in_recep": "heat",
    "pick_cool_then_place_in_recep": "cool",
    "pick_clean_then_place_in_recep": "clean",
}


def _malformed(task_type: str, p: dict[str, Any]) -> bool:
    if task_type != "pick_and_place_with_movable_recep":
        return False
    m = p.get("mrecep_target")
    return m not in MOVABLE_RECEPTACLES or m in (p.get("parent_target"), p.get("object_target"))


def _type_said(text: str, ms: list[Mention], named: set[str], task_type: str, p: dict[str, Any]) -> bool:
    low = text.lower()
    if task_type in _STEP:
        step = _STEP[task_type]
        return bool(STATE_WORDS[step].search(without_names(low, ms))) or bool(named & _APPLIANCE[step])
    if task_type == "look_at_obj_in_light":
        return bool(_SAYS["look"].search(low) or _SAYS["light"].search(low)) or bool(named & LAMPS)
    if task_type == "pick_two_obj_and_place":
        obj = p.get("object_target")
        return bool(_SAYS["two"].search(low)) or any(m.plural and obj in m.classes for m in ms)
    if task_type == "pick_and_place_with_movable_recep":
        return bool(named & MOVABLE_RECEPTACLES)
    return True


def _arguments_named(named: set[str], task_type: str, p: dict[str, Any]) -> bool:
    keys = ["object_target", "parent_target", "mrecep_target"]
    if task_type == "look_at_obj_in_light":
        keys = ["object_target"]  # the lamp may go unnamed: "turn on the light"
    return all(p.get(k) is None or p[k] in named for k in keys)


def screen(text: str, record: dict[str, Any]) -> str | None:
    """The first reason ``text`` cannot yield ``record``'s goal, or None if nothing stands in the way."""
    task_type, p = record["task_type"], record["pddl_params"]
    if _malformed(task_type, p):
        return "gt_malformed"
    ms = find_mentions(text)
    named = {c for m in ms for c in m.classes}
    if not _type_said(text, ms, named, task_type, p):
        return "type_unsaid"
    if p.get("object_sliced") and not _SAYS["slice"].search(text.lower()):
        return "sliced_unsaid"
    if not _arguments_named(named, task_type, p):
        return "argument_unnamed"
    return None
