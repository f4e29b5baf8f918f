"""Breadth-first search over any graph given by a neighbour function: the one search every map, grid and pose graph uses.

Nodes are found in breadth-first order; each node's neighbours are taken in the order its function gives them, and a
node is kept with the first parent that reaches it, so a caller's neighbour order is its tie-breaking. ``walk`` yields
nodes as they are found (lazily: a caller may stop early), ``path`` is the shortest labelled path to the first node
found that satisfies a goal, and ``distances`` the step count from one or several sources to every reachable node;
``largest_grid_component`` is the largest 4-connected region of a set of grid cells.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Hashable, Iterable, Iterator
from typing import TypeVar

N = TypeVar("N", bound=Hashable)  # a node
L = TypeVar("L")  # an edge's label (an action)

Moves = Callable[[N], Iterable[tuple[L, N]]]  # node -> its (label, next node) pairs, in preference order


def walk(
    start: N, moves: Moves[N, L], limit: int | None = None
) -> Iterator[tuple[N, int, N | None, L | None]]:
    """Every node reachable from ``start``, in breadth-first order, as (node, steps, parent, label from the parent);
    the start comes first, as (start, 0, None, None). With ``limit``, nodes ``limit`` steps away are the last found
    (they are not expanded)."""
    seen = {start}
    todo: deque[tuple[N, int]] = deque([(start, 0)])
    yield start, 0, None, None
    while todo:
        node, steps = todo.popleft()
        if limit is not None and steps >= limit:
            return
        for label, nxt in moves(node):
            if nxt not in seen:
                seen.add(nxt)
                todo.append((nxt, steps + 1))
                yield nxt, steps + 1, node, label


def path(start: N, moves: Moves[N, L], goal: Callable[[N], bool], limit: int | None = None) -> list[L] | None:
    """The labels of a shortest path from ``start`` to the first node found that satisfies ``goal`` ([] if the
    start does), or None if no node found does (``limit`` as in ``walk``)."""
    found = path_and_end(start, moves, goal, limit)
    return None if found is None else found[0]


def path_and_end(
    start: N, moves: Moves[N, L], goal: Callable[[N], bool], limit: int | None = None
) -> tuple[list[L], N] | None:
    """``path`` and the goal node it ends at, or None."""
    back: dict[N, tuple[N, L]] = {}
    for node, _steps, parent, label in walk(start, moves, limit):
        if parent is not None:
            back[node] = (parent, label)  # type: ignore[assignment]  # a found node's label is set
        if goal(node):
            labels: list[L] = []
            at = node
            while at in back:
                at, step = back[at]
                labels.append(step)
            labels.reverse()
            return labels, node
    return None


def distances(sources: Iterable[N], neighbours: Callable[[N], Iterable[N]]) -> dict[N, int]:
    """Steps from the nearest of ``sources`` to every node reachable from them, in the order found (the sources
    first, at 0)."""
    dist: dict[N, int] = {}
    for s in sources:
        dist.setdefault(s, 0)
    todo = deque(dist)
    while todo:
        node = todo.popleft()
        d = dist[node] + 1
        for nxt in neighbours(node):
            if nxt not in dist:
                dist[nxt] = d
                todo.append(nxt)
    return dist


Cell = tuple[int, int]


def largest_grid_component(cells: frozenset[Cell]) -> frozenset[Cell]:
    """The largest 4-connected region of ``cells`` (ties: the one holding the smallest cell)."""

    def neighbours(c: Cell) -> Iterator[Cell]:
        cx, cz = c
        return (n for n in ((cx + 1, cz), (cx - 1, cz), (cx, cz + 1), (cx, cz - 1)) if n in cells)

    seen: set[Cell] = set()
    best: frozenset[Cell] = frozenset()
    for start in sorted(cells):
        if start in seen:
            continue
        comp = frozenset(distances([start], neighbours))
        seen |= comp
        if len(comp) > len(best):
            best = comp
    return best
