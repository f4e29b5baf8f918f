"""Reachability audit of the renderer: can every thing a bench task needs be seen, within reach, from somewhere?

Run ``python -m egoagent.bench.render_reach [--per-type N] [--only TASK_ID]``. For each of the bench-episodes tasks
(``bench.episodes.bench_tasks``) and each thing its goal needs (the object, the receptacle it goes to, the movable
receptacle, the lamp, the appliance, and the object inside that appliance, where the agent must take it out again),
this finds the most instance pixels the thing shows from any reachable pose (the floor plan's main component) within
the visibility distance (1.5 m, horizontal, to its drawn centre), any heading and any horizon in ALFRED's range,
with the receptacles it is in opened. A role is met when one instance shows at least ALFRED's 10 pixels (for two
objects, the second best). The tasks with a role under 10 are listed; a frame-based agent cannot solve them.
The last line is JSON, also written to ``results/bench/render_reach.json``.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from egoagent.bench.common import emit
from egoagent.sim import vocab
from egoagent.sim.api import Pose, TaskSpec
from egoagent.sim.camera import CAMERA, CAMERA_HEIGHT
from egoagent.sim.camera_visibility import MIN_PIXELS
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.geometry import HORIZON_MAX, HORIZON_MIN, HORIZON_STEP
from egoagent.sim.render import Renderer
from egoagent.sim.world import HAND, World

APPLIANCE = {
    "pick_heat_then_place_in_recep": "Microwave",
    "pick_cool_then_place_in_recep": "Fridge",
    "pick_clean_then_place_in_recep": "SinkBasin",
}
HEADINGS = (0, 90, 180, 270)
HORIZONS = tuple(range(HORIZON_MIN, HORIZON_MAX + 1, HORIZON_STEP))


@dataclass
class Role:
    """One thing a task needs: a name, its candidate instances (simulator ids), how many of them are needed, and
    the best pixel count of each candidate."""

    name: str
    ids: list[str]
    need: int = 1
    best: dict[str, int] | None = None

    def score(self) -> int:
        """The pixel count of the ``need``-th best instance (0 when there are fewer)."""
        counts = sorted((self.best or {}).values(), reverse=True)
        return counts[self.need - 1] if len(counts) >= self.need else 0


def _of_class(world: World, classes: Iterable[str], kind: str | None = None) -> list[str]:
    cs = set(classes)
    return sorted(t.id for t in world.things.values() if t.cls in cs and (kind is None or t.kind == kind))


def roles(task: TaskSpec, world: World) -> list[Role]:
    """The things ``task``'s goal needs, found in ``world`` (its initial state)."""
    p = task.params
    out: list[Role] = []
    obj = p.object_target
    if obj:
        out.append(
            Role(obj, _of_class(world, [obj], "object"), 2 if task.task_type.startswith("pick_two") else 1)
        )
    if p.object_sliced:
        out.append(Role("knife", _of_class(world, vocab.SLICERS, "object")))
    if p.mrecep_target:
        out.append(Role(p.mrecep_target, _of_class(world, [p.mrecep_target], "object")))
    if p.parent_target:
        out.append(Role(p.parent_target, _of_class(world, [p.parent_target])))
    if p.toggle_target:
        out.append(Role(p.toggle_target, _of_class(world, [p.toggle_target])))
    app = APPLIANCE.get(task.task_type)
    if app:
        out.append(Role(app, _of_class(world, [app], "receptacle")))
    return [r for r in out if r.ids]


def _sees(pose: Pose, centre: np.ndarray, half: float) -> bool:
    """``_in_view`` of a thing's box centre and half size."""
    return _in_view(float(centre[0]), float(centre[1]), float(centre[2]), pose, half)


def _in_view(cx: float, cy: float, cz: float, pose: Pose, half: float) -> bool:
    """A cheap test that a sphere of radius ``half`` at (cx, cy, cz) can be in the view from ``pose``."""
    th, hz = math.radians(pose.rotation), math.radians(pose.horizon)
    dx, dy, dz = cx - pose.x, cy - CAMERA_HEIGHT, cz - pose.z
    fwd = dx * math.sin(th) + dz * math.cos(th)
    side = dx * math.cos(th) - dz * math.sin(th)
    depth = fwd * math.cos(hz) - dy * math.sin(hz)
    up = dy * math.cos(hz) + fwd * math.sin(hz)
    t = (CAMERA.width / 2) / CAMERA.focal + 0.05
    if depth < -half:
        return False
    lim = t * max(depth, 0.0) + half * 1.5
    return abs(side) <= lim and abs(up) <= lim


