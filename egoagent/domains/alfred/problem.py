"""Mental state -> planning problem: relevance pruning, key locations, and the facts the domain needs.

Only what can matter to the goal goes in: objects of the goal's classes, the tools its conditions need (microwave,
fridge, sink, knife), the containers those objects are in, a few receptacles the held object could be put down in,
and the exploration anchors. Locations are key poses (where one of those objects is best reached, the agent's own
pose) and frontier cells, not every pose of the grid: this is what keeps each planner call at planner speed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from egoagent.catalogue import APPLIANCE
from egoagent.domains.alfred.mental_state import Belief, MentalState
from egoagent.domains.alfred.spatial_graph import Cell, PoseKey
from egoagent.formulas import AnyGoal
from egoagent.goals import type_constant
from egoagent.planning.api import Atom, ExploreSpec, ProblemSpec
from egoagent.sim import vocab

# The tool classes each goal predicate needs besides the goal's own classes.
TOOLS: dict[str, frozenset[str]] = {pred: frozenset({cls}) for pred, cls in APPLIANCE.items()} | {
    "isSliced": vocab.SLICERS
}
HEATERS, COOLERS, CLEANERS = (frozenset({APPLIANCE[p]}) for p in ("isHeated", "isCooled", "isCleaned"))
PUT_DOWN_CHOICES = 3  # receptacles offered for putting the held object down before exploring


def pose_name(k: PoseKey) -> str:
    def n(v: int) -> str:
        return f"m{-v}" if v < 0 else str(v)

    return f"p_{n(k.cx)}_{n(k.cz)}_{k.rotation}_{n(k.horizon)}"


def cell_name(c: Cell) -> str:
    return "c_" + "_".join(f"m{-v}" if v < 0 else str(v) for v in c)


@dataclass
class BuiltProblem:
    """A problem and what its names stand for, so the skill layer can execute the plan."""

    spec: ProblemSpec
    poses: dict[str, PoseKey] = field(default_factory=dict)  # location name -> pose to stand at
    cells: dict[str, Cell] = field(default_factory=dict)  # frontier location name -> cell to explore
    objects: dict[str, Belief] = field(default_factory=dict)  # object name -> belief


def relevant_classes(goal: AnyGoal) -> set[str]:
    need = set(goal.types)
    for p in goal.predicates:
        need |= TOOLS.get(p, frozenset())
    return need


def interest_classes(goal: AnyGoal) -> set[str]:
    """Classes whose sight makes a place promising: the relevant ones and the receptacles that hold goal objects."""
    need = relevant_classes(goal)
    return need | vocab.holders(need)


def build_problem(
    ms: MentalState,
    goal: AnyGoal,
    name: str,
    *,
    anchors_cells: list[Cell] | None = None,
    anchor_receptacles: list[Belief] | None = None,
    explore: ExploreSpec | None = None,
    distrust: set[Atom] | None = None,
) -> BuiltProblem:
    """The planning problem of the mental state; ``distrust`` lists facts the agent no longer relies on (an
    appliance whose skill ran but did not take effect)."""
    need = relevant_classes(goal)
    chosen: dict[str, Belief] = {}
    hiding = goal.hiding_classes()
    for b in ms.objects.values():
        if b.cls in need and (b.pose is not None or b.object_id == ms.held):
            chosen[b.object_id] = b
        elif b.cls in need and (hiding is None or b.cls in hiding):
            # a known object a goal over every object of its class ranges over, its whereabouts lost (not found
            # again where it was seen): in the problem without a location, so the goal over it is what the agent
            # believes of it (met, or unsolvable until it is found again: explore), not vacuously true
            chosen[b.object_id] = b
    if ms.held and ms.held in ms.objects:
        chosen[ms.held] = ms.objects[ms.held]
    # Containers of chosen objects (to pick them up from), transitively (apple in bowl on table).
    frontier = list(chosen.values())
    while frontier:
        b = frontier.pop()
        p = ms.objects.get(b.parent) if b.parent else None
        if p is not None and p.pose is not None and p.object_id not in chosen:
            chosen[p.object_id] = p
            frontier.append(p)
    for r in anchor_receptacles or []:
        chosen[r.object_id] = r
    dist = ms.graph.distances_from(ms.pose)

    def put_down(thing: Belief) -> None:
        options = [
            b
            for b in ms.objects.values()
            if b.is_receptacle and b.pose is not None and vocab.accepts(b.cls, thing.cls)
        ]
        options.sort(key=lambda b: dist.get(b.pose.cell, 10**6) if b.pose else 10**6)
        for b in options[:PUT_DOWN_CHOICES]:
            chosen[b.object_id] = b

    if explore is not None and ms.held and ms.held in ms.objects:
        put_down(ms.objects[ms.held])
    if hiding is None or hiding:
        # a goal over every object of a class may ask for each to be out of somewhere ("no phone on the desk"):
        # places to put one down, whether or not the goal names them
        for b in [b for b in chosen.values() if not b.is_receptacle and b.cls in (hiding or need)]:
            put_down(b)

    bp = BuiltProblem(
        spec=ProblemSpec(name=name, objects={}, init=set(), goal=goal.to_pddl(), explore=explore)
    )
    objs, init = bp.spec.objects, bp.spec.init
    here = PoseKey.of(ms.pose)
    here_name = pose_name(here)
    bp.poses[here_name] = here
    objs[here_name] = "location"
    init.add(("atLocation", here_name))
    for t in sorted(goal.types):
        objs[type_constant(t)] = "itemtype"

    for b in chosen.values():
        bp.objects[b.name] = b
        objs[b.name] = "receptacle" if b.is_receptacle else "obj"
        if b.pose is not None:
            loc = pose_name(b.pose)
            bp.poses[loc] = b.pose
            objs[loc] = "location"
            init.add(("receptacleAtLocation" if b.is_receptacle else "objectAtLocation", b.name, loc))
        init.update(_facts(b, ms, goal, chosen))
    for b in chosen.values():
        if b.is_receptacle:
            continue
        for r in chosen.values():
            if r is b:
                continue
            if r.is_receptacle and vocab.accepts(r.cls, b.cls):
                init.add(("canContain", r.name, b.name))
            elif r.is_movable_receptacle and not r.is_receptacle and vocab.accepts(r.cls, b.cls):
                init.add(("canContainObject", r.name, b.name))
    for c in anchors_cells or []:
        loc = cell_name(c)
        bp.cells[loc] = c
        objs[loc] = "location"
    if explore is not None:
        init.update(("unvisited", a) for a in explore.anchors)
    if distrust:
        init.difference_update(distrust)
    return bp


AFFORDANCES = (
    "pickupable",
    "toggleable",
    "heatable",
    "coolable",
    "cleanable",
    "sliceable",
)  # same-named predicates


def object_predicates(cls: str, properties: frozenset[str]) -> list[str]:
    """The domain's static unary predicates of an object of ALFRED class ``cls`` with these affordances."""
    preds = [p for p in AFFORDANCES if p in properties]
    if cls in vocab.MOVABLE_RECEPTACLES:
        preds.append("isReceptacleObject")
    if cls in vocab.SLICERS:
        preds.append("slicer")
    return preds


