"""A corridor world with lamps: a second, tiny domain package for testing the generic loop (not ALFRED).

The corridor has cells 0..n-1; the agent sees its own cell and the next one on each side. Lamps stand in some
cells; ``switch`` turns on the lamp where the agent stands (a ``dud`` lamp never lights). The goal is a sequence of
lamps to turn on in order; the environment's goal progress counts the lamps lit in that order, as a verifier of
ordered missions would.
"""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from egoagent.agent.domain import (
    Anchor,
    ExplorationModel,
    Feedback,
    GoalError,
    MissedEffect,
    OrderedGoal,
    Probe,
    SkillError,
    TaskBrief,
)
from egoagent.planning.api import Atom, ExploreSpec, ProblemSpec

PDDL = Path(__file__).resolve().parent / "data" / "corridor.pddl"


class CorridorTask(BaseModel):
    task_id: str = "corridor"
    seed: int = 0
    length: int = 12
    start: int = 5
    lamps: dict[str, int] = {"a": 3, "b": 10}
    order: tuple[str, ...] = ("b", "a")  # the mission: light b, then a
    dud: str | None = None
    expert_path_length: int | None = None

    @property
    def goal(self) -> str:  # what the domain is told (``TaskBrief``): the mission, and the lamps' names
        return ",".join(self.order)

    @property
    def description(self) -> str:
        return "lamps " + " ".join(sorted(self.lamps))


@dataclass(frozen=True)
class Act:
    name: str  # "left", "right", "switch"
    object_id: str | None = None


@dataclass(frozen=True)
class Obs:
    pos: int
    seen: dict[int, str | None]  # visible cell -> the lamp there (None: an empty cell)
    lit: frozenset[str]
    step: int
    moved: bool


class CorridorEnv:
    def __init__(self) -> None:
        self.lit_order: list[str] = []

    def reset(self, task: CorridorTask) -> tuple[Obs, Feedback]:
        self.t, self.pos, self.steps, self.failures = task, task.start, 0, 0
        self.lit_order = []
        return self._obs(True), self._fb(True, "")

    def step(self, action: Act) -> tuple[Obs, Feedback]:
        self.steps += 1
        ok, err = True, ""
        if action.name in ("left", "right"):
            to = self.pos + (1 if action.name == "right" else -1)
            ok = 0 <= to < self.t.length
            self.pos = to if ok else self.pos
            err = "" if ok else "a wall"
        elif action.name == "switch":
            here = [k for k, c in self.t.lamps.items() if c == self.pos]
            ok = bool(here)
            if here and here[0] != self.t.dud and here[0] not in self.lit_order:
                self.lit_order.append(here[0])
            err = "" if ok else "no lamp here"
        self.failures += not ok
        return self._obs(ok), self._fb(ok, err)

    def diagnose(self, failure_mode: str, goal: OrderedGoal) -> str:
        return failure_mode

    def record(self) -> dict[str, Any]:
        return {"result": {"lit": list(self.lit_order)}}

    def _obs(self, ok: bool) -> Obs:
        where = {c: k for k, c in self.t.lamps.items()}
        seen = {c: where.get(c) for c in (self.pos - 1, self.pos, self.pos + 1) if 0 <= c < self.t.length}
        return Obs(self.pos, seen, frozenset(self.lit_order), self.steps, ok)

    def _fb(self, ok: bool, err: str) -> Feedback:
        order = list(self.t.order)
        met = 0
        for lamp in self.lit_order:  # lamps lit in the mission's order
            if met < len(order) and lamp == order[met]:
                met += 1
        return Feedback(
            success=ok,
            error=err,
            step=self.steps,
            failures=self.failures,
            done=self.steps >= 200,
            goal_met=met,
            goal_total=len(order),
        )


@dataclass
class CorridorMS:
    pos: int = 0
    cells: set[int] = field(default_factory=set)
    visited: set[int] = field(default_factory=set)
    lamps: dict[str, int] = field(default_factory=dict)
    lit: frozenset[str] = frozenset()
    step: int = 0

    def update(self, obs: Obs) -> None:
        self.pos, self.step, self.lit = obs.pos, obs.step, obs.lit
        self.visited.add(obs.pos)
        self.cells.update(obs.seen)
        self.lamps.update({k: c for c, k in obs.seen.items() if k is not None})


