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
from egoagent.sim.render.arrange import (  # noqa: F401 - floor_plan's names of old, used by its importers
    COVERED_CLEARANCE,
    FLUSH,
    HOSTS,
    INNER,
    STANDS_ON,
    SURFACES,
    WALL_CABINET_BOTTOM,
    WALL_CABINET_MIN_Y,
    ReceptacleBox,
    _front,
    _over,
    _overlap,
    face_index,
    settle,
)
from egoagent.sim.render.boxes import receptacle_box
from egoagent.sim.render.faces import CEILING, MASS, WALL, FaceSet
from egoagent.sim.render.materials import Look, look
from egoagent.sim.scenes import Scene, load_scene

WALL_HEIGHT = CEILING
MASS_HEIGHT = 0.5
PLINTH_HEIGHT = 0.06  # every other cell off the reachable floor: low, so it hides nothing, but depth shows it
GRID = 0.25


@dataclass
class StaticScene:
    """What of a floor plan never changes: structure faces (walls, mass) and the receptacles' boxes."""

    scene: Scene
    structure: FaceSet
    boxes: dict[str, ReceptacleBox]
    wall_cells: frozenset[tuple[int, int]]
    mass_cells: frozenset[tuple[int, int]]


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


def _cell_faces(cells: set[tuple[int, int]], height: float, lk: Look, inst: int) -> FaceSet:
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
    n = len(normals)
    return FaceSet(
        np.array(corners, dtype=np.float64),
        np.array(normals, dtype=np.float64),
        np.zeros(n, bool),
        np.tile(lk.albedo, (n, 1)),
        np.full(n, inst, np.int32),
        np.full(n, lk.texture, np.uint8),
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
    furniture = look("Furniture", name, "Furniture", shared=True)
    structure = FaceSet.concat(
        [
            _cell_faces(walls, WALL_HEIGHT, look("Wall", name, "Wall", shared=True), WALL),
            _cell_faces(mass, MASS_HEIGHT, furniture, MASS),
            _cell_faces(plinth, PLINTH_HEIGHT, furniture.darker(0.9), MASS),
        ]
    )
    return StaticScene(scene, structure, boxes, frozenset(walls), frozenset(mass))


# How receptacles sit with each other. Classes that stand on a surface (a microwave on a counter top), surfaces,
# furniture that holds drawers, cabinets and shelves in it, and wall cabinets (recorded above WALL_CABINET_MIN_Y: their
# underside is at WALL_CABINET_BOTTOM, about 0.5 m over a kitchen counter, or on what stands below them).
