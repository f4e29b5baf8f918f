"""ALFRED's task parameters: the one model of them, for the goal catalogue, the simulator's tasks and the suites.

``TaskParams`` is ALFRED's ``pddl_params`` (class names, None where a parameter does not apply) plus
``object2_target`` for the paper's new task types. It is a frozen pydantic dataclass: hashable, built by position or
by name as a plain dataclass is, its fields checked when it is made (an unknown field is refused), and a field of
``TaskSpec`` that reads and writes the same JSON as before (the six fields in this order).
"""

from __future__ import annotations

from pydantic import ConfigDict
from pydantic.dataclasses import dataclass


@dataclass(frozen=True, config=ConfigDict(extra="forbid"))
class TaskParams:
    """ALFRED's task parameters (``pddl_params`` of its task files), plus ``object2_target`` for the new types."""

    object_target: str | None = None
    parent_target: str | None = None
    mrecep_target: str | None = None
    toggle_target: str | None = None
    object_sliced: bool = False
    object2_target: str | None = None
