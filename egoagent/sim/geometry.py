"""Camera geometry on a floor plan: pinhole projection, the view cone, and per-pose caches of what can be seen.

The camera is a 90-degree pinhole over the 300x300 view, 1.5 m above the floor, turned by the agent's heading
(0 = +z, 90 = +x, as AI2-THOR) and pitched by its horizon (+ is down). A receptacle is seen from a pose when it is
within the visibility distance (horizontal, to its centre) and its box falls in the view; the pose ALFRED's data
gives for reaching a receptacle always sees it (63 of 1,755 big receptacles, e.g. long counter tops or a fridge whose
recorded point is its base, would otherwise fall outside the rule: the data's pose is authoritative for them).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

from egoagent import graphs
from egoagent.sim.api import VIEW_SIZE, Pose
from egoagent.sim.scenes import Receptacle, Scene, load_scene

CAMERA_HEIGHT = 1.5
FOCAL = VIEW_SIZE / 2  # 90-degree field of view
HORIZON_MIN, HORIZON_MAX, HORIZON_STEP = -30, 60, 15  # ALFRED's camera range and step
NAV_VIEW_DISTANCE = 2.5  # metres of free floor the agent perceives ahead (depth-derived free space)
GRID = 0.25
HEADINGS: dict[int, tuple[int, int]] = {0: (0, 1), 90: (1, 0), 180: (0, -1), 270: (-1, 0)}

# Half extents (m) used for boxes in the view; small objects default to SMALL.
BIG = {
    "CounterTop",
    "DiningTable",
    "Bed",
    "Sofa",
    "Fridge",
    "BathtubBasin",
    "Dresser",
    "Desk",
    "TVStand",
    "Shelf",
}
MEDIUM = {
    "Cabinet",
    "SideTable",
    "CoffeeTable",
    "ArmChair",
    "Toilet",
    "Microwave",
    "SinkBasin",
    "Safe",
    "Ottoman",
}
MEDIUM |= {"GarbageCan", "Cart", "LaundryHamper", "FloorLamp"}
SMALL = 0.08


def half_extent(cls: str) -> float:
    if cls in BIG:
        return 0.45
    if cls in MEDIUM:
        return 0.22
    return SMALL


def project(pose: Pose, p: tuple[float, float, float]) -> tuple[float, float, float] | None:
    """(u, v, depth) of world point ``p`` in the view from ``pose``; None when behind the camera."""
    th = math.radians(pose.rotation)
    h = math.radians(pose.horizon)
    dx, dy, dz = p[0] - pose.x, p[1] - CAMERA_HEIGHT, p[2] - pose.z
    zc = dx * math.sin(th) + dz * math.cos(th)
    xc = dx * math.cos(th) - dz * math.sin(th)
    depth = zc * math.cos(h) - dy * math.sin(h)
    if depth <= 0.05:
        return None
    up = dy * math.cos(h) + zc * math.sin(h)
    return FOCAL + FOCAL * xc / depth, FOCAL - FOCAL * up / depth, depth


def box(pose: Pose, p: tuple[float, float, float], extent: float) -> tuple[int, int, int, int] | None:
    """The clipped box of a thing of half size ``extent`` centred at ``p``; None when it is out of view."""
    q = project(pose, p)
    if q is None:
        return None
    u, v, depth = q
    r = FOCAL * extent / depth
    x0, y0, x1, y1 = int(u - r), int(v - r), int(u + r) + 1, int(v + r) + 1
    if x1 <= 0 or y1 <= 0 or x0 >= VIEW_SIZE or y0 >= VIEW_SIZE:
        return None
    return max(0, x0), max(0, y0), min(VIEW_SIZE, x1), min(VIEW_SIZE, y1)


def cell(x: float, z: float) -> tuple[int, int]:
    return round(x / GRID), round(z / GRID)


@dataclass
class SceneGeometry:
    """A floor plan's reachable cells and memoised per-pose perception (receptacles seen, free floor in view)."""

    scene: Scene
    visibility: float
    cells: frozenset[tuple[int, int]] = field(init=False)
    by_id: dict[str, Receptacle] = field(init=False)
    main: frozenset[tuple[int, int]] = field(init=False)  # the largest 4-connected set of reachable cells
    _seen: dict[tuple[int, int, int, int], tuple[tuple[str, float, tuple[int, int, int, int]], ...]] = field(
        init=False, default_factory=dict
    )
    _nav: dict[tuple[int, int, int], tuple[tuple[float, float], ...]] = field(
        init=False, default_factory=dict
    )

    def __post_init__(self) -> None:
        self.cells = frozenset(cell(x, z) for x, z in self.scene.reachable)
        self.by_id = {r.id: r for r in self.scene.receptacles}
        self.main = graphs.largest_grid_component(self.cells)

    def reachable_receptacles(self) -> tuple[Receptacle, ...]:
        """Receptacles whose interaction pose lies in the main component (ALFRED's grid leaves a few cut off)."""
        return tuple(r for r in self.scene.receptacles if cell(r.pose.x, r.pose.z) in self.main)

    def seen(self, pose: Pose) -> tuple[tuple[str, float, tuple[int, int, int, int]], ...]:
        """(receptacle id, distance, box) of every receptacle visible from ``pose``."""
        key = pose.key()
        hit = self._seen.get(key)
        if hit is None:
            out = []
            for r in self.scene.receptacles:
                dist = math.hypot(r.position[0] - pose.x, r.position[2] - pose.z)
                b = box(pose, r.position, half_extent(r.cls))
                own = r.pose.key() == key
                if own and b is None:
                    b = (VIEW_SIZE // 3, VIEW_SIZE // 3, 2 * VIEW_SIZE // 3, 2 * VIEW_SIZE // 3)
                if own or (dist <= self.visibility and b is not None):
                    out.append((r.id, min(dist, self.visibility) if own else dist, b))
            hit = self._seen[key] = tuple(out)  # type: ignore[arg-type]
        return hit

    def navigable(self, pose: Pose) -> tuple[tuple[float, float], ...]:
        """Reachable cells in the horizontal view cone (90 degrees, NAV_VIEW_DISTANCE) with a free line of sight."""
        cx, cz = cell(pose.x, pose.z)
        key = (cx, cz, pose.rotation % 360)
        hit = self._nav.get(key)
        if hit is None:
            fx, fz = HEADINGS[pose.rotation % 360]
            reach = int(NAV_VIEW_DISTANCE / GRID)
            out = []
            for gx, gz in self.cells:
                dx, dz = gx - cx, gz - cz
                ahead = dx * fx + dz * fz
                side = abs(dx * fz - dz * fx)
                if ahead <= 0 or side > ahead or dx * dx + dz * dz > reach * reach:
                    continue
                if self._line_free(cx, cz, gx, gz):
                    out.append((gx * GRID, gz * GRID))
            hit = self._nav[key] = tuple(sorted(out))
        return hit

    def _line_free(self, ax: int, az: int, bx: int, bz: int) -> bool:
        n = max(abs(bx - ax), abs(bz - az)) * 2
        for i in range(1, n):
            t = i / n
            if (round(ax + (bx - ax) * t), round(az + (bz - az) * t)) not in self.cells:
                return False
        return True


@functools.lru_cache(maxsize=256)
def geometry(scene_name: str, visibility: float = 1.5) -> SceneGeometry:
    return SceneGeometry(load_scene(scene_name), visibility)
