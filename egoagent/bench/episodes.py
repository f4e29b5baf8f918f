"""`make bench-episodes`: success rate and episode wall time per planner on fixed sampled tasks.

Two task lists of 10 tasks per ALFRED task type (70), placement seeds fixed, ground-truth goals:

- the development tasks (``bench_tasks``): each on a floor plan of a room that allows the type (kitchens, living
  rooms, bedrooms and bathrooms in turn) over all 120 floor plans. The agent was developed on these: 51 are on the
  network's training floor plans, 3 on development ones, 2 on unseen ones and 14 on ALFRED's test scenes;
- the unseen tasks (``unseen_tasks``): on FloorPlan10, 219, 308 and 424 alone, which nothing was fitted on.

Both planners run the development tasks with the oracle's perception. The frame columns run both lists:
``gt-frames`` (rendered frames and tracked detections, ``agent.perception=gt-frames``) and ``learned`` (the trained
network's class map and depth from RGB alone), with Fast Downward (``--gt-frames-planners``,
``--learned-planners``); the unseen tasks are the headline (``gt-frames``, ``learned``), the development tasks the
columns marked so (``gt-frames_development_tasks``, ``learned_development_tasks``). Each column gives success, p50
and p90 episode wall time, p50 and p90 CPU time (this process and its ended children: not the resident planner
process), the failures by failure mode, and where the time went (``seconds``: planning, the agent, and the
simulator's parts in the frame modes: the world with its renderer, perception, tracking).
"""

from __future__ import annotations

import argparse
import os
import time
from collections import Counter
from typing import Any

from egoagent.bench.common import emit, percentile
from egoagent.catalogue import ALFRED_TASK_TYPES
from egoagent.config import load_config
from egoagent.sim import vocab
from egoagent.sim.api import TaskSpec
from egoagent.sim.scenes import list_scenes
from egoagent.sim.tasks import sample_task

PER_TYPE = 10


def bench_tasks(per_type: int = PER_TYPE) -> list[TaskSpec]:
    """The fixed task list: for each type, floor plans of its allowed rooms taken in a fixed rotation."""
    out: list[TaskSpec] = []
    by_room: dict[str, list[str]] = {}
    for name in list_scenes():
        by_room.setdefault(vocab.room_of(name), []).append(name)
    for t_i, task_type in enumerate(ALFRED_TASK_TYPES):
        rooms = sorted(vocab.GOALS_VALID[task_type])
        k = 0
        while len([x for x in out if x.task_type == task_type]) < per_type:
            room = rooms[k % len(rooms)]
            scenes = by_room[room]
            scene = scenes[(7 * k + 3 * t_i) % len(scenes)]
            k += 1
            try:
                out.append(sample_task(scene, task_type, seed=1000 + k))
            except Exception:  # noqa: BLE001 - a scene without the objects for this type: take the next
                if k > 200:
                    raise
        # keep going
    return out


def unseen_tasks(per_type: int = PER_TYPE) -> list[TaskSpec]:
    """The unseen task list: for each type, the unseen floor plans of its allowed rooms in turn (seeds from 1001)."""
    from egoagent.splits import UNSEEN_FLOOR_PLANS

    out: list[TaskSpec] = []
    for task_type in ALFRED_TASK_TYPES:
        plans = [p for p in UNSEEN_FLOOR_PLANS if vocab.room_of(p) in vocab.GOALS_VALID[task_type]]
        k = n = 0
        while n < per_type:
            plan = plans[k % len(plans)]
            k += 1
            try:
                out.append(sample_task(plan, task_type, seed=1000 + k))
                n += 1
            except Exception:  # noqa: BLE001 - no objects for this type with this seed: take the next
                if k > 400:
                    raise
    return out


