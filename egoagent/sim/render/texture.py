"""Textures: a brightness per pixel from the point of the world it shows, so a surface's pattern stays on it.

A face's texture is one of the kinds below. Each is a solid texture, a function of the world point (x, y, z) in
metres, so it holds still on a surface as the camera moves and differs between two things of one material. It only
darkens (a factor in (0, 1]), and so keeps every shaded pixel below a lit lamp's glow (``colours.GLOW``). Light
also falls off a little with distance (``FALLOFF``).

It is computed on every other pixel of every other row (the network sees frames at half size) and widened back.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np

from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA_HEIGHT, Intrinsics, rotation

SMOOTH, WOOD, METAL, FABRIC, SPECKLE, TILE, PRINT = range(7)
EMISSIVE = 255  # a glowing face: drawn in its own colour, untextured and unshaded
FALLOFF = 0.03  # brightness lost a metre of distance from the camera, up to FALLOFF_MAX metres
FALLOFF_MAX = 6.0
TILE_SIZE = 0.4  # metres
STEP = 2  # texture on every STEP-th pixel
_SAMPLED = slice(STEP // 2, None, STEP)

_rng = np.random.default_rng(25)
# a smooth 1-d noise (grain, brushing) and a white one (speckle, print), both in [0, 1]
_SMOOTH_NOISE = np.convolve(np.tile(_rng.random(1024), 3), np.ones(9) / 9, "same")[1024:2048]
_SMOOTH_NOISE = ((_SMOOTH_NOISE - _SMOOTH_NOISE.min()) / np.ptp(_SMOOTH_NOISE)).astype(np.float32)
_WHITE_NOISE = _rng.random(4096).astype(np.float32)


def _lattice(p: np.ndarray, cells_per_metre: float) -> np.ndarray:
    """A white-noise value per cube of a lattice (``cells_per_metre`` a metre) at points ``p`` (N, 3)."""
    i = np.floor(p * cells_per_metre).astype(np.int64)
    h = (i[:, 0] * 73856093) ^ (i[:, 1] * 19349663) ^ (i[:, 2] * 83492791)
    return _WHITE_NOISE[h & 4095]


def _kind(kind: int, p: np.ndarray) -> np.ndarray:
    """The brightness factor of texture ``kind`` at points ``p`` (N, 3)."""
    if kind == WOOD:  # grain: bands across a slanted direction, a couple of centimetres wide
        s = (p @ np.array([37.0, 11.0, 53.0], np.float32)) * 8.0
        return 0.78 + 0.22 * _SMOOTH_NOISE[s.astype(np.int64) & 1023]
    if kind == METAL:  # brushed: fine level streaks
        return 0.86 + 0.14 * _SMOOTH_NOISE[(p[:, 1] * 700.0).astype(np.int64) & 1023]
    if kind == FABRIC:  # a weave of about a centimetre
        i = np.floor(p * 90.0).astype(np.int64)
        return 0.86 + 0.14 * ((i[:, 0] + i[:, 1] + i[:, 2]) & 1).astype(np.float32)
    if kind == SPECKLE:  # stone, fruit skin: mottled at about a centimetre
        return 0.80 + 0.20 * _lattice(p, 80.0)
    if kind == TILE:  # square tiles with dark grout lines
        fx = (p[:, 0] / TILE_SIZE) % 1.0
        fz = (p[:, 2] / TILE_SIZE) % 1.0
        grout = (np.minimum(fx, 1 - fx) < 0.03) | (np.minimum(fz, 1 - fz) < 0.03)
        return np.where(grout, 0.62, 0.94 + 0.06 * _lattice(p, 2.0 / TILE_SIZE)).astype(np.float32)
    if kind == PRINT:  # printed patches: covers, pages, pictures
        return 0.55 + 0.45 * _lattice(p, 25.0)
    return np.ones(len(p), np.float32)


@functools.lru_cache(maxsize=64)
def _rays(cam: Intrinsics, rotation_deg: int, horizon: int) -> np.ndarray:
    """The world-frame rays (z-depth 1) of the sampled pixels (``_SAMPLED`` rows and columns), for one heading and
    horizon, in float64 until the end (``camera.pixel_rays`` keeps float32 rays: a texture drawn from them differs
    in the last bit at some lattice edges, and so do the frames)."""
    u = (np.arange(cam.width)[_SAMPLED] + 0.5 - cam.cx) / cam.focal
    v = (np.arange(cam.height)[_SAMPLED] + 0.5 - cam.cy) / cam.focal
    rays = np.stack(np.broadcast_arrays(u[None, :], v[:, None], np.ones((1, 1))), -1).reshape(-1, 3)
    world = (rays @ rotation(Pose(0.0, 0.0, rotation_deg, horizon))).astype(np.float32)
    world.flags.writeable = False
    return world


def brightness(
    cam: Intrinsics, pose: Pose, depth: np.ndarray, face: np.ndarray, kinds: np.ndarray
) -> np.ndarray:
    """The (H, W) uint8 brightness factor (255 = 1) of a frame from ``pose`` whose pixels show faces ``face`` (H, W)
    with textures ``kinds[face]`` at ``depth`` (H, W, z-depth in metres)."""
    rays = _rays(cam, pose.rotation, pose.horizon)
    sampled = depth[_SAMPLED, _SAMPLED]
    shape = sampled.shape
    flat = sampled.ravel()
    d = np.minimum(flat, FALLOFF_MAX)
    k = kinds[face[_SAMPLED, _SAMPLED].ravel()]
    out = 1.0 - FALLOFF * d
    present = np.flatnonzero(np.bincount(k, minlength=256))
    textured = [int(kind) for kind in present if kind not in (SMOOTH, EMISSIVE)]
    if textured:
        far = np.minimum(flat, 50.0)
        centre = np.array([pose.x, CAMERA_HEIGHT, pose.z], np.float32)
        for kind in textured:
            idx = np.flatnonzero(k == kind)
            out[idx] *= _kind(kind, rays[idx] * far[idx, None] + centre)
    if present[-1] == EMISSIVE:
        out[k == EMISSIVE] = 1.0
    small = (out * 255.0 + 0.5).astype(np.uint8).reshape(shape)
    return cv2.resize(small, (cam.width, cam.height), interpolation=cv2.INTER_NEAREST)
