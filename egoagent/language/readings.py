"""What a parse returns: a reading of a description (task type, parameters, confidence) and the parse's result
(the best reading, its goal, the next best readings), apart from the parser so that what ranks readings does not
import the parser."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from egoagent.catalogue import TaskParams
from egoagent.formulas import FormulaGoal
from egoagent.goals import Goal


@dataclass(frozen=True)
class Reading:
    """One interpretation: task type, parameters, and how likely it is."""

    task_type: str
    params: TaskParams
    confidence: float
    # False if a class of it is one the text names by another class's name only (a class alike the one named):
    # an agent believes such a reading only once it has nothing left to explore
    said: bool = True

    def to_json(self) -> dict[str, Any]:
        p = self.params
        d: dict[str, Any] = {
            "task_type": self.task_type,
            "pddl_params": {
                "object_target": p.object_target,
                "parent_target": p.parent_target,
                "mrecep_target": p.mrecep_target,
                "toggle_target": p.toggle_target,
                "object_sliced": p.object_sliced,
            },
        }
        if p.object2_target:
            d["pddl_params"]["object2_target"] = p.object2_target
        d["confidence"] = round(self.confidence, 4)
        return d


@dataclass(frozen=True)
class ParseResult:
    """The best reading of a description, its goal, and the next best readings."""

    text: str
    task_type: str
    params: TaskParams
    goal: Goal | FormulaGoal
    confidence: float
    alternatives: tuple[Reading, ...] = field(default=())
    # the next readings kept as goal hypotheses (``language.hypotheses`` of them; the alternatives come first)
    hypotheses: tuple[Reading, ...] = field(default=())

    def to_json(self) -> dict[str, Any]:
        """``{"task_type", "pddl_params": {...}, "goal": "<PDDL>", "confidence"}`` as in the shared data file."""
        d = Reading(self.task_type, self.params, self.confidence).to_json()
        conf = d.pop("confidence")
        d["goal"] = self.goal.to_pddl()
        d["confidence"] = conf
        return d

    def dumps(self) -> str:
        return json.dumps(self.to_json())