def _cpu() -> float:
    """CPU seconds of this process (simulator, rendering, perception, agent) and of its children that have
    ended; the resident planner process runs on and is not counted. On a shared machine the episode's wall time
    also counts other jobs' turns."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def _episode(job: tuple[TaskSpec, list[str]]) -> tuple[float, float, dict[str, Any]]:
    """One episode (in this process or a worker's): its wall time, CPU time and result."""
    from egoagent.agent.episode import run_episode

    task, overrides = job
    cfg = load_config(None, overrides)
    t, c = time.perf_counter(), _cpu()
    doc = run_episode(task, cfg)
    return time.perf_counter() - t, _cpu() - c, doc["result"]


def run(planner: str, tasks: list[TaskSpec], overrides: list[str], workers: int = 1) -> dict[str, Any]:
    """One column: ``tasks`` with ``planner`` and the config ``overrides``, in ``workers`` processes (each
    episode's times are its own process's; with 2 workers on 2 cores they compete with each other less than with
    anything else)."""
    import concurrent.futures as cf

    jobs = [(task, [f"planner.name={planner}", *overrides]) for task in tasks]
    walls, cpus, ok, failed = [], [], 0, []
    modes: Counter[str] = Counter()
    spent: Counter[str] = Counter()  # seconds over the column: planning, agent, and the simulator's parts
    pool = cf.ProcessPoolExecutor(workers) if workers > 1 else None
    done = pool.map(_episode, jobs) if pool is not None else map(_episode, jobs)
    for i, (task, (wall, cpu, r)) in enumerate(zip(tasks, done, strict=True)):
        walls.append(wall)
        cpus.append(cpu)
        spent["planning"] += r["times"]["planning"]
        spent["agent"] += r["times"]["agent"]
        parts = r.get("simulator_parts") or {"world": r["times"]["simulator"]}
        spent.update(parts)
        ok += bool(r["success"])
        if not r["success"]:
            failed.append(f"{task.task_id}: {r['failure_mode']} ({r['reason']})")
            modes[str(r["failure_mode"])] += 1
        print(
            f"  {planner:<14} {i + 1:>2}/{len(tasks)} {task.task_id:<55} "
            f"{'ok ' if r['success'] else 'FAIL'} {walls[-1]:6.2f} s ({cpus[-1]:5.2f} s CPU)  "
            f"{r['path_length']:>4} steps",
            flush=True,
        )
    if pool is not None:
        pool.shutdown()
    for f in failed:
        print(f"    failed: {f}")
    return {
        "success_rate": round(ok / len(tasks), 4),
        "p50_s": round(percentile(walls, 50), 3),
        "p90_s": round(percentile(walls, 90), 3),
        "cpu_p50_s": round(percentile(cpus, 50), 3),
        "cpu_p90_s": round(percentile(cpus, 90), 3),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "episodes": len(tasks),
        "workers": workers,
        "failure_modes": dict(modes.most_common()),
        # where the column's episode time went (world: the simulator with its renderer; perception: the network
        # in the learned mode; tracking: the rest of turning frames into tracks)
        "seconds": {k: round(v, 2) for k, v in spent.items()},
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--per-type", type=int, default=PER_TYPE)
    ap.add_argument("--planners", default="fast-downward,pyperplan")
    ap.add_argument("--set", action="append", default=[], help="config override")
    ap.add_argument(
        "--gt-frames-planners", default="fast-downward", help="planners of the gt-frames column ('' for none)"
    )
    ap.add_argument(
        "--learned-planners", default="fast-downward", help="planners of the learned column ('' for none)"
    )
    ap.add_argument("--workers", type=int, default=1, help="processes per column (1: one after another)")
    ap.add_argument(
        "--frame-tasks",
        default="unseen,development",
        help="task lists of the frame columns: unseen, development or both (comma-separated)",
    )
    ap.add_argument(
        "--name", default="episodes", help="results/bench/<name>.json (for a run of some columns)"
    )
    args = ap.parse_args(argv)
    tasks = bench_tasks(args.per_type)
    print(f"{len(tasks)} tasks: {', '.join(sorted({t.floor_plan for t in tasks}))}")
    figures: dict[str, Any] = {}
    for planner in [p for p in args.planners.split(",") if p]:
        figures[planner] = run(planner, tasks, args.set, args.workers)
        f = figures[planner]
        print(
            f"{planner}: success {f['success_rate']:.1%}, p50 {f['p50_s']} s, p90 {f['p90_s']} s "
            f"(CPU p50 {f['cpu_p50_s']} s)"
        )
    lists = {"unseen": unseen_tasks(args.per_type), "development": tasks}
    chosen = [x for x in args.frame_tasks.split(",") if x]
    if unknown := [x for x in chosen if x not in lists]:
        raise SystemExit(
            f"error: --frame-tasks {','.join(unknown)} is not a task list; use unseen or development"
        )
    if "unseen" in chosen:
        print(
            f"unseen: {len(lists['unseen'])} tasks on {', '.join(sorted({t.floor_plan for t in lists['unseen']}))}"
        )
    for mode, planners in (("gt-frames", args.gt_frames_planners), ("learned", args.learned_planners)):
        for which in chosen:
            key = mode if which == "unseen" else f"{mode}_development_tasks"
            column: dict[str, Any] = {}
            for planner in [p for p in planners.split(",") if p]:
                column[planner] = run(
                    planner, lists[which], [*args.set, f"agent.perception={mode}"], args.workers
                )
                f = column[planner]
                print(
                    f"{key} {planner}: success {f['success_rate']:.1%}, p50 {f['p50_s']} s, p90 {f['p90_s']} s "
                    f"(CPU p50 {f['cpu_p50_s']} s)"
                )
            if column:
                figures[key] = column
    emit(args.name, figures)


if __name__ == "__main__":
    main()
