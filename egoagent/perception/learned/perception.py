"""The ``learned`` Perception mode: the network's class map and depth in place of the ground-truth frames, then
the same detection code as ``gt-frames``.

The RGB frame is downscaled to the network's input size and run with the elevation channel of the pose's horizon.
The class map's connected components (opencv, 8-connected) per non-structure class, of at least
``MIN_COMPONENT_PIXELS``, become the instance map, both are brought back to 300x300 (nearest for the map, bilinear
for depth), and ``gt_frames.detections_from_segments`` makes the detections. The free floor comes from the class
map and the floor plane (``floor_plane``), with depth used only where it agrees with the plane, not from depth
(predicted depth showed cells free that are not). It is shown the RGB frame alone
(``egoagent.perception.views.RgbFrame``), unless ``gt`` names outputs to take from the rendered frames instead (``agent.perception_gt``, the paper's w/ gt segmentation and w/ gt
depth ablations): ``segmentation`` replaces the class map's instances by the rendered instance frame and its
classes, ``depth`` replaces the predicted depth by the rendered one; those presets alone are shown those frames
(``views.RgbWithGt``, the instance frame relabelled per frame). With both, the network is not run at all and
the percept is the ``gt-frames`` one.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import cv2
import numpy as np

from egoagent.errors import UserError
from egoagent.perception.api import Percept
from egoagent.perception.gt_frames import detections_from_segments, frames_percept
from egoagent.perception.learned.classes import CLASSES, STRUCTURE_INDICES, class_map
from egoagent.perception.learned.floor_plane import plane_floor_cells
from egoagent.perception.learned.weights import WEIGHTS_FILE, load_model
from egoagent.perception.views import RgbWithGt
from egoagent.sim.api import VIEW_SIZE, Observation, Pose
from egoagent.sim.camera import world_coordinates
from egoagent.sim.render import Frames

if TYPE_CHECKING:
    from egoagent.perception.learned.model import UNet

GT_OUTPUTS: tuple[str, ...] = ("segmentation", "depth")  # what ``gt`` may take from the rendered frames
# at the network's 150x150 (40 of the frame's pixels): smaller blobs of a class are mostly wrong. On frames of the
# four held-out training floor plans, task objects within 1.5 m: recall 0.788 -> 0.765, precision 0.724 -> 0.840
MIN_COMPONENT_PIXELS = 10
# predictions kept, by the frame's bytes and horizon: the frame of a pose seen again is the same frame (the
# renderer's noise is seeded by what it draws), and the network gives it the same output; 750 frames of a 500-step
# initial walk were 283 different ones. About 0.2 MB each (the 150x150 class, instance and depth maps)
CACHE_SIZE = 512
# how far the network's outputs are trusted to act on (``PerceivedEnv`` reads them): predicted depth's relative
# error, allowed for before a thing counts as within reach (first set from the AbsRel on the unseen floor plans, 0.185
# for the weights before 02a008b, 0.166 after; on the development split, ``python -m egoagent.bench.perception
# --split development --episodes 1``, 144 frames of FloorPlan19, 218, 319 and 418, the shipped weights' AbsRel is
# 0.152: 0.2 is kept as the bound above it until the learned mode is measured with a refitted value); the pixels at 300x300 a track must have shown before it is acted on, static receptacles and other
# things (on 4,443 detections within 1.5 m on 690 random-walk frames of 23 bench tasks, weights before 02a008b, a
# static receptacle's blob under 400 pixels was of its class and within reach 18-22% of the time, one of 1,600 or
# more 56%; a thing's under 100 pixels 8%, of 400 or more 29-39%)
DEPTH_ERROR = 0.2
ACT_PIXELS = (400, 100)


@dataclass
class Prediction:
    """The network's output for one frame, at the network's size: class indices (h, w) uint8, depth (h, w) metres;
    and, made once for it, the class map's components (``instances_from_labels``)."""

    labels: np.ndarray
    depth: np.ndarray
    instances: tuple[np.ndarray, dict[int, str]] | None = None


def instances_from_labels(
    labels: np.ndarray, min_pixels: int = MIN_COMPONENT_PIXELS
) -> tuple[np.ndarray, dict[int, str]]:
    """(instance map int32, id -> class) from a class map: one id per connected component of each thing class of
    at least ``min_pixels``; structure, background and smaller components get 0 (no detection)."""
    inst = np.zeros(labels.shape, dtype=np.int32)
    classes: dict[int, str] = {}
    nxt = 1
    counts = np.bincount(labels.ravel())
    for c in np.flatnonzero(counts).tolist():
        if c in STRUCTURE_INDICES or counts[c] < min_pixels:  # no component of a class can be bigger than it
            continue
        n, comp, stats, _ = cv2.connectedComponentsWithStats(
            (labels == c).astype(np.uint8), connectivity=8, ltype=cv2.CV_32S
        )
        keep = np.zeros(n, dtype=np.int32)
        for k in range(1, n):
            if stats[k, cv2.CC_STAT_AREA] >= min_pixels:
                keep[k] = nxt
                classes[nxt] = CLASSES[c]
                nxt += 1
        if keep.any():
            sel = keep[comp]
            inst[sel > 0] = sel[sel > 0]
    return inst, classes


