"""The floor plan's static part: walls, furniture mass and plinths from the reachable grid, and the receptacles' boxes
made to sit with each other.

Cells of the 0.25 m grid that are not reachable become walls (the region connected to the outside of the plan, three
or more cells from the reachable floor, not under a receptacle), furniture mass (holes inside the room, two or more
cells from it) or, all the others, a plinth a few centimetres high: the agent's clearance from obstacles shows in
depth as not free floor without hiding what stands behind it. Receptacles are boxes sized per class from
``boxes.RECEPTACLE_BOXES``, at their recorded positions, their front facing the nearest reachable floor, then made to
sit with each other (``settle``: a microwave on its counter top, a basin's top above its counter's, a wall cabinet
under the ceiling with its floor below the eye, drawers and shelves reaching the front of the furniture they are in).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from egoagent import graphs
from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.render.boxes import BASIN_LIFT, receptacle_box
from egoagent.sim.render.colours import instance_colour, shade
from egoagent.sim.render.faces import CEILING, MASS, WALL, FaceSet
from egoagent.sim.scenes import Scene, load_scene

WALL_HEIGHT = CEILING
MASS_HEIGHT = 0.5
PLINTH_HEIGHT = 0.06  # every other cell off the reachable floor: low, so it hides nothing, but depth shows it
GRID = 0.25


@dataclass
class ReceptacleBox:
    """A receptacle's box: low and high corners, the axis (0 = x, 2 = z) and sign its front faces; ``open_face``:
    a face left out (a piece of furniture with open shelves in it shows them); ``covered``: something stands close
    above its top (a shelf inside a stand), so what is put on it sits toward its front; ``on``: the surface it
    stands on."""

    id: str
    cls: str
    lo: np.ndarray
    hi: np.ndarray
    front_axis: int
    front_sign: int
    open_face: int | None = None
    covered: bool = False
    on: str | None = None  # the surface it stands on (a microwave's counter top)


@dataclass
class StaticScene:
    """What of a floor plan never changes: structure faces (walls, mass) and the receptacles' boxes."""

    scene: Scene
    structure: FaceSet
    boxes: dict[str, ReceptacleBox]
    wall_cells: frozenset[tuple[int, int]]
    mass_cells: frozenset[tuple[int, int]]


def _front(
    scene: Scene, reach: frozenset[tuple[int, int]], x: float, z: float, pose: Pose
) -> tuple[int, int]:
    """The axis and sign from a receptacle's centre toward the nearest reachable floor (ties: toward its pose)."""
    best: tuple[float, int, int] | None = None
    px, pz = pose.x - x, pose.z - z
    for axis, sign in ((0, 1), (0, -1), (2, 1), (2, -1)):
        for k in range(1, 13):
            cx = x + (sign * k * GRID if axis == 0 else 0.0)
            cz = z + (sign * k * GRID if axis == 2 else 0.0)
            if (round(cx / GRID), round(cz / GRID)) in reach:
                toward = -(px if axis == 0 else pz) * sign  # prefer the side the interaction pose is on
                cand = (k + 0.01 * toward, axis, sign)
                if best is None or cand < best:
                    best = cand
                break
    if best is None:
        return (0, 1 if px >= 0 else -1) if abs(px) >= abs(pz) else (2, 1 if pz >= 0 else -1)
    return best[1], best[2]


