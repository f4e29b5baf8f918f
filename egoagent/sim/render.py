"""The renderer: a floor plan and an episode's world as egocentric RGB, depth and instance frames (numpy + opencv).

Geometry. The floor is the plane y = 0 and the ceiling y = ``CEILING`` (both solved per pixel, analytically). Cells
of the 0.25 m grid that are not reachable become walls (the region connected to the outside of the plan, three or
more cells from the reachable floor, not under a receptacle), furniture mass (holes inside the room, two or more
cells from it) or, all the others, a plinth a few centimetres high: the agent's clearance from obstacles shows in
depth as not free floor without hiding what stands behind it. Receptacles are boxes sized per class from
``RECEPTACLE_BOXES`` (the one table of sizes, with how a recorded position anchors the box), at their recorded
positions, their front facing the nearest reachable floor, then made to sit with each other (``settle``: a microwave
on its counter top, a basin's top above its counter's, a wall cabinet under the ceiling with its floor below the eye,
drawers and shelves reaching the front of the furniture they are in). Objects are boxes sized by ``OBJECT_BOXES``, on
top of their receptacle, or inside it for openable ones, each at a spot of its own that it keeps while others come and go
(see ``_object_place``); a closed openable box hides what it holds, an open one loses its front face (a drawer slides out and loses its top) and shows a door. Fixtures (faucets,
lamps) stand at their host. The held object is drawn in front of the camera, low in the view.

Rasterisation. Every face is a convex quad. Per frame, faces are moved to camera coordinates at once, culled
(back faces, outside the frustum), clipped at the near plane, and filled with ``cv2.fillConvexPoly`` in their screen
box; a z-buffer of inverse depth (affine in screen space for a plane) keeps the nearest. Depth is z-depth in metres
(as AI2-THOR's), colours are a per-face lookup.

Appearance. A base colour per class (from a hash of its name), varied per floor plan and per instance, shaded by face
orientation; optional Gaussian sensor noise, seeded per frame. All of it is deterministic.
"""

from __future__ import annotations

import colorsys
import functools
import math
import zlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np

from egoagent import graphs
from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, CAMERA_HEIGHT, Intrinsics, pixel_rays, rotation
from egoagent.sim.scenes import Scene, load_scene

if TYPE_CHECKING:
    from egoagent.sim.world import World

CEILING = 2.6
WALL_HEIGHT = CEILING
MASS_HEIGHT = 0.5
PLINTH_HEIGHT = 0.06  # every other cell off the reachable floor: low, so it hides nothing, but depth shows it
NEAR = 0.02
GRID = 0.25

# Instance ids of the structure; things get FIRST_THING and up (sorted by their simulator id, stable per episode).
FLOOR, WALL, CEILING_ID, MASS = 1, 2, 3, 4
FIRST_THING = 16
STRUCTURE = {FLOOR: "Floor", WALL: "Wall", CEILING_ID: "Ceiling", MASS: "Furniture"}

# The one table of receptacle sizes: class -> (width, height, depth) in metres and how the recorded position anchors
# the box: "base" (it is the bottom centre), "centre", "top" (the top centre), "floor" (the top centre, the box
# reaching down to the floor). Width runs along the front, depth away from it.
RECEPTACLE_BOXES: dict[str, tuple[float, float, float, str]] = {
    "ArmChair": (0.9, 0.8, 0.9, "base"),
    "BathtubBasin": (1.4, 0.5, 0.7, "base"),
    "Bed": (1.8, 0.6, 1.6, "base"),
    "Cabinet": (0.5, 0.5, 0.5, "centre"),
    "Cart": (0.6, 0.9, 0.5, "base"),
    "CoffeeTable": (1.0, 0.45, 0.6, "base"),
    "CounterTop": (1.2, 0.9, 0.6, "floor"),
    "Desk": (1.2, 0.75, 0.6, "base"),
    "DiningTable": (1.2, 0.75, 0.8, "base"),
    "Drawer": (0.5, 0.16, 0.45, "centre"),
    "Dresser": (1.0, 0.8, 0.5, "base"),
    "Fridge": (0.75, 1.8, 0.7, "base"),
    "GarbageCan": (0.35, 0.4, 0.35, "base"),
    "HandTowelHolder": (0.3, 0.3, 0.1, "centre"),
    "LaundryHamper": (0.5, 0.6, 0.5, "base"),
    "Microwave": (0.5, 0.3, 0.4, "centre"),
    "Ottoman": (0.6, 0.45, 0.6, "base"),
    "Safe": (0.5, 0.5, 0.5, "base"),
    "Shelf": (0.8, 0.04, 0.35, "top"),
    "SideTable": (0.5, 0.6, 0.5, "base"),
    "SinkBasin": (0.5, 0.2, 0.4, "top"),
    "Sofa": (2.0, 0.8, 0.9, "base"),
    "TVStand": (1.2, 0.55, 0.45, "base"),
    "Toilet": (0.4, 0.45, 0.7, "base"),
    "ToiletPaperHanger": (0.15, 0.1, 0.1, "centre"),
    "TowelHolder": (0.5, 0.1, 0.1, "centre"),
}
DEFAULT_RECEPTACLE_BOX = (0.5, 0.5, 0.5, "centre")
BASIN_LIFT = 0.02  # a basin's top stands this far above its recorded point, so it shows above the counter top

