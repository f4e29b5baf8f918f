"""Ground-truth-frames perception: detections from the rendered instance and depth frames (the paper's "all ground
truth" condition), by the same code a learned model's class map and depth will go through.

An instance segment becomes a detection when it covers at least ``MIN_PIXELS``; its class is the segment's class,
its 3D place comes from depth and the camera model; a lamp's colours say whether it is lit, and a hollow in an
openable receptacle's depth that it is open. Segment numbers are not passed on: the same object in the next frame is
found again only by association (``egoagent.perception.tracking``). Free floor comes from depth alone (see
``free_cells``).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from egoagent.errors import UserError
from egoagent.perception.api import Detection, Percept
from egoagent.perception.lamps import lamp_lit
from egoagent.perception.openness import shows_open
from egoagent.sim import vocab
from egoagent.sim.api import Observation, Pose
from egoagent.sim.camera import CAMERA, CAMERA_HEIGHT, world_coordinates

if TYPE_CHECKING:
    from egoagent.perception.views import GtFrame
    from egoagent.sim.render import Frames

MIN_PIXELS = 10  # ALFRED's visibility threshold
STRUCTURE_CLASSES = frozenset({"Floor", "Wall", "Ceiling", "Furniture"})
OPENABLE_RECEPTACLES = vocab.OPENABLE & vocab.STATIC_RECEPTACLES
GRID = 0.25
FLOOR_EPS = 0.03  # metres: a point this close to y = 0 is floor
OBSTACLE_TOP = 1.8  # metres: points between the floor and this height block a cell
FREE_RANGE = 2.5  # metres of floor perceived (as the simulator's free-space rule)
FREE_STRIDE = 3  # every third pixel in each direction is enough for 0.25 m cells
MIN_FLOOR_POINTS = 3
MAX_OBSTACLE_SHARE = 0.2  # a cell with more of its points above the floor than this is not free


def detections_from_segments(
    pose: Pose,
    instance: np.ndarray,
    depth: np.ndarray,
    classes: dict[int, str],
    score: float = 1.0,
    coords: tuple[np.ndarray, ...] | None = None,
    rgb: np.ndarray | None = None,
    hollows: bool = False,
) -> list[Detection]:
    """One detection per segment of an instance map (any labelling: ground truth or a model's components).

    Its place is the mean of its back-projected pixels, its box their extent. ``coords``: the frame's world
    coordinates, if already computed (``world_coordinates(pose, depth)``). ``rgb``: the colour frame, from which a
    lamp's detection says whether it is lit (``egoagent.perception.lamps``). ``hollows``: whether depth is exact
    enough to read an openable receptacle open from a hollow in it (``egoagent.perception.openness``)."""
    flat = instance.ravel()
    counts = np.bincount(flat)
    keep = [
        int(i)
        for i in np.nonzero(counts >= MIN_PIXELS)[0]
        if classes.get(int(i)) is not None and classes[int(i)] not in STRUCTURE_CLASSES
    ]
    if not keep:
        return []
    xyz = world_coordinates(pose, depth) if coords is None else coords
    flat_xyz = [a.ravel() for a in xyz]
    out = []
    for i in keep:
        mask = instance == i
        at = np.flatnonzero(mask)  # one pass over the frame, then gathers of the segment's own pixels
        own = [a[at] for a in flat_xyz]
        lo = [float(a.min()) for a in own]
        hi = [float(a.max()) for a in own]
        pos = [float(a.mean()) for a in own]
        out.append(
            Detection(
                cls=classes[i],
                mask=mask,
                score=score,
                position=(pos[0], pos[1], pos[2]),
                lo=(lo[0], lo[1], lo[2]),
                hi=(hi[0], hi[1], hi[2]),
                distance=math.hypot(pos[0] - pose.x, pos[2] - pose.z),
                pixels=int(counts[i]),
                lit=lamp_lit(classes[i], pose, rgb, mask, depth, xyz),
                shows_open=hollows and classes[i] in OPENABLE_RECEPTACLES and shows_open(mask, depth),
            )
        )
    return out


def _cell_counts(cx: np.ndarray, cz: np.ndarray) -> dict[tuple[int, int], int]:
    if not len(cx):
        return {}
    keys, counts = np.unique((cx + 4096) * 8192 + (cz + 4096), return_counts=True)
    return {(int(k // 8192) - 4096, int(k % 8192) - 4096): int(c) for k, c in zip(keys, counts, strict=True)}


def free_cells(
    pose: Pose, depth: np.ndarray, coords: tuple[np.ndarray, ...] | None = None
) -> frozenset[tuple[int, int]]:
    """Grid cells (0.25 m indices) seen to be free floor, from depth alone (see ``floor_cells``)."""
    free, _blind, _obstacles = floor_cells(pose, depth, coords)
    return free


def floor_cells(
    pose: Pose, depth: np.ndarray, coords: tuple[np.ndarray, ...] | None = None
) -> tuple[frozenset[tuple[int, int]], frozenset[tuple[int, int]], frozenset[tuple[int, int]]]:
    """Grid cells (0.25 m indices) seen to be free floor, from depth alone.

    A cell is free when floor points fall in it and hardly any obstacle points (between the floor and
    ``OBSTACLE_TOP``). The cells between the agent and a free cell, under the lower edge of the view, count as free
    when no obstacle was seen in them: the rays above them passed over nothing. Returns the free cells, those of them
    assumed so (blind), and the cells with obstacle points and no free floor."""
    xyz = world_coordinates(pose, depth) if coords is None else coords
    pts = np.stack([a[::FREE_STRIDE, ::FREE_STRIDE].ravel() for a in xyz], 1)
    cx = np.round(pts[:, 0] / GRID).astype(np.int64)
    cz = np.round(pts[:, 2] / GRID).astype(np.int64)
    # the range applies to whole cells: cut point by point, a plinth cell at the limit keeps only the foot of its
    # near face, points at floor height, and looks free
    near = np.hypot(cx * GRID - pose.x, cz * GRID - pose.z) <= FREE_RANGE
    pts, cx, cz = pts[near], cx[near], cz[near]
    floor = np.abs(pts[:, 1]) < FLOOR_EPS
    blocked = (pts[:, 1] >= FLOOR_EPS) & (pts[:, 1] < OBSTACLE_TOP)
    floor_n = _cell_counts(cx[floor], cz[floor])
    block_n = _cell_counts(cx[blocked], cz[blocked])
    out = {
        c
        for c, n in floor_n.items()
        if n >= MIN_FLOOR_POINTS and block_n.get(c, 0) <= MAX_OBSTACLE_SHARE * (n + block_n.get(c, 0))
    }
    seen = set(floor_n) | set(block_n)
    gap = blind_gap(pose, out, seen, math.atan(depth.shape[0] / 2 / CAMERA.focal))
    obstacles = frozenset(c for c, n in block_n.items() if n >= MIN_FLOOR_POINTS and c not in out)
    return frozenset(out | gap), frozenset(gap), obstacles


def blind_gap(
    pose: Pose, free: set[tuple[int, int]], seen: set[tuple[int, int]], half_view: float
) -> set[tuple[int, int]]:
    """The cells under the view's lower edge (``half_view``: the view's vertical half angle, radians) on the line
    from the agent to a free cell, that no ray reached and that are not already free: the rays above them passed
    over nothing, so they count as free too. ``seen``: the cells some ray reached."""
    here = (round(pose.x / GRID), round(pose.z / GRID))
    # the floor the view's lower edge cuts off: up to this far ahead nothing on the floor can be seen
    below = math.radians(pose.horizon) + half_view
    if below >= math.pi / 2 - 1e-6:
        blind = 0.0
    elif below <= 1e-6:
        blind = FREE_RANGE
    else:
        blind = min(FREE_RANGE, CAMERA_HEIGHT / math.tan(below))
    th = math.radians(pose.rotation)
    fx, fz = math.sin(th), math.cos(th)
    gap: set[tuple[int, int]] = set()
    for c in free:
        n = max(abs(c[0] - here[0]), abs(c[1] - here[1]))
        line = [
            (round(here[0] + (c[0] - here[0]) * i / n), round(here[1] + (c[1] - here[1]) * i / n))
            for i in range(1, n)
        ]
        if all(q in free or q not in seen for q in line):
            for q in line:
                ahead = ((q[0] - here[0]) * fx + (q[1] - here[1]) * fz) * GRID
                if q not in free and ahead <= blind + GRID / 2:
                    gap.add(q)
    return gap


def frames_percept(pose: Pose, fr: Frames | GtFrame) -> Percept:
    """The percept of the rendered instance and depth frames (or the gt-frames mode's view of them, whose labels
    are the frame's own): detections and the free floor from depth."""
    xyz = world_coordinates(pose, fr.depth)
    dets = detections_from_segments(
        pose, fr.instance, fr.depth, fr.classes, coords=xyz, rgb=fr.rgb, hollows=True
    )
    free, blind, obstacles = floor_cells(pose, fr.depth, xyz)
    return Percept(pose, dets, free, fr.depth, blind, obstacles)


class GtFramesPerception:
    """Detections from the ground-truth instance and depth frames; no simulator ids."""

    mode = "gt-frames"
    sees = frozenset({"rgb", "depth", "instance"})  # egoagent.perception.views.GtFrame

    def perceive(self, obs: Observation) -> Percept:
        fr = obs.frames
        if fr is None:
            raise UserError(
                "gt-frames perception needs rendered frames",
                "run the simulator with rendering on (render=True)",
            )
        return frames_percept(obs.pose, fr)
