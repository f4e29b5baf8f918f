"""The planning layer's seam: what the agent hands over (a ground problem over a domain) and what comes back.

The agent describes its mental state as ``ProblemSpec`` (objects with types, true ground atoms, and a goal); the
planning layer writes it as PDDL with tarski, optionally extended for exploration (Algorithm 1's ExploreAct), and
dispatches it to a planner chosen by name through unified-planning. Every call yields a ``PlanningCall`` record,
never an exception that ends the episode.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

Status = Literal["solved", "unsolvable", "timeout", "error"]
Atom = tuple[str, ...]  # ("inReceptacle", "Apple_1", "Fridge_1"): predicate, then object names


@dataclass(frozen=True)
class ExploreSpec:
    """Algorithm 1's exploration problem: anchors not yet visited, and which actions explore them.

    ``actions`` maps an exploration action of the domain to the name of its parameter that takes the anchor
    (``{"move": "?to", "openObject": "?r"}``); ``anchors`` are the objects not yet visited. For each action a and
    anchor o the domain gains ExploreAct(a, o): a with (unvisited o) added to its precondition and (explored) and
    (not (unvisited o)) to its effect. The goal becomes (and (explored) (not (holdsAny))), or (explored) without
    ``hand_empty`` (a held thing that no known place can take is carried while exploring).
    ``exclude_actions`` drops actions from the exploration domain (irreversible ones, by the agent's option).
    """

    anchors: tuple[str, ...]
    actions: dict[str, str]
    exclude_actions: tuple[str, ...] = ()
    hand_empty: bool = True


@dataclass
class ProblemSpec:
    """A ground planning problem over a domain file, as the agent's mental state gives it."""

    name: str
    objects: dict[str, str]  # object name -> PDDL type (location, receptacle, obj, itemtype)
    init: set[Atom]
    goal: str  # a PDDL goal formula over the domain's predicates and the objects above
    explore: ExploreSpec | None = None


@dataclass
class PlanningCall:
    """The record of one planner call (it goes into the episode trace as is)."""

    planner: str
    status: Status
    plan: list[Atom] = field(
        default_factory=list
    )  # ("move", "loc_3", "loc_7"), lower-cased as the planner says
    reason: str = ""  # why it is not solved (error text, timeout), empty when solved
    mode: Literal["solve", "explore"] = "solve"
    times: dict[str, float] = field(default_factory=dict)  # build, write, translate, search, total (seconds)
    planner_time: float | None = None  # the planner's own time from its log (FD: translate + search)
    problem_size: dict[str, int] = field(default_factory=dict)  # objects, init atoms, actions
    validated: bool = False
    pddl_dir: str | None = None  # where domain and problem were saved with --save-pddl

    def to_json(self) -> dict[str, Any]:
        return {
            "planner": self.planner,
            "status": self.status,
            "mode": self.mode,
            "plan": [list(a) for a in self.plan],
            "reason": self.reason,
            "times": self.times,
            "planner_time": self.planner_time,
            "problem_size": self.problem_size,
            "validated": self.validated,
            "pddl_dir": self.pddl_dir,
        }
