"""Appearance: a base colour per class (from a hash of its name), varied per floor plan and per instance, shading
by face orientation, and the glow of a lit lamp. All of it is deterministic.
"""

from __future__ import annotations

import colorsys
import functools
import zlib

import numpy as np

LIGHT = np.array([0.35, 1.0, 0.55]) / np.linalg.norm([0.35, 1.0, 0.55])
# a lit lamp's shade gives off its own light: drawn in this colour on every face, unshaded. No shaded surface comes
# near it: a class's colour has saturation >= 0.28 and so a smallest channel <= 0.72 x 255 = 184 before shading
GLOW = np.array([255, 244, 204], dtype=np.uint8)


def hash01(*parts: str) -> float:
    """A stable hash of the parts in [0, 1] (also the order in which an object tries its spots)."""
    return zlib.crc32("|".join(parts).encode()) / 0xFFFFFFFF


def base_colour(cls: str) -> tuple[float, float, float]:
    """A class's base colour in RGB [0, 1] (a hash of its name: any two classes differ, on average, clearly)."""
    if cls in ("Floor", "Wall", "Ceiling", "Furniture"):
        table = {"Floor": (0.08, 0.35, 0.55), "Wall": (0.12, 0.12, 0.80), "Ceiling": (0.0, 0.0, 0.92)}
        h, s, v = table.get(cls, (0.07, 0.3, 0.45))
    else:
        h, s, v = hash01(cls, "h"), 0.35 + 0.55 * hash01(cls, "s"), 0.45 + 0.5 * hash01(cls, "v")
    return colorsys.hsv_to_rgb(h, s, v)


def instance_colour(cls: str, scene: str, key: str) -> np.ndarray:
    """The base colour varied per floor plan (hue and brightness) and per instance (brightness, saturation)."""
    h, s, v = colorsys.rgb_to_hsv(*base_colour(cls))
    h = (h + 0.06 * (hash01(scene, cls, "h") - 0.5)) % 1.0
    v *= 0.85 + 0.3 * hash01(scene, cls, "v")
    s *= 0.9 + 0.2 * hash01(key, "s")
    v *= 0.92 + 0.16 * hash01(key, "v")
    return np.array(colorsys.hsv_to_rgb(h, min(1.0, s), min(1.0, v)))


def shade(colour: np.ndarray, normals: np.ndarray, double: np.ndarray) -> np.ndarray:
    """Face colours as uint8, lit by ``LIGHT`` from their normals (a face drawn from both sides: either side lit)."""
    lam = normals @ LIGHT
    lam = np.where(double, np.abs(lam) * 0.8, np.maximum(lam, 0.0))
    out = colour * (0.55 + 0.45 * lam)[:, None]
    return np.clip(out * 255.0 + 0.5, 0, 255).astype(np.uint8)


@functools.lru_cache(maxsize=256)
def structure_colours(scene: str) -> np.ndarray:
    """The floor's and the ceiling's colour in a floor plan (uint8, shaded as the rasteriser draws them)."""
    floor = instance_colour("Floor", scene, "Floor")
    ceil = instance_colour("Ceiling", scene, "Ceiling")
    return np.clip(np.array([floor * 0.8, ceil * 0.75]) * 255 + 0.5, 0, 255).astype(np.uint8)
