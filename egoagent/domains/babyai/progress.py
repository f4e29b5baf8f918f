"""What the agent has done towards each clause of the mission, mirrored from its own actions as BabyAI's verifier
judges them: a "go to" holds after any action that leaves a matching object in front of the agent; "pick up",
"open" and "put next to" hold after the pick-up, toggle or drop that does it. A stage's clauses latch in any
order; the next stage starts with the action that completed the one before (the verifier passes that action on).

Objects match a description by type, colour and, for location words, by where they stood relative to the start
pose, among the objects of the start room. Objects revealed by opening a box never match: the verifier resolves
its descriptions over the grid as generated.
"""

from __future__ import annotations

from dataclasses import dataclass

from egoagent.domains.babyai.mission import Clause, Mission, ObjDesc
from egoagent.domains.babyai.state import DIRS, Cell, Event, MentalState, Thing


@dataclass(frozen=True)
class Stage:
    """One stage of an ordered mission: its index, its clauses (in any order) and the mission it belongs to."""

    index: int
    clauses: tuple[Clause, ...]
    mission: Mission


def stages_of(mission: Mission) -> tuple[Stage, ...]:
    return tuple(Stage(i, cl, mission) for i, cl in enumerate(mission.stages))


def matches(ms: MentalState, t: Thing, desc: ObjDesc, room: set[Cell] | None = None) -> bool:
    if (
        t.from_box
        or (desc.type is not None and t.type != desc.type)
        or (desc.color and t.color != desc.color)
    ):
        return False
    if desc.loc is None:
        return True
    if t.origin not in (room if room is not None else ms.start_room()):
        return False
    v = t.origin  # the start cell is the frame's origin
    d1 = DIRS[ms.start_dir]
    d2 = (-d1[1], d1[0])
    front, right = v[0] * d1[0] + v[1] * d1[1], v[0] * d2[0] + v[1] * d2[1]
    return {"front": front > 0, "behind": front < 0, "right": right > 0, "left": right < 0}[desc.loc]


def candidates(ms: MentalState, desc: ObjDesc, room: set[Cell] | None = None) -> list[Thing]:
    room = room if room is not None or desc.loc is None else ms.start_room()
    return [t for t in ms.things.values() if matches(ms, t, desc, room)]


def _done_by(ms: MentalState, c: Clause, e: Event, room: set[Cell]) -> bool:
    things = ms.things
    if c.kind == "goto":
        return e.facing is not None and matches(ms, things[e.facing], c.obj, room)
    if c.kind == "pickup":
        return e.picked is not None and matches(ms, things[e.picked], c.obj, room)
    if c.kind == "open":
        return e.opened is not None and matches(ms, things[e.opened], c.obj, room)
    assert c.fixed is not None
    return (
        e.dropped is not None
        and matches(ms, things[e.dropped], c.obj, room)
        and any(matches(ms, things[n], c.fixed, room) for n in e.next_to)
    )


def replay(ms: MentalState, mission: Mission) -> tuple[int, frozenset[int]]:
    """The current stage's index (``len(stages)`` when all are done) and which of its clauses already hold."""
    room = ms.start_room()
    stages = stages_of(mission)
    i, latched = 0, set()
    for e in ms.events:
        while i < len(stages):
            cl = stages[i].clauses
            latched |= {k for k, c in enumerate(cl) if k not in latched and _done_by(ms, c, e, room)}
            if len(latched) < len(cl):
                break
            i, latched = i + 1, set()  # the same action is judged again by the next stage
        if i >= len(stages):
            break
    return i, frozenset(latched)