@dataclass
class Built:
    spec: ProblemSpec
    cells: dict[str, int]


def cname(c: int) -> str:
    return f"c{c}"


class CorridorDomain:
    name = "corridor"
    pddl_path = PDDL

    def __init__(self, anchor_types: tuple[str, ...] = ("location",)) -> None:
        self.exploration = ExplorationModel(anchor_types, {"move": "?to"})

    def new_mental_state(self) -> CorridorMS:
        return CorridorMS()

    def goal(self, task: TaskBrief, obs: Obs, goal_text: str | None) -> OrderedGoal:
        order = tuple((goal_text or task.goal).split(","))
        if any(k not in task.description.split()[1:] for k in order):
            raise GoalError(f"no such lamp in {order}")
        return OrderedGoal(order, ", then ".join(order))

    def initial_actions(self, ms: CorridorMS, rng: random.Random) -> Iterator[Probe]:
        return iter(())

    def stage_holds(self, ms: CorridorMS, stage: str) -> bool:
        return stage in ms.lit

    def build_problem(
        self,
        ms: CorridorMS,
        stage: str,
        name: str,
        *,
        anchors: Sequence[Anchor] = (),
        explore: ExploreSpec | None = None,
        distrust: frozenset[Atom] = frozenset(),
    ) -> Built:
        objs = {cname(c): "cell" for c in ms.cells} | {k: "lamp" for k in ms.lamps} | {stage: "lamp"}
        init: set[Atom] = {("at", cname(ms.pos))}
        init |= {("adj", cname(c), cname(c + d)) for c in ms.cells for d in (-1, 1) if c + d in ms.cells}
        init |= {("lampAt", k, cname(c)) for k, c in ms.lamps.items()}
        init |= {("on", k) for k in ms.lit}
        init -= distrust
        return Built(ProblemSpec(name, objs, init, f"(on {stage})", explore), {cname(c): c for c in ms.cells})

    def anchors(self, ms: CorridorMS, stage: str, given_up: frozenset[str]) -> list[Anchor]:
        edge = sorted(c for c in ms.cells - ms.visited if cname(c) not in given_up)
        edge.sort(key=lambda c: abs(c - ms.pos))
        return [Anchor(cname(c), "location", cname(c), c) for c in edge[:2]]

    def expand(self, step: Atom, bp: Built, ms: CorridorMS) -> Iterator[Act]:
        name = step[0].lower()
        if name == "move":
            if step[2] not in bp.cells:
                raise SkillError(f"no cell {step[2]}")
            while ms.pos != bp.cells[step[2]]:
                yield Act("right" if bp.cells[step[2]] > ms.pos else "left")
        elif name == "switchon":
            yield Act("switch", step[2])
        else:
            raise SkillError(f"no skill for {step}")

    def check_effect(self, step: Atom, bp: Built, ms: CorridorMS) -> MissedEffect | None:
        if step[0].lower() == "switchon" and step[2] not in ms.lit:
            return MissedEffect(f"{step[2]} did not light", frozenset({("lampAt", step[2], step[1])}))
        return None

    def action_failure_mode(self, action: Any | None) -> str:
        return (
            "collision" if action is not None and action.name in ("left", "right") else "interaction_failed"
        )

    def no_plan_mode(self, ms: CorridorMS, stage: str) -> str:
        return "object_not_found" if stage not in ms.lamps else "other"


# -- the package interface of a domain (what egoagent.domains and egoagent.envs load by name) -------------------
def make_domain(config: Any = None) -> CorridorDomain:
    return CorridorDomain()


def make_env(config: Any = None) -> CorridorEnv:
    return CorridorEnv()


def make_task(name: str, seed: int = 0) -> CorridorTask:
    """Task ``ba``: light b, then a; the seed moves the start along the corridor."""
    from egoagent.errors import UserError

    if not name or set(name) - {"a", "b"}:
        raise UserError(f"unknown corridor task {name!r}", "name lamps to light in order, e.g. ba")
    return CorridorTask(task_id=f"{name}/{seed}", seed=seed, start=4 + seed % 4, order=tuple(name))