def _classify_cells(
    scene: Scene, covered: set[tuple[int, int]]
) -> tuple[set[tuple[int, int]], set[tuple[int, int]], set[tuple[int, int]]]:
    """(wall cells, furniture-mass cells, plinth cells) of the padded grid around the reachable floor."""
    reach = {(round(x / GRID), round(z / GRID)) for x, z in scene.reachable}
    xs = [c[0] for c in reach]
    zs = [c[1] for c in reach]
    pad = 6
    x0, x1, z0, z1 = min(xs) - pad, max(xs) + pad, min(zs) - pad, max(zs) + pad

    def around(c: tuple[int, int]) -> list[tuple[int, int]]:
        out = [(c[0] + dx, c[1] + dz) for dx in (-1, 0, 1) for dz in (-1, 0, 1)]
        return [n for n in out if x0 <= n[0] <= x1 and z0 <= n[1] <= z1]

    # distance (Chebyshev, in cells) to the reachable floor, by a multi-source BFS
    dist = graphs.distances(reach, around)
    outside: set[tuple[int, int]] = set()
    stack = [(x, z) for x in range(x0, x1 + 1) for z in (z0, z1)] + [
        (x, z) for z in range(z0, z1 + 1) for x in (x0, x1)
    ]
    while stack:
        c = stack.pop()
        if c in outside or c in reach or not (x0 <= c[0] <= x1 and z0 <= c[1] <= z1):
            continue
        outside.add(c)
        stack.extend(((c[0] + 1, c[1]), (c[0] - 1, c[1]), (c[0], c[1] + 1), (c[0], c[1] - 1)))
    walls, mass, plinth = set(), set(), set()
    for c, d in dist.items():
        if c in reach:
            continue
        if c not in covered and c in outside and d >= 3:
            walls.add(c)
        elif c not in covered and c not in outside and d >= 2:
            mass.add(c)
        else:
            plinth.add(c)
    return walls, mass, plinth


def _cell_faces(cells: set[tuple[int, int]], height: float, colour: np.ndarray, inst: int) -> FaceSet:
    """Vertical faces between the cells of a set and the rest, merged into runs along grid lines, plus tops."""
    corners, normals = [], []
    for axis in (0, 2):
        for sign in (1, -1):
            # faces on the side `sign` along `axis` of a cell whose neighbour there is not in the set
            lines: dict[int, list[int]] = {}
            for cx, cz in cells:
                nb = (cx + sign, cz) if axis == 0 else (cx, cz + sign)
                if nb in cells:
                    continue
                a, b = (cx, cz) if axis == 0 else (cz, cx)
                lines.setdefault(a, []).append(b)
            for a, bs in lines.items():
                bs.sort()
                start = prev = bs[0]
                nexts: list[int | None] = [*bs[1:], None]
                for nb_ in nexts:
                    if nb_ is not None and nb_ == prev + 1:
                        prev = nb_
                        continue
                    p = (a + 0.5 * sign) * GRID
                    q0, q1 = (start - 0.5) * GRID, (prev + 0.5) * GRID
                    if axis == 0:
                        quad = [(p, 0.0, q0), (p, 0.0, q1), (p, height, q1), (p, height, q0)]
                        normal = (float(sign), 0.0, 0.0)
                    else:
                        quad = [(q0, 0.0, p), (q1, 0.0, p), (q1, height, p), (q0, height, p)]
                        normal = (0.0, 0.0, float(sign))
                    corners.append(quad)
                    normals.append(normal)
                    if nb_ is not None:
                        start = prev = nb_
    if height < CEILING - 1e-6:  # tops, merged into runs along x
        rows: dict[int, list[int]] = {}
        for cx, cz in cells:
            rows.setdefault(cz, []).append(cx)
        for cz, xs in rows.items():
            xs.sort()
            runs, start, prev = [], xs[0], xs[0]
            for x in xs[1:]:
                if x != prev + 1:
                    runs.append((start, prev))
                    start = x
                prev = x
            runs.append((start, prev))
            for a, b in runs:
                x0, x1, z0, z1 = (a - 0.5) * GRID, (b + 0.5) * GRID, (cz - 0.5) * GRID, (cz + 0.5) * GRID
                corners.append([(x0, height, z0), (x1, height, z0), (x1, height, z1), (x0, height, z1)])
                normals.append((0.0, 1.0, 0.0))
    if not corners:
        return FaceSet.empty()
    n = np.array(normals, dtype=np.float64)
    dbl = np.zeros(len(n), bool)
    return FaceSet(
        np.array(corners, dtype=np.float64),
        n,
        dbl,
        shade(np.tile(colour, (len(n), 1)), n, dbl),
        np.full(len(n), inst, np.int32),
    )


