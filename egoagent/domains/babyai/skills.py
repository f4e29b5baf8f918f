"""Skills: each BabyAI plan step becomes minigrid primitives, produced one at a time against the mental state.

``face``, ``pickup``, ``unblock``, the door and box toggles walk a shortest path (over poses, on known free cells) to
stand facing the thing, then act; ``drop`` puts the item down on a free cell out of the way (not in front of a door,
not where it would cut the floor in two); ``putNext`` on a free cell beside the other thing; ``move`` needs no
primitives of its own (the next step's path goes through the door); ``scout`` walks to its spot and stops early
once what it was to reveal is seen, or an object the stage names comes into view.
"""

from __future__ import annotations

from collections.abc import Iterator

from egoagent import graphs
from egoagent.agent.domain import (
    BLOCKED_APPROACH,
    NEEDS_FREE_CELL_NEAR,
    NO_KNOWN_PATH,
    NOT_IN_VIEW,
    MissedEffect,
    SkillError,
    SkillRefusal,
)
from egoagent.domains.babyai.api import Action
from egoagent.domains.babyai.navigate import Pose, facing, path_to, view_gain
from egoagent.domains.babyai.problem import BuiltProblem, remaining
from egoagent.domains.babyai.progress import candidates
from egoagent.domains.babyai.state import (
    DIRS,
    DROP,
    PICKUP,
    TOGGLE,
    Cell,
    MentalState,
    Thing,
    add,
    neighbours,
)
from egoagent.planning.api import Atom

TOGGLES = ("opendoor", "unlockdoor", "closedoor", "openbox")


def _thing(bp: BuiltProblem, name: str, step: Atom) -> Thing:
    t = bp.things.get(name)
    if t is None:
        raise SkillError(f"plan step {' '.join(step)} names {name!r}, which the problem does not have")
    return t


def _walk(ms: MentalState, goal, what: str, kind: str, about: str | None) -> Iterator[Action]:  # noqa: ANN001
    found = path_to(ms, goal)  # ``goal``: a pose predicate
    if found is None:
        raise SkillRefusal(kind, f"no known path to {what}", about)
    for a in found[0]:
        yield Action(a)


def _face(ms: MentalState, t: Thing) -> Iterator[Action]:
    if t.pos is None:
        raise SkillRefusal(NOT_IN_VIEW, f"{t.id} is not where the agent can see it", t.id)
    # every cell around it known, and none on a known path: the way to it is blocked, not merely unseen
    kind = BLOCKED_APPROACH if all(n in ms.cells for n in neighbours(t.pos)) else NO_KNOWN_PATH
    yield from _walk(ms, facing(t.pos), f"face {t.id}", kind, t.id)


def _harmless(ms: MentalState, f: Cell) -> bool:
    """A free cell where an item can lie without blocking a door or cutting the known floor in two."""
    if ms.cells.get(f) != "empty" or f in ms.at or f == ms.pos:
        return False
    if any(ms.cells.get(n) == "door" for n in neighbours(f)):
        return False
    around = [n for n in neighbours(f) if ms.passable(n)]
    if len(around) <= 1:
        return True
    box = {(f[0] + dx, f[1] + dy) for dx in range(-2, 3) for dy in range(-2, 3)} - {f}
    seen = graphs.distances(
        [around[0]], lambda c: (n for n in neighbours(c) if n in box and (ms.passable(n) or n == ms.pos))
    )
    return all(n in seen for n in around)


def _out_of_the_way(ms: MentalState, f: Cell, memo: dict[Cell, bool]) -> bool:
    """The looser choice, once nothing is left to explore for a harmless cell (``ms.loose_drop``): a free cell
    whose item cuts no part of the known floor (doors of any state counted as floor) from the rest, though it may
    stand beside a door or in a corridor (a corridor of one-cell rooms has no harmless cell)."""
    if f in memo:
        return memo[f]
    ok = False
    if ms.cells.get(f) == "empty" and f not in ms.at and f != ms.pos:

        def floor(c: Cell) -> bool:
            return c != f and (ms.passable(c) or ms.cells.get(c) == "door")

        around = [n for n in neighbours(f) if floor(n)]
        seen = graphs.distances(around[:1], lambda c: (n for n in neighbours(c) if floor(n)))
        ok = all(n in seen for n in around)
    memo[f] = ok
    return ok