# Object sizes (width, height, depth) in metres; classes not listed get DEFAULT_OBJECT_BOX.
OBJECT_BOXES: dict[str, tuple[float, float, float]] = {
    "AlarmClock": (0.15, 0.1, 0.08),
    "Apple": (0.09, 0.09, 0.09),
    "BaseballBat": (0.8, 0.07, 0.07),
    "BasketBall": (0.24, 0.24, 0.24),
    "Book": (0.2, 0.04, 0.25),
    "Bowl": (0.18, 0.07, 0.18),
    "Box": (0.35, 0.25, 0.3),
    "Bread": (0.25, 0.12, 0.12),
    "ButterKnife": (0.2, 0.02, 0.03),
    "CD": (0.12, 0.01, 0.12),
    "Candle": (0.07, 0.15, 0.07),
    "CellPhone": (0.07, 0.01, 0.14),
    "Cloth": (0.25, 0.02, 0.25),
    "CreditCard": (0.09, 0.01, 0.055),
    "Cup": (0.08, 0.1, 0.08),
    "DeskLamp": (0.2, 0.45, 0.2),
    "DishSponge": (0.1, 0.03, 0.07),
    "Egg": (0.05, 0.06, 0.05),
    "Faucet": (0.08, 0.3, 0.08),
    "FloorLamp": (0.35, 1.6, 0.35),
    "Fork": (0.2, 0.02, 0.03),
    "Glassbottle": (0.08, 0.28, 0.08),
    "HandTowel": (0.25, 0.3, 0.03),
    "Kettle": (0.2, 0.22, 0.2),
    "KeyChain": (0.06, 0.02, 0.06),
    "Knife": (0.3, 0.02, 0.04),
    "Ladle": (0.3, 0.05, 0.08),
    "Laptop": (0.35, 0.03, 0.25),
    "Lettuce": (0.18, 0.16, 0.18),
    "Mug": (0.1, 0.1, 0.1),
    "Newspaper": (0.3, 0.02, 0.25),
    "Pan": (0.3, 0.06, 0.3),
    "PaperTowelRoll": (0.12, 0.25, 0.12),
    "Pen": (0.14, 0.015, 0.015),
    "Pencil": (0.17, 0.015, 0.015),
    "PepperShaker": (0.05, 0.1, 0.05),
    "Pillow": (0.5, 0.15, 0.35),
    "Plate": (0.25, 0.03, 0.25),
    "Plunger": (0.15, 0.5, 0.15),
    "Pot": (0.28, 0.18, 0.28),
    "Potato": (0.1, 0.07, 0.07),
    "RemoteControl": (0.05, 0.02, 0.18),
    "SaltShaker": (0.05, 0.1, 0.05),
    "ScrubBrush": (0.12, 0.1, 0.12),
    "SoapBar": (0.09, 0.03, 0.06),
    "SoapBottle": (0.08, 0.2, 0.08),
    "Spatula": (0.3, 0.03, 0.08),
    "Spoon": (0.18, 0.02, 0.04),
    "SprayBottle": (0.1, 0.25, 0.08),
    "Statue": (0.12, 0.25, 0.12),
    "TeddyBear": (0.3, 0.35, 0.25),
    "TennisRacket": (0.6, 0.03, 0.28),
    "TissueBox": (0.22, 0.1, 0.12),
    "ToiletPaper": (0.11, 0.11, 0.11),
    "Tomato": (0.08, 0.07, 0.08),
    "Towel": (0.4, 0.05, 0.3),
    "Vase": (0.14, 0.28, 0.14),
    "Watch": (0.05, 0.015, 0.05),
    "WateringCan": (0.3, 0.25, 0.15),
    "WineBottle": (0.08, 0.32, 0.08),
}
DEFAULT_OBJECT_BOX = (0.12, 0.12, 0.12)
# A <Class>Sliced piece is a thin cut of its whole object's box.
SLICE_FRACTION = 0.35

