"""The mental state: the objects the agent has seen and the facts it believes about them (Algorithm 1's (O, I)).

It is initialised from the first perception and updated from every perception after that: each visible object's
class, state and container, and the pose from which it was seen best (closest). An object that should be in view
from the pose it was recorded at, but is not, loses that pose: it moved or was hidden (a closed door), and is not
offered to the planner until seen again. A MoveAhead that failed marks that move blocked in the spatial graph.
Nothing here reads the simulator's world: only ``Observation``.
"""

from __future__ import annotations

import math
from collections.abc import KeysView
from dataclasses import dataclass, field

from egoagent.domains.alfred.spatial_graph import PoseKey, SpatialGraph
from egoagent.formulas import AnyGoal
from egoagent.goals import Kind
from egoagent.sim import vocab
from egoagent.sim.api import VIEW_SIZE, ObjectState, ObjectView, Observation, Pose
from egoagent.sim.camera import CAMERA


@dataclass
class Belief:
    """What the agent believes about one object it has seen."""

    object_id: str
    cls: str
    name: str  # its PDDL object name, stable for the whole episode
    is_receptacle: bool  # static receptacle (countertop, fridge, ...)
    properties: frozenset[str]
    state: ObjectState
    parent: str | None
    pose: PoseKey | None  # where to stand to interact with it; None while its whereabouts are unknown
    distance: float
    inspected: bool = False  # openable receptacle: has been seen open (its contents are known)
    last_seen: int = 0
    seen_at: tuple[float, float] | None = None  # seen through frames: where on the floor plan (x, z), roughly
    # seen through frames: where depth placed it (x, y, z; y up from the floor)
    seen_position: tuple[float, float, float] | None = None

    @property
    def is_movable_receptacle(self) -> bool:
        return self.cls in vocab.MOVABLE_RECEPTACLES


STACK_REACH = 0.25  # metres apart on the floor plan: two receptacles this close are one above the other
STACK_GAP = 0.08  # metres: one whose seen height is this much lower is below


def stacked_above(b: Belief, c: Belief) -> bool:
    """Whether ``b`` stands over ``c``, both seen through frames: a chest of drawers, a drawer over a cabinet door.
    A drawer or door left open hides from a standing camera, which looks down on it, what is below it, never what
    is above it: so of a stack the lowest is explored first (``anchors``), and an open one over the one to open is
    shut first (``skills``)."""
    if b.seen_position is None or c.seen_position is None:
        return False
    (bx, by, bz), (cx, cy, cz) = b.seen_position, c.seen_position
    near = math.hypot(bx - cx, bz - cz) <= STACK_REACH
    return near and cy < by - STACK_GAP


OFF_AXIS = (
    1.0  # metres a receptacle that opens counts as farther when seen at the frame's side edge, not ahead
)


# Basins are used with the faucet at their back edge, which a pose that sees the basin from the side misses.
FACED_BASINS = frozenset({"SinkBasin", "BathtubBasin"})


def _view_cost(view: ObjectView) -> float:
    """How good a pose is to act on a thing from, seen through frames: its distance; for a receptacle that opens or
    a basin, plus ``OFF_AXIS`` times how far off the view's centre line it was seen, so the agent faces it (a door,
    swung open from a pose that saw only its side, would fill the view and hide what is inside; a basin seen at the
    frame's edge leaves its faucet out of view). The oracle's rule keeps the distance alone."""
    x0, _, x1, _ = view.bbox
    faced = view.is_receptacle and ("openable" in view.properties or view.object_type in FACED_BASINS)
    if not faced or x1 <= x0:
        return view.distance
    return view.distance + OFF_AXIS * abs((x0 + x1) / 2 - VIEW_SIZE / 2) / (VIEW_SIZE / 2)