class LearnedPerception:
    """Detections from the U-Net's class map and depth (see the module docstring)."""

    mode = "learned"

    def __init__(self, weights: Path | None = None, gt: Iterable[str] = ()) -> None:
        import os

        self.gt = frozenset(gt)
        unknown = sorted(self.gt - set(GT_OUTPUTS))
        if unknown:
            raise UserError(
                f"unknown ground-truth output {', '.join(unknown)} for learned perception",
                f"use any of {', '.join(GT_OUTPUTS)} (agent.perception_gt)",
            )
        self.model: UNet | None = None
        self.size = 0
        self.depth_error = 0.0 if "depth" in self.gt else DEPTH_ERROR
        self.act_pixels = (0, 0) if "segmentation" in self.gt else ACT_PIXELS
        # what shows in the hand is read to check the held thing's class (``PerceivedEnv._check_held``): the class
        # map reads it wrong in 33 of 125 in-hand views of bench worlds with evidence (a loaf of bread as a tissue
        # box), but 19 of 24 pick-ups on 18 bench tasks lifted another class than the track's
        self.reads_hand = True
        self.learned_classes = "segmentation" not in self.gt  # classes from the class map (``Tracker``)
        # what it is shown of a frame (``egoagent.perception.views``): RGB, and the ground truth the preset names
        self.sees = frozenset(
            {"rgb"}
            | ({"instance"} if "segmentation" in self.gt else set())
            | ({"depth"} if "depth" in self.gt else set())
        )
        if self.gt != set(GT_OUTPUTS):  # with every output from the frames, no network is needed
            import torch

            # one core: OpenMP threads that spin while they wait made a frame 5x slower on the shared machine
            # (measured 716 ms against 144 ms a perceive at load 8 with torch's default of 2 threads)
            torch.set_num_threads(1)
            path = weights or Path(os.environ.get("EGOAGENT_PERCEPTION_WEIGHTS", WEIGHTS_FILE))
            self.model, self.size = load_model(Path(path))
        self._cache: OrderedDict[tuple[bytes, int], Prediction] = OrderedDict()
        self.cache_hits = 0  # frames seen again, whose prediction was reused

    def predict(self, rgb: np.ndarray, pose: Pose) -> Prediction:
        """Class map and depth for a 300x300 RGB frame seen from ``pose`` (only its horizon is used); a frame seen
        before (the same bytes at the same horizon) gets its kept prediction."""
        key = (hashlib.blake2b(rgb.tobytes(), digest_size=16).digest(), int(pose.horizon))
        pred = self._cache.get(key)
        if pred is not None:
            self._cache.move_to_end(key)
            self.cache_hits += 1
            return pred
        pred = self._predict(rgb, pose)
        self._cache[key] = pred
        if len(self._cache) > CACHE_SIZE:
            self._cache.popitem(last=False)
        return pred

    def _predict(self, rgb: np.ndarray, pose: Pose) -> Prediction:
        scores, depth = self.outputs(rgb, pose)
        # the class scores come channels-last: numpy's argmax over the contiguous last axis is ~5x faster than
        # torch's over dim 0 of the same memory (1.0 against 5.3 ms a frame), with the same first-maximum rule
        return Prediction(scores.argmax(-1).astype(np.uint8), depth)

    def outputs(self, rgb: np.ndarray, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """The network's class scores (h, w, classes) float32 logits and depth (h, w) metres for a 300x300 RGB frame
        seen from ``pose``, at the network's size (not kept: ``predict`` keeps what the agent uses)."""
        import torch

        from egoagent.perception.learned.model import elevation, to_input

        small = cv2.resize(rgb, (self.size, self.size), interpolation=cv2.INTER_AREA)
        x = to_input(
            torch.from_numpy(small)[None], torch.from_numpy(elevation(int(pose.horizon), self.size))[None]
        )
        assert self.model is not None, "predict() needs the network: some output is not taken from the frames"
        with torch.inference_mode():
            seg, logd = self.model(x.contiguous(memory_format=torch.channels_last))
        return seg[0].permute(1, 2, 0).float().numpy(), torch.exp(logd[0]).numpy()

    def full_size(self, pred: Prediction) -> tuple[np.ndarray, np.ndarray, dict[int, str], np.ndarray]:
        """(labels, instance map, id -> class, depth) at the frame's 300x300."""
        if pred.instances is None:
            pred.instances = instances_from_labels(pred.labels)
        inst, classes = pred.instances
        up = (VIEW_SIZE, VIEW_SIZE)
        # nearest at an exact factor repeats each pixel, as np.repeat does, in a third of the time
        labels = cv2.resize(pred.labels, up, interpolation=cv2.INTER_NEAREST)
        inst = cv2.resize(inst, up, interpolation=cv2.INTER_NEAREST)
        depth = cv2.resize(pred.depth, up, interpolation=cv2.INTER_LINEAR)
        return labels, inst, classes, depth

    def perceive(self, obs: Observation) -> Percept:
        fr = obs.frames
        if fr is None:
            raise UserError(
                "learned perception needs rendered RGB frames",
                "run the simulator with rendering on (render=True)",
            )
        if self.model is None:
            return frames_percept(obs.pose, fr)
        return self.percept(obs.pose, self.predict(fr.rgb, obs.pose), fr)

    def percept(self, pose: Pose, pred: Prediction, fr: Frames | RgbWithGt) -> Percept:
        """The percept of a prediction (with the outputs ``gt`` names taken from the rendered frames ``fr``)."""
        labels, depth_small = pred.labels, pred.depth
        _, inst, classes, depth = self.full_size(pred)
        step = VIEW_SIZE // labels.shape[0]
        if "segmentation" in self.gt:
            assert fr.instance is not None and fr.classes is not None
            inst, classes = fr.instance, fr.classes
            labels = class_map(fr.instance, fr.classes)[::step, ::step]
        if "depth" in self.gt:
            assert fr.depth is not None
            depth = fr.depth
            depth_small = fr.depth[::step, ::step]
        xyz = world_coordinates(pose, depth)
        dets = detections_from_segments(pose, inst, depth, classes, coords=xyz, rgb=fr.rgb)
        free, blind, obstacles = plane_floor_cells(pose, labels, depth_small)
        return Percept(pose, dets, free, depth, blind, obstacles)
