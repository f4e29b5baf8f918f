"""Light and colour: each floor plan's lighting (a direction, a strength, an ambient share and a tint), shading a
face by it, the glow of a lit lamp, and a flat colour per class for maps (never for the camera's frames: those take
their colours from ``materials``). All of it is deterministic.
"""

from __future__ import annotations

import colorsys
import functools
import math
import zlib
from typing import NamedTuple

import numpy as np

# a lit lamp's shade gives off its own light: drawn in this colour on every face, unshaded. No shaded surface comes
# near it: a material's channels are at most materials.ALBEDO_MAX (0.92), the light's strength at most
# LIGHT_MAX (0.8) and textures only darken, so every shaded channel is at most 0.92 x 0.8 x 255 = 188 (lamps.py reads
# a pixel as glowing from 196 in its smallest channel).
GLOW = np.array([255, 244, 204], dtype=np.uint8)
LIGHT_MIN, LIGHT_MAX = 0.62, 0.80
AMBIENT_MIN, AMBIENT_MAX = 0.55, 0.75
TINTS = (  # a floor plan's light: warm bulbs, neutral, cool daylight
    (1.0, 0.93, 0.82),
    (1.0, 0.97, 0.92),
    (1.0, 1.0, 1.0),
    (0.92, 0.96, 1.0),
)


def hash01(*parts: str) -> float:
    """A stable hash of the parts in [0, 1] (also the order in which an object tries its spots)."""
    return zlib.crc32("|".join(parts).encode()) / 0xFFFFFFFF


class Light(NamedTuple):
    """A floor plan's light: unit direction towards it, strength, ambient share of it, and RGB tint."""

    direction: np.ndarray
    strength: float
    ambient: float
    tint: np.ndarray


@functools.lru_cache(maxsize=256)
def scene_light(scene: str) -> Light:
    """The light of floor plan ``scene`` (from above, at an elevation of 40 to 75 degrees, from any side)."""
    az = 2 * math.pi * hash01(scene, "light", "azimuth")
    el = math.radians(40 + 35 * hash01(scene, "light", "elevation"))
    d = np.array([math.cos(el) * math.cos(az), math.sin(el), math.cos(el) * math.sin(az)])
    strength = LIGHT_MIN + (LIGHT_MAX - LIGHT_MIN) * hash01(scene, "light", "strength")
    ambient = AMBIENT_MIN + (AMBIENT_MAX - AMBIENT_MIN) * hash01(scene, "light", "ambient")
    tint = np.array(TINTS[int(hash01(scene, "light", "tint") * len(TINTS)) % len(TINTS)])
    return Light(d, strength, ambient, tint)


def shade(albedo: np.ndarray, normals: np.ndarray, double: np.ndarray, light: Light) -> np.ndarray:
    """Face colours (F, 3) uint8 lit by ``light`` from their normals (a face drawn from both sides: either side lit,
    a little less)."""
    lam = normals @ light.direction
    lam = np.where(double, np.abs(lam) * 0.8, np.maximum(lam, 0.0))
    level = light.strength * (light.ambient + (1.0 - light.ambient) * lam)
    out = albedo * level[:, None] * light.tint
    return np.clip(out * 255.0 + 0.5, 0, 255).astype(np.uint8)


def base_colour(cls: str) -> tuple[float, float, float]:
    """A flat colour per class in RGB [0, 1], for maps and videos seen from above (a hash of the name)."""
    if cls in ("Floor", "Wall", "Ceiling", "Furniture"):
        table = {"Floor": (0.08, 0.35, 0.55), "Wall": (0.12, 0.12, 0.80), "Ceiling": (0.0, 0.0, 0.92)}
        h, s, v = table.get(cls, (0.07, 0.3, 0.45))
    else:
        h, s, v = hash01(cls, "h"), 0.35 + 0.55 * hash01(cls, "s"), 0.45 + 0.5 * hash01(cls, "v")
    return colorsys.hsv_to_rgb(h, s, v)
