"""Whether a receptacle shows itself open, from depth: an open box has a hollow, a closed one has none.

A closed receptacle is a convex body, and along any line of the image the depth of a convex body's visible surface
has no hollow: no pixel lies farther than the nearest pixels of the body on both sides of it. An open one shows its
inside (the back wall is deeper than the rims around it) or its door standing out of its front: either way some
pixel well inside its segment lies at least ``HOLLOW`` metres behind the nearest pixels of the segment to its left and to its
right (or above and below) in the same row (column). That is evidence the receptacle is open; seeing no hollow is no
evidence it is closed (an open door seen edge-on hides the inside). The constant is checked on the development
floor plans' openable receptacles (``tests/perception/test_openness.py``).
"""

from __future__ import annotations

import cv2
import numpy as np

HOLLOW = 0.12  # metres a pixel must lie behind the segment's nearest pixels on both sides of it
MIN_HOLLOW_PIXELS = 12  # pixels of the hollow before it counts
EDGE = 2  # pixels: a hollow's pixels lie this far inside the segment (its outline's pixels mix faces)


def _hollow(depth: np.ndarray) -> np.ndarray:
    """Per pixel of (rows of) ``depth`` (np.inf off the segment): how far it lies behind the larger of the nearest
    depths to its left and to its right in its row."""
    with np.errstate(invalid="ignore"):  # inf - inf off the segment: not a hollow
        return _behind(depth)


def _behind(depth: np.ndarray) -> np.ndarray:
    left = np.minimum.accumulate(depth, axis=1)
    right = np.minimum.accumulate(depth[:, ::-1], axis=1)[:, ::-1]
    # the nearest strictly to each side
    inf = np.full((depth.shape[0], 1), np.inf, depth.dtype)
    left = np.concatenate([inf, left[:, :-1]], axis=1)
    right = np.concatenate([right[:, 1:], inf], axis=1)
    return depth - np.maximum(left, right)


def shows_open(mask: np.ndarray, depth: np.ndarray) -> bool:
    """Whether the segment under ``mask`` of a ``depth`` frame (metres) has a hollow (see the module docstring)."""
    rows = np.flatnonzero(mask.any(1))
    cols = np.flatnonzero(mask.any(0))
    if len(rows) < 3 or len(cols) < 3:
        return False
    sub = mask[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
    d = np.where(sub, depth[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1], np.inf).astype(np.float64)
    kernel = np.ones((2 * EDGE + 1, 2 * EDGE + 1), np.uint8)
    inner = cv2.erode(sub.astype(np.uint8), kernel, borderType=cv2.BORDER_CONSTANT, borderValue=0).astype(
        bool
    )
    deep = ((_hollow(d) >= HOLLOW) | (_hollow(d.T).T >= HOLLOW)) & inner
    return int(deep.sum()) >= MIN_HOLLOW_PIXELS
