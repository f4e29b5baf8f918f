"""Frames for the learned perception: rendered RGB with its class map and depth, at the poses an agent visits.

The training split is ALFRED's training floor plans (``training_floor_plans``): every floor plan of
``vocab.TRAIN_SCENES`` except those of the unseen validation suite (read from ``valid_unseen.jsonl`` itself, which
holds FloorPlan10, 219, 308 and 424) and ALFRED's test scenes. Benchmark frames come from the unseen floor plans
alone (``EVAL_FLOOR_PLANS``).

Per floor plan, a few sampled tasks, each giving: exploring poses (random reachable cells, headings and horizons,
with some openables opened), poses at receptacles (where ALFRED reaches them from, several horizons), and the
expert's own trajectory to the goal (walking, picking up, carrying, opening, slicing), with look-arounds from its
positions. Rendering uses the renderer's appearance variation (per floor plan and per instance) and a sensor noise
level drawn per episode. Everything is seeded: the same call gives the same frames.
"""

from __future__ import annotations

import json
import random
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from egoagent import splits
from egoagent.errors import UserError
from egoagent.evaluation.suites import SUITE_DIR, UNSEEN_FLOOR_PLANS
from egoagent.perception.learned.classes import class_map
from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.geometry import HORIZON_MAX, HORIZON_MIN, HORIZON_STEP
from egoagent.sim.render import Frames, Renderer

INPUT_SIZE = 150  # the network sees the 300x300 frame downscaled by 2
EVAL_FLOOR_PLANS: tuple[str, ...] = UNSEEN_FLOOR_PLANS
NOISE_LEVELS = (0.0, 0.0, 0.01, 0.02, 0.04)  # per-episode RGB noise (fraction of 255), drawn uniformly
HORIZONS = tuple(range(HORIZON_MIN, HORIZON_MAX + 1, HORIZON_STEP))
HORIZON_WEIGHTS = (1, 1, 4, 3, 4, 3, 2)  # -30 .. 60: the agent looks level and down far more often than up
# 5 sampled episodes a floor plan: 17,136 frames in 400 s (3 gave 10,316). A training step is ~3x cheaper than it
# was (bfloat16, the loss on a pixel list), so the same hour passes over these frames 4.4 times: more placements
# and poses, not the same frames again
EPISODES_PER_PLAN = 5
EXPLORE_FRAMES = 12
RECEPTACLE_FRAMES = 6
EXPERT_FRAMES = 14
LOOK_FRAMES = 6


def unseen_suite_floor_plans() -> frozenset[str]:
    """Every floor plan the unseen validation suite uses, read from its file."""
    path = SUITE_DIR / "valid_unseen.jsonl"
    plans = set(UNSEEN_FLOOR_PLANS)
    for line in path.read_text().splitlines()[1:]:
        if line.strip():
            plans.add(json.loads(line)["floor_plan"])
    return frozenset(plans)


def training_floor_plans() -> list[str]:
    """ALFRED's training floor plans without any unseen-suite or test floor plan (the generator's own list)."""
    excluded = unseen_suite_floor_plans()  # the suite's file, checked again: it holds no other floor plan
    return [p for p in splits.training_floor_plans() if p not in excluded]


@dataclass
class Sample:
    """One frame for training or scoring: the full-size frames and where they come from."""

    floor_plan: str
    kind: str  # "explore" | "receptacle" | "expert" | "look"
    frames: Frames
    goal_classes: frozenset[str] = frozenset()  # the classes the episode's task names (objects, receptacles)


def renderer_digest() -> str:
    """A digest of the renderer's source: frames from another renderer are another distribution."""
    from egoagent.sim.render import source_digest

    return source_digest()


def downscale_rgb(rgb: np.ndarray) -> np.ndarray:
    """The network's input: the RGB frame at INPUT_SIZE (area averaging)."""
    return cv2.resize(rgb, (INPUT_SIZE, INPUT_SIZE), interpolation=cv2.INTER_AREA)


