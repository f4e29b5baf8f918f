"""Free floor from a class map and the floor plane: which 0.25 m cells a frame shows free, with no depth for the
floor itself.

A pixel the class map calls floor lies on the plane y = 0, so its world point follows from the camera model alone:
its ray meets the plane at z-depth ``CAMERA_HEIGHT / -dir_y``. Predicted depth is far less accurate than the
network's floor class (on walk frames of the bench tasks, the free floor from predicted depth put 996 of its 2,846
seen cells where the floor is not reachable; from the floor plane, 0 of 6,363). Per cell within ``FREE_RANGE``:

- every pixel whose ray would meet the floor in the cell is one of the cell's pixels; the cell is **free** when at
  least ``MIN_FLOOR_SHARE`` of them are floor (and at least ``MIN_FLOOR_PIXELS``): what stands in the cell, or in
  front of it, hides its floor;
- the cell holds an **obstacle** when a non-floor pixel's ray, meeting the plane in it, is stopped by something
  near that floor: a floor/non-floor edge in a pixel column (what stands on the floor meets it there), or a
  predicted depth within ``DEPTH_AGREEMENT`` of the plane's depth. Where predicted depth disagrees with the plane
  (the thing stands well in front of the cell), the cell is not marked from it: it is only hidden.

The blind zone under the view's lower edge is filled as in ``gt_frames.floor_cells``: a cell there counts as free
when it lies on the line to a free cell and no ray showed anything in it.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from egoagent.perception.gt_frames import blind_gap
from egoagent.perception.learned.classes import INDEX
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA_HEIGHT, Intrinsics, pixel_rays, rotation

GRID = 0.25
FREE_RANGE = 2.5  # metres of floor perceived (as the depth rule and the simulator's free-space rule)
MIN_FLOOR_SHARE = 0.8  # of a cell's pixels (rays meeting its floor) that must be floor for it to be free
MIN_FLOOR_PIXELS = 6  # at the network's 150x150: a cell far off covers a few pixels only
MIN_EDGE_PIXELS = 2  # floor/non-floor edges in a cell that make it an obstacle
DEPTH_AGREEMENT = 0.25  # a non-floor pixel whose depth is within this share of the plane's depth stands there
MIN_OBSTACLE_PIXELS = 6  # such pixels in a cell that make it an obstacle
FLOOR = INDEX["Floor"]


@functools.lru_cache(maxsize=32)
def _plane_hits(size: int, rotation_deg: int, horizon: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(z-depth, x offset, z offset) of each pixel's ray meeting the floor plane, from a camera at the origin's
    column; rays that do not go down get an infinite depth."""
    rays = pixel_rays(Intrinsics(width=size, height=size)).reshape(-1, 3).astype(np.float64)
    dirs = rays @ rotation(Pose(0.0, 0.0, rotation_deg, horizon))
    down = dirs[:, 1] < -1e-6
    t = np.full(len(dirs), np.inf)
    t[down] = CAMERA_HEIGHT / -dirs[down, 1]
    dx = np.where(down, t * dirs[:, 0], 0.0)
    dz = np.where(down, t * dirs[:, 2], 0.0)
    depth, x_off, z_off = (a.reshape(size, size) for a in (t, dx, dz))
    for a in (depth, x_off, z_off):
        a.flags.writeable = False
    return depth, x_off, z_off


def _counts(keys: np.ndarray) -> dict[int, int]:
    if not len(keys):
        return {}
    k, n = np.unique(keys, return_counts=True)
    return dict(zip(k.tolist(), n.tolist(), strict=True))


def _key(cx: np.ndarray, cz: np.ndarray) -> np.ndarray:
    return (cx + 4096) * 8192 + (cz + 4096)


def _cell(k: int) -> tuple[int, int]:
    return k // 8192 - 4096, k % 8192 - 4096


def plane_floor_cells(
    pose: Pose, labels: np.ndarray, depth: np.ndarray | None = None
) -> tuple[frozenset[tuple[int, int]], frozenset[tuple[int, int]], frozenset[tuple[int, int]]]:
    """(free cells, those of them only assumed free under the view's lower edge, obstacle cells) of one frame
    from its class map ``labels`` (square, any size) and, for obstacles only, its ``depth`` at the same size."""
    n = labels.shape[0]
    t, dx, dz = _plane_hits(n, int(pose.rotation) % 360, int(pose.horizon))
    cx = np.round((pose.x + dx) / GRID).astype(np.int64)
    cz = np.round((pose.z + dz) / GRID).astype(np.int64)
    near = np.isfinite(t) & (np.hypot(cx * GRID - pose.x, cz * GRID - pose.z) <= FREE_RANGE)
    keys = _key(cx, cz)
    floor = labels == FLOOR
    pix_n = _counts(keys[near])
    floor_n = _counts(keys[near & floor])
    free = {k for k, m in floor_n.items() if m >= MIN_FLOOR_PIXELS and m >= MIN_FLOOR_SHARE * pix_n[k]}
    # something stands on the floor where a column's floor ends (the pixel above the last floor pixel)
    edge = np.zeros_like(floor)
    edge[:-1] = ~floor[:-1] & floor[1:]
    edge_n = _counts(keys[edge & near])
    obstacles = {k for k, m in edge_n.items() if m >= MIN_EDGE_PIXELS}
    if depth is not None:
        ratio = depth / np.where(near, t, 1.0)
        at = near & ~floor & (np.abs(ratio - 1.0) <= DEPTH_AGREEMENT)
        obstacles |= {k for k, m in _counts(keys[at]).items() if m >= MIN_OBSTACLE_PIXELS}
    obstacles -= free
    free_cells = {_cell(k) for k in free}
    half_view = math.atan(n / 2 / Intrinsics(width=n, height=n).focal)
    gap = blind_gap(pose, free_cells, {_cell(k) for k in pix_n}, half_view)
    return frozenset(free_cells | gap), frozenset(gap), frozenset(_cell(k) for k in obstacles)
