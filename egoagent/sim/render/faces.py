"""What is drawn: convex quads with outward normals, a material's albedo and texture, and instance ids
(``FaceSet``), boxes as six of them; and the frame they stand in (the floor is the plane y = 0, the ceiling
y = ``CEILING``; the instance ids of the structure).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from egoagent.sim.render.colours import GLOW
from egoagent.sim.render.materials import Look
from egoagent.sim.render.texture import EMISSIVE

CEILING = 2.6

# Instance ids of the structure; things get FIRST_THING and up (sorted by their simulator id, stable per episode).
FLOOR, WALL, CEILING_ID, MASS = 1, 2, 3, 4
FIRST_THING = 16
STRUCTURE = {FLOOR: "Floor", WALL: "Wall", CEILING_ID: "Ceiling", MASS: "Furniture"}

# A box's six faces as corner indices into its eight corners (bit 0: x, bit 1: y, bit 2: z set to the high side),
# listed counter-clockwise seen from outside, with their outward normals: -x, +x, -y, +y, -z, +z.
_FACES = np.array([[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]])
_NORMALS = np.array([[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]], dtype=np.float64)
_CORNER_BITS = np.array([[(i >> 0) & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float64)


@dataclass
class FaceSet:
    """Quads to draw: corners (F, 4, 3), outward normals (F, 3), drawn from both sides, albedo (F, 3) in [0, 1]
    (shaded by the floor plan's light when drawn), instance id (F,), texture (F,) uint8 (``texture``'s kinds;
    ``EMISSIVE``: drawn in its albedo as it is)."""

    corners: np.ndarray
    normals: np.ndarray
    double: np.ndarray
    albedo: np.ndarray
    instance: np.ndarray
    texture: np.ndarray

    @staticmethod
    def empty() -> FaceSet:
        return FaceSet(
            np.zeros((0, 4, 3)),
            np.zeros((0, 3)),
            np.zeros(0, bool),
            np.zeros((0, 3)),
            np.zeros(0, np.int32),
            np.zeros(0, np.uint8),
        )

    @staticmethod
    def concat(parts: list[FaceSet]) -> FaceSet:
        parts = [p for p in parts if len(p.instance)] or [FaceSet.empty()]
        return FaceSet(
            np.concatenate([p.corners for p in parts]),
            np.concatenate([p.normals for p in parts]),
            np.concatenate([p.double for p in parts]),
            np.concatenate([p.albedo for p in parts]),
            np.concatenate([p.instance for p in parts]),
            np.concatenate([p.texture for p in parts]),
        )


def box_faces(
    lo: np.ndarray,
    hi: np.ndarray,
    look: Look,
    inst: int,
    drop: tuple[int, ...] = (),
    double: bool = False,
) -> FaceSet:
    """The faces of an axis-aligned box (``drop``: face indices to leave out, 0..5 = -x, +x, -y, +y, -z, +z)."""
    corners = lo + _CORNER_BITS * (hi - lo)
    keep = [f for f in range(6) if f not in drop]
    return FaceSet(
        corners[_FACES[keep]],
        _NORMALS[keep],
        np.full(len(keep), double),
        np.tile(look.albedo, (len(keep), 1)),
        np.full(len(keep), inst, np.int32),
        np.full(len(keep), look.texture, np.uint8),
    )


def glowing_box_faces(lo: np.ndarray, hi: np.ndarray, inst: int) -> FaceSet:
    """A box that gives off light (a lit lamp's shade): every face in ``GLOW``, unshaded."""
    return box_faces(lo, hi, Look(GLOW / 255.0, EMISSIVE), inst)


def quad(
    corners: list[tuple[float, float, float]],
    normal: tuple[float, float, float],
    look: Look,
    inst: int,
) -> FaceSet:
    """One quad, drawn from both sides (a door swung open)."""
    return FaceSet(
        np.array([corners], dtype=np.float64),
        np.array([normal], dtype=np.float64),
        np.array([True]),
        look.albedo[None].copy(),
        np.array([inst], np.int32),
        np.array([look.texture], np.uint8),
    )