def targets(fr: Frames) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb, class map, depth) at INPUT_SIZE: the input and what the network should predict for it."""
    step = fr.rgb.shape[0] // INPUT_SIZE
    labels = class_map(fr.instance, fr.classes)[::step, ::step]
    return downscale_rgb(fr.rgb), labels, fr.depth[::step, ::step].astype(np.float16)


def _horizon(rng: random.Random) -> int:
    return rng.choices(HORIZONS, HORIZON_WEIGHTS)[0]


def goal_classes(task) -> frozenset[str]:  # noqa: ANN001 - a TaskSpec
    """The classes a task names: its targets, the sliced pieces it asks for, the appliances its states need."""
    from egoagent.evaluation.suites import STATE_RECEPTACLES

    p = task.params
    names = {p.object_target, p.parent_target, p.mrecep_target, p.toggle_target, p.object2_target}
    if p.object_sliced and p.object_target:
        names.add(f"{p.object_target}Sliced")
    names |= set(STATE_RECEPTACLES.get(task.task_type, ()))
    return frozenset(n for n in names if n)


def _task(fp: str, rng: random.Random):  # noqa: ANN202 - a TaskSpec or None
    from egoagent.sim.tasks import sample_task, supported_task_types

    types = supported_task_types(fp)
    for _ in range(6):
        try:
            return sample_task(fp, rng.choice(types), rng.randrange(1 << 30))
        except UserError:
            continue
    return None


def episode_samples(fp: str, episode: int, seed: int = 0) -> Iterator[Sample]:
    """The frames of one sampled episode on a floor plan (see the module docstring), deterministic."""
    from egoagent.sim.expert import solve

    rng = random.Random(f"perception/{seed}/{fp}/{episode}")
    task = _task(fp, rng)
    if task is None:
        return
    goal = goal_classes(task)
    noise = rng.choice(NOISE_LEVELS)
    env = HouseholdEnv()
    env.reset(task)
    w = env.world
    assert w is not None
    renderer = Renderer(noise=noise, seed=rng.randrange(1 << 30))
    cells = sorted(w.geo.cells)
    openables = sorted(t.id for t in w.things.values() if t.kind == "receptacle" and t.cls in vocab.OPENABLE)
    # exploring: anywhere reachable, half of the time with some openables standing open
    for k in range(EXPLORE_FRAMES):
        opened = (
            rng.sample(openables, k=min(len(openables), rng.randint(1, 4))) if k % 2 and openables else []
        )
        for tid in opened:
            w.things[tid].is_open = True
        w.version += 1
        c = rng.choice(cells)
        pose = Pose(c[0] * 0.25, c[1] * 0.25, rng.choice((0, 90, 180, 270)), _horizon(rng))
        yield Sample(fp, "explore", renderer.render(w, pose), goal)
        for tid in opened:
            w.things[tid].is_open = False
        w.version += 1
    # at receptacles, from where ALFRED reaches them (open ones open)
    for r in rng.sample(list(w.scene.receptacles), k=min(RECEPTACLE_FRAMES, len(w.scene.receptacles))):
        t = w.things[r.id]
        t.is_open = r.openable and rng.random() < 0.6
        w.version += 1
        hor = max(HORIZON_MIN, min(HORIZON_MAX, r.pose.horizon + rng.choice((-15, 0, 0, 15, 30))))
        yield Sample(
            fp, "receptacle", renderer.render(w, Pose(r.pose.x, r.pose.z, r.pose.rotation, hor)), goal
        )
        t.is_open = False
        w.version += 1
    # the expert's trajectory: what the agent sees while it walks, carries, opens and slices
    plan = solve(task) or []
    env.reset(task)
    w = env.world
    assert w is not None
    keep = set(rng.sample(range(len(plan)), k=min(EXPERT_FRAMES, len(plan))))
    look = set(rng.sample(range(len(plan)), k=min(LOOK_FRAMES, len(plan))))
    for i, action in enumerate(plan):
        env.step(action)
        if i in keep:
            yield Sample(fp, "expert", renderer.render(w), goal)
        if i in look:
            p = w.pose
            pose = Pose(
                p.x, p.z, rng.choice((p.rotation, p.rotation, (p.rotation + 90) % 360)), _horizon(rng)
            )
            yield Sample(fp, "look", renderer.render(w, pose), goal)


def floor_plan_samples(fp: str, episodes: int = EPISODES_PER_PLAN, seed: int = 0) -> Iterator[Sample]:
    for e in range(episodes):
        yield from episode_samples(fp, e, seed)


def build_dataset(out_dir: Path, plans: list[str], episodes: int = EPISODES_PER_PLAN, seed: int = 0) -> dict:
    """Render the training frames of ``plans`` into ``out_dir`` (rgb.npy, label.npy, depth.npy, plan.npy,
    pose.npy: x, z, rotation, horizon; and manifest.json), printing progress per floor plan."""
    out_dir.mkdir(parents=True, exist_ok=True)
    rgbs, labels, depths, owner, poses = [], [], [], [], []
    kinds: dict[str, int] = {}
    t0 = time.perf_counter()
    for n, fp in enumerate(plans, 1):
        for s in floor_plan_samples(fp, episodes, seed):
            rgb, lab, dep = targets(s.frames)
            rgbs.append(rgb)
            labels.append(lab)
            depths.append(dep)
            owner.append(n - 1)
            p = s.frames.pose
            poses.append((p.x, p.z, p.rotation, p.horizon))
            kinds[s.kind] = kinds.get(s.kind, 0) + 1
        el = time.perf_counter() - t0
        eta = el / n * (len(plans) - n)
        print(
            f"[{n}/{len(plans)}] {fp}: {len(rgbs)} frames so far, {el:.0f} s elapsed, ETA {eta:.0f} s",
            flush=True,
        )
    np.save(out_dir / "rgb.npy", np.stack(rgbs))
    np.save(out_dir / "label.npy", np.stack(labels))
    np.save(out_dir / "depth.npy", np.stack(depths))
    np.save(out_dir / "plan.npy", np.array(owner, dtype=np.int16))
    np.save(out_dir / "pose.npy", np.array(poses, dtype=np.float32))
    manifest = {
        "floor_plans": plans,
        "frames": len(rgbs),
        "kinds": kinds,
        "episodes_per_plan": episodes,
        "seed": seed,
        "input_size": INPUT_SIZE,
        "renderer": renderer_digest(),
        "seconds": round(time.perf_counter() - t0, 1),
    }
    (out_dir / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    return manifest


def main(argv: list[str] | None = None) -> int:
    import argparse

    from egoagent.config import REPO_ROOT

    ap = argparse.ArgumentParser(description="render the learned perception's training frames")
    ap.add_argument("--out", type=Path, default=REPO_ROOT / "results" / "perception" / "data")
    ap.add_argument("--episodes", type=int, default=EPISODES_PER_PLAN, help="sampled episodes per floor plan")
    ap.add_argument("--limit", type=int, default=None, help="only the first N training floor plans")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    cv2.setNumThreads(1)
    plans = training_floor_plans()[: args.limit]
    print(f"rendering frames on {len(plans)} training floor plans (none of {', '.join(EVAL_FLOOR_PLANS)})")
    m = build_dataset(args.out, plans, args.episodes, args.seed)
    print(f"{m['frames']} frames ({m['kinds']}) in {m['seconds']} s -> {args.out}")
    return 0


if __name__ == "__main__":
    from egoagent.perception.learned.entry import exit_on_user_error

    raise SystemExit(exit_on_user_error(main))
