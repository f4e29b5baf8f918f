"""ALFRED's exploration anchors, ranked: unvisited frontier cells and closed receptacles not yet seen open.

Candidates are ranked by cost (steps to get there, plus a look-around or an open) less, with object preference, a
bonus for being near objects of interest (cells) or able to hold a missing class (receptacles). Far frontier cells
and promising receptacles come first; nearer cells and the other receptacles only when those run out. Anchors of
one kind are offered together (at most ``agent.max_anchors``), so the planner's shortest plan cannot override the
ranking by preferring the cheaper kind.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from egoagent.agent.config import AgentConfig
from egoagent.agent.domain import Anchor
from egoagent.domains.alfred.mental_state import Belief, MentalState, stacked_above
from egoagent.domains.alfred.problem import cell_name, interest_classes, relevant_classes
from egoagent.domains.alfred.spatial_graph import GRID, Cell, pose_cell
from egoagent.formulas import AnyGoal
from egoagent.sim import vocab

NEAR_CELLS = 6  # 1.5 m in grid cells: "near" a frontier cell for object preference
SIGHT_REACH = 1.0  # metres: a known free cell this close to a thing seen beyond reach brings it within reach
# cells given up (learned perception: or stood on) near a sighting: no reason to go there then
SIGHT_TRIES = 2
SCAN_COST = 8  # primitive steps of a look-around on arriving at a frontier cell
CELL, RECEPTACLE = "location", "receptacle"  # ALFRED's anchor types (agent.anchor_types)


def missing_classes(ms: MentalState, goal: AnyGoal) -> set[str]:
    """Relevant classes of which no instance is known and reachable."""
    have = {b.cls for b in ms.objects.values() if b.pose is not None or b.object_id == ms.held}
    return relevant_classes(goal) - have


def rank_anchors(
    ms: MentalState, goal: AnyGoal, given_up: frozenset[str], a: AgentConfig, anchor_types: tuple[str, ...]
) -> list[Anchor]:
    """The next unvisited anchors to offer the planner, best first, all of one kind."""
    dist = ms.graph.distances_from(ms.pose)
    missing = missing_classes(ms, goal)
    holders = vocab.holders(missing)
    interest = interest_classes(goal)
    known = [(b.pose.cell, b.cls) for b in ms.objects.values() if b.pose is not None]
    use_cells = CELL in anchor_types
    closed = _unopened(ms, dist, anchor_types, lambda b: b.object_id not in given_up)

    def cells_at(spacing: float) -> list[Cell]:
        return _frontier(ms, dist, spacing, given_up) if use_cells else []

    def cell_cost(c: Cell) -> float:
        cost = float(dist[c] + SCAN_COST)
        if a.object_preference:
            near = [cls for (kc, cls) in known if abs(kc[0] - c[0]) + abs(kc[1] - c[1]) <= NEAR_CELLS]
            cost -= 3.0 * min(4, sum(1 for cls in near if cls in interest)) + 0.5 * min(6, len(near))
        return cost

    def rec_cost(b: Belief) -> float:
        assert b.pose is not None
        return dist[b.pose.cell] + 1.0 - (3.0 if a.object_preference and b.cls in holders else 0.0)

    promising = [b for b in closed if b.cls in holders or not missing]
    # a learned class map's sightings are often false (a blob of the wrong class): there a cell stood on counts
    # as a try; through ground-truth frames a sighting is a real thing, looked for until cells are given up
    learned = a.perception == "learned"
    sight = _sighting_cells(ms, relevant_classes(goal), dist, given_up, learned) if use_cells else []
    tiers: list[list[tuple[float, Any]]] = [
        [(cell_cost(c), c) for c in cells_at(a.frontier_spacing_m)]
        + [(cell_cost(c) - 3.0, c) for c in sight]
        + [(rec_cost(b), b) for b in promising],
        [(cell_cost(c), c) for c in cells_at(a.frontier_spacing_m / 2)],
        [(cell_cost(c), c) for c in cells_at(0.25)],
        [(rec_cost(b), b) for b in closed if b not in promising],
    ]
    for tier in tiers:
        if not tier:
            continue
        tier.sort(key=lambda t: (t[0], str(t[1])))
        kind = type(tier[0][1])
        best = [x for _, x in tier if type(x) is kind][: a.max_anchors]
        return [_anchor(x) for x in best]
    return []


def hiding_anchors(
    ms: MentalState, goal: AnyGoal, given_up: frozenset[str], a: AgentConfig, anchor_types: tuple[str, ...]
) -> list[Anchor]:
    """The unexplored anchors where an object that could make a goal over every object of a class false could be
    hiding, best first, all of one kind: closed receptacles not yet seen open whose class can hold one of the
    goal's universal classes by ALFRED's placement rules (``vocab.RECEPTACLE_OBJECTS``: an egg may be in a fridge
    or a microwave, never in a drawer or a toilet); then the cells near such a receptacle, or a thing of those
    classes, seen only from beyond reach; then frontier cells down to half the frontier spacing (an unseen
    stretch of floor may hold anything). Empty for a goal that seeing more can never make false (every
    existential conjunction)."""
    hiding = goal.hiding_classes()
    if hiding is not None and not hiding:
        return []
    dist = ms.graph.distances_from(ms.pose)
    holders = vocab.holders(hiding) if hiding is not None else set()

    def could_hold(b: Belief) -> bool:
        return hiding is None or b.cls in holders

    closed = _unopened(ms, dist, anchor_types, lambda b: _hiding_key(b) not in given_up and could_hold(b))
    tiers: list[list[tuple[float, Any]]] = [
        [(dist[b.pose.cell] + 1.0, b) for b in closed if b.pose is not None]
    ]
    if CELL in anchor_types:
        # a thing of a universal class, or a receptacle that could hold one, seen only from beyond reach (a wall
        # cabinet across the kitchen): the known free cells near it, to bring it within reach and look
        need = None if hiding is None else set(hiding) | holders
        learned = a.perception == "learned"
        tiers.append(
            [(float(dist[c] + SCAN_COST), c) for c in _sighting_cells(ms, need, dist, given_up, learned)]
        )
        # frontier cells down to half the spacing, not every unvisited cell: a cell within half a metre of one the
        # agent looked around from hides nothing its look-around missed (the universal suite's oracle episodes ran
        # into the 1,000-step limit while walking every last 0.25 m cell, in a quarter of them)
        for spacing in (a.frontier_spacing_m, a.frontier_spacing_m / 2):
            tiers.append([(float(dist[c] + SCAN_COST), c) for c in _frontier(ms, dist, spacing, given_up)])
    for tier in tiers:
        if tier:
            tier.sort(key=lambda t: (t[0], str(t[1])))
            return [_hiding_anchor(x) for _, x in tier[: a.max_anchors]]
    return []


def _unopened(
    ms: MentalState, dist: dict[Cell, int], anchor_types: tuple[str, ...], keep: Callable[[Belief], bool]
) -> list[Belief]:
    """Closed receptacles not yet seen open, whose pose a known path reaches, that ``keep`` keeps (none when
    receptacles are not an anchor type)."""
    if RECEPTACLE not in anchor_types:
        return []
    out = [
        b
        for b in ms.objects.values()
        if b.is_receptacle
        and "openable" in b.properties
        and not b.inspected
        and b.pose is not None
        and b.pose.cell in dist
        and keep(b)
    ]
    return [b for b in out if not any(stacked_above(b, c) for c in out)]


def _frontier(ms: MentalState, dist: dict[Cell, int], spacing: float, given_up: frozenset[str]) -> list[Cell]:
    """Frontier cells at ``spacing`` that a known path reaches and that were not given up."""
    return [c for c in ms.graph.frontier(spacing) if c in dist and cell_name(c) not in given_up]


def _hiding_key(b: Belief) -> str:
    """A closed receptacle's key as a hiding place: with the pose it is opened from. A receptacle set aside from
    one pose (its skill found it not in view there, as it may from a pose estimated far off) is offered again
    once a closer view gives it another; the pose only ever improves, so it is offered a bounded number of times."""
    return f"{b.object_id}@{b.pose}"


def _hiding_anchor(x: Cell | Belief) -> Anchor:
    if isinstance(x, Belief):
        return Anchor(name=x.name, kind=RECEPTACLE, key=_hiding_key(x), ref=x)
    return _anchor(x)


def _sighting_cells(
    ms: MentalState,
    need: set[str] | None,
    dist: dict[Cell, int],
    given_up: frozenset[str],
    visits_count: bool = False,
) -> list[Cell]:
    """Known free cells within reach of a thing of a class in ``need`` (None: any) seen only from beyond reach (a
    basin across the room): going there and looking around brings it into the mental state. A sighting near which
    ``SIGHT_TRIES`` cells were given up (or, with ``visits_count``, given up or stood on) is not pursued further;
    for a thing that moves, a cell stood on before it was first sighted is no try for it (a cloth in a cabinet showed
    from afar only after the cells near the cabinet were looked around from, the cabinet closed); furniture does
    not move, and was there to be seen from each cell stood on."""
    visited = ms.graph.visited if visits_count else set()
    r = SIGHT_REACH / GRID
    out: set[Cell] = set()
    for oid, (cls, (x, z), _height, since) in ms.sighted.items():
        b = ms.objects.get(oid)
        if (need is not None and cls not in need) or (b is not None and b.pose is not None):
            continue
        gx, gz = x / GRID, z / GRID
        near = [c for c in dist if (c[0] - gx) ** 2 + (c[1] - gz) ** 2 <= r * r]
        # a cell near it the agent has stood on or given up is a try: a thing still seen only from afar after
        # those is a false sighting (a class map's blob) or out of reach, and going to the next cell near it and
        # the next, one look-around each, walked learned episodes into the step limit; a cell last stood on before
        # a thing that moves was first sighted is no try for it (a cell no plan reached, never stood on, is one)
        if cls in vocab.STATIC_RECEPTACLES:
            since = -1
        tried = [
            c
            for c in near
            if (cell_name(c) in given_up or c in visited) and ms.graph.last_stood.get(c, since) >= since
        ]
        if len(tried) >= SIGHT_TRIES:
            continue
        out.update(c for c in near if cell_name(c) not in given_up and c not in visited)
    return sorted(out)


def _anchor(x: Cell | Belief) -> Anchor:
    if isinstance(x, Belief):
        return Anchor(name=x.name, kind=RECEPTACLE, key=x.object_id, ref=x)
    n = cell_name(x)
    return Anchor(name=n, kind=CELL, key=n, ref=x)


SURROUND_REACH = 1.5  # metres from a thing's whereabouts within which known free cells are its surroundings


def surroundings(
    ms: MentalState, where: tuple[float, float], given_up: frozenset[str], limit: int
) -> list[Anchor]:
    """Cells to look around from for what a skill lacked at a thing (a faucet never seen at its basin, a way to a
    place whose approach is blocked): known free cells reachable by a known path within ``SURROUND_REACH`` of
    ``where`` (floor-plan metres), not given up and not where the agent stands; cells not yet stood on first, then
    the nearest to ``where``, then the shortest walk."""
    dist = ms.graph.distances_from(ms.pose)
    here = pose_cell(ms.pose)
    x, z = where
    out: list[tuple[tuple[bool, int, int], Cell]] = []
    for c, steps in dist.items():
        d = math.hypot(c[0] * GRID - x, c[1] * GRID - z)
        if d > SURROUND_REACH or c == here or cell_name(c) in given_up:
            continue
        out.append(((c in ms.graph.visited, int(d / GRID), steps), c))
    out.sort()
    return [_anchor(c) for _, c in out[:limit]]
