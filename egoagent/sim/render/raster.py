"""The rasteriser: faces to RGB, depth and instance frames from a pose.

Every face is a convex quad. Per frame, faces are moved to camera coordinates at once, culled (back faces, outside
the frustum), clipped at the near plane, and filled with ``cv2.fillConvexPoly`` in their screen box; a z-buffer of
inverse depth (affine in screen space for a plane) keeps the nearest. The floor and the ceiling are planes solved per
pixel, analytically. Depth is z-depth in metres (as AI2-THOR's). A pixel's colour is its face's albedo shaded by the
floor plan's light (``colours``), times its texture's brightness at the world point it shows (``texture``).
"""

from __future__ import annotations

import functools
import math

import cv2
import numpy as np

from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, CAMERA_HEIGHT, Intrinsics, pixel_rays, rotation
from egoagent.sim.render.colours import scene_light, shade
from egoagent.sim.render.faces import CEILING, CEILING_ID, FLOOR, FaceSet
from egoagent.sim.render.materials import look
from egoagent.sim.render.texture import EMISSIVE, brightness

NEAR = 0.02


@functools.lru_cache(maxsize=16)
def _floor_ceiling(horizon: int, cam: Intrinsics = CAMERA) -> tuple[np.ndarray, np.ndarray]:
    """Inverse depth and face index (0 floor, 1 ceiling) of the floor and ceiling planes, for one horizon."""
    rays = pixel_rays(cam).astype(np.float64)
    up_c = rotation(Pose(0.0, 0.0, 0, horizon)) @ np.array([0.0, 1.0, 0.0])  # independent of heading
    dot = rays @ up_c
    inv_floor = dot / (0.0 - CAMERA_HEIGHT)
    inv_ceil = dot / (CEILING - CAMERA_HEIGHT)
    floor = inv_floor > 0
    inv = np.where(floor, inv_floor, inv_ceil).astype(np.float32)
    idx = np.where(floor, 0, 1).astype(np.int32)
    inv.flags.writeable = False
    idx.flags.writeable = False
    return inv, idx


@functools.lru_cache(maxsize=256)
def _structure_palette(scene: str) -> tuple[np.ndarray, np.ndarray]:
    """The floor's and the ceiling's shaded colour (uint8) and texture in a floor plan."""
    floor = look("Floor", scene, "Floor", shared=True)
    ceiling = look("Ceiling", scene, "Ceiling", shared=True)
    albedo = np.array([floor.albedo, ceiling.albedo])
    normals = np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    colours = shade(albedo, normals, np.zeros(2, bool), scene_light(scene))
    textures = np.array([floor.texture, ceiling.texture], np.uint8)
    for a in (colours, textures):
        a.flags.writeable = False
    return colours, textures


def palette(faces: FaceSet, keep: np.ndarray, scene: str) -> tuple[np.ndarray, np.ndarray]:
    """The colour (uint8) and texture of the floor, the ceiling and then each face of ``keep`` in ``scene``."""
    base, base_tex = _structure_palette(scene)
    if not len(keep):
        return base, base_tex
    albedo = faces.albedo[keep]
    tex = faces.texture[keep]
    cols = shade(albedo, faces.normals[keep], faces.double[keep], scene_light(scene))
    glow = tex == EMISSIVE
    if glow.any():
        cols[glow] = np.clip(albedo[glow] * 255.0 + 0.5, 0, 255).astype(np.uint8)
    return np.concatenate([base, cols]), np.concatenate([base_tex, tex])


