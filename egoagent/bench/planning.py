"""Planning benchmark: goal and exploration problems from real floor plans at several stages of exploration.

For each floor plan and stage (a growing fraction of its receptacles known, objects of the scene's classes placed in
compatible known receptacles, frontier poses as unvisited anchors), one goal problem (an ALFRED task goal valid for
the room) and one exploration problem (Algorithm 1). Each planner solves every problem through ``plan``; the naive
path (tarski's PDDL text -> UP PDDLReader -> OneshotPlanner) runs on a subset, each call in a child process under a
time cap. Prints per planner p50/p90 seconds and the overhead ratio (our wall / the planner's own time). Last, what
abstract navigation buys: the goal problems at half the receptacles known, with every pose of the floor plan as a
location against the key locations only, with and without relevance pruning (Fast Downward).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import random
import statistics
import time
from typing import Any

from egoagent.bench.common import emit, percentile
from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.domains.alfred.problem import object_predicates
from egoagent.goals import type_constant
from egoagent.planning.api import ExploreSpec, ProblemSpec
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import DEFAULT_DOMAIN, plan
from egoagent.sim import vocab
from egoagent.sim.scenes import load_scene

SCENES = (
    "FloorPlan1",
    "FloorPlan5",
    "FloorPlan12",
    "FloorPlan20",
    "FloorPlan203",
    "FloorPlan305",
    "FloorPlan402",
)
STAGES = (0.25, 0.5, 0.75, 1.0)
MAX_OBJECTS = 40
FRONTIERS = 4


def _name(cls: str, i: int) -> str:
    return f"{cls.lower()}_{i}"


def build_problem(scene_name: str, stage: float, seed: int = 0) -> tuple[ProblemSpec, ProblemSpec]:
    """(goal problem, exploration problem) for a floor plan with ``stage`` of its receptacles known."""
    scene = load_scene(scene_name)
    rnd = random.Random(f"{scene_name}:{stage}:{seed}")
    recs = list(scene.receptacles)
    rnd.shuffle(recs)
    known = recs[: max(1, round(stage * len(recs)))]
    objects: dict[str, str] = {}
    init: set[tuple[str, ...]] = set()
    poses: dict[Any, str] = {}
    for r in known:
        poses.setdefault((r.pose.x, r.pose.z, r.pose.rotation), f"loc_{len(poses)}")
    frontier = [p for p in scene.reachable if all((p[0], p[1]) != (k[0], k[1]) for k in poses)]
    rnd.shuffle(frontier)
    anchors = [f"loc_{len(poses) + i}" for i in range(min(FRONTIERS, len(frontier)))] if stage < 1 else []
    for loc in [*poses.values(), *anchors]:
        objects[loc] = "location"
    init.add(("atLocation", "loc_0"))
    rec_names: list[tuple[str, str, str]] = []
    for i, r in enumerate(known):
        rn = _name(r.cls, i)
        loc = poses[(r.pose.x, r.pose.z, r.pose.rotation)]
        objects[rn] = "receptacle"
        rec_names.append((rn, r.cls, loc))
        init |= {("receptacleAtLocation", rn, loc), ("receptacleType", rn, type_constant(r.cls))}
        if r.openable:
            init.add(("openable", rn))
        for cls, pred in (("Microwave", "heater"), ("Fridge", "cooler"), ("SinkBasin", "cleaner")):
            if r.cls == cls:
                init.add((pred, rn))
    classes = sorted(c for c in scene.object_classes if c in vocab.PICKUPABLE or c in vocab.LAMPS)
    placed: list[tuple[str, str]] = []
    for i in range(MAX_OBJECTS):
        cls = classes[i % len(classes)] if i < len(classes) else rnd.choice(classes)
        holders = [x for x in rec_names if vocab.accepts(x[1], cls)]
        if not holders and cls not in vocab.LAMPS:
            continue
        if rnd.random() > stage + 0.2:
            continue  # not seen yet
        on = _name(cls, 100 + i)
        objects[on] = "obj"
        placed.append((on, cls))
        init.add(("objectType", on, type_constant(cls)))
        if holders:
            rn, _, loc = rnd.choice(holders)
            init |= {("inReceptacle", on, rn), ("isInReceptacle", on), ("objectAtLocation", on, loc)}
        else:
            init.add(("objectAtLocation", on, rnd.choice(list(poses.values()))))
        init.update((pred, on) for pred in object_predicates(cls, vocab.properties(cls)))
    for on, cls in placed:
        for rn, rcls, _ in rec_names:
            if vocab.accepts(rcls, cls):
                init.add(("canContain", rn, on))
        for mn, mcls in placed:
            if mcls in vocab.MOVABLE_RECEPTACLES and vocab.accepts(mcls, cls) and mn != on:
                init.add(("canContainObject", mn, on))
    goal = _goal(scene.room, [c for _, c in placed], [c for _, c, _ in rec_names], rnd)
    for t in {type_constant(c) for c in [*classes, *{x[1] for x in rec_names}]} | set(_constants(goal)):
        objects[t] = "itemtype"
    name = f"{scene_name.lower()}-s{int(stage * 100)}"
    goal_spec = ProblemSpec(name, dict(objects), set(init), goal)
    closed = [rn for rn, cls, _ in rec_names if cls in vocab.OPENABLE][:2]
    ex = ExploreSpec(tuple(anchors + closed) or ("loc_0",), {"move": "?to", "openObject": "?r"})
    explore_spec = ProblemSpec(name + "-explore", dict(objects), set(init), "(and)", ex)
    return goal_spec, explore_spec


def _constants(goal: str) -> list[str]:
    return [t.strip(")") for t in goal.split() if not t.startswith("(") and t.strip(")").endswith("Type")]


def _goal(room: str, objs: list[str], recs: list[str], rnd: random.Random) -> str:
    """An ALFRED goal valid for the room over classes the scene has (not necessarily all seen yet)."""
    types = [t for t, rooms in vocab.GOALS_VALID.items() if room in rooms]
    rnd.shuffle(types)
    for t in types:
        cands = [
            (o, r)
            for o in sorted(set(objs))
            for r in sorted(set(recs))
            if vocab.accepts(r, o) and o in vocab.PICKUPABLE and _fits(t, o, recs)
        ]
        if not cands:
            continue
        o, r = rnd.choice(cands)
        if t == "look_at_obj_in_light":
            lamps = [c for c in objs if c in vocab.LAMPS]
            if not lamps:
                continue
            return alfred_goal(t, TaskParams(object_target=o, toggle_target=lamps[0])).to_pddl()
        if t == "pick_and_place_with_movable_recep":
            ms = [
                m
                for m in set(objs)
                if m in vocab.MOVABLE_RECEPTACLES and vocab.accepts(m, o) and vocab.accepts(r, m)
            ]
            if not ms:
                continue
            return alfred_goal(
                t, TaskParams(object_target=o, mrecep_target=sorted(ms)[0], parent_target=r)
            ).to_pddl()
        return alfred_goal(t, TaskParams(object_target=o, parent_target=r)).to_pddl()
    o = sorted(set(objs))[0]
    return alfred_goal("pick_and_place_simple", TaskParams(o, sorted(set(recs))[0])).to_pddl()


def _fits(task: str, o: str, recs: list[str]) -> bool:
    if "heat" in task and (o not in vocab.HEATABLE or "Microwave" not in recs):
        return False
    if "cool" in task and (o not in vocab.COOLABLE or "Fridge" not in recs):
        return False
    return not ("clean" in task and (o not in vocab.CLEANABLE or "SinkBasin" not in recs))


def suite() -> list[ProblemSpec]:
    out: list[ProblemSpec] = []
    for s in SCENES:
        for st in STAGES:
            g, e = build_problem(s, st)
            out += [g, e]
    return out


HEADINGS = 4  # a pose is a reachable grid position with one of four headings


def with_every_pose(spec: ProblemSpec, scene_name: str) -> ProblemSpec:
    """``spec`` with a location for every pose of the floor plan, not only the key ones (no facts at the others).

    What an agent without abstract navigation would plan over: objects and receptacles stay at their
    interaction poses, and every other pose of the grid is a location the agent may move to.
    """
    scene = load_scene(scene_name)
    keys = [o for o, t in spec.objects.items() if t == "location"]
    extra = max(0, len(scene.reachable) * HEADINGS - len(keys))
    objects = {**spec.objects, **{f"pose_{i}": "location" for i in range(extra)}}
    return ProblemSpec(spec.name + "-poses", objects, set(spec.init), spec.goal, spec.explore)


def navigation_suite() -> list[ProblemSpec]:
    """The goal problems at half the receptacles known, one per floor plan, with every pose as a location."""
    return [with_every_pose(build_problem(s, 0.5)[0], s) for s in SCENES]


def _naive_child(q: Any, spec: ProblemSpec, engine: str) -> None:
    from egoagent.planning.explore import explore_problem
    from egoagent.planning.pddl import load_domain
    from egoagent.planning.up_path import solve_with_up
    from egoagent.planning.write import write_pddl

    dom = load_domain(DEFAULT_DOMAIN)
    t0 = time.perf_counter()
    d, task = dom, spec
    if spec.explore is not None:
        d, task, _ = explore_problem(dom, spec)
    dt, pt = write_pddl(d, task.name, task.objects, task.init, task.goal)
    try:
        res, _, _ = solve_with_up(dt, pt, engine, None)
        q.put((time.perf_counter() - t0, res.status.name))
    except Exception as e:  # noqa: BLE001 - reported as an outcome
        q.put((time.perf_counter() - t0, f"error: {type(e).__name__}"))


def naive_time(spec: ProblemSpec, engine: str, cap: float) -> tuple[float, str]:
    """Seconds of UP's own path on ``spec`` (``cap`` and "capped" if it did not finish in time)."""
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_naive_child, args=(q, spec, engine))
    t0 = time.perf_counter()
    p.start()
    p.join(cap)
    if p.is_alive():
        p.kill()
        p.join()
        return cap, "capped"
    try:
        return q.get(timeout=1)
    except Exception:  # noqa: BLE001 - the child died
        return time.perf_counter() - t0, "crashed"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--planners", default="fast-downward,pyperplan")
    ap.add_argument("--naive-n", type=int, default=6, help="problems of the suite timed on the naive path")
    ap.add_argument("--naive-cap", type=float, default=30.0, help="seconds before a naive call is cut off")
    ap.add_argument("--unpruned-timeout", type=float, default=20.0, help="per-call limit without pruning")
    ap.add_argument("--limit", type=int, default=0, help="use only the first N problems (0: all)")
    ap.add_argument(
        "--poses-timeout", type=float, default=20.0, help="per-call limit with every pose a location"
    )
    args = ap.parse_args(argv)
    problems = suite()
    if args.limit:
        problems = problems[: args.limit]
    print(
        f"{len(problems)} problems from {len(SCENES)} floor plans x {len(STAGES)} stages (goal + exploration)"
    )
    figures: dict[str, Any] = {"problems": len(problems), "planners": {}, "unpruned": {}, "naive": {}}
    step = max(1, len(problems) // max(1, args.naive_n))
    subset = list(range(0, len(problems), step))[: args.naive_n]
    walls: dict[tuple[str, bool], list[float]] = {}
    for name in args.planners.split(","):
        for pruned in (True, False):
            limit = 60.0 if pruned else args.unpruned_timeout
            cfg = PlannerConfig(name=name, timeout_s=limit, validate_plans=True, save_pddl_dir=None)
            ws, ratios, statuses = [], [], []
            for spec in problems:
                call = plan(spec, cfg, prune=pruned)
                statuses.append(call.status)
                ws.append(call.times["total"])
                if call.planner_time:
                    ratios.append(call.times["total"] / call.planner_time)
            walls[(name, pruned)] = ws
            f = {
                "p50_s": round(percentile(ws, 50), 4),
                "p90_s": round(percentile(ws, 90), 4),
                "overhead_ratio_p50": round(statistics.median(ratios), 4) if ratios else None,
                "solved": statuses.count("solved"),
                "unsolvable": statuses.count("unsolvable"),
                "timeout": statuses.count("timeout"),
                "calls": len(problems),
            }
            figures["planners" if pruned else "unpruned"][name] = f
            label = name + ("" if pruned else " (no pruning)")
            print(
                f"{label:28s} p50 {f['p50_s']:.3f}s p90 {f['p90_s']:.3f}s overhead x{f['overhead_ratio_p50']} "
                f"solved {f['solved']} unsolvable {f['unsolvable']} timeout {f['timeout']} of {len(problems)}"
            )
    for name in args.planners.split(","):
        times, outcomes = [], []
        for i in subset:
            t, st = naive_time(problems[i], name, args.naive_cap)
            times.append(t)
            outcomes.append(st)
        p50 = percentile(times, 50)
        ours = percentile([walls[(name, True)][i] for i in subset], 50)
        ours_np = percentile([walls[(name, False)][i] for i in subset], 50)
        figures["naive"][name] = {
            "p50_s": round(p50, 4),
            "calls": len(subset),
            "capped": outcomes.count("capped"),
            "errors": sum(1 for o in outcomes if o.startswith("error") or o == "crashed"),
            "cap_s": args.naive_cap,
            "ours_p50_s_same_problems": round(ours, 4),
            "speedup_p50": round(p50 / ours, 1) if ours else None,
            "speedup_p50_unpruned": round(p50 / ours_np, 1) if ours_np else None,
        }
        n = figures["naive"][name]
        print(
            f"naive {name:14s} p50 {p50:.3f}s on {len(subset)} of the problems (cap {args.naive_cap}s, "
            f"{n['capped']} capped, a capped call counts as the cap): ours x{n['speedup_p50']} faster "
            f"(x{n['speedup_p50_unpruned']} without pruning)"
        )
    figures["navigation"] = navigation(args.poses_timeout)
    emit("planning", figures)
    return 0


def navigation(limit: float) -> dict[str, Any]:
    """What abstract navigation buys: Fast Downward on key locations against every pose, with and without pruning.

    A call cut off at ``limit`` counts as ``limit`` seconds.
    """
    cfg = PlannerConfig(name="fast-downward", timeout_s=limit, validate_plans=True, save_pddl_dir=None)
    key = [build_problem(s, 0.5)[0] for s in SCENES]
    out: dict[str, Any] = {"problems": len(key), "cap_s": limit}
    for label, specs in (("key locations", key), ("every pose", navigation_suite())):
        locations = [float(sum(1 for t in sp.objects.values() if t == "location")) for sp in specs]
        for pruned in (False, True):
            calls = [plan(sp, cfg, prune=pruned) for sp in specs]
            ws = [limit if c.status == "timeout" else c.times["total"] for c in calls]
            name = f"{label}{'' if pruned else ' (no pruning)'}"
            out[name] = {
                "p50_s": round(percentile(ws, 50), 4),
                "p90_s": round(percentile(ws, 90), 4),
                "timeout": sum(c.status == "timeout" for c in calls),
                "solved": sum(c.status == "solved" for c in calls),
                "locations_p50": int(percentile(locations, 50)),
            }
            f = out[name]
            print(
                f"navigation {name:28s} p50 {f['p50_s']:.3f}s p90 {f['p90_s']:.3f}s solved {f['solved']} "
                f"timeout {f['timeout']} of {len(specs)} (median {f['locations_p50']} locations; cap {limit}s)",
                flush=True,
            )
    return out


if __name__ == "__main__":
    raise SystemExit(main())
