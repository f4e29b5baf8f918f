"""Benchmark: the learned perception on frames of the unseen floor plans (``make bench-perception``).

Frames come from the training data's generator (``egoagent.perception.learned.data``: exploring poses, poses at
receptacles, the expert's trajectory and look-arounds), on FloorPlan10, 219, 308 and 424 only, with another seed.
Scored at the frame's 300x300 against the renderer's ground truth:

- mean IoU over the classes present in the ground truth (IoU from the summed confusion of all frames), and the mean
  over the small object classes alone (pickupable, no side over 0.15 m);
- depth absolute relative error and the share of pixels within 1.25x of the truth (delta1);
- for the classes each episode's task names, objects within 1.5 m: detection recall (a ground-truth object of at
  least 10 pixels is found when a detection of its class resolves to it as ALFRED's mask rule would, by IoU) and
  precision (a detection within 1.5 m is right when it resolves to a thing of its class);
- the free floor against the floor plan's reachable grid: the share of cells seen free (and of cells assumed free
  under the view's lower edge) that are not reachable, beside the same share for free floor from predicted depth;
- for each class, the other class most of its pixels are predicted as (the lowest-IoU classes are printed);
- calibration: the expected calibration error of the class scores' softmax on the benchmark's frames, as they
  come and at the temperature fitted on frames of the development floor plans (``calibration``), on every
  ``CALIBRATION_EVERY``-th pixel of the network's output;
- the colour-only baseline (``egoagent.perception.learned.colour_only``: each pixel's class from its RGB alone,
  fitted on the network's training frames) scored the same way, as ``colour_only_miou``: what the looks give away;
- milliseconds per frame on one core (``torch.set_num_threads(1)``): the whole ``perceive`` (network, components,
  detections, free floor) and the network alone, wall clock and CPU time, beside the ``gt-frames`` perception on the
  same frames as the baseline measured in the same run.
"""

from __future__ import annotations

import functools
import os
import time
from pathlib import Path

import numpy as np

from egoagent.bench.common import emit, percentile
from egoagent.perception.gt_frames import floor_cells
from egoagent.perception.learned.classes import NUM_CLASSES, class_map
from egoagent.perception.learned.data import EVAL_FLOOR_PLANS, Sample, floor_plan_samples
from egoagent.sim import vocab

TARGET_MS = 40.0
TARGET_MIOU = 0.6
# The shipped weights' floor (tests/perception/test_learned_quality.py): under it they are broken, not merely short
# of the target. The weights of 2026-12-22 17:16 (7,227 steps, renderer 658cbe155d3d, the looks of materials)
# measure 0.153 here and 0.176 on the test's 32 frames; their checkpoint after 30 of the 70 minutes 0.069 and 0.084,
# so it would fail it. (On the renderer before, whose colours named the class, the weights of 2026-12-15 measured
# 0.445 and 0.495.)
MIOU_FLOOR = 0.15
TARGET_ABSREL = 0.15
EPISODES = 2  # per unseen floor plan
SEED = 1  # the training frames use seed 0
NEAR = 1.5
MIN_PIXELS = 10
SMALL_SIDE = 0.15
CALIBRATION_EVERY = 8  # pixels of the 150x150 output, in each direction, that calibration reads
COLOUR_TARGET = 0.5  # the colour-only baseline's mean IoU at most this share of the network's (issue 25)
COLOUR_EPISODES = 1  # per network floor plan, when the colour-only baseline renders its own training frames


def small_classes() -> frozenset[str]:
    from egoagent.sim.render import object_box

    return frozenset(c for c in vocab.PICKUPABLE if max(object_box(c)) <= SMALL_SIDE)


@functools.lru_cache(maxsize=8)
def reachable_cells(floor_plan: str) -> frozenset[tuple[int, int]]:
    from egoagent.sim.scenes import load_scene

    return frozenset((round(x / 0.25), round(z / 0.25)) for x, z in load_scene(floor_plan).reachable)


def bench_samples(
    episodes: int = EPISODES, seed: int = SEED, plans: tuple[str, ...] = EVAL_FLOOR_PLANS
) -> list[Sample]:
    """The benchmark's frames: ``episodes`` sampled episodes on each of ``plans`` (the unseen floor plans)."""
    return [s for fp in plans for s in floor_plan_samples(fp, episodes, seed)]


