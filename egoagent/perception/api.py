"""The Perception seam: detections (class, mask, score, 3D position) and the free floor seen, from one observation.

Every mode implements ``Perception.perceive``. ``oracle`` reads the simulator's ground-truth object lists (and so
carries its ids); ``gt-frames`` reads the rendered instance and depth frames through the detection code a learned
model feeds and carries no simulator ids, parents or hidden states; ``learned`` (``egoagent.perception.learned``)
puts a trained network's class map and depth through that same code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from egoagent.sim.api import Observation, Pose


@dataclass
class Detection:
    """One thing seen in one frame.

    ``position`` is the median of its pixels back-projected from depth (world metres), ``lo``/``hi`` the box of those
    points (5th to 95th percentile), ``distance`` horizontal from the agent. ``object_id`` is set only by the oracle.
    """

    cls: str
    mask: np.ndarray  # (H, W) bool
    score: float
    position: tuple[float, float, float] | None
    lo: tuple[float, float, float] | None = None
    hi: tuple[float, float, float] | None = None
    distance: float = 0.0
    pixels: int = 0
    object_id: str | None = None
    # a lamp: whether its pixels show it on (``egoagent.perception.lamps``); None: unknown or not a lamp
    lit: bool | None = None
    # an openable receptacle whose depth has a hollow: it is open (``egoagent.perception.openness``)
    shows_open: bool = False


@dataclass
class Percept:
    """What perception makes of one observation: detections, the free floor cells seen (0.25 m grid indices), and
    the depth it used (the tracker checks with it whether a remembered thing should be in view)."""

    pose: Pose
    detections: list[Detection]
    free_cells: frozenset[tuple[int, int]] = frozenset()
    depth: np.ndarray | None = field(default=None, repr=False)
    # of the free cells, those assumed free under the view's lower edge (no ray reached their floor), and the cells
    # where depth showed an obstacle: a blind cell once seen blocked is not offered as free (``PerceivedEnv``)
    blind_cells: frozenset[tuple[int, int]] = frozenset()
    obstacle_cells: frozenset[tuple[int, int]] = frozenset()


@runtime_checkable
class Perception(Protocol):
    """Frames (or ground truth) and pose in, detections out."""

    mode: str

    def perceive(self, obs: Observation) -> Percept: ...