@functools.lru_cache(maxsize=32)
def static_scene(name: str) -> StaticScene:
    """The floor plan's walls, furniture mass and receptacle boxes (cached per floor plan)."""
    scene = load_scene(name)
    reach = frozenset((round(x / GRID), round(z / GRID)) for x, z in scene.reachable)
    boxes: dict[str, ReceptacleBox] = {}
    covered: set[tuple[int, int]] = set()
    for r in scene.receptacles:
        axis, sign = _front(scene, reach, r.position[0], r.position[2], r.pose)
        lo, hi = receptacle_box(r.cls, r.position, axis)
        boxes[r.id] = ReceptacleBox(r.id, r.cls, lo, hi, axis, sign)
    settle(boxes)
    for rb in boxes.values():
        lo, hi = rb.lo, rb.hi
        for cx in range(math.ceil(lo[0] / GRID - 0.5), math.floor(hi[0] / GRID + 0.5) + 1):
            for cz in range(math.ceil(lo[2] / GRID - 0.5), math.floor(hi[2] / GRID + 0.5) + 1):
                covered.add((cx, cz))
    walls, mass, plinth = _classify_cells(scene, covered)
    furniture = instance_colour("Furniture", name, "Furniture")
    structure = FaceSet.concat(
        [
            _cell_faces(walls, WALL_HEIGHT, instance_colour("Wall", name, "Wall"), WALL),
            _cell_faces(mass, MASS_HEIGHT, furniture, MASS),
            _cell_faces(plinth, PLINTH_HEIGHT, furniture * 0.9, MASS),
        ]
    )
    return StaticScene(scene, structure, boxes, frozenset(walls), frozenset(mass))


# How receptacles sit with each other. Classes that stand on a surface (a microwave on a counter top), surfaces,
# furniture that holds drawers, cabinets and shelves in it, and wall cabinets (recorded above WALL_CABINET_MIN_Y: their
# underside is at WALL_CABINET_BOTTOM, about 0.5 m over a kitchen counter, or on what stands below them).
STANDS_ON = frozenset({"Microwave", "Safe", "CoffeeMachine", "Toaster", "StoveBurner"})
SURFACES = frozenset(
    {"CounterTop", "DiningTable", "SideTable", "Desk", "Dresser", "TVStand", "CoffeeTable", "Shelf", "Cart"}
)
HOSTS = SURFACES | {"Bed"}
INNER = frozenset({"Drawer", "Cabinet", "Shelf"})
WALL_CABINET_MIN_Y = 1.3
WALL_CABINET_BOTTOM = 1.45
COVERED_CLEARANCE = 0.45  # metres of free height over a top below which what is put on it goes to the front
FLUSH = 0.01  # an inner drawer's or cabinet's front stands this far proud of its host's


def _over(inner: ReceptacleBox, host: ReceptacleBox) -> bool:
    """Whether ``inner``'s centre lies over ``host``'s footprint."""
    c = (inner.lo + inner.hi) / 2
    return bool(host.lo[0] <= c[0] <= host.hi[0] and host.lo[2] <= c[2] <= host.hi[2])


def _overlap(a: ReceptacleBox, b: ReceptacleBox) -> float:
    """The volume both boxes share, as a fraction of the smaller one's."""
    inter = np.clip(np.minimum(a.hi, b.hi) - np.maximum(a.lo, b.lo), 0.0, None).prod()
    va, vb = (a.hi - a.lo).prod(), (b.hi - b.lo).prod()
    return float(inter / max(min(va, vb), 1e-9))