LIGHT = np.array([0.35, 1.0, 0.55]) / np.linalg.norm([0.35, 1.0, 0.55])
# A box's six faces as corner indices into its eight corners (bit 0: x, bit 1: y, bit 2: z set to the high side),
# listed counter-clockwise seen from outside, with their outward normals: -x, +x, -y, +y, -z, +z.
_FACES = np.array([[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]])
_NORMALS = np.array([[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]], dtype=np.float64)
_CORNER_BITS = np.array([[(i >> 0) & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float64)


def object_box(cls: str) -> tuple[float, float, float]:
    """The (width, height, depth) of an object class, sliced pieces included."""
    if cls.endswith("Sliced"):
        w, h, d = OBJECT_BOXES.get(cls[: -len("Sliced")], DEFAULT_OBJECT_BOX)
        return w * SLICE_FRACTION, h, d
    return OBJECT_BOXES.get(cls, DEFAULT_OBJECT_BOX)


def _hash01(*parts: str) -> float:
    return zlib.crc32("|".join(parts).encode()) / 0xFFFFFFFF


def base_colour(cls: str) -> tuple[float, float, float]:
    """A class's base colour in RGB [0, 1] (a hash of its name: any two classes differ, on average, clearly)."""
    if cls in ("Floor", "Wall", "Ceiling", "Furniture"):
        table = {"Floor": (0.08, 0.35, 0.55), "Wall": (0.12, 0.12, 0.80), "Ceiling": (0.0, 0.0, 0.92)}
        h, s, v = table.get(cls, (0.07, 0.3, 0.45))
    else:
        h, s, v = _hash01(cls, "h"), 0.35 + 0.55 * _hash01(cls, "s"), 0.45 + 0.5 * _hash01(cls, "v")
    return colorsys.hsv_to_rgb(h, s, v)


def instance_colour(cls: str, scene: str, key: str) -> np.ndarray:
    """The base colour varied per floor plan (hue and brightness) and per instance (brightness, saturation)."""
    h, s, v = colorsys.rgb_to_hsv(*base_colour(cls))
    h = (h + 0.06 * (_hash01(scene, cls, "h") - 0.5)) % 1.0
    v *= 0.85 + 0.3 * _hash01(scene, cls, "v")
    s *= 0.9 + 0.2 * _hash01(key, "s")
    v *= 0.92 + 0.16 * _hash01(key, "v")
    return np.array(colorsys.hsv_to_rgb(h, min(1.0, s), min(1.0, v)))


@dataclass
class Frames:
    """One rendered view: RGB (H, W, 3) uint8, depth (H, W) float32 metres, instance (H, W) int32, and what the
    instance ids stand for (``names``: the simulator's id, or Floor/Wall/Ceiling/Furniture; ``classes``)."""

    pose: Pose
    rgb: np.ndarray
    depth: np.ndarray
    instance: np.ndarray
    names: dict[int, str]
    classes: dict[int, str]

    def ids_of(self, name: str) -> int | None:
        return next((i for i, n in self.names.items() if n == name), None)

    def pixel_counts(self) -> dict[int, int]:
        counts = np.bincount(self.instance.ravel())
        return {int(i): int(c) for i, c in enumerate(counts) if c}


@dataclass
class FaceSet:
    """Quads to draw: corners (F, 4, 3), outward normals (F, 3), drawn from both sides, colour (F, 3) uint8 after
    shading, instance id (F,)."""

    corners: np.ndarray
    normals: np.ndarray
    double: np.ndarray
    colour: np.ndarray
    instance: np.ndarray

    @staticmethod
    def empty() -> FaceSet:
        return FaceSet(
            np.zeros((0, 4, 3)),
            np.zeros((0, 3)),
            np.zeros(0, bool),
            np.zeros((0, 3), np.uint8),
            np.zeros(0, np.int32),
        )

    @staticmethod
    def concat(parts: list[FaceSet]) -> FaceSet:
        parts = [p for p in parts if len(p.instance)] or [FaceSet.empty()]
        return FaceSet(
            np.concatenate([p.corners for p in parts]),
            np.concatenate([p.normals for p in parts]),
            np.concatenate([p.double for p in parts]),
            np.concatenate([p.colour for p in parts]),
            np.concatenate([p.instance for p in parts]),
        )


def _shade(colour: np.ndarray, normals: np.ndarray, double: np.ndarray) -> np.ndarray:
    lam = normals @ LIGHT
    lam = np.where(double, np.abs(lam) * 0.8, np.maximum(lam, 0.0))
    out = colour * (0.55 + 0.45 * lam)[:, None]
    return np.clip(out * 255.0 + 0.5, 0, 255).astype(np.uint8)


def box_faces(
    lo: np.ndarray,
    hi: np.ndarray,
    colour: np.ndarray,
    inst: int,
    drop: tuple[int, ...] = (),
    double: bool = False,
) -> FaceSet:
    """The faces of an axis-aligned box (``drop``: face indices to leave out, 0..5 = -x, +x, -y, +y, -z, +z)."""
    corners = lo + _CORNER_BITS * (hi - lo)
    keep = [f for f in range(6) if f not in drop]
    quads = corners[_FACES[keep]]
    normals = _NORMALS[keep]
    dbl = np.full(len(keep), double)
    return FaceSet(
        quads,
        normals,
        dbl,
        _shade(np.tile(colour, (len(keep), 1)), normals, dbl),
        np.full(len(keep), inst, np.int32),
    )


def _quad(
    corners: list[tuple[float, float, float]],
    normal: tuple[float, float, float],
    colour: np.ndarray,
    inst: int,
) -> FaceSet:
    n = np.array([normal], dtype=np.float64)
    return FaceSet(
        np.array([corners], dtype=np.float64),
        n,
        np.array([True]),
        _shade(colour[None], n, np.array([True])),
        np.array([inst], np.int32),
    )


# -- the floor plan's static part ------------------------------------------------------------------------------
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


def receptacle_box(
    cls: str, position: tuple[float, float, float], front_axis: int
) -> tuple[np.ndarray, np.ndarray]:
    """The low and high corners of a receptacle of ``cls`` recorded at ``position`` (see RECEPTACLE_BOXES)."""
    w, h, d, anchor = RECEPTACLE_BOXES.get(cls, DEFAULT_RECEPTACLE_BOX)
    x, y, z = position
    if anchor == "base":
        y0, y1 = y, y + h
    elif anchor == "top":
        y1 = y + (BASIN_LIFT if cls in ("SinkBasin",) else 0.0)
        y0 = y1 - h
    elif anchor == "floor":
        y0, y1 = 0.0, max(y, 0.3)
    else:
        y0, y1 = y - h / 2, y + h / 2
    hx, hz = (d / 2, w / 2) if front_axis == 0 else (w / 2, d / 2)
    return np.array([x - hx, y0, z - hz]), np.array([x + hx, y1, z + hz])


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
        _shade(np.tile(colour, (len(n), 1)), n, dbl),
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
STANDS_ON = frozenset({"Microwave", "Safe", "CoffeeMachine", "Toaster"})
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
                h.open_face = _face_index(ax, sg)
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


# -- the episode's dynamic part ----------------------------------------------------------------------------------
def _face_index(axis: int, sign: int) -> int:
    return {(0, -1): 0, (0, 1): 1, (2, -1): 4, (2, 1): 5}[(axis, sign)]


@dataclass
class SceneModel:
    """Everything drawn for one world state: faces, and per thing its box (for placement and tests)."""

    faces: FaceSet
    boxes: dict[str, tuple[np.ndarray, np.ndarray]]
    ids: dict[str, int]


def instance_ids(world: World) -> dict[str, int]:
    """Instance ids of an episode's things: FIRST_THING + rank of the simulator id (stable for the episode)."""
    return {tid: FIRST_THING + i for i, tid in enumerate(sorted(world.things))}


def build_model(
    world: World, ids: dict[str, int], slots: dict[str, tuple[str, float, float, float]] | None = None
) -> SceneModel:
    """Faces of the world as it is now (receptacles open or closed, objects where they are, the held one left out).
    ``slots``: where each object sits on its parent (parent id, x, z, bottom), kept from earlier calls of one
    episode so a thing stays where it was put while others come and go; updated in place."""
    from egoagent.sim.world import HAND

    slots = {} if slots is None else slots
    st = static_scene(world.scene.name)
    name = world.scene.name
    parts = [st.structure]
    boxes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for rid, rb in st.boxes.items():
        t = world.things[rid]
        col = instance_colour(t.cls, name, rid)
        lo, hi = rb.lo.copy(), rb.hi.copy()
        front = _face_index(rb.front_axis, rb.front_sign)
        if t.cls in vocab.OPENABLE and t.is_open:
            if t.cls == "Drawer":  # slides out, its top open
                shift = np.zeros(3)
                shift[rb.front_axis] = rb.front_sign * (hi - lo)[rb.front_axis] * 0.8
                lo, hi = lo + shift, hi + shift
                parts.append(box_faces(lo, hi, col, ids[rid], drop=(3,), double=True))
            else:  # its front is a door swung open by 90 degrees about one vertical edge
                parts.append(box_faces(lo, hi, col, ids[rid], drop=(front,), double=True))
                parts.append(_door(lo, hi, rb.front_axis, rb.front_sign, col * 0.9, ids[rid]))
        elif rb.open_face is not None:
            parts.append(box_faces(lo, hi, col, ids[rid], drop=(rb.open_face,), double=True))
        else:
            parts.append(box_faces(lo, hi, col, ids[rid]))
        boxes[rid] = (lo, hi)
    for t in world.things.values():  # fixtures, at their host
        if t.kind != "fixture" or t.host not in boxes:
            continue
        hlo, hhi = boxes[t.host]
        w, h, d = object_box(t.cls)
        rb = st.boxes[t.host]
        c = (hlo + hhi) / 2
        if t.cls == "FloorLamp":
            side = 2 if rb.front_axis == 0 else 0
            c[side] = hhi[side] + w / 2 + 0.05
            y0 = 0.0
        elif t.cls == "Faucet":  # at the back of the basin
            c[rb.front_axis] = (hlo if rb.front_sign > 0 else hhi)[rb.front_axis] + rb.front_sign * 0.06
            y0 = hhi[1]
        else:
            y0 = hhi[1]
        lo = np.array([c[0] - w / 2, y0, c[2] - d / 2])
        hi = np.array([c[0] + w / 2, y0 + h, c[2] + d / 2])
        boxes[t.id] = (lo, hi)
        parts.append(box_faces(lo, hi, instance_colour(t.cls, name, t.id), ids[t.id]))
    # objects, parents before children (movable receptacles carry what is on them); on one parent, those with a
    # slot kept from before first, so a newcomer takes a free spot instead of pushing them
    pending = sorted(
        (t for t in world.things.values() if t.kind == "object"),
        key=lambda t: (slots.get(t.id, ("",))[0] != t.parent, t.id),
    )
    for tid in [k for k, v in slots.items() if k not in world.things or world.things[k].parent != v[0]]:
        del slots[tid]
    taken: dict[str, list[tuple[float, float, float, float, float, float]]] = {}
    for rb in st.boxes.values():  # nothing is put where a receptacle stands on a surface, or before its door
        if rb.on is not None:
            lo, hi = rb.lo.copy(), rb.hi.copy()
            if rb.cls in vocab.OPENABLE:
                side = 2 if rb.front_axis == 0 else 0
                reach = hi[side] - lo[side]
                if rb.front_sign > 0:
                    hi[rb.front_axis] += reach
                else:
                    lo[rb.front_axis] -= reach
            taken.setdefault(rb.on, []).append((lo[0], hi[0], lo[2], hi[2], lo[1] - 0.01, hi[1]))
    placed = True
    while pending and placed:
        placed = False
        rest = []
        for t in pending:
            if world.anchor(t.id) == HAND:
                continue
            if t.parent is None or t.parent not in boxes:
                rest.append(t)
                continue
            lo, hi = _object_place(world, t.id, t.cls, t.parent, boxes[t.parent], st, slots, taken)
            boxes[t.id] = (lo, hi)
            parts.append(box_faces(lo, hi, instance_colour(t.cls, name, t.id), ids[t.id]))
            placed = True
        pending = rest
    return SceneModel(FaceSet.concat(parts), boxes, ids)


HELD_AT = np.array([0.0, 0.25, 0.5])  # camera frame: a little below the optical axis, half a metre ahead
HELD_MAX = 0.22  # metres: a long object in the hand is drawn shortened


def held_faces(world: World, pose: Pose, inst: int) -> FaceSet:
    """The held object, in front of the camera at ``HELD_AT`` (it moves with the agent's view)."""
    t = world.things[world.held or ""]
    c = CAMERA_HEIGHT * np.array([0.0, 1.0, 0.0]) + np.array([pose.x, 0.0, pose.z]) + HELD_AT @ rotation(pose)
    half = np.minimum(np.array(object_box(t.cls)), HELD_MAX) / 2
    return box_faces(c - half, c + half, instance_colour(t.cls, world.scene.name, t.id), inst)


def _door(lo: np.ndarray, hi: np.ndarray, axis: int, sign: int, col: np.ndarray, inst: int) -> FaceSet:
    other = 2 if axis == 0 else 0
    f = (hi if sign > 0 else lo)[axis]
    hinge = lo[other]
    width = hi[other] - lo[other]
    y0, y1 = lo[1], hi[1]
    p0 = [0.0, 0.0, 0.0]
    p1 = [0.0, 0.0, 0.0]
    p0[axis], p0[other] = f, hinge
    p1[axis], p1[other] = f + sign * width, hinge
    normal = [0.0, 0.0, 0.0]
    normal[other] = -1.0
    corners = [
        (p0[0], y0, p0[2]),
        (p1[0], y0, p1[2]),
        (p1[0], y1, p1[2]),
        (p0[0], y1, p0[2]),
    ]
    return _quad(corners, (normal[0], normal[1], normal[2]), col, inst)


SLOT_STEPS = 5  # candidate spots per axis over a parent's top
FRONT_STEPS = 9  # candidate spots along the front inside an openable or on a covered top
FRONT_GAP = 0.03  # metres between an enclosed object's front and its parent's front
SHELF_GAP = 0.4  # metres between the levels a tall openable (a fridge) holds things at, from its floor up
LEVEL_PREFERRED = 0.9  # metres: of those levels, the ones nearest this height (a counter's) are filled first


def _object_place(
    world: World,
    tid: str,
    cls: str,
    parent: str,
    pbox: tuple[np.ndarray, np.ndarray],
    st: StaticScene,
    slots: dict[str, tuple[str, float, float, float]],
    taken: dict[str, list[tuple[float, float, float, float, float, float]]],
) -> tuple[np.ndarray, np.ndarray]:
    """An object's box: on top of its parent, or inside it when the parent is openable (on its floor, or on one of
    the levels ``SHELF_GAP`` apart of a tall one). Its spot is the one it had (``slots``), else the first free one
    among candidates over the parent (``taken``: boxes already there) in a stable order of its own: inside an
    openable or on a covered top, along the front (the camera sees in from the front), centre first, the level
    nearest ``LEVEL_PREFERRED`` first; otherwise spread over the top. Where nothing is free, the spot overlapping
    least."""
    w, h, d = object_box(cls)
    plo, phi = pbox
    p = world.things[parent]
    rb = st.boxes.get(parent)
    inside = p.kind == "receptacle" and p.cls in vocab.OPENABLE and rb is not None
    to_front = rb is not None and (inside or rb.covered)
    if inside:
        h = min(h, max(phi[1] - plo[1] - 0.04, 0.01))
        levels = [max(plo[1] + 0.02, PLINTH_HEIGHT + 0.01)]  # above the plinth drawn under furniture
        while levels[-1] + 1.75 * SHELF_GAP <= phi[1]:  # a level with room above it for most things
            levels.append(levels[-1] + SHELF_GAP)
    else:
        levels = [max(phi[1] + 0.001, PLINTH_HEIGHT + 0.005)]
    mine = taken.setdefault(parent, [])
    kept = slots.get(tid)
    if kept is not None and kept[0] == parent:
        x, z, y0 = kept[1], kept[2], kept[3]
    else:
        margin = 0.02
        steps = FRONT_STEPS if to_front else SLOT_STEPS
        xs = np.linspace(plo[0] + w / 2 + margin, phi[0] - w / 2 - margin, steps)
        zs = np.linspace(plo[2] + d / 2 + margin, phi[2] - d / 2 - margin, steps)
        if plo[0] + w / 2 + margin > phi[0] - w / 2 - margin:
            xs = np.array([(plo[0] + phi[0]) / 2])
        if plo[2] + d / 2 + margin > phi[2] - d / 2 - margin:
            zs = np.array([(plo[2] + phi[2]) / 2])
        spots = [(float(cx), float(cz)) for cx in xs for cz in zs]
        if to_front and rb is not None:
            ax, sg = rb.front_axis, rb.front_sign
            ext = (w if ax == 0 else d) / 2
            front = (phi if sg > 0 else plo)[ax] - sg * (ext + FRONT_GAP)
            spots = sorted({(front, cz) if ax == 0 else (cx, front) for cx, cz in spots})
            mid = (plo + phi) / 2
            side = 2 if ax == 0 else 0

            def along(q: tuple[float, float]) -> tuple[float, float]:
                # centre first, then outward, the side away from a door's hinge (its low end) before that one
                off = (q[1] if side == 2 else q[0]) - mid[side]
                return round(off if off >= 0 else -1.5 * off, 3), _hash01(tid, f"{q}")

            spots.sort(key=along)
        else:
            spots.sort(key=lambda q: _hash01(tid, f"{q[0]:.3f},{q[1]:.3f}"))
        levels.sort(key=lambda y: abs(y - LEVEL_PREFERRED))
        cands = [(q[0], q[1], y) for y in levels for q in spots]

        def overlap(q: tuple[float, float, float]) -> float:
            tot = 0.0
            for a0, a1, b0, b1, c0, c1 in mine:
                ox = min(q[0] + w / 2, a1) - max(q[0] - w / 2, a0)
                oz = min(q[1] + d / 2, b1) - max(q[1] - d / 2, b0)
                oy = min(q[2] + h, c1) - max(q[2], c0)
                if ox > 0 and oz > 0 and oy > 0:
                    tot += ox * oz
            return tot

        x, z, y0 = min(cands, key=lambda q: (overlap(q) > 1e-9, overlap(q)))
        slots[tid] = (parent, x, z, y0)
    mine.append((x - w / 2, x + w / 2, z - d / 2, z + d / 2, y0, y0 + h))
    return np.array([x - w / 2, y0, z - d / 2]), np.array([x + w / 2, y0 + h, z + d / 2])


# -- rasterisation ---------------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=16)
def _floor_ceiling(horizon: int, cam: Intrinsics = CAMERA) -> tuple[np.ndarray, np.ndarray]:
    """Inverse depth and face index (0 floor, 1 ceiling) of the floor and ceiling planes, for one horizon."""
    rays = pixel_rays(cam).astype(np.float64)
    up_c = rotation(Pose(0.0, 0.0, 0, horizon)) @ np.array([0.0, 1.0, 0.0])  # independent of heading
    dot = rays @ up_c
    inv_floor = dot / (0.0 - CAMERA_HEIGHT)
    inv_ceil = dot / (CEILING - CAMERA_HEIGHT)
    floor = inv_floor > 0
    inv = np.where(floor, inv_floor, inv_ceil).astype(np.float32)
    idx = np.where(floor, 0, 1).astype(np.int32)
    inv.flags.writeable = False
    idx.flags.writeable = False
    return inv, idx


def _clip_near(poly: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman clip of a camera-frame polygon (N, 3) to z >= NEAR."""
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ina, inb = a[2] >= NEAR, b[2] >= NEAR
        if ina:
            out.append(a)
        if ina != inb:
            t = (NEAR - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out)


class Renderer:
    """Renders one episode's world; faces are rebuilt only when the world changes (``World.version``)."""

    def __init__(self, cam: Intrinsics = CAMERA, noise: float = 0.0, seed: int = 0) -> None:
        self.cam = cam
        self.noise = noise
        self.seed = seed
        self._world: World | None = None
        self._key: tuple[int, int, str | None] | None = None
        self._model: SceneModel | None = None
        self._ids: dict[str, int] = {}
        self._slots: dict[str, tuple[str, float, float, float]] = {}
        self._frame = 0
        f, cx, cy = cam.focal, cam.cx, cam.cy
        self._ru = ((np.arange(cam.width) + 0.5 - cx) / f).astype(np.float32)
        self._rv = ((np.arange(cam.height) + 0.5 - cy) / f).astype(np.float32)
        self._mask = np.zeros((cam.height, cam.width), np.uint8)

    def model(self, world: World) -> SceneModel:
        if world is not self._world:
            self._world, self._key = world, None
            self._ids = instance_ids(world)
            self._slots = {}
        for tid in world.things:  # things born in the episode (sliced pieces) get the next ids
            if tid not in self._ids:
                self._ids[tid] = max(self._ids.values(), default=FIRST_THING - 1) + 1
        key = (id(world), world.version, world.held)
        if self._key != key or self._model is None:
            self._model = build_model(world, self._ids, self._slots)
            self._key = key  # type: ignore[assignment]
        return self._model

    def render(self, world: World, pose: Pose | None = None) -> Frames:
        """The frames from ``pose`` (the agent's by default)."""
        model = self.model(world)
        pose = pose or world.pose
        names = {**STRUCTURE, **{i: t for t, i in model.ids.items()}}
        classes = {**STRUCTURE, **{i: world.things[t].cls for t, i in model.ids.items()}}
        faces = model.faces
        if world.held is not None:
            faces = FaceSet.concat([faces, held_faces(world, pose, model.ids[world.held])])
        rgb, depth, inst = self.rasterise(faces, pose, world.scene.name)
        if self.noise > 0:
            rng = np.random.default_rng((self.seed, self._frame))
            noisy = rgb.astype(np.int16) + rng.normal(0.0, self.noise * 255.0, rgb.shape).astype(np.int16)
            rgb = np.clip(noisy, 0, 255).astype(np.uint8)
        self._frame += 1
        return Frames(pose, rgb, depth, inst, names, classes)

    def rasterise(
        self, faces: FaceSet, pose: Pose, scene: str = ""
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        cam = self.cam
        W, H, f = cam.width, cam.height, cam.focal
        R = rotation(pose)
        C = np.array([pose.x, CAMERA_HEIGHT, pose.z])
        inv0, idx0 = _floor_ceiling(pose.horizon, cam)
        zinv = inv0.copy()
        fid = idx0.copy()
        keep_faces: list[int] = []
        if len(faces.instance):
            rel = faces.corners - C
            cc = rel @ R.T  # (F, 4, 3) camera coordinates
            x, y, z = cc[..., 0], cc[..., 1], cc[..., 2]
            tx, ty = (W / 2) / f, (H / 2) / f
            facing = faces.double | (np.einsum("fi,fi->f", faces.normals, rel[:, 0]) < -1e-9)
            zt, zty = z * tx, z * ty
            vis = (
                facing
                & (z >= NEAR).any(1)
                & ~(x > zt + 1e-9).all(1)
                & ~(-x > zt + 1e-9).all(1)
                & ~(y > zty + 1e-9).all(1)
                & ~(-y > zty + 1e-9).all(1)
            )
            sel = np.nonzero(vis)[0]
            if len(sel):
                cs = cc[sel]
                ncam = faces.normals[sel] @ R.T
                dplane = np.einsum("fi,fi->f", ncam, cs[:, 0])
                ok = np.abs(dplane) > 1e-9
                sel, cs, ncam, dplane = sel[ok], cs[ok], ncam[ok], dplane[ok]
                a = ncam[:, 0] / dplane
                b = ncam[:, 1] / dplane
                g = ncam[:, 2] / dplane
                zs = cs[..., 2]
                whole = (zs >= NEAR).all(1)
                with np.errstate(divide="ignore", invalid="ignore"):
                    uv = np.stack([cam.cx + f * cs[..., 0] / zs, cam.cy + f * cs[..., 1] / zs], -1)
                mask = self._mask
                ru, rv = self._ru, self._rv
                for k in range(len(sel)):
                    if whole[k]:
                        pts = uv[k]
                    else:
                        poly = _clip_near(cs[k])
                        if len(poly) < 3:
                            continue
                        pts = np.stack(
                            [cam.cx + f * poly[:, 0] / poly[:, 2], cam.cy + f * poly[:, 1] / poly[:, 2]], -1
                        )
                    x0 = max(int(pts[:, 0].min()), 0)
                    x1 = min(int(math.ceil(pts[:, 0].max())), W)
                    y0 = max(int(pts[:, 1].min()), 0)
                    y1 = min(int(math.ceil(pts[:, 1].max())), H)
                    if x1 <= x0 or y1 <= y0:
                        continue
                    sub = mask[y0:y1, x0:x1]
                    sub.fill(0)
                    ipts = np.round((pts - (x0 + 0.5, y0 + 0.5)) * 16).astype(np.int32)
                    cv2.fillConvexPoly(sub, ipts, 1, cv2.LINE_8, 4)
                    inv = (a[k] * ru[x0:x1])[None, :] + (b[k] * rv[y0:y1] + g[k])[:, None]
                    zsl = zinv[y0:y1, x0:x1]
                    upd = inv > zsl
                    upd &= sub.view(bool)
                    np.copyto(zsl, inv, where=upd)
                    np.copyto(fid[y0:y1, x0:x1], len(keep_faces) + 2, where=upd)
                    keep_faces.append(int(sel[k]))
        kf = np.array(keep_faces, dtype=np.int64)
        base_cols = _structure_colours(scene)
        palette = np.concatenate([base_cols, faces.colour[kf]]) if len(kf) else base_cols
        inst_table = np.concatenate([np.array([FLOOR, CEILING_ID], np.int32), faces.instance[kf]])
        rgb = palette[fid]
        inst = inst_table[fid]
        depth = np.reciprocal(zinv)
        return rgb, depth, inst


@functools.lru_cache(maxsize=256)
def _structure_colours(scene: str) -> np.ndarray:
    floor = instance_colour("Floor", scene, "Floor")
    ceil = instance_colour("Ceiling", scene, "Ceiling")
    return np.clip(np.array([floor * 0.8, ceil * 0.75]) * 255 + 0.5, 0, 255).astype(np.uint8)


def side_by_side(frames: Frames, max_depth: float = 5.0) -> np.ndarray:
    """RGB | depth (grey, near is bright) | instances (a colour per id), as one (H, 3W, 3) uint8 image."""
    d = np.clip(frames.depth / max_depth, 0, 1)
    grey = ((1.0 - d) * 255).astype(np.uint8)
    depth_img = np.repeat(grey[..., None], 3, axis=2)
    ids = frames.instance.astype(np.uint32)
    lut_r = (ids * 2654435761 >> 8) & 255
    lut_g = (ids * 2246822519 >> 8) & 255
    lut_b = (ids * 3266489917 >> 8) & 255
    inst_img = np.stack([lut_r, lut_g, lut_b], -1).astype(np.uint8)
    return np.concatenate([frames.rgb, depth_img, inst_img], axis=1)
