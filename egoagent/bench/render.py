"""Benchmark: rendered frames per second (RGB, depth and instances together) over 2,000 poses in 10 floor plans.

Run ``python -m egoagent.bench.render``. Poses are drawn (seeded) from each floor plan's reachable grid, with every
heading and ALFRED's horizons; the world is the bench-sim task's placement. Only ``Renderer.render`` is timed, on one
core, in CPU time of this process (``time.process_time``: on a shared machine, wall time counts the other jobs'
turns too; it is printed as well). In the same run: the time of the rendering-free rule's observation
(``World.visible``) over the same poses, as the baseline, and how often the rule and the frames agree on what is
interactable.
"""

from __future__ import annotations

import os
import random
import time

from egoagent.bench.common import emit, percentile
from egoagent.bench.sim import SCENES
from egoagent.sim.api import Pose
from egoagent.sim.camera_visibility import agreement, interactable_in_frames
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.geometry import HORIZON_MAX, HORIZON_MIN, HORIZON_STEP
from egoagent.sim.render import Renderer
from egoagent.sim.tasks import sample_task

POSES = 2000
TARGET_FPS = 200.0


def poses_for(env: HouseholdEnv, n: int, rng: random.Random) -> list[Pose]:
    assert env.world is not None
    cells = sorted(env.world.geo.cells)
    horizons = list(range(HORIZON_MIN, HORIZON_MAX + 1, HORIZON_STEP))
    return [
        Pose(c[0] * 0.25, c[1] * 0.25, rng.choice((0, 90, 180, 270)), rng.choice(horizons))
        for c in (rng.choice(cells) for _ in range(n))
    ]


def main() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    import cv2

    cv2.setNumThreads(1)
    rng = random.Random(0)
    env = HouseholdEnv()
    per = POSES // len(SCENES)
    times: list[float] = []
    walls: list[float] = []
    rule_time = 0.0
    pairs = []
    for scene, task_type in SCENES:
        env.reset(sample_task(scene, task_type, 0))
        w = env.world
        assert w is not None
        renderer = Renderer()
        renderer.render(w)  # builds the scene's faces once (cached per floor plan and world state)
        poses = poses_for(env, per, rng)
        for p in poses:
            t0, c0 = time.perf_counter(), time.process_time()
            fr = renderer.render(w, p)
            times.append(time.process_time() - c0)
            walls.append(time.perf_counter() - t0)
            w.pose = p
            t1 = time.process_time()
            rule = set(w.visible())
            rule_time += time.process_time() - t1
            pairs.append((rule, set(interactable_in_frames(fr, w))))
    total = sum(times)
    fps = len(times) / total
    wall_fps = len(walls) / sum(walls)
    ag = agreement(pairs)
    p50, p95 = percentile(times, 50) * 1000, percentile(times, 95) * 1000
    print(
        f"{len(times)} frames (RGB + depth + instances, 300x300) over {len(SCENES)} floor plans in {total:.2f} s "
        f"of CPU ({sum(walls):.2f} s wall, load average {os.getloadavg()[0]:.1f})"
    )
    print(
        f"  {fps:.0f} frames per CPU second ({wall_fps:.0f} per wall second); per frame p50 {p50:.2f} ms, p95 {p95:.2f} ms; target {TARGET_FPS:.0f} frames/s"
    )
    print(f"  baseline: the rule's visibility without rendering, {len(times) / rule_time:.0f} poses/s")
    print(
        f"  rule vs frames (interactable sets): mean Jaccard {ag.jaccard:.3f}, rule precision {ag.precision:.3f}, "
        f"recall {ag.recall:.3f} ({ag.both} in both, {ag.rule_only} rule only, {ag.frames_only} frames only)"
    )
    emit(
        "render",
        {
            "frames_per_s": round(fps, 1),
            "wall_frames_per_s": round(wall_fps, 1),
            "load_average_1min": round(os.getloadavg()[0], 2),
            "frames": len(times),
            "ms_p50": round(p50, 3),
            "ms_p95": round(p95, 3),
            "target_frames_per_s": TARGET_FPS,
            "meets_target": fps >= TARGET_FPS,
            "rule_poses_per_s": round(len(times) / rule_time, 1),
            "render_vs_rule_time": round(total / rule_time, 2),
            "agreement": {
                "jaccard": round(ag.jaccard, 4),
                "rule_precision": round(ag.precision, 4),
                "rule_recall": round(ag.recall, 4),
            },
        },
    )


if __name__ == "__main__":
    main()