def _put_down(ms: MentalState, ok, what: str, about: str | None) -> Iterator[Action]:  # noqa: ANN001
    def goal(pose: Pose) -> bool:  # ``ok``: a cell predicate
        return ok(add(pose[0], DIRS[pose[1]]))

    yield from _walk(ms, goal, what, NEEDS_FREE_CELL_NEAR, about)
    yield Action(DROP, ms.held)


def expand(step: Atom, bp: BuiltProblem, ms: MentalState) -> Iterator[Action]:
    """Primitive actions for one plan step; reads ``ms`` lazily (the caller updates it after each action)."""
    name, args = step[0].lower(), step[1:]
    if name == "move":
        return
    if name == "face":
        yield from _face(ms, _thing(bp, args[0], step))
    elif name in ("pickup", "unblock"):
        t = _thing(bp, args[0], step)
        yield from _face(ms, t)
        yield Action(PICKUP, t.id)
    elif name == "drop":
        memo: dict[Cell, bool] = {}
        yield from _put_down(
            ms,
            lambda f: _harmless(ms, f) or (ms.loose_drop and _out_of_the_way(ms, f, memo)),
            "a free cell to put the item down",
            None,
        )
    elif name == "putnext":
        t = _thing(bp, args[1], step)
        if t.pos is None:
            raise SkillRefusal(NOT_IN_VIEW, f"{t.id} is not where the agent can see it", args[1])
        beside = set(neighbours(t.pos))
        yield from _put_down(
            ms,
            lambda f: f in beside and ms.cells.get(f) == "empty" and f not in ms.at,
            f"a cell next to {t.id}",
            args[1],
        )
    elif name in TOGGLES:
        t = _thing(bp, args[0], step)
        yield from _face(ms, t)
        yield Action(TOGGLE, t.id)
    elif name == "scout":
        yield from _scout(ms, bp, args[0], step)
    else:
        raise SkillError(f"no skill for plan step {' '.join(step)}")


def _scout(ms: MentalState, bp: BuiltProblem, spot: str, step: Atom) -> Iterator[Action]:
    if spot not in bp.spots:
        raise SkillError(f"plan step {' '.join(step)} names {spot!r}, which is not a spot of the problem")
    target = bp.spots[spot]
    hidden = view_gain(ms, target)
    found = path_to(ms, lambda pose: pose == target)
    if found is None:
        raise SkillRefusal(NO_KNOWN_PATH, f"no known path to {spot}", spot)
    wanted = _wanted(ms, bp)
    for a in found[0]:
        if hidden and all(c in ms.cells for c in hidden):
            return
        if _wanted(ms, bp) - wanted:
            return  # something the stage names came into view: plan again
        yield Action(a)


def _wanted(ms: MentalState, bp: BuiltProblem) -> set[str]:
    if bp.stage is None:
        return set()
    out: set[str] = set()
    for _k, c in remaining(ms, bp.stage):
        for desc in (c.obj, c.fixed):
            if desc is not None:
                out |= {t.id for t in candidates(ms, desc) if t.pos is not None}
    return out


def check_effect(step: Atom, bp: BuiltProblem, ms: MentalState) -> MissedEffect | None:
    """The perceived effect of a step that changes the world; None when it is there (or there is none to check)."""
    name, args = step[0].lower(), step[1:]
    t = bp.things.get(args[0]) if args else None
    if t is None:
        return None
    if name in ("pickup", "unblock") and ms.held != t.id:
        return MissedEffect(f"{' '.join(step)} ran but the agent does not hold {t.id}")
    if name in ("drop", "putnext") and ms.held == t.id:
        return MissedEffect(f"{' '.join(step)} ran but the agent still holds {t.id}")
    if name in ("opendoor", "unlockdoor") and t.state != "open":
        return MissedEffect(f"{' '.join(step)} ran but {t.id} is {t.state}")
    if name == "face" and (t.pos is None or ms.front != t.pos):
        return MissedEffect(f"{' '.join(step)} ran but the agent does not face {t.id}")
    return None
