"""Mental state -> BabyAI planning problem: regions of known floor, the things that can matter, their facts.

Regions are the connected stretches of floor the agent knows (an open door is floor; closed and locked doors,
objects, walls and unseen cells are not). Only what can matter to the stage goes in (relevance pruning, as for
ALFRED): the objects its clauses describe, the held item, the doors between known regions or onto unseen ones, the
keys of locked doors' colours, the items standing in front of doors, and the exploration anchors. A problem thus
holds a few regions and a dozen things, whatever the size of the grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from egoagent import graphs
from egoagent.agent.domain import Anchor
from egoagent.domains.babyai.mission import Clause
from egoagent.domains.babyai.navigate import facing_costs
from egoagent.domains.babyai.progress import Stage, candidates, replay
from egoagent.domains.babyai.state import Cell, MentalState, Thing, neighbours
from egoagent.planning.api import Atom, ExploreSpec, ProblemSpec


def regions(ms: MentalState) -> dict[Cell, int]:
    """Each passable known cell -> its region number (0, 1, ... in order of discovery from the agent's cell)."""
    out: dict[Cell, int] = {}
    seeds = [ms.pos] + sorted(c for c in ms.cells if ms.passable(c))
    n = 0
    for s in seeds:
        if s in out or not ms.passable(s):
            continue
        for c in graphs.distances([s], lambda c: (m for m in neighbours(c) if ms.passable(m))):
            out[c] = n  # a region reached from a passable seed holds no cell numbered before
        n += 1
    return out


def region_name(n: int) -> str:
    return f"r{n}"


@dataclass
class BuiltProblem:
    """A problem and what its names stand for, so that skills can act on real things."""

    spec: ProblemSpec
    things: dict[str, Thing] = field(default_factory=dict)  # PDDL name -> thing
    spots: dict[str, tuple[Cell, int]] = field(default_factory=dict)  # spot name -> pose to look from
    regions: dict[str, int] = field(default_factory=dict)
    stage: Stage | None = None


def remaining(ms: MentalState, stage: Stage) -> list[tuple[int, Clause]]:
    """The stage's clauses not yet done (all of them if an earlier stage is still open)."""
    current, latched = replay(ms, stage.mission)
    if current > stage.index:
        return []
    if current < stage.index:
        return list(enumerate(stage.clauses))
    return [(k, c) for k, c in enumerate(stage.clauses) if k not in latched]


def _goal(stage: Stage, todo: list[tuple[int, Clause]]) -> str:
    open_ = {k for k, _ in todo}
    parts = []
    for k, c in enumerate(stage.clauses):
        g = f"g{k}"
        if k not in open_:
            parts.append(f"(achieved {g})")
        elif c.kind == "goto":
            parts.append(f"(exists (?t{k} - thing) (and (match ?t{k} {g}) (didFace ?t{k})))")
        elif c.kind == "pickup":
            parts.append(f"(exists (?i{k} - thing) (and (match ?i{k} {g}) (didPickup ?i{k})))")
        elif c.kind == "open":
            parts.append(f"(exists (?d{k} - thing) (and (match ?d{k} {g}) (didOpen ?d{k})))")
        else:
            parts.append(
                f"(exists (?i{k} - thing ?t{k} - thing) (and (match ?i{k} {g}) (matchFixed ?t{k} {g})"
                f" (didPut ?i{k} ?t{k})))"
            )
    return parts[0] if len(parts) == 1 else "(and " + " ".join(parts) + ")"


def _nearest(
    ms: MentalState, cands: list[Thing], cost: dict[Cell, int], near: list[Thing] | None = None
) -> list[Thing]:
    """Relevance pruning among the objects a description matches: the held one, and of those the agent can reach
    by a known path only the nearest (to the agent, or to ``near``'s objects for the other of a pair); all of them
    when none can be reached (the planner then finds what opens the way)."""
    held = [t for t in cands if t.id == ms.held]
    placed = [t for t in cands if t.pos is not None]
    if near:
        anchor = [t.pos for t in near if t.pos is not None] or [ms.pos]

        def key(t: Thing) -> tuple[int, str]:
            assert t.pos is not None
            return (min(abs(t.pos[0] - a[0]) + abs(t.pos[1] - a[1]) for a in anchor), t.id)

        reach = sorted((t for t in placed if t.pos in cost), key=key)
    else:
        reach = sorted((t for t in placed if t.pos in cost), key=lambda t: (cost[t.pos], t.id))  # type: ignore[index]
    if held and not near:
        return held + reach[:1]
    return held + (reach[:1] if reach else placed)


def build_problem(
    ms: MentalState,
    stage: Stage,
    name: str,
    *,
    anchors: tuple[Anchor, ...] | list[Anchor] = (),
    explore: ExploreSpec | None = None,
    distrust: frozenset[Atom] = frozenset(),
) -> BuiltProblem:
    reg = regions(ms)
    here = reg[ms.pos]
    todo = remaining(ms, stage)
    bp = BuiltProblem(ProblemSpec(name, {}, set(), _goal(stage, todo), explore), stage=stage)
    objs, init = bp.spec.objects, bp.spec.init
    used_regions: set[int] = {here}
    chosen: dict[str, Thing] = {}
    room = ms.start_room()
    cost = facing_costs(ms)
    for k, c in enumerate(stage.clauses):
        g = f"g{k}"
        objs[g] = "clause"
        if k not in {i for i, _ in todo}:
            init.add(("achieved", g))
            continue
        moved = _nearest(ms, candidates(ms, c.obj, room), cost)
        for t in moved:
            chosen[t.id] = t
            init.add(("match", t.id, g))
        if c.fixed is not None:
            for t in _nearest(ms, candidates(ms, c.fixed, room), cost, moved):
                chosen[t.id] = t
                init.add(("matchFixed", t.id, g))
    if ms.held is not None:
        chosen[ms.held] = ms.things[ms.held]
        init.add(("holding", ms.held))
    else:
        init.add(("handEmpty",))
    # Doors: every closed one with a known side (it separates regions, or leads to unseen cells), open ones with an
    # item in front of them, and those the stage names; what blocks them; keys for the locked ones.
    for d in ms.things.values():
        if d.type != "door" or d.pos is None:
            continue
        side_regions: set[int] = {reg[d.pos]} if d.pos in reg else set()
        blockers: list[Thing] = []
        reach: set[int] = set()
        for s in ms.door_sides(d):
            if s in reg:
                side_regions.add(reg[s])
                reach.add(reg[s])
            elif (b := ms.thing_at(s)) is not None and b.type != "door":
                blockers.append(b)
                side_regions |= {reg[m] for m in neighbours(s) if m in reg and m != d.pos}
        if not side_regions or (d.state == "open" and not blockers and d.id not in chosen):
            continue
        chosen[d.id] = d
        init.update(("reachable", d.id, region_name(r)) for r in reach)
        if d.state == "open":
            init.add(("open", d.id))
        elif d.state == "locked":
            init.add(("locked", d.id))
        if not blockers:
            init.add(("clear", d.id))
        for b in blockers:
            chosen[b.id] = b
            init.update({("blocks", b.id, d.id), ("blocker", b.id)})
        init.update(
            ("connects", d.id, region_name(a), region_name(b2))
            for a in side_regions
            for b2 in side_regions
            if a != b2
        )
        used_regions |= side_regions
    locked_colours = {d.color for d in chosen.values() if d.type == "door" and d.state == "locked"}
    for t in ms.things.values():
        if t.type == "key" and t.color in locked_colours and (t.pos is not None or t.id == ms.held):
            chosen[t.id] = t
    for a in anchors:
        if isinstance(a.ref, Thing):
            chosen[a.ref.id] = a.ref
    # Items: where they can be reached from; keys fit the locked doors of their colour.
    for t in chosen.values():
        objs[t.id] = "thing"
        bp.things[t.id] = t
        if t.type == "door":
            init.add(("isDoor", t.id))
            continue
        init.add(("isItem", t.id))
        if t.type == "box":
            init.add(("isBox", t.id))
        if t.pos is not None:
            for n in {reg[m] for m in neighbours(t.pos) if m in reg}:
                init.add(("reachable", t.id, region_name(n)))
                used_regions.add(n)
        if t.type == "key":
            for d in chosen.values():
                if d.type == "door" and d.state == "locked" and d.color == t.color:
                    init.add(("keyOf", t.id, d.id))
    for a in anchors:
        if isinstance(a.ref, tuple):
            cell, _dir = a.ref
            bp.spots[a.name] = a.ref
            objs[a.name] = "spot"
            init.add(("spotIn", a.name, region_name(reg[cell])))
            used_regions.add(reg[cell])
    for n in used_regions:
        objs[region_name(n)] = "region"
        bp.regions[region_name(n)] = n
    init.add(("at", region_name(here)))
    init.difference_update(distrust)
    init.difference_update({f for f in list(init) if any(x not in objs for x in f[1:])})
    return bp
