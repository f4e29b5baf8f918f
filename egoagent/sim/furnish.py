"""Places the receptacles a floor plan's ALFRED object list names but its layout data does not position.

ALFRED's layout files give a position and an interaction pose only for some receptacles (cabinets, counters,
drawers, fridges, microwaves, shelves, sinks and the like); its object lists name more (a CoffeeMachine, a
GarbageCan, a StoveBurner, a Toaster, towel holders...). Each class a floor plan's list names and its data lacks
gets one instance, placed by one rule (``PLACES``), deterministic per floor plan (``random.Random`` seeded with the
floor plan and the class):

- ``counter``: appliances (CoffeeMachine, StoveBurner, Toaster; a SinkBasin where there is a counter) stand on a
  counter top's free stretch, against its back (the side away from the floor), clear of what stands there already,
  packed against an end of the top or a neighbour (so that the next one still finds room); ``table``, where no
  counter has room: the same on a dining or side table, a dresser or a desk; where none has room either (the stove
  burner and toaster of FloorPlan25, whose one counter top holds a sink and the coffee machine), on the floor;
- ``floor``: a GarbageCan, LaundryHamper, Toilet, Ottoman, Safe or floor Cabinet stands on the floor just off the
  reachable grid, against a wall (the cells under it and behind it are not reachable floor);
- ``wall``: holders (ToiletPaperHanger, TowelHolder, HandTowelHolder), a wall Shelf, a wall-hung SinkBasin, hang at
  their class's height over such a spot; a holder goes near the receptacle it serves (a toilet paper hanger by the
  toilet, a hand towel holder by the basin, a towel holder by the bathtub) when the floor plan has one;
- ``inside``: a Drawer sits in the front of a dresser, desk, side table or counter, below its top (on the floor by a
  wall where none has room).

A spot is taken only if its box (``render.boxes.RECEPTACLE_BOXES``) overlaps no other receptacle and some cell of
the reachable grid's main component lies straight in front of it within ALFRED's reach (1.5 m): that cell, facing
it, at the camera horizon nearest its centre, is its interaction pose. The reachable grid is not changed: every
spot is off it, so no placed receptacle blocks a path or any existing task. The task generator leaves placed
receptacles empty at the start (its objects go where ALFRED's data puts receptacles, as before) and does not draw
them as a sampled task's target (so the generated suites stay as they were); a task list or a goal may name them,
and the agent may put things in them.
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable, Sequence

import numpy as np

from egoagent import graphs
from egoagent.sim import vocab
from egoagent.sim.api import Pose, Receptacle

GRID = 0.25
REACH = 1.5  # ALFRED's visibility distance: how far the agent may interact
MARGIN = 0.03  # metres kept between a placed receptacle and anything else
COUNTER_BAND = 0.3
FLAT = (
    0.2  # metres: a thing on the floor lower than this lies on the plinth (render.floor_plan.PLINTH_HEIGHT)
)
PLINTH = 0.065
STEP = 0.05  # metres between the spots tried along a top
FLOOR_COLUMN = 1.3  # metres: nothing below this height may stand over a receptacle put on the floor  # metres above a counter top inside which standing things collide
HORIZONS = (-30, -15, 0, 15, 30, 45, 60)
CAMERA_HEIGHT = 1.5
# class -> where it may go, in order of preference, and the height (m) it hangs at for "wall"
PLACES: dict[str, tuple[tuple[str, ...], float]] = {
    "CoffeeMachine": (("counter", "table", "floor"), 0.0),
    "StoveBurner": (("counter", "table", "floor"), 0.0),
    "Microwave": (("counter", "table"), 0.0),
    "Toaster": (("counter", "table", "floor"), 0.0),
    "SinkBasin": (("counter", "wall"), 0.85),
    "GarbageCan": (("floor",), 0.0),
    "LaundryHamper": (("floor",), 0.0),
    "Toilet": (("floor",), 0.0),
    "Ottoman": (("floor",), 0.0),
    "Safe": (("floor",), 0.0),
    "Cabinet": (("floor",), 0.0),
    "Drawer": (("inside", "floor"), 0.0),
    "ToiletPaperHanger": (("wall",), 0.7),
    "HandTowelHolder": (("wall",), 1.0),
    "TowelHolder": (("wall",), 1.1),
    "Shelf": (("wall",), 1.2),
}
DEFAULT_PLACE: tuple[tuple[str, ...], float] = (("floor",), 0.0)
NEAR = {"ToiletPaperHanger": "Toilet", "HandTowelHolder": "SinkBasin", "TowelHolder": "BathtubBasin"}
COUNTERS = ("CounterTop",)
TABLES = ("DiningTable", "SideTable", "Dresser", "Desk", "CoffeeTable")
DRAWER_HOSTS = ("Dresser", "Desk", "SideTable", "CounterTop")
NEAREST_OF = 3  # a holder is drawn among the spots this near its receptacle, an appliance among the tightest
HEADING_OF = {(0, 1): 0, (1, 0): 90, (0, -1): 180, (-1, 0): 270}

Box = tuple[np.ndarray, np.ndarray]


def missing_classes(object_classes: Iterable[str], receptacles: Sequence[Receptacle]) -> list[str]:
    """The static receptacle classes the object list names and no positioned receptacle has, sorted."""
    have = {r.cls for r in receptacles}
    return sorted(c for c in set(object_classes) & vocab.STATIC_RECEPTACLES if c not in have)


def furnish(
    name: str,
    reachable: Sequence[tuple[float, float]],
    receptacles: Sequence[Receptacle],
    object_classes: Iterable[str],
) -> tuple[Receptacle, ...]:
    """The receptacles placed for ``name`` (see the module docstring), in class order."""
    from egoagent.sim.render.arrange import ReceptacleBox, _front, settle
    from egoagent.sim.render.boxes import receptacle_box

    reach = frozenset((round(x / GRID), round(z / GRID)) for x, z in reachable)
    main = graphs.largest_grid_component(reach)
    drawn: dict[str, ReceptacleBox] = {}  # the data's receptacles as the renderer draws them (settled)
    for r in receptacles:
        axis, sign = _front(None, reach, r.position[0], r.position[2], r.pose)  # type: ignore[arg-type]
        lo, hi = receptacle_box(r.cls, r.position, axis)
        drawn[r.id] = ReceptacleBox(r.id, r.cls, lo, hi, axis, sign)
    settle(drawn)
    boxes: list[tuple[str, Box]] = [(rid, (b.lo, b.hi)) for rid, b in drawn.items()]
    out: list[Receptacle] = []
    order = list(PLACES)
    for cls in sorted(
        missing_classes(object_classes, receptacles),
        key=lambda c: (c not in PLACES, order.index(c) if c in PLACES else 0, c),
    ):
        kinds, height = PLACES.get(cls, DEFAULT_PLACE)
        rng = random.Random(f"{name}/furnish/{cls}")
        for kind in kinds:
            spots = _spots(kind, cls, height, reach, main, [*receptacles, *out], boxes, receptacle_box)
            if not spots:
                continue
            near = NEAR.get(cls)
            anchors = [r.position for r in receptacles if r.cls == near]
            if anchors:
                spots.sort(key=lambda s: min(math.hypot(s[0][0] - a[0], s[0][2] - a[2]) for a in anchors))
            if anchors or kind in ("counter", "table"):
                spots = spots[:NEAREST_OF]
            pos, pose, box = rng.choice(spots)
            rid = f"{cls}|{pos[0]:+06.2f}|{pos[1]:+06.2f}|{pos[2]:+06.2f}"
            out.append(Receptacle(rid, cls, pos, pose, cls in vocab.OPENABLE))
            boxes.append((rid, box))
            break
    return tuple(out)


def _cell(x: float, z: float) -> tuple[int, int]:
    return round(x / GRID), round(z / GRID)


def _footprint(box: Box) -> set[tuple[int, int]]:
    lo, hi = box[0] + 0.01, box[1] - 0.01  # a box touching a cell's edge does not stand on it
    return {
        (cx, cz)
        for cx in range(math.ceil(lo[0] / GRID - 0.5), math.floor(hi[0] / GRID + 0.5) + 1)
        for cz in range(math.ceil(lo[2] / GRID - 0.5), math.floor(hi[2] / GRID + 0.5) + 1)
    }


def _clear(
    box: Box, boxes: list[tuple[str, Box]], skip: str | None = None, band: tuple[float, float] | None = None
) -> bool:
    """Whether ``box`` (grown by MARGIN) overlaps none of ``boxes`` (those crossing ``band`` in height, if given)."""
    lo, hi = box[0] - MARGIN, box[1] + MARGIN
    for rid, (blo, bhi) in boxes:
        if rid == skip:
            continue
        if band is not None and not (bhi[1] > band[0] and blo[1] < band[1]):
            continue
        if band is None and not (bhi[1] > lo[1] and blo[1] < hi[1]):
            continue
        if blo[0] < hi[0] and bhi[0] > lo[0] and blo[2] < hi[2] and bhi[2] > lo[2]:
            return False
    return True


def _pose(
    pos: tuple[float, float, float], centre_y: float, axis: int, sign: int, main: frozenset[tuple[int, int]]
) -> Pose | None:
    """The interaction pose of a thing at ``pos`` whose front faces (``axis``, ``sign``): the first cell of the main
    component straight in front of it, a step back when there is room, facing it, within REACH."""
    step = (sign, 0) if axis == 0 else (0, sign)
    c = _cell(pos[0], pos[2])
    first = None
    for k in range(1, 8):
        nxt = (c[0] + k * step[0], c[1] + k * step[1])
        if nxt in main:
            first = k
            break
    if first is None:
        return None
    best = None
    for k in (first + 1, first):  # a step back shows more of it; the nearest cell if that one is not free
        gx, gz = c[0] + k * step[0], c[1] + k * step[1]
        if (gx, gz) not in main:
            continue
        x, z = gx * GRID, gz * GRID
        dist = math.hypot(pos[0] - x, pos[2] - z)
        if dist > REACH - 0.1:
            continue
        down = math.degrees(math.atan2(CAMERA_HEIGHT - centre_y, max(dist, 0.05)))
        horizon = min(HORIZONS, key=lambda h: abs(h - down))
        best = Pose(x, z, HEADING_OF[(-step[0], -step[1])], horizon)
        break
    return best


def _spots(
    kind: str,
    cls: str,
    height: float,
    reach: frozenset[tuple[int, int]],
    main: frozenset[tuple[int, int]],
    receptacles: Sequence[Receptacle],
    boxes: list[tuple[str, Box]],
    receptacle_box,  # noqa: ANN001 - egoagent.sim.render.boxes.receptacle_box
) -> list[tuple[tuple[float, float, float], Pose, Box]]:
    """Every free spot of ``kind`` for ``cls``: (recorded position, interaction pose, box)."""
    from egoagent.sim.render.arrange import _front
    from egoagent.sim.render.boxes import DEFAULT_RECEPTACLE_BOX, RECEPTACLE_BOXES

    w, h, d, anchor = RECEPTACLE_BOXES.get(cls, DEFAULT_RECEPTACLE_BOX)
    out: list[tuple[tuple[float, float, float], Pose, Box]] = []
    tier: list[tuple[int, float]] = []  # per spot: (0 at the back of a top, 1 in its middle; its side gap)

    def y_of(bottom: float) -> float:  # the recorded y of a box whose underside is at ``bottom``
        return {"base": bottom, "top": bottom + h, "floor": bottom + h}.get(anchor, bottom + h / 2)

    def add(
        pos: tuple[float, float, float], axis: int, sign: int, box: Box, rank: tuple[int, float] = (0, 0.0)
    ) -> None:
        pose = _pose(pos, float(box[0][1] + box[1][1]) / 2, axis, sign, main)
        if pose is not None and _in_view(pose, (box[0] + box[1]) / 2):
            out.append(((round(pos[0], 3), round(pos[1], 3), round(pos[2], 3)), pose, box))
            tier.append(rank)

    if kind in ("counter", "table", "inside"):
        classes = {"counter": COUNTERS, "table": TABLES, "inside": DRAWER_HOSTS}[kind]
        hosts = [r for c in classes for r in receptacles if r.cls == c]
        for host in hosts:
            axis, sign = _front(None, reach, host.position[0], host.position[2], host.pose)  # type: ignore[arg-type]
            hlo, hhi = next(b for rid, b in boxes if rid == host.id)
            side = 2 if axis == 0 else 0
            top = float(hhi[1])
            back = (hlo if sign > 0 else hhi)[axis] + sign * (d / 2 + MARGIN)  # against its back
            band: tuple[float, float] | None = (top + 0.01, top + max(COUNTER_BAND, h + MARGIN))
            if kind == "inside":
                depths = [(hhi if sign > 0 else hlo)[axis] - sign * d / 2]
                bottom = top - 0.06 - h
                band = None
            elif cls == "SinkBasin":
                depths = [(hlo[axis] + hhi[axis]) / 2]
                bottom = top + 0.02 - h
            else:  # the back of the top first, then its middle
                depths = (
                    [back, (hlo[axis] + hhi[axis]) / 2]
                    if kind == "counter"
                    else [(hlo[axis] + hhi[axis]) / 2]
                )
                bottom = top
            along = np.arange(hlo[side] + w / 2 + MARGIN, hhi[side] - w / 2 - MARGIN + 1e-9, STEP)
            for rank, depth_at, t in [(i, q, t) for i, q in enumerate(depths) for t in along]:
                c = [0.0, 0.0, 0.0]
                c[axis], c[side] = float(depth_at), float(t)
                pos = (c[0], y_of(bottom), c[2])
                box = receptacle_box(cls, pos, axis)
                if _footprint(box) & reach or not _clear(box, boxes, skip=host.id, band=band):
                    continue
                behind = [0.0, 0.0]
                k = 0 if axis == 0 else 1
                behind[k] = -sign * (d / 2 + 0.15)
                if kind == "counter" and _cell(pos[0] + behind[0], pos[2] + behind[1]) in reach:
                    continue  # not against a wall
                add(pos, axis, sign, box, (rank, _gap(box, side, axis, (hlo, hhi), boxes, host.id, band)))
        best = min((k[0] for k in tier), default=0)
        kept = sorted((k[1], i) for i, k in enumerate(tier) if k[0] == best)
        return [out[i] for _, i in kept]  # the tightest first: packed against an end or a neighbour
    for gx, gz in sorted(main):
        for dx, dz in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            if (gx + dx, gz + dz) in reach:
                continue
            axis, sign = (0, dx) if dx else (2, dz)
            off = GRID / 2 + d / 2 + (MARGIN if kind == "floor" else 0.01)
            x, z = gx * GRID + dx * off, gz * GRID + dz * off
            bottom = height - (h if anchor in ("top", "floor") else h / 2)
            if (
                kind == "floor"
            ):  # a flat thing lies on the low plinth the renderer draws off the reachable floor
                bottom = 0.0 if h >= FLAT else PLINTH
            pos = (x, y_of(bottom), z)
            box = receptacle_box(cls, pos, axis)
            if _footprint(box) & reach:
                continue
            if _cell(x + dx * (d / 2 + 0.15), z + dz * (d / 2 + 0.15)) in reach:
                continue  # not against a wall
            if not _clear(box, boxes, band=(-1.0, FLOOR_COLUMN) if kind == "floor" else None):
                continue  # on the floor: nothing may stand over it either (it would hide it)
            add(pos, axis, -sign, box)
    return out


def _gap(
    box: Box,
    side: int,
    axis: int,
    host: Box,
    boxes: list[tuple[str, Box]],
    skip: str,
    band: tuple[float, float] | None,
) -> float:
    """The free width beside ``box`` along its host's ``side`` axis, to the host's ends or the nearest thing on it."""
    lo, hi = box
    gaps = [float(lo[side] - host[0][side]), float(host[1][side] - hi[side])]
    for rid, (blo, bhi) in boxes:
        if rid == skip or bhi[axis] <= lo[axis] or blo[axis] >= hi[axis]:
            continue
        if band is not None and not (bhi[1] > band[0] and blo[1] < band[1]):
            continue
        if blo[side] >= hi[side]:
            gaps.append(float(blo[side] - hi[side]))
        elif bhi[side] <= lo[side]:
            gaps.append(float(lo[side] - bhi[side]))
    return round(max(0.0, min(gaps)), 3)


def _in_view(pose: Pose, p: np.ndarray) -> bool:
    """Whether the point lies well inside the view from ``pose`` (a 90-degree pinhole camera)."""
    th, hz = math.radians(pose.rotation), math.radians(pose.horizon)
    dx, dy, dz = p[0] - pose.x, p[1] - CAMERA_HEIGHT, p[2] - pose.z
    fwd = dx * math.sin(th) + dz * math.cos(th)
    side = dx * math.cos(th) - dz * math.sin(th)
    depth = fwd * math.cos(hz) - dy * math.sin(hz)
    up = dy * math.cos(hz) + fwd * math.sin(hz)
    return depth > 0.2 and abs(side) < 0.8 * depth and abs(up) < 0.8 * depth