def fixed_samples(per_plan: int = 8) -> list[Sample]:
    """A small fixed set for tests: ``per_plan`` frames spread over one episode on each unseen floor plan."""
    out = []
    for fp in EVAL_FLOOR_PLANS:
        got = list(floor_plan_samples(fp, 1, SEED))
        step = max(1, len(got) // per_plan)
        out.extend(got[::step][:per_plan])
    return out


def fit_colour_only(data_dir: Path | None = None, episodes: int = COLOUR_EPISODES):  # noqa: ANN201
    """The colour-only baseline fitted on the network's training frames: those ``make perception-data`` wrote when
    they come from this renderer (the network split of them), else ``episodes`` freshly rendered episodes on each
    network floor plan. Returns the classifier and a line saying which frames it saw."""
    import json

    from egoagent.perception.learned.colour_only import ColourOnly
    from egoagent.perception.learned.data import renderer_digest, targets
    from egoagent.splits import is_development, network_floor_plans

    model = ColourOnly()
    if data_dir is not None and (data_dir / "manifest.json").exists():
        manifest = json.loads((data_dir / "manifest.json").read_text())
        if manifest.get("renderer") == renderer_digest():
            plan = np.load(data_dir / "plan.npy")
            keep = ~np.isin(plan, [i for i in range(len(manifest["floor_plans"])) if is_development(i)])
            rgb = np.load(data_dir / "rgb.npy", mmap_mode="r")
            labels = np.load(data_dir / "label.npy", mmap_mode="r")
            idx = np.nonzero(keep)[0]
            for a in range(0, len(idx), 512):
                model.fit(np.asarray(rgb[idx[a : a + 512]]), np.asarray(labels[idx[a : a + 512]]))
            return model, f"{len(idx)} training frames of {data_dir}"
    plans = network_floor_plans()
    n = 0
    for fp in plans:
        for s in floor_plan_samples(fp, episodes, 0):
            rgb, lab, _ = targets(s.frames)
            model.fit(rgb, lab)
            n += 1
    return model, f"{n} frames rendered on the {len(plans)} network floor plans ({episodes} episode each)"


def calibration_pixels(perception, samples: list[Sample]) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN001
    """Class logits (N, classes) and true classes (N,) of every CALIBRATION_EVERY-th output pixel of ``samples``."""
    from egoagent.perception.learned.data import targets

    logits, labels = [], []
    step = CALIBRATION_EVERY
    for s in samples:
        scores, _ = perception.outputs(s.frames.rgb, s.frames.pose)
        _, truth, _ = targets(s.frames)
        logits.append(scores[::step, ::step].reshape(-1, scores.shape[-1]))
        labels.append(truth[::step, ::step].ravel())
    return np.concatenate(logits), np.concatenate(labels).astype(np.int64)


def calibration(perception, samples: list[Sample], development: list[Sample]) -> dict:  # noqa: ANN001
    """ECE on ``samples`` as the scores come and at the temperature fitted on ``development``'s frames."""
    from egoagent.perception.learned.calibration import expected_calibration_error, fit_temperature

    dev_logits, dev_labels = calibration_pixels(perception, development)
    t = fit_temperature(dev_logits, dev_labels)
    logits, labels = calibration_pixels(perception, samples)
    return {
        "ece": expected_calibration_error(logits, labels),
        "temperature": t,
        "ece_calibrated": expected_calibration_error(logits, labels, t),
        "development_frames": len(development),
        "pixels": len(labels),
    }


class Scores:
    """Running sums of the segmentation, depth and detection scores over frames."""

    def __init__(self) -> None:
        self.conf = np.zeros(NUM_CLASSES * NUM_CLASSES, dtype=np.int64)
        self.rel = 0.0
        self.good = 0
        self.pixels = 0
        self.gt_objects = self.found = self.dets = self.right = 0
        self.free_seen = self.free_wrong = self.free_blind = self.blind_wrong = 0
        self.depth_seen = self.depth_wrong = 0  # the free floor from the predicted depth, for comparison

    def add_free(self, percept, fr, floor_plan: str) -> None:  # noqa: ANN001 - a Percept and its Frames
        """The free cells against the floor plan's reachable grid: those seen, and those assumed under the view."""
        reach = reachable_cells(floor_plan)
        seen = percept.free_cells - percept.blind_cells
        self.free_seen += len(seen)
        self.free_wrong += len(seen - reach)
        self.free_blind += len(percept.blind_cells)
        self.blind_wrong += len(percept.blind_cells - reach)
        free, blind, _ = floor_cells(fr.pose, percept.depth)
        self.depth_seen += len(free - blind)
        self.depth_wrong += len(free - blind - reach)

    def add_segmentation(self, true: np.ndarray, pred: np.ndarray) -> None:
        self.conf += np.bincount(
            true.astype(np.int64).ravel() * NUM_CLASSES + pred.ravel(), minlength=NUM_CLASSES**2
        )

    def add_depth(self, true: np.ndarray, pred: np.ndarray) -> None:
        t = np.maximum(true.astype(np.float64), 1e-3)
        p = np.maximum(pred.astype(np.float64), 1e-3)
        self.rel += float((np.abs(p - t) / t).sum())
        self.good += int((np.maximum(p / t, t / p) < 1.25).sum())
        self.pixels += t.size

    def confusions(self) -> dict[str, tuple[str, float]]:
        """For each class in the ground truth, the other class most of its pixels are predicted as, and the share
        of its pixels that goes there."""
        from egoagent.perception.learned.classes import CLASSES

        m = self.conf.reshape(NUM_CLASSES, NUM_CLASSES).copy()
        gt = m.sum(1)
        np.fill_diagonal(m, 0)
        return {
            CLASSES[i]: (CLASSES[int(m[i].argmax())], float(m[i].max() / gt[i])) for i in np.nonzero(gt)[0]
        }

    def ious(self) -> dict[str, float]:
        m = self.conf.reshape(NUM_CLASSES, NUM_CLASSES)
        inter = np.diag(m).astype(np.float64)
        gt = m.sum(1)
        union = gt + m.sum(0) - inter
        from egoagent.perception.learned.classes import CLASSES

        return {CLASSES[i]: float(inter[i] / union[i]) for i in range(NUM_CLASSES) if gt[i] > 0}


def score_detections(sample: Sample, dets: list, scores: Scores) -> None:  # noqa: ANN001 - Detection list
    """Recall and precision for the task's classes within NEAR metres (see the module docstring)."""
    from egoagent.sim.camera import backproject

    fr = sample.frames
    goal = sample.goal_classes
    inst = fr.instance
    counts = np.bincount(inst.ravel())
    near_ids = set()
    for i in np.nonzero(counts >= MIN_PIXELS)[0].tolist():
        if fr.classes.get(i) not in goal:
            continue
        pts = backproject(fr.pose, fr.depth, inst == i)
        x, _, z = np.median(pts, axis=0)
        if np.hypot(x - fr.pose.x, z - fr.pose.z) <= NEAR:
            near_ids.add(i)
    found = set()
    for d in dets:
        if d.cls not in goal or d.distance > NEAR:
            continue
        scores.dets += 1
        under = np.bincount(inst[d.mask], minlength=len(counts))
        if not under.any():
            continue
        iou = under / (counts + d.mask.sum() - under + 1e-9)
        hit = int(np.argmax(iou))
        if fr.classes.get(hit) == d.cls:
            scores.right += 1
            if hit in near_ids:
                found.add(hit)
    scores.gt_objects += len(near_ids)
    scores.found += len(found)


def evaluate(samples: list[Sample], perception, timing: bool = True, colour=None) -> dict:  # noqa: ANN001
    """Every score of the module docstring for ``samples`` (``perception``: a LearnedPerception; ``colour``: a fitted
    colour-only baseline to score beside it, or None)."""
    import torch

    from egoagent.perception.gt_frames import GtFramesPerception
    from egoagent.perception.learned.data import downscale_rgb
    from egoagent.sim.api import Observation

    gt = GtFramesPerception()
    scores = Scores()
    colour_scores = Scores()
    wall, cpu, net_wall, gt_wall = [], [], [], []
    for s in samples:
        fr = s.frames
        obs = Observation(pose=fr.pose, held_object=None, objects=(), frames=fr)
        t0, c0 = time.perf_counter(), time.process_time()
        pred = perception.predict(fr.rgb, fr.pose)
        t1 = time.perf_counter()
        percept = perception.percept(fr.pose, pred, fr)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        net_wall.append(t1 - t0)
        if timing:
            g0 = time.perf_counter()
            gt.perceive(obs)
            gt_wall.append(time.perf_counter() - g0)
        k = fr.rgb.shape[0] // pred.labels.shape[0]
        labels = np.repeat(np.repeat(pred.labels, k, 0), k, 1)
        truth = class_map(fr.instance, fr.classes)
        scores.add_segmentation(truth, labels)
        if colour is not None:
            c = colour.predict(downscale_rgb(fr.rgb))
            colour_scores.add_segmentation(truth, np.repeat(np.repeat(c, k, 0), k, 1))
        scores.add_depth(fr.depth, percept.depth)
        score_detections(s, percept.detections, scores)
        scores.add_free(percept, fr, s.floor_plan)
    ious = scores.ious()
    small = small_classes()
    small_ious = [v for c, v in ious.items() if c in small]
    del torch
    colour_ious = colour_scores.ious() if colour is not None else {}
    return {
        "colour_only_miou": float(np.mean(list(colour_ious.values()))) if colour_ious else None,
        "frames": len(samples),
        "miou": float(np.mean(list(ious.values()))) if ious else 0.0,
        "classes": len(ious),
        "small_miou": float(np.mean(small_ious)) if small_ious else 0.0,
        "small_classes": len(small_ious),
        "depth_absrel": scores.rel / max(scores.pixels, 1),
        "depth_delta1": scores.good / max(scores.pixels, 1),
        "det_recall": scores.found / max(scores.gt_objects, 1),
        "det_precision": scores.right / max(scores.dets, 1),
        "det_objects": scores.gt_objects,
        "det_detections": scores.dets,
        "free_cells": scores.free_seen,
        "free_not_reachable": scores.free_wrong / max(scores.free_seen, 1),
        "blind_cells": scores.free_blind,
        "blind_not_reachable": scores.blind_wrong / max(scores.free_blind, 1),
        "depth_free_cells": scores.depth_seen,
        "depth_free_not_reachable": scores.depth_wrong / max(scores.depth_seen, 1),
        "ms_p50": percentile(wall, 50) * 1000,
        "ms_p95": percentile(wall, 95) * 1000,
        "cpu_ms_p50": percentile(cpu, 50) * 1000,
        "net_ms_p50": percentile(net_wall, 50) * 1000,
        "gt_frames_ms_p50": percentile(gt_wall, 50) * 1000 if gt_wall else None,
        "ious": ious,
        "confusions": scores.confusions(),
    }


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description="benchmark the learned perception on unseen floor plans")
    ap.add_argument("--weights", type=Path, default=None)
    ap.add_argument("--episodes", type=int, default=EPISODES)
    ap.add_argument(
        "--data",
        type=Path,
        default=None,
        help="the training frames the colour-only baseline is fitted on (default: results/perception/data when "
        "it is from this renderer, else frames rendered here)",
    )
    ap.add_argument(
        "--split",
        choices=("unseen", "development"),
        default="unseen",
        help="the unseen floor plans (the benchmark), or the development split of the training floor plans "
        "(egoagent.splits: where the agent's constants, DEPTH_ERROR first, are fitted)",
    )
    args = ap.parse_args(argv)
    from egoagent.splits import development_floor_plans

    plans = EVAL_FLOOR_PLANS if args.split == "unseen" else tuple(development_floor_plans())
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    import cv2
    import torch

    from egoagent.perception.learned.data import renderer_digest
    from egoagent.perception.learned.perception import LearnedPerception
    from egoagent.perception.learned.weights import WEIGHTS_FILE, read_weights

    torch.set_num_threads(1)
    cv2.setNumThreads(1)
    load0 = os.getloadavg()[0]
    perception = LearnedPerception(args.weights)
    trained = read_weights(args.weights or WEIGHTS_FILE).get("train", {})
    t0 = time.perf_counter()
    samples = bench_samples(args.episodes, plans=plans)
    render_s = time.perf_counter() - t0
    from egoagent.perception.learned.train import DATA_DIR

    c0 = time.perf_counter()
    colour, colour_frames = fit_colour_only(args.data or DATA_DIR)
    colour_s = time.perf_counter() - c0
    r = evaluate(samples, perception, colour=colour)
    cal = calibration(perception, samples, bench_samples(1, plans=tuple(development_floor_plans())))
    load1 = os.getloadavg()[0]
    same_renderer = trained.get("renderer") == renderer_digest()
    print(
        f"{r['frames']} frames of {', '.join(plans)} ({args.split}; rendered in {render_s:.0f} s); "
        f"weights trained on {len(trained.get('train_floor_plans', []))} training floor plans"
        + ("" if same_renderer else " WITH ANOTHER RENDERER VERSION")
    )
    print(
        f"  segmentation: mean IoU {r['miou']:.3f} over {r['classes']} classes (target >= {TARGET_MIOU}); "
        f"small objects {r['small_miou']:.3f} over {r['small_classes']} classes"
    )
    share = r["colour_only_miou"] / r["miou"] if r["miou"] else float("inf")
    print(
        f"  colour-only baseline (one pixel's RGB; fitted in {colour_s:.0f} s on {colour_frames}): mean IoU "
        f"{r['colour_only_miou']:.3f}, {share:.2f} of the network's (target <= {COLOUR_TARGET})"
    )
    print(
        f"  calibration ({cal['pixels']} pixels): ECE {cal['ece']:.3f} as the scores come; temperature "
        f"{cal['temperature']:.2f} fitted on {cal['development_frames']} development frames, ECE then "
        f"{cal['ece_calibrated']:.3f}"
    )
    print(
        f"  depth: AbsRel {r['depth_absrel']:.3f} (target <= {TARGET_ABSREL}), delta1 {r['depth_delta1']:.3f}"
    )
    print(
        f"  task objects within {NEAR} m: recall {r['det_recall']:.3f} of {r['det_objects']}, "
        f"precision {r['det_precision']:.3f} of {r['det_detections']} detections"
    )
    print(
        f"  free floor (class map and floor plane): {r['free_cells']} cells seen free, "
        f"{r['free_not_reachable']:.1%} not reachable; {r['blind_cells']} assumed under the view, "
        f"{r['blind_not_reachable']:.1%} not reachable; from the predicted depth instead: {r['depth_free_cells']} "
        f"seen free, {r['depth_free_not_reachable']:.1%} not reachable"
    )
    ratio = r["ms_p50"] / r["gt_frames_ms_p50"] if r["gt_frames_ms_p50"] else None
    print(
        f"  one core: {r['ms_p50']:.1f} ms/frame p50 wall (p95 {r['ms_p95']:.1f}; CPU {r['cpu_ms_p50']:.1f}; "
        f"network {r['net_ms_p50']:.1f}), target <= {TARGET_MS:.0f}; gt-frames perception "
        f"{r['gt_frames_ms_p50']:.1f} ms ({ratio:.1f}x); load average {load0:.1f} -> {load1:.1f} on "
        f"{os.cpu_count()} cores (shared)"
    )
    worst = sorted(r["ious"].items(), key=lambda kv: kv[1])[:8]
    conf = r["confusions"]
    print(
        "  lowest IoU (and the class most of its pixels are taken for): "
        + ", ".join(f"{c} {v:.2f} ({conf[c][0]} {conf[c][1]:.0%})" for c, v in worst)
    )
    emit(
        "perception" if args.split == "unseen" else "perception-development",
        {
            "miou": round(r["miou"], 4),
            "depth_absrel": round(r["depth_absrel"], 4),
            "ece": round(cal["ece"], 4),
            "temperature": round(cal["temperature"], 3),
            "ece_calibrated": round(cal["ece_calibrated"], 4),
            "colour_only_miou": round(r["colour_only_miou"], 4),
            "colour_only_vs_network_miou": round(share, 3),
            "colour_only_frames": colour_frames,
            "ms_per_frame": round(r["ms_p50"], 2),
            "cpu_ms_per_frame": round(r["cpu_ms_p50"], 2),
            "network_ms_per_frame": round(r["net_ms_p50"], 2),
            "ms_p95": round(r["ms_p95"], 2),
            "small_object_miou": round(r["small_miou"], 4),
            "depth_delta1": round(r["depth_delta1"], 4),
            "detection_recall": round(r["det_recall"], 4),
            "detection_precision": round(r["det_precision"], 4),
            "free_not_reachable": round(r["free_not_reachable"], 4),
            "blind_not_reachable": round(r["blind_not_reachable"], 4),
            "depth_free_not_reachable": round(r["depth_free_not_reachable"], 4),
            "gt_frames_ms_per_frame": round(r["gt_frames_ms_p50"], 2),
            "learned_vs_gt_frames_time": round(ratio, 2) if ratio else None,
            "frames": r["frames"],
            "classes": r["classes"],
            "floor_plans": list(plans),
            "split": args.split,
            "same_renderer_as_training": same_renderer,
            "load_average": [round(load0, 1), round(load1, 1)],
            "targets": {
                "ms_per_frame": TARGET_MS,
                "miou": TARGET_MIOU,
                "depth_absrel": TARGET_ABSREL,
                "colour_only_vs_network_miou": COLOUR_TARGET,
            },
            "colour_only_meets_target": share <= COLOUR_TARGET,
            "meets_targets": r["ms_p50"] <= TARGET_MS
            and r["miou"] >= TARGET_MIOU
            and r["depth_absrel"] <= TARGET_ABSREL,
            "class_iou": {c: round(v, 3) for c, v in sorted(r["ious"].items())},
            "class_confused_with": {c: [o, round(f, 3)] for c, (o, f) in sorted(r["confusions"].items())},
        },
    )
    return 0


if __name__ == "__main__":
    from egoagent.perception.learned.entry import exit_on_user_error

    raise SystemExit(exit_on_user_error(main))