@dataclass
class MentalState:
    """Objects, believed facts, the agent's pose and held object, and the spatial graph."""

    graph: SpatialGraph = field(default_factory=SpatialGraph)
    objects: dict[str, Belief] = field(default_factory=dict)
    held: str | None = None
    pose: Pose = field(default_factory=lambda: Pose(0.0, 0.0, 0, 0))
    visible_now: set[str] = field(default_factory=set)
    # of those, the ones drawn in the current view, with their boxes of pixels in it (x0, y0, x1, y1): seen through
    # frames, a thing believed where the agent just put it but not found again in this frame is visible without a
    # mask to act on it by (``in_frame``)
    frame_boxes: dict[str, tuple[int, int, int, int]] = field(default_factory=dict)
    # things seen beyond reach and not known within it (perception from frames): id -> (class, (x, z), the height
    # it was seen at in metres, the step it was first seen so)
    sighted: dict[str, tuple[str, tuple[float, float], float, int]] = field(default_factory=dict)
    # the receptacles something was seen in or on, ever (their insides were in view once)
    shown_inside: set[str] = field(default_factory=set)
    step: int = 0
    _counts: dict[str, int] = field(default_factory=dict)

    @property
    def in_frame(self) -> KeysView[str]:
        """The things drawn in the current view (of ``visible_now``)."""
        return self.frame_boxes.keys()

    def update(self, obs: Observation) -> None:
        """Fold one perception into the mental state."""
        if obs.last_action == "MoveAhead" and not obs.success:
            self.graph.mark_blocked(self.pose)  # the move from where the agent stood is blocked
        self.pose = obs.pose
        self.step = obs.step
        self.held = obs.held_object
        here = PoseKey.of(obs.pose)
        self.visible_now = {v.object_id for v in obs.objects}
        self.frame_boxes = {
            v.object_id: v.bbox for v in obs.objects if v.bbox[2] > v.bbox[0] and v.bbox[3] > v.bbox[1]
        }
        frames = obs.frames is not None  # seen through frames (the oracle's rule has no doors to swing)
        for view in obs.objects:
            self._see(view, here, frames)
            if view.parent_id is not None:
                self.shown_inside.add(view.parent_id)
        # What was recorded as seen from exactly this pose, but is not in view now, has moved or been hidden.
        for b in self.objects.values():
            if b.pose == here and b.object_id not in self.visible_now:
                b.pose = None
        if self.held is not None and self.held in self.objects:
            b = self.objects[self.held]
            b.parent, b.pose = None, None
        for oid, cls, x, z, y in obs.sighted:
            since = self.sighted[oid][3] if oid in self.sighted else self.step
            self.sighted[oid] = (cls, (x, z), y, since)
        for oid in [o for o in self.sighted if o == self.held or o in self.visible_now]:
            del self.sighted[oid]
        self.graph.observe(obs.pose, obs.navigable, self.visible_now, obs.blocked, obs.step)

    def _see(self, view: ObjectView, here: PoseKey, frames: bool = False) -> None:
        b = self.objects.get(view.object_id)
        cost = _view_cost(view) if frames else view.distance
        if b is None:
            n = self._counts.get(view.object_type, 0) + 1
            self._counts[view.object_type] = n
            b = Belief(
                object_id=view.object_id,
                cls=view.object_type,
                name=f"{view.object_type.lower()}_{n}",
                is_receptacle=view.is_receptacle,
                properties=view.properties,
                state=view.state,
                parent=view.parent_id,
                pose=here,
                distance=cost,
            )
            self.objects[view.object_id] = b
        else:
            moved = b.parent != view.parent_id or b.pose is None
            b.state, b.parent = view.state, view.parent_id
            if moved or cost < b.distance - 1e-6:
                b.pose, b.distance = here, cost
        b.last_seen = self.step
        if frames:  # only the frames' skills look for a thing from where it lies (skills._look_facing)
            b.seen_at = self._whereabouts(view)
        if view.position is not None:  # kept when a view has none (the held thing, a changed one)
            b.seen_position = view.position
        if view.state.is_open or "openable" not in view.properties:
            b.inspected = True

    def _whereabouts(self, view: ObjectView) -> tuple[float, float]:
        """The floor-plan point (x, z) ``view`` shows its thing at: along the bearing of its box's centre column,
        at its distance."""
        x0, _, x1, _ = view.bbox
        bearing = math.radians(self.pose.rotation) + math.atan(((x0 + x1) / 2 - CAMERA.cx) / CAMERA.focal)
        return (
            self.pose.x + view.distance * math.sin(bearing),
            self.pose.z + view.distance * math.cos(bearing),
        )

    # -- queries ------------------------------------------------------------------------------------------------
    def by_name(self) -> dict[str, Belief]:
        return {b.name: b for b in self.objects.values()}

    def of_class(self, cls: str) -> list[Belief]:
        return [b for b in self.objects.values() if b.cls == cls]

    def holds(self, predicate: str, ids: tuple[str, ...]) -> bool:
        """Whether the agent believes a goal condition of concrete objects (for the goal test of Algorithm 1)."""
        b = self.objects.get(ids[0])
        if b is None:
            return False
        s = b.state
        if predicate in ("inReceptacle", "inReceptacleObject"):
            return b.parent == ids[1]
        if predicate == "holds":
            return self.held == ids[0]
        if predicate == "near":
            return ids[0] in self.visible_now
        return {
            "isHeated": s.is_hot,
            "isCooled": s.is_cool,
            "isCleaned": s.is_clean,
            "isSliced": s.is_sliced,
            "isToggled": s.is_toggled,
            "isOpen": s.is_open,
        }.get(predicate, False)

    def goal_progress(self, goal: AnyGoal) -> tuple[int, int]:
        """The goal over the objects the agent knows: (conditions met, total)."""
        cands: dict[str, list[str]] = {}
        kinds: dict[str, Kind] = {}
        for b in self.objects.values():
            cands.setdefault(b.cls, []).append(b.object_id)
            kinds[b.cls] = "receptacle" if b.is_receptacle else "obj"
        return goal.evaluate(cands, self.holds, lambda c: kinds.get(c, "obj"))

    def believes(self, goal: AnyGoal) -> bool:
        met, total = self.goal_progress(goal)
        return met == total
