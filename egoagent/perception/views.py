"""What each perception mode may see of a rendered view: one observation type a mode, cut from the renderer's frames.

The renderer's ``Frames`` (``egoagent.sim.render``) hold the simulator's side of a view: the instance frame with
the simulator's ids (``names``) and classes, ground-truth depth. ``PerceivedEnv`` hands a perception, and the agent's
observation, only the type its mode may see:

- ``RgbFrame`` (``learned``): the RGB frame alone; with the pose from the agent's own odometry, that is all.
- ``GtFrame`` (``gt-frames``, the paper's ground-truth segmentation and depth): RGB, depth, and an instance frame
  relabelled afresh in every frame (labels 1, 2, ... in the order of each segment's first pixel, row by row), with
  the class of each label, as a ground-truth segmenter gives a class per mask. A label means nothing outside its
  frame: no simulator id, nothing stable to follow a thing by.
- ``RgbWithGt`` (``learned`` with ``agent.perception_gt``, the paper's w/ gt segmentation and w/ gt depth
  ablations, ``configs/ablations/learned_gt_*.yaml``): RGB plus only the ground-truth outputs the preset names, the
  instance frame relabelled as in ``GtFrame``; the others are None.

A perception says what it sees in ``sees`` (a subset of ``SEES``); one without it sees what ``gt-frames`` sees.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from egoagent.sim.render import Frames

SEES = frozenset({"rgb", "depth", "instance"})
GT_FRAMES_SEES = SEES


@dataclass(frozen=True)
class RgbFrame:
    """The ``learned`` mode's view: RGB (H, W, 3) uint8."""

    rgb: np.ndarray


@dataclass(frozen=True)
class GtFrame:
    """The ``gt-frames`` mode's view: RGB, depth (H, W) metres, a frame-local instance labelling and its classes."""

    rgb: np.ndarray
    depth: np.ndarray
    instance: np.ndarray
    classes: dict[int, str]


@dataclass(frozen=True)
class RgbWithGt:
    """The ``learned`` mode's view with ground-truth outputs for an ablation: RGB and what the preset names."""

    rgb: np.ndarray
    depth: np.ndarray | None = None
    instance: np.ndarray | None = None
    classes: dict[int, str] | None = None


def relabel(instance: np.ndarray, classes: dict[int, str]) -> tuple[np.ndarray, dict[int, str]]:
    """The instance frame with labels 1, 2, ... in the order of each segment's first pixel (row by row), and the
    class of each new label: the same segments and classes, with labels that mean nothing outside the frame."""
    flat = instance.ravel()
    values, first, inverse = np.unique(flat, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    new_of = np.empty(len(values), dtype=np.int32)
    new_of[order] = np.arange(1, len(values) + 1, dtype=np.int32)
    out = new_of[inverse].reshape(instance.shape)
    cls = {int(new_of[k]): classes[int(v)] for k, v in enumerate(values) if int(v) in classes}
    return out, cls


def view_of(frames: Frames, sees: frozenset[str]) -> Any:
    """The observation type of a mode that sees ``sees`` (see the module docstring), cut from ``frames``."""
    if sees == {"rgb"}:
        return RgbFrame(frames.rgb)
    instance, classes = relabel(frames.instance, frames.classes) if "instance" in sees else (None, None)
    depth = frames.depth if "depth" in sees else None
    if sees == SEES:
        assert instance is not None and classes is not None and depth is not None
        return GtFrame(frames.rgb, depth, instance, classes)
    return RgbWithGt(frames.rgb, depth, instance, classes)
