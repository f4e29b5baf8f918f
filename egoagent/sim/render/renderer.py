"""The renderer: an episode's world as egocentric RGB, depth and instance frames from a pose.

It keeps the world's scene model (``scene_model``), rebuilt only when the world changes, adds the held object, hands
the faces to the rasteriser (``raster``) and adds optional Gaussian sensor noise, seeded per frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, Intrinsics
from egoagent.sim.render.faces import FIRST_THING, STRUCTURE, FaceSet
from egoagent.sim.render.raster import Raster
from egoagent.sim.render.scene_model import SceneModel, build_model, held_faces, instance_ids

if TYPE_CHECKING:
    from egoagent.sim.world import World


@dataclass
class Frames:
    """One rendered view: RGB (H, W, 3) uint8, depth (H, W) float32 metres, instance (H, W) int32, and what the
    instance ids stand for (``names``: the simulator's id, or Floor/Wall/Ceiling/Furniture; ``classes``)."""

    pose: Pose
    rgb: np.ndarray
    depth: np.ndarray
    instance: np.ndarray
    names: dict[int, str]
    classes: dict[int, str]

    def ids_of(self, name: str) -> int | None:
        return next((i for i, n in self.names.items() if n == name), None)

    def pixel_counts(self) -> dict[int, int]:
        counts = np.bincount(self.instance.ravel())
        return {int(i): int(c) for i, c in enumerate(counts) if c}


class Renderer(Raster):
    """Renders one episode's world; faces are rebuilt only when the world changes (``World.version``)."""

    def __init__(self, cam: Intrinsics = CAMERA, noise: float = 0.0, seed: int = 0) -> None:
        super().__init__(cam)
        self.noise = noise
        self.seed = seed
        self._world: World | None = None
        self._key: tuple[int, int, str | None] | None = None
        self._model: SceneModel | None = None
        self._ids: dict[str, int] = {}
        self._slots: dict[str, tuple[str, float, float, float]] = {}
        self._frame = 0

    def model(self, world: World) -> SceneModel:
        if world is not self._world:
            self._world, self._key = world, None
            self._ids = instance_ids(world)
            self._slots = {}
        for tid in world.things:  # things born in the episode (sliced pieces) get the next ids
            if tid not in self._ids:
                self._ids[tid] = max(self._ids.values(), default=FIRST_THING - 1) + 1
        key = (id(world), world.version, world.held)
        if self._key != key or self._model is None:
            self._model = build_model(world, self._ids, self._slots)
            self._key = key  # type: ignore[assignment]
        return self._model

    def render(self, world: World, pose: Pose | None = None) -> Frames:
        """The frames from ``pose`` (the agent's by default)."""
        model = self.model(world)
        pose = pose or world.pose
        names = {**STRUCTURE, **{i: t for t, i in model.ids.items()}}
        classes = {**STRUCTURE, **{i: world.things[t].cls for t, i in model.ids.items()}}
        faces = model.faces
        if world.held is not None:
            faces = FaceSet.concat([faces, held_faces(world, pose, model.ids[world.held])])
        rgb, depth, inst = self.rasterise(faces, pose, world.scene.name)
        if self.noise > 0:
            rng = np.random.default_rng((self.seed, self._frame))
            noisy = rgb.astype(np.int16) + rng.normal(0.0, self.noise * 255.0, rgb.shape).astype(np.int16)
            rgb = np.clip(noisy, 0, 255).astype(np.uint8)
        self._frame += 1
        return Frames(pose, rgb, depth, inst, names, classes)


def side_by_side(frames: Frames, max_depth: float = 5.0) -> np.ndarray:
    """RGB | depth (grey, near is bright) | instances (a colour per id), as one (H, 3W, 3) uint8 image."""
    d = np.clip(frames.depth / max_depth, 0, 1)
    grey = ((1.0 - d) * 255).astype(np.uint8)
    depth_img = np.repeat(grey[..., None], 3, axis=2)
    ids = frames.instance.astype(np.uint32)
    lut_r = (ids * 2654435761 >> 8) & 255
    lut_g = (ids * 2246822519 >> 8) & 255
    lut_b = (ids * 3266489917 >> 8) & 255
    inst_img = np.stack([lut_r, lut_g, lut_b], -1).astype(np.uint8)
    return np.concatenate([frames.rgb, depth_img, inst_img], axis=1)
