"""Whether a lamp is on, from its pixels: a lit lamp's shade gives off light, and light is what the camera sees.

A pixel glows when its smallest channel is at least ``GLOW_MIN``: a lit shade is near white and warm, while a lit
surface keeps the saturation of its colour, which holds its smallest channel lower. A lamp with at least
``LIT_SHARE`` of its segment's pixels glowing is on. One with fewer is off only when its top was in sight, for the
shade is the top of a lamp: the segment touches neither side of the frame nor its top, and in most of its columns
the point ``RISE`` above the column's topmost pixel (from depth) falls inside the frame, off the segment, with nothing
nearer in front of it. A dark lamp cut by the frame's edge, or whose outline is something in front of it, is of
unknown state. The constants are checked on
the development floor plans' lamps seen from every pose that shows them (``tests/perception/test_lamps.py``).
"""

from __future__ import annotations

import numpy as np

from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, to_camera

GLOW_MIN = 196  # the smallest channel of a glowing pixel (0-255)
LIT_SHARE = 0.05  # of the segment's pixels glowing: the lamp is on
TOP_SEEN = 0.8  # of the segment's columns whose top is the lamp's own: its top is in sight
RISE = 0.05  # metres above a column's top pixel where nothing of the lamp should be
BEHIND = (
    0.05  # metres: what shows at the point above is at least this close to it, or farther: nothing in front
)


def top_in_sight(pose: Pose, mask: np.ndarray, depth: np.ndarray, coords: tuple[np.ndarray, ...]) -> bool:
    """Whether the upper outline of the segment under ``mask`` is the thing's own top (see the module docstring).
    ``coords``: the frame's world coordinates (``egoagent.sim.camera.world_coordinates``)."""
    cols = np.flatnonzero(mask.any(0))
    h, w = mask.shape
    if not len(cols) or cols[0] == 0 or cols[-1] == w - 1 or mask[0].any():
        return False  # cut by the frame's side or top edge
    rows = mask[:, cols].argmax(0)  # each column's topmost pixel of the segment
    above = np.stack([a[rows, cols] for a in coords], 1).astype(np.float64)
    above[:, 1] += RISE
    cam = to_camera(pose, above)  # x right, y down, z forward
    z = np.maximum(cam[:, 2], 1e-6)
    u = np.floor(CAMERA.cx + CAMERA.focal * cam[:, 0] / z).astype(np.int64)
    v = np.floor(CAMERA.cy + CAMERA.focal * cam[:, 1] / z).astype(np.int64)
    inside = (cam[:, 2] > 1e-6) & (u >= 0) & (u < w) & (v >= 0) & (v < h)
    uu, vv = np.where(inside, u, 0), np.where(inside, v, 0)
    clear = inside & ~mask[vv, uu] & (depth[vv, uu] >= z - BEHIND)
    return bool(clear.mean() >= TOP_SEEN)


def lamp_lit(
    cls: str,
    pose: Pose,
    rgb: np.ndarray | None,
    mask: np.ndarray,
    depth: np.ndarray,
    coords: tuple[np.ndarray, ...],
) -> bool | None:
    """Whether a lamp of class ``cls`` is on by its pixels under ``mask`` in ``rgb``: None for a thing that is not
    a lamp, without a colour frame, or dark with its top out of sight."""
    if cls not in vocab.LAMPS or rgb is None or not mask.any():
        return None
    if (rgb[mask].min(1) >= GLOW_MIN).mean() >= LIT_SHARE:
        return True
    return False if top_in_sight(pose, mask, depth, coords) else None
