"""BabyAI's exploration anchors, ranked: frontier spots (poses that would reveal unseen cells), closed doors with an
unseen side (opening one reveals a room) and boxes (opening one reveals what it holds).

A spot's cost is the steps to reach it less a bonus per unseen cell it would reveal; a door's is the steps to face
it plus a room's worth of bonus; boxes come only when neither is left (no box of BabyAI's levels holds the object
of a mission, and an opened box is gone). A locked door is offered only while a key of its colour is known: the
planner then finds the steps (fetch the key, unlock). Boxes and doors a mission clause may name are never opened
for exploration.
"""

from __future__ import annotations

from egoagent.agent.domain import Anchor
from egoagent.domains.babyai.mission import Clause
from egoagent.domains.babyai.navigate import search_through, unseen_in_cone, view_gain
from egoagent.domains.babyai.progress import matches
from egoagent.domains.babyai.state import DIRS, Cell, MentalState, add, neighbours

GAIN_WEIGHT = 0.1  # steps one unseen cell is worth (measured on 20 seeds of four levels against the bot)
GAIN_CAP = 40  # cells counted per pose at most
ROOM_GAIN = 40  # unseen cells opening a door onto unseen cells is taken to reveal
DOORS_LAST = 0  # 1: doors only once no frontier spot is left (rooms are seen whole first)
TIE_MARGIN = 0.5  # anchors this close to the best are offered together (the planner picks among them blindly)


def spot_name(cell: tuple[int, int], d: int) -> str:
    def n(v: int) -> str:
        return f"m{-v}" if v < 0 else str(v)

    return f"s_{n(cell[0])}_{n(cell[1])}_{d}"


DOOR_COST = 1.0  # steps to open a closed door on the way
UNLOCK_COST = 10.0  # a locked door whose key is known: fetching the key, roughly
UNBLOCK_COST = 6.0  # an item in front of a door: picking it up and putting it aside


def _extra(ms: MentalState, c: Cell, keys: set[str]) -> float | None:
    """What entering a cell the agent cannot walk into yet would cost, if the planner can make it free."""
    t = ms.thing_at(c)
    if t is None:
        return None
    if t.type == "door":
        if t.state == "locked":
            return UNLOCK_COST if t.color in keys else None
        return DOOR_COST
    if any(ms.cells.get(n) == "door" for n in neighbours(c)):
        return UNBLOCK_COST
    return None


def rank(
    ms: MentalState, clauses: list[Clause], given_up: frozenset[str], kinds: tuple[str, ...], limit: int
) -> list[Anchor]:
    scored: list[tuple[float, Anchor]] = []
    named = [c.obj for c in clauses] + [c.fixed for c in clauses if c.fixed is not None]
    doors = [
        t
        for t in ms.things.values()
        if t.type == "door"
        and t.pos is not None
        and t.state != "open"
        and t.id not in given_up
        and any(s not in ms.cells for s in ms.door_sides(t))
    ]
    # Where a door is worked from: facing it, or facing the item that stands in front of it (to move it aside).
    access: dict[tuple[int, int], list] = {}
    for t in doors:
        assert t.pos is not None
        access.setdefault(t.pos, []).append(t)
        for s in ms.door_sides(t):
            if (b := ms.thing_at(s)) is not None and b.type != "door":
                access.setdefault(s, []).append(t)
    offered: set[str] = set()
    keys = {t.color for t in ms.things.values() if t.type == "key" and (t.pos is not None or t.id == ms.held)}
    boxes = {
        t.pos: t
        for t in ms.things.values()
        if t.type == "box"
        and t.pos is not None
        and t.id not in given_up
        and not any(matches(ms, t, desc) for desc in named)
    }
    best = float("inf")
    box_scored: list[tuple[float, Anchor]] = []
    door_scored: list[tuple[float, Anchor]] = []
    for (cell, d), steps in search_through(ms, lambda c: _extra(ms, c, keys)):
        if steps > best + GAIN_WEIGHT * GAIN_CAP + TIE_MARGIN:
            break
        front = add(cell, DIRS[d])
        if "location" in kinds and ms.passable(cell):
            name = spot_name(cell, d)
            bound = unseen_in_cone(ms, (cell, d))
            if (
                bound
                and name not in given_up
                and steps - GAIN_WEIGHT * min(bound, GAIN_CAP) < best + TIE_MARGIN
            ):
                gain = len(view_gain(ms, (cell, d)))
                if gain:
                    score = steps - GAIN_WEIGHT * min(gain, GAIN_CAP)
                    scored.append((score, Anchor(name, "location", name, (cell, d))))
                    best = min(best, score)
        if "door" in kinds and front in access:
            for t in access.pop(front):
                if t.id in offered or (t.state == "locked" and t.color not in keys):
                    continue
                offered.add(t.id)
                extra = (4 if t.state == "locked" else 0) + (4 if front != t.pos else 0)
                score = steps + 1 - GAIN_WEIGHT * ROOM_GAIN + extra
                if DOORS_LAST:
                    door_scored.append((score, Anchor(t.id, "door", t.id, t)))
                else:
                    scored.append((score, Anchor(t.id, "door", t.id, t)))
                    best = min(best, score)
        if "box" in kinds and front in boxes:
            t = boxes.pop(front)
            box_scored.append((steps + 1.0, Anchor(t.id, "box", t.id, t)))
    pool = scored or door_scored or box_scored
    if not pool:
        return []
    pool.sort(key=lambda x: (x[0], x[1].name))
    top = pool[0][0]
    return [a for s, a in pool if s <= top + TIE_MARGIN][:limit]


def near(
    ms: MentalState,
    given_up: frozenset[str],
    kinds: tuple[str, ...],
    limit: int,
    cell: Cell,
) -> list[Anchor]:
    """Anchors for what a skill lacked near ``cell`` (a free cell to put an item down, a way to a thing): frontier
    spots and closed doors onto unseen cells, ranked by the steps to them plus their distance from ``cell``, less
    the view's gain. Unlike ``rank`` it looks at every reachable pose: the stage's own anchors may have run out
    while the plan is still refused (the plan exists, so the loop did not explore)."""
    scored: list[tuple[float, Anchor]] = []
    keys = {t.color for t in ms.things.values() if t.type == "key" and (t.pos is not None or t.id == ms.held)}
    doors = {
        t.pos: t
        for t in ms.things.values()
        if "door" in kinds
        and t.type == "door"
        and t.pos is not None
        and t.state != "open"
        and t.id not in given_up
        and not (t.state == "locked" and t.color not in keys)
        and any(s not in ms.cells for s in ms.door_sides(t))
    }

    def dist(c: Cell) -> int:
        return abs(c[0] - cell[0]) + abs(c[1] - cell[1])

    for (c, d), steps in search_through(ms, lambda x: _extra(ms, x, keys)):
        front = add(c, DIRS[d])
        if "location" in kinds and ms.passable(c) and unseen_in_cone(ms, (c, d)):
            name = spot_name(c, d)
            gain = len(view_gain(ms, (c, d))) if name not in given_up else 0
            if gain:
                score = steps + dist(c) - GAIN_WEIGHT * min(gain, GAIN_CAP)
                scored.append((score, Anchor(name, "location", name, (c, d))))
        if front in doors:
            t = doors.pop(front)
            scored.append((steps + 1 + dist(front) - GAIN_WEIGHT * ROOM_GAIN, Anchor(t.id, "door", t.id, t)))
    scored.sort(key=lambda x: (x[0], x[1].name))
    if not scored:
        return []
    top = scored[0][0]
    return [a for s, a in scored if s <= top + TIE_MARGIN][:limit]