def settle(boxes: dict[str, ReceptacleBox]) -> None:
    """Make the receptacles of one floor plan sit with each other as they do in AI2-THOR (in place):
    - a receptacle that stands on a surface (``STANDS_ON``) and reaches into it sits on its top;
    - a sink basin in a counter has its top just above the counter's, where it shows;
    - a wall cabinet's underside is at ``WALL_CABINET_BOTTOM`` or on what stands below it, and below the ceiling;
    - two openables of a class that share most of their box (the two doors of one cabinet) split it between them;
    - a drawer, cabinet or shelf inside a piece of furniture reaches to that furniture's face on its front side,
      and furniture with a shelf in it is drawn open on that side;
    - a top with something close above it is ``covered``."""
    bs = list(boxes.values())
    for b in bs:
        if b.cls in STANDS_ON:
            for h in bs:
                if h is not b and h.cls in SURFACES and _over(b, h) and b.lo[1] - 0.05 <= h.hi[1] < b.hi[1]:
                    lift = h.hi[1] - b.lo[1]
                    b.lo[1] += lift
                    b.hi[1] += lift
                    b.on = h.id
                    break
        elif b.cls == "SinkBasin":
            for h in bs:
                if h is not b and h.cls in SURFACES and _over(b, h) and b.hi[1] < h.hi[1] + BASIN_LIFT:
                    if h.hi[1] - b.hi[1] < 0.4:
                        drop = b.hi[1] - b.lo[1]
                        b.hi[1] = h.hi[1] + BASIN_LIFT
                        b.lo[1] = b.hi[1] - drop
                        break
    for b in bs:
        if b.cls == "Cabinet" and (b.lo[1] + b.hi[1]) / 2 >= WALL_CABINET_MIN_Y:
            below = [h.hi[1] for h in bs if h is not b and _over(b, h) and h.hi[1] <= (b.lo[1] + b.hi[1]) / 2]
            b.lo[1] = max([WALL_CABINET_BOTTOM, *[y + 0.01 for y in below]])
            b.hi[1] = min(max(b.hi[1], b.lo[1] + 0.3), CEILING - 0.02)
    for i, a in enumerate(bs):
        for b in bs[i + 1 :]:
            if a.cls != b.cls or a.cls not in vocab.OPENABLE or _overlap(a, b) < 0.5:
                continue
            ca, cb = (a.lo + a.hi) / 2, (b.lo + b.hi) / 2
            axis = 0 if abs(ca[0] - cb[0]) >= abs(ca[2] - cb[2]) else 2
            first, second = (a, b) if ca[axis] <= cb[axis] else (b, a)
            lo, hi = min(a.lo[axis], b.lo[axis]), max(a.hi[axis], b.hi[axis])
            mid = (lo + hi) / 2
            first.lo[axis], first.hi[axis] = lo, mid
            second.lo[axis], second.hi[axis] = mid, hi
    for b in bs:
        if b.cls not in INNER:
            continue
        c = (b.lo + b.hi) / 2
        for h in bs:
            if h is b or h.cls not in HOSTS or h.cls == b.cls or not _over(b, h):
                continue
            if not (h.lo[1] - 1e-3 <= c[1] <= h.hi[1] + 1e-3) or b.hi[1] > h.hi[1] + 0.05:
                continue
            ax, sg = b.front_axis, b.front_sign
            face = (h.hi if sg > 0 else h.lo)[ax]
            edge = b.hi if sg > 0 else b.lo
            if sg * (edge[ax] - face) < FLUSH:
                edge[ax] = face + sg * FLUSH
            if b.cls == "Shelf":
                h.open_face = face_index(ax, sg)
    for b in bs:
        c = (b.lo + b.hi) / 2
        for h in bs:
            if h is b or not _over(b, h) or h.lo[1] < b.hi[1] - 1e-3:
                continue
            if h.lo[1] - b.hi[1] < COVERED_CLEARANCE:
                b.covered = True
                break
        if b.cls == "Shelf":
            for h in bs:
                if (
                    h is not b
                    and h.cls in HOSTS
                    and _over(b, h)
                    and h.lo[1] <= c[1]
                    and b.hi[1] < h.hi[1] - 0.05
                ):
                    b.covered = True


def face_index(axis: int, sign: int) -> int:
    """The index (as ``box_faces`` numbers them) of the box face on side ``sign`` of ``axis``."""
    return {(0, -1): 0, (0, 1): 1, (2, -1): 4, (2, 1): 5}[(axis, sign)]