def _facts(b: Belief, ms: MentalState, goal: AnyGoal, declared: Mapping[str, Belief]) -> set[Atom]:
    """What the agent believes of ``b``, over the objects ``declared`` in the problem."""
    out: set[Atom] = set()
    n, props, s = b.name, b.properties, b.state
    if b.cls in goal.types:
        out.add(("receptacleType" if b.is_receptacle else "objectType", n, type_constant(b.cls)))
    if b.is_receptacle:
        if "openable" in props:
            out.add(("openable", n))
        if s.is_open:
            out.add(("isOpen", n))
        if b.cls in HEATERS:
            out.add(("heater", n))
        if b.cls in COOLERS:
            out.add(("cooler", n))
        if b.cls in CLEANERS:
            out.add(("cleaner", n))
        return out
    if ms.held == b.object_id:
        out |= {("holds", n), ("holdsAny",)}
    parent = declared.get(b.parent) if b.parent else None
    # in a declared parent, whether or not the agent knows where to stand to reach the parent: a newspaper on a
    # sofa with no known pose is still on the sofa (left out, a goal "no newspaper on the sofa" reads as met)
    if parent is not None:
        out.add(("inReceptacle" if parent.is_receptacle else "inReceptacleObject", n, parent.name))
        out.add(("isInReceptacle", n))
    out.update((pred, n) for pred in object_predicates(b.cls, props))
    for flag, pred in (
        (s.is_toggled, "isToggled"),
        (s.is_hot, "isHeated"),
        (s.is_cool, "isCooled"),
        (s.is_clean, "isCleaned"),
        (s.is_sliced, "isSliced"),
    ):
        if flag:
            out.add((pred, n))
    return out