def _clip_near(poly: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman clip of a camera-frame polygon (N, 3) to z >= NEAR."""
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ina, inb = a[2] >= NEAR, b[2] >= NEAR
        if ina:
            out.append(a)
        if ina != inb:
            t = (NEAR - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out)


class Raster:
    """Draws faces from a pose into frames of one camera (its per-pixel rays and a fill mask are kept between calls)."""

    def __init__(self, cam: Intrinsics = CAMERA) -> None:
        self.cam = cam
        f, cx, cy = cam.focal, cam.cx, cam.cy
        self._ru = ((np.arange(cam.width) + 0.5 - cx) / f).astype(np.float32)
        self._rv = ((np.arange(cam.height) + 0.5 - cy) / f).astype(np.float32)
        self._mask = np.zeros((cam.height, cam.width), np.uint8)

    def rasterise(
        self, faces: FaceSet, pose: Pose, scene: str = ""
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rgb, depth, instance) of ``faces`` seen from ``pose``; ``scene`` names the floor plan whose floor and
        ceiling colours to use."""
        cam = self.cam
        W, H, f = cam.width, cam.height, cam.focal
        R = rotation(pose)
        C = np.array([pose.x, CAMERA_HEIGHT, pose.z])
        inv0, idx0 = _floor_ceiling(pose.horizon, cam)
        zinv = inv0.copy()
        fid = idx0.copy()
        keep_faces: list[int] = []
        if len(faces.instance):
            rel = faces.corners - C
            cc = rel @ R.T  # (F, 4, 3) camera coordinates
            x, y, z = cc[..., 0], cc[..., 1], cc[..., 2]
            tx, ty = (W / 2) / f, (H / 2) / f
            facing = faces.double | (np.einsum("fi,fi->f", faces.normals, rel[:, 0]) < -1e-9)
            zt, zty = z * tx, z * ty
            vis = (
                facing
                & (z >= NEAR).any(1)
                & ~(x > zt + 1e-9).all(1)
                & ~(-x > zt + 1e-9).all(1)
                & ~(y > zty + 1e-9).all(1)
                & ~(-y > zty + 1e-9).all(1)
            )
            sel = np.nonzero(vis)[0]
            if len(sel):
                cs = cc[sel]
                ncam = faces.normals[sel] @ R.T
                dplane = np.einsum("fi,fi->f", ncam, cs[:, 0])
                ok = np.abs(dplane) > 1e-9
                sel, cs, ncam, dplane = sel[ok], cs[ok], ncam[ok], dplane[ok]
                a = ncam[:, 0] / dplane
                b = ncam[:, 1] / dplane
                g = ncam[:, 2] / dplane
                zs = cs[..., 2]
                whole = (zs >= NEAR).all(1)
                with np.errstate(divide="ignore", invalid="ignore"):
                    uv = np.stack([cam.cx + f * cs[..., 0] / zs, cam.cy + f * cs[..., 1] / zs], -1)
                mask = self._mask
                ru, rv = self._ru, self._rv
                for k in range(len(sel)):
                    if whole[k]:
                        pts = uv[k]
                    else:
                        poly = _clip_near(cs[k])
                        if len(poly) < 3:
                            continue
                        pts = np.stack(
                            [cam.cx + f * poly[:, 0] / poly[:, 2], cam.cy + f * poly[:, 1] / poly[:, 2]], -1
                        )
                    x0 = max(int(pts[:, 0].min()), 0)
                    x1 = min(int(math.ceil(pts[:, 0].max())), W)
                    y0 = max(int(pts[:, 1].min()), 0)
                    y1 = min(int(math.ceil(pts[:, 1].max())), H)
                    if x1 <= x0 or y1 <= y0:
                        continue
                    sub = mask[y0:y1, x0:x1]
                    sub.fill(0)
                    ipts = np.round((pts - (x0 + 0.5, y0 + 0.5)) * 16).astype(np.int32)
                    cv2.fillConvexPoly(sub, ipts, 1, cv2.LINE_8, 4)
                    inv = (a[k] * ru[x0:x1])[None, :] + (b[k] * rv[y0:y1] + g[k])[:, None]
                    zsl = zinv[y0:y1, x0:x1]
                    upd = inv > zsl
                    upd &= sub.view(bool)
                    np.copyto(zsl, inv, where=upd)
                    np.copyto(fid[y0:y1, x0:x1], len(keep_faces) + 2, where=upd)
                    keep_faces.append(int(sel[k]))
        kf = np.array(keep_faces, dtype=np.int64)
        colours, textures = palette(faces, kf, scene)
        inst_table = np.concatenate([np.array([FLOOR, CEILING_ID], np.int32), faces.instance[kf]])
        inst = inst_table[fid]
        depth = np.reciprocal(zinv)
        shine = brightness(cam, pose, depth, fid, textures)
        rgb = cv2.multiply(colours[fid], cv2.merge([shine, shine, shine]), scale=1.0 / 255.0)
        return rgb, depth, inst
