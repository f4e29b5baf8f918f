"""Breadth-first search over the agent's poses (cell, direction) on known free cells, and what a pose would see.

A path is the shortest sequence of minigrid's turn and forward actions, so turns count as the steps they are.
``view_gain`` replays minigrid's visibility rule (walls and closed doors hide what is behind them) on the known map,
taking unseen cells as see-through, except an unseen cell that continues a known wall line (two known wall or door
cells in a row ahead of it): BabyAI's walls run in straight lines, so such a cell is most likely wall too, and taking
it as see-through would promise the rooms behind the wall (minigrid's view spreads sideways along a row). It still
counts as a cell to reveal (it may be a door).
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Iterator

from egoagent import graphs
from egoagent.domains.babyai.state import DIRS, FORWARD, LEFT, RIGHT, VIEW, Cell, MentalState, add

Pose = tuple[Cell, int]


def pose_moves(ms: MentalState) -> Callable[[Pose], list[tuple[int, Pose]]]:
    """A pose's (action, next pose) pairs on the known map: turn left, turn right, then forward if passable."""

    def out(pose: Pose) -> list[tuple[int, Pose]]:
        c, d = pose
        nxt: list[tuple[int, Pose]] = [(LEFT, (c, (d - 1) % 4)), (RIGHT, (c, (d + 1) % 4))]
        ahead = add(c, DIRS[d])
        if ms.passable(ahead):
            nxt.append((FORWARD, (ahead, d)))
        return nxt

    return out


def search(ms: MentalState, limit: int = 10_000) -> Iterator[tuple[Pose, int, Pose | None, int | None]]:
    """Every reachable pose in order of steps: (pose, steps, previous pose, action from it)."""
    return graphs.walk((ms.pos, ms.dir), pose_moves(ms), limit)


def search_through(ms: MentalState, extra: Callable[[Cell], float | None]) -> Iterator[tuple[Pose, float]]:
    """Every pose in order of estimated cost when cells the agent cannot enter yet may be entered at ``extra(cell)``
    more steps (a closed door: opening it; an item in front of a door: moving it aside); None: never."""
    start: Pose = (ms.pos, ms.dir)
    best = {start: 0.0}
    heap: list[tuple[float, int, Pose]] = [(0.0, 0, start)]
    n = 0
    while heap:
        cost, _, pose = heapq.heappop(heap)
        if cost > best.get(pose, float("inf")):
            continue
        yield pose, cost
        c, d = pose
        moves: list[tuple[Pose, float]] = [((c, (d - 1) % 4), 1.0), ((c, (d + 1) % 4), 1.0)]
        ahead = add(c, DIRS[d])
        if ms.passable(ahead):
            moves.append(((ahead, d), 1.0))
        elif (x := extra(ahead)) is not None:
            moves.append(((ahead, d), 1.0 + x))
        for p, w in moves:
            if cost + w < best.get(p, float("inf")):
                best[p] = cost + w
                n += 1
                heapq.heappush(heap, (cost + w, n, p))


def path_to(ms: MentalState, goal: Callable[[Pose], bool]) -> tuple[list[int], Pose] | None:
    """The shortest action sequence to a pose satisfying ``goal`` (and that pose), or None."""
    return graphs.path_and_end((ms.pos, ms.dir), pose_moves(ms), goal, limit=10_000)


def facing_costs(ms: MentalState) -> dict[Cell, int]:
    """For every cell the agent can come to face by a known path: the fewest steps to face it."""
    out: dict[Cell, int] = {}
    for (c, d), n, _prev, _act in search(ms):
        f = add(c, DIRS[d])
        if f not in out:
            out[f] = n
    return out


def facing(cell: Cell) -> Callable[[Pose], bool]:
    return lambda pose: add(pose[0], DIRS[pose[1]]) == cell


# Per direction: the world offset of each view cell (column i, row j; the agent at (3, 6) looking up).
_OFFSETS: list[list[list[Cell]]] = [
    [
        [
            (
                DIRS[d][0] * (VIEW - 1 - j) + DIRS[(d + 1) % 4][0] * (i - VIEW // 2),
                DIRS[d][1] * (VIEW - 1 - j) + DIRS[(d + 1) % 4][1] * (i - VIEW // 2),
            )
            for j in range(VIEW)
        ]
        for i in range(VIEW)
    ]
    for d in range(4)
]


def view_cells(pose: Pose) -> list[list[Cell]]:
    """The world cell of each view cell, indexed [column i][row j]."""
    (x, y), d = pose
    return [[(x + ox, y + oy) for ox, oy in col] for col in _OFFSETS[d]]


def unseen_in_cone(ms: MentalState, pose: Pose) -> int:
    """Unseen cells in the 7x7 view square, ignoring occlusion: a bound on ``len(view_gain(...))``."""
    (x, y), d = pose
    cells = ms.cells
    return sum(1 for col in _OFFSETS[d] for ox, oy in col if (x + ox, y + oy) not in cells)


WALL_LINE_REACH = 8  # unseen cells a known wall line is taken to go on for (a BabyAI room is 8 cells a side)


def wall_guess(ms: MentalState) -> set[Cell]:
    """Unseen cells taken to be wall: those continuing a known line of wall (or door) cells, at most
    ``WALL_LINE_REACH`` cells on. Cached on the mental state until it has seen another cell."""
    cached = ms.__dict__.get("_wall_guess")
    if cached is not None and cached[0] == len(ms.cells):
        return cached[1]
    cells = ms.cells
    out: set[Cell] = set()
    for c, kind in cells.items():
        if kind not in ("wall", "door"):
            continue
        for dx, dy in DIRS:
            back = (c[0] - dx, c[1] - dy)
            if cells.get(back) not in ("wall", "door"):
                continue
            n = (c[0] + dx, c[1] + dy)
            k = 0
            while n not in cells and k < WALL_LINE_REACH:
                out.add(n)
                n, k = (n[0] + dx, n[1] + dy), k + 1
    ms.__dict__["_wall_guess"] = (len(cells), out)
    return out


def _opaque(ms: MentalState, c: Cell, guess: set[Cell]) -> bool:
    kind = ms.cells.get(c)
    if kind is None:
        return c in guess
    if kind == "empty":
        return False
    if kind == "wall":
        return True
    if kind == "door":
        t = ms.thing_at(c)
        return t is None or t.state != "open"
    return False


def visible(ms: MentalState, pose: Pose) -> list[Cell]:
    """The cells a pose would see, by minigrid's rule, with unseen cells taken as see-through (but for those
    ``wall_guess`` takes to be wall)."""
    cells = view_cells(pose)
    guess = wall_guess(ms)
    opaque = [[_opaque(ms, c, guess) for c in col] for col in cells]
    mask = [[False] * VIEW for _ in range(VIEW)]
    mask[VIEW // 2][VIEW - 1] = True
    for j in reversed(range(VIEW)):
        for i in range(VIEW - 1):
            if mask[i][j] and not opaque[i][j]:
                mask[i + 1][j] = True
                if j > 0:
                    mask[i + 1][j - 1] = mask[i][j - 1] = True
        for i in reversed(range(1, VIEW)):
            if mask[i][j] and not opaque[i][j]:
                mask[i - 1][j] = True
                if j > 0:
                    mask[i - 1][j - 1] = mask[i][j - 1] = True
    return [cells[i][j] for i in range(VIEW) for j in range(VIEW) if mask[i][j]]


def view_gain(ms: MentalState, pose: Pose) -> list[Cell]:
    """The unseen cells this pose would reveal."""
    return [c for c in visible(ms, pose) if c not in ms.cells]