def best_pixels(world: World, renderer: Renderer, tids: list[str], reach: float) -> dict[str, int]:
    """For each of ``tids``: the most instance pixels from a reachable pose within ``reach`` of its drawn centre."""
    model = renderer.model(world)
    cells = sorted(world.geo.main)
    out = {t: 0 for t in tids}
    centres = {}
    for t in tids:
        box = model.boxes.get(t)
        if box is None:
            continue
        centres[t] = ((box[0] + box[1]) / 2, float(np.max(box[1] - box[0])) / 2)
    if not centres:
        return out
    ids = {model.ids[t]: t for t in centres}
    for gx, gz in cells:
        x, z = gx * 0.25, gz * 0.25
        near = [t for t, (c, _) in centres.items() if math.hypot(c[0] - x, c[2] - z) <= reach]
        if not near:
            continue
        for rot in HEADINGS:
            for hor in HORIZONS:
                pose = Pose(x, z, rot, hor)
                if not any(_sees(pose, *centres[t]) for t in near):
                    continue
                fr = renderer.render(world, pose)
                counts = np.bincount(fr.instance.ravel())
                for i, t in ids.items():
                    if t in near and i < len(counts) and counts[i] > out[t]:
                        out[t] = int(counts[i])
    return out


def _open_ancestors(world: World, tid: str) -> None:
    for a in world.ancestors(tid):
        th = world.things[a]
        if th.kind == "receptacle" and th.cls in vocab.OPENABLE:
            th.is_open = True
    world.version += 1


def _closed(world: World, opened: dict[str, bool]) -> None:
    for rid, was in opened.items():
        world.things[rid].is_open = was
    world.version += 1


def audit_task(task: TaskSpec, env: HouseholdEnv | None = None) -> list[Role]:
    """The roles of ``task`` with their best pixel counts (see the module docstring)."""
    env = env or HouseholdEnv()
    env.reset(task)
    world = env.world
    assert world is not None
    if world.held is not None:  # the audit looks at things where they lie
        world.held = None
    renderer = Renderer()
    reach = world.geo.visibility
    initial = {t.id: t.is_open for t in world.things.values() if t.kind == "receptacle"}
    out = roles(task, world)
    for role in out:
        role.best = {}
        free = [t for t in role.ids if not world.enclosed(t) and world.anchor(t) != HAND]
        if free:
            role.best.update(best_pixels(world, renderer, free, reach))
        for t in role.ids:
            if t in free or world.anchor(t) == HAND:
                continue
            _open_ancestors(world, t)
            role.best.update(best_pixels(world, renderer, [t], reach))
            _closed(world, initial)
    app = APPLIANCE.get(task.task_type)
    obj = task.params.object_target
    if app and obj:  # the object inside the appliance (opened), where the agent takes it out again
        cls = vocab.piece_of(obj) if task.params.object_sliced else obj
        inside = Role(f"{cls} in {app}", [])
        inside.best = {}
        mover = next((t for t in sorted(world.things) if world.things[t].cls == obj), None)
        for rid in _of_class(world, [app], "receptacle"):
            if mover is None:
                break
            parent = world.things[mover].parent
            world._move(mover, rid)
            world.things[mover].cls = cls
            world.things[rid].is_open = True
            world.version += 1
            got = best_pixels(world, renderer, [mover], reach)[mover]
            inside.ids.append(f"{mover}@{rid}")
            inside.best[f"{mover}@{rid}"] = got
            world.things[mover].cls = obj
            world._move(mover, parent)
            _closed(world, initial)
        if inside.ids:
            out.append(inside)
    return out


def main(argv: list[str] | None = None) -> None:
    from egoagent.bench.episodes import PER_TYPE, bench_tasks

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--per-type", type=int, default=PER_TYPE)
    ap.add_argument("--only", default="", help="comma-separated task ids")
    args = ap.parse_args(argv)
    tasks = bench_tasks(args.per_type)
    if args.only:
        want = set(args.only.split(","))
        tasks = [t for t in tasks if t.task_id in want]
    env = HouseholdEnv()
    short: list[dict[str, object]] = []
    for i, task in enumerate(tasks):
        rs = audit_task(task, env)
        low = [r for r in rs if r.score() < MIN_PIXELS]
        line = ", ".join(f"{r.name} {r.score()}" for r in rs)
        print(f"{i + 1:>2}/{len(tasks)} {task.task_id:<55} {'LOW ' if low else 'ok  '} {line}", flush=True)
        if low:
            short.append({"task": task.task_id, "roles": {r.name: r.score() for r in low}})
    print(f"{len(short)} of {len(tasks)} tasks have a needed thing under {MIN_PIXELS} pixels within reach")
    for s in short:
        print(f"  {s['task']}: {s['roles']}")
    emit("render_reach", {"tasks": len(tasks), "under_min_pixels": len(short), "short": short})


if __name__ == "__main__":
    main()
