"""The rendered camera: ALFRED's pinhole model (intrinsics, pose to camera transform, projection, back-projection).

ALFRED-based systems see through a 300x300 camera with a 60 degree horizontal field of view, 1.576 m above the
floor, turned by the agent's heading (0 = +z, 90 = +x, as AI2-THOR) and pitched by its horizon (+ is down).
Camera coordinates are x right, y down, z forward (depth). This module is shared by the renderer (world to pixels)
and by perception (pixels and depth back to world points); it knows nothing about scenes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from egoagent.sim.api import VIEW_SIZE, Pose

HFOV_DEG = 60.0
CAMERA_HEIGHT = 1.576


@dataclass(frozen=True)
class Intrinsics:
    """A square pinhole camera: focal length and principal point in pixels."""

    width: int = VIEW_SIZE
    height: int = VIEW_SIZE
    hfov_deg: float = HFOV_DEG

    @property
    def focal(self) -> float:
        return (self.width / 2) / math.tan(math.radians(self.hfov_deg) / 2)

    @property
    def cx(self) -> float:
        return self.width / 2

    @property
    def cy(self) -> float:
        return self.height / 2

    def matrix(self) -> np.ndarray:
        """The 3x3 intrinsic matrix K."""
        return np.array([[self.focal, 0, self.cx], [0, self.focal, self.cy], [0, 0, 1]], dtype=np.float64)


CAMERA = Intrinsics()


def rotation(pose: Pose) -> np.ndarray:
    """The 3x3 matrix whose rows are the camera's right, down and forward axes in world coordinates."""
    th, h = math.radians(pose.rotation), math.radians(pose.horizon)
    s, c, sh, ch = math.sin(th), math.cos(th), math.sin(h), math.cos(h)
    return np.array(
        [[c, 0.0, -s], [-s * sh, -ch, -c * sh], [s * ch, -sh, c * ch]],
        dtype=np.float64,
    )


def centre(pose: Pose) -> np.ndarray:
    """The camera's position in the world."""
    return np.array([pose.x, CAMERA_HEIGHT, pose.z], dtype=np.float64)


def to_camera(pose: Pose, points: np.ndarray) -> np.ndarray:
    """World points (..., 3) in camera coordinates (x right, y down, z forward)."""
    return (np.asarray(points, dtype=np.float64) - centre(pose)) @ rotation(pose).T


def project(
    pose: Pose, point: tuple[float, float, float], cam: Intrinsics = CAMERA
) -> tuple[float, float, float] | None:
    """(u, v, depth) of a world point: pixel column and row (continuous, pixel centres at +0.5) and the z-depth;
    None when the point is behind the camera."""
    x, y, z = to_camera(pose, np.array(point))
    if z <= 1e-6:
        return None
    return cam.cx + cam.focal * x / z, cam.cy + cam.focal * y / z, float(z)


@functools.lru_cache(maxsize=4)
def pixel_rays(cam: Intrinsics = CAMERA) -> np.ndarray:
    """(H, W, 3) float32: for each pixel centre the camera-frame ray with z = 1."""
    u = (np.arange(cam.width, dtype=np.float64) + 0.5 - cam.cx) / cam.focal
    v = (np.arange(cam.height, dtype=np.float64) + 0.5 - cam.cy) / cam.focal
    rays = np.empty((cam.height, cam.width, 3), dtype=np.float32)
    rays[..., 0] = u[None, :]
    rays[..., 1] = v[:, None]
    rays[..., 2] = 1.0
    rays.flags.writeable = False
    return rays


def backproject(
    pose: Pose, depth: np.ndarray, mask: np.ndarray | None = None, cam: Intrinsics = CAMERA
) -> np.ndarray:
    """World points (N, 3) of the pixels of a depth frame (all of them, or those under ``mask``, row-major)."""
    rays = pixel_rays(cam)
    if mask is None:
        pts = rays.reshape(-1, 3) * depth.reshape(-1, 1)
    else:
        pts = rays[mask] * depth[mask][:, None]
    return pts.astype(np.float64) @ rotation(pose) + centre(pose)


def world_coordinates(pose: Pose, depth: np.ndarray, cam: Intrinsics = CAMERA) -> tuple[np.ndarray, ...]:
    """(X, Y, Z): the world coordinates of every pixel of a depth frame, as three (H, W) float32 arrays."""
    rays = pixel_rays(cam)
    ru, rv = rays[0, :, 0], rays[:, 0, 1]
    d = depth.astype(np.float32, copy=False)
    xc = d * ru[None, :]
    yc = d * rv[:, None]
    r = rotation(pose).astype(np.float32)
    c = centre(pose)
    return tuple(r[0, k] * xc + r[1, k] * yc + r[2, k] * d + np.float32(c[k]) for k in range(3))
