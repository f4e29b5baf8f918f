"""Evaluation suites and external task lists: deterministic, versioned episode lists built from the simulator.

Suites (files under ``egoagent/data/suites/``, generated once by ``egoagent suites generate`` and committed):
``valid_seen`` (ALFRED's 251 validation-seen tasks but its malformed records, one episode per human description,
on ALFRED's training floor plans, or another floor plan where none of them holds a task's classes), ``valid_unseen`` (821 generated episodes on ALFRED's unseen
validation floor plans 10, 219, 308 and 424, in ALFRED's task-type mix, with template descriptions), ``new_tasks``
(the paper's 5 new task types, 20 each, on training floor plans), ``smoke`` (2 per ALFRED type) and ``universal``
(goals over every object of a class, issue 28: the catalogue's 8 universal task types, 18 each, on the training
floor plans of every room type that are neither unseen nor development ones, with descriptions written by
``egoagent.language.universal.describe``). ``ablation`` is the first 20 episodes of each ALFRED type of
``valid_unseen``.

An external task list (``--tasks FILE.jsonl``) holds ALFRED tasks one a line (``task_id``, ``task_type``,
``pddl_params``, ``descriptions``, optional ``floor_plan``); each task is placed on its floor plan or on one chosen
deterministically from its ``task_id`` among the floor plans that can hold it, and run once per description.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from egoagent import splits
from egoagent.catalogue import (
    ALFRED_TASK_TYPES,
    APPLIANCE,
    NEW_TASK_TYPES,
    STATE_CONDITIONS,
    UNIVERSAL_TASK_TYPES,
    TaskParams,
    alfred_goal,
)
from egoagent.errors import UserError
from egoagent.evaluation.episodes import EpisodeSpec, read_jsonl, write_jsonl
from egoagent.evaluation.templates import describe
from egoagent.sim.api import TaskSpec

SUITE_DIR = Path(__file__).resolve().parent.parent / "data" / "suites"
SUITE_VERSION = 2  # 2: valid_seen stages every task but the malformed records (egoagent.sim.furnish)
SUITES = ("valid_seen", "valid_unseen", "new_tasks", "smoke", "universal")
UNIVERSAL_PER_TYPE = 18  # episodes per universal task type (8 types: 144 episodes)
DERIVED = {"ablation": ("valid_unseen", 20)}  # name -> (suite, episodes per ALFRED task type)
UNSEEN_FLOOR_PLANS = splits.UNSEEN_FLOOR_PLANS  # the one split of the floor plans: egoagent.splits
# ALFRED's task-type mix: episodes per type of its validation-seen split (820 descriptions); the unseen suite uses
# the same mix, its one extra episode going to the most common type.
ALFRED_MIX = {
    "pick_and_place_simple": 143,
    "pick_cool_then_place_in_recep": 126,
    "pick_two_obj_and_place": 124,
    "pick_and_place_with_movable_recep": 115,
    "pick_clean_then_place_in_recep": 112,
    "pick_heat_then_place_in_recep": 107,
    "look_at_obj_in_light": 94,
}
STATE_RECEPTACLES = {t: tuple(APPLIANCE[c] for c in cs) for t, cs in STATE_CONDITIONS.items()}


def seen_floor_plans() -> list[str]:
    """ALFRED's training floor plans (its seen environments), without the unseen validation ones."""
    from egoagent.sim import vocab

    return [f"FloorPlan{n}" for n in vocab.TRAIN_SCENES if f"FloorPlan{n}" not in UNSEEN_FLOOR_PLANS]


def _digest(text: str) -> int:
    return int(hashlib.sha256(text.encode()).hexdigest()[:12], 16)


def floor_plan_name(value: str | int) -> str:
    text = str(value)
    return f"FloorPlan{text}" if text.isdigit() else text


def parse_floor_plans(text: str | None) -> list[str] | None:
    """``10,219,308,424`` -> ``["FloorPlan10", ...]`` (each checked)."""
    if not text:
        return None
    from egoagent.sim.scenes import load_scene

    names = [floor_plan_name(t.strip()) for t in text.split(",") if t.strip()]
    for n in names:
        load_scene(n)  # raises UserError for an unknown floor plan
    return names


def fits(floor_plan: str, task_type: str, p: TaskParams, placed: bool = True) -> bool:
    """Whether the floor plan's room suits the task type and it holds every class the task needs (``placed``: counting
    the receptacles ``egoagent.sim.furnish`` placed, not only those ALFRED's data positions)."""
    from egoagent.sim import vocab
    from egoagent.sim.scenes import load_scene

    scene = load_scene(floor_plan)
    if scene.room not in vocab.ALL_GOALS_VALID.get(task_type, frozenset()):
        return False
    if p.mrecep_target in vocab.STATIC_RECEPTACLES and p.parent_target in vocab.MOVABLE_RECEPTACLES:
        p = TaskParams(**{**p.__dict__, "mrecep_target": p.parent_target, "parent_target": p.mrecep_target})
    objects = {c for c in (p.object_target, p.mrecep_target, p.toggle_target, p.object2_target) if c}
    receptacles = {c for c in (p.parent_target,) if c} | set(STATE_RECEPTACLES.get(task_type, ()))
    if task_type == "pick_and_place_in_drawer":
        receptacles.add(p.parent_target or "Drawer")
    have = {r.cls for r in scene.receptacles if placed or r.id not in scene.placed}
    if not objects <= scene.object_classes or not receptacles <= have:
        return False
    return not p.object_sliced or bool(scene.object_classes & vocab.SLICERS)


def instantiate(spec: EpisodeSpec) -> TaskSpec:
    """The simulator's task for an episode (placement replayed from floor plan, parameters and seed)."""
    from egoagent.sim.tasks import task_from_params

    task = task_from_params(spec.floor_plan, spec.task_type, spec.params, spec.seed, task_id=spec.task_id)
    update: dict[str, Any] = {"description": spec.description}
    if spec.start_pose is not None and tuple(spec.start_pose) != tuple(task.start_pose):
        # the suite's start pose is authoritative; re-measure the expert from it
        from egoagent.sim.expert import solve

        plan = solve(task.model_copy(update={"start_pose": spec.start_pose}))
        if plan is not None:
            update |= {"start_pose": spec.start_pose, "expert_path_length": len(plan)}
    return task.model_copy(update=update)


def _spec(task: TaskSpec, episode_id: str, description: str, task_id: str | None = None) -> EpisodeSpec:
    return EpisodeSpec(
        episode_id=episode_id,
        task_id=task_id or task.task_id,
        task_type=task.task_type,
        floor_plan=task.floor_plan,
        seed=task.seed,
        params=task.params,
        description=description,
        start_pose=task.start_pose,
    )


# -- generated suites ------------------------------------------------------------------------------------------
def _sampled(suite: str, plan: Iterable[tuple[str, list[str], int]]) -> list[EpisodeSpec]:
    """Episodes sampled by the simulator: for each (task type, floor plans, count), round-robin over the plans."""
    from egoagent.sim.tasks import sample_task

    out: list[EpisodeSpec] = []
    for task_type, plans, count in plan:
        made, seed, misses = 0, 0, 0
        while made < count:
            fp = plans[(made + misses) % len(plans)]
            seed += 1
            try:
                task = sample_task(fp, task_type, _digest(f"{suite}/{task_type}/{fp}/{seed}") % (1 << 30))
            except UserError:
                misses += 1
                if misses > 50 * count:
                    raise UserError(f"cannot sample {task_type} tasks on {', '.join(plans)}") from None
                continue
            n = len(out)
            out.append(_spec(task, f"{suite}/{n}", describe(task_type, _params(task), n), f"{suite}-{n}"))
            made += 1
    return out


def _universal(suite: str) -> list[EpisodeSpec]:
    """The universal suite: for each universal task type, ``UNIVERSAL_PER_TYPE`` tasks sampled round-robin over the
    room types (then floor plans) that can hold it, each with a description the parser reads back."""
    import random

    from egoagent.language.universal import describe as describe_universal
    from egoagent.sim import vocab
    from egoagent.sim.scenes import load_scene
    from egoagent.sim.tasks import sample_task, supports

    out: list[EpisodeSpec] = []
    plans = splits.network_floor_plans()  # training floor plans, neither unseen nor development ones
    for task_type in UNIVERSAL_TASK_TYPES:
        by_room: dict[str, list[str]] = {}
        for fp in _shuffled(suite, task_type, [p for p in plans if supports(p, task_type)]):
            by_room.setdefault(load_scene(fp).room, []).append(fp)
        rooms = [r for r in vocab.ROOM_TYPES if r in by_room]
        order = [
            by_room[r][i]
            for i in range(max(len(v) for v in by_room.values()))
            for r in rooms
            if i < len(by_room[r])
        ]
        made, attempt = 0, 0
        while made < UNIVERSAL_PER_TYPE:
            if attempt > 20 * UNIVERSAL_PER_TYPE:
                raise UserError(f"cannot sample {task_type} tasks on the training floor plans")
            fp = order[attempt % len(order)]
            attempt += 1
            seed = _digest(f"{suite}/{task_type}/{fp}/{attempt}") % (1 << 30)
            try:
                task = sample_task(fp, task_type, seed)
                text = describe_universal(task_type, task.params, random.Random(seed))
            except UserError:
                continue
            n = len(out)
            out.append(_spec(task, f"{suite}/{n}", text, f"{suite}-{n}"))
            made += 1
    return out


def _params(task: TaskSpec) -> TaskParams:
    return task.params


def _shuffled(suite: str, task_type: str, plans: list[str]) -> list[str]:
    return sorted(plans, key=lambda fp: _digest(f"{suite}/{task_type}/{fp}"))


def _plans_for(task_type: str, plans: list[str]) -> list[str]:
    from egoagent.sim import vocab
    from egoagent.sim.scenes import load_scene

    return [p for p in plans if load_scene(p).room in vocab.ALL_GOALS_VALID[task_type]]


def generate_suite(
    name: str, shared_valid_seen: Path | None = None
) -> tuple[dict[str, Any], list[EpisodeSpec]]:
    """Build a suite from scratch (deterministic): its header and episodes."""
    seen = seen_floor_plans()
    header: dict[str, Any] = {"suite": name, "version": SUITE_VERSION}
    if name == "smoke":
        eps = _sampled(name, [(t, _shuffled(name, t, _plans_for(t, seen)), 2) for t in ALFRED_TASK_TYPES])
    elif name == "new_tasks":
        eps = _sampled(name, [(t, _shuffled(name, t, _plans_for(t, seen)), 20) for t in NEW_TASK_TYPES])
    elif name == "valid_unseen":
        eps = _sampled(name, [(t, _plans_for(t, list(UNSEEN_FLOOR_PLANS)), n) for t, n in ALFRED_MIX.items()])
    elif name == "universal":
        eps = _universal(name)
        header["floor_plans"] = (
            "training floor plans without the unseen and the development ones (egoagent.splits)"
        )
    elif name == "valid_seen":
        if shared_valid_seen is None or not shared_valid_seen.exists():
            raise UserError(
                "valid_seen is built from ALFRED's validation-seen task list",
                "pass its path (../shared/data/alfred_language/valid_seen.jsonl)",
            )
        eps, skipped = load_task_list(shared_valid_seen, seen, suite="valid_seen")
        header["source"] = (
            "ALFRED valid_seen tasks and descriptions via the 'Revisiting ALFRED' command set "
            "(MIT License, (c) 2025 Minsu Jang; ALFRED: MIT License, Shridhar et al.)"
        )
        header["skipped_tasks"] = skipped
    else:
        raise UserError(f"unknown suite {name!r}", f"choose one of {', '.join(SUITES)}")
    header["episodes"] = len(eps)
    return header, eps


def write_suites(
    names: Iterable[str], shared_valid_seen: Path | None = None, out_dir: Path = SUITE_DIR
) -> dict[str, int]:
    sizes = {}
    for name in names:
        header, eps = generate_suite(name, shared_valid_seen)
        write_jsonl(out_dir / f"{name}.jsonl", eps, header)
        sizes[name] = len(eps)
    return sizes


def load_suite(name: str) -> list[EpisodeSpec]:
    """The episodes of a suite (or of the derived ``ablation`` subset)."""
    if name in DERIVED:
        base, per_type = DERIVED[name]
        counts: dict[str, int] = {}
        out = []
        for e in load_suite(base):
            if counts.get(e.task_type, 0) < per_type:
                counts[e.task_type] = counts.get(e.task_type, 0) + 1
                out.append(e)
        return out
    path = SUITE_DIR / f"{name}.jsonl"
    if name not in SUITES or not path.exists():
        known = ", ".join([*SUITES, *DERIVED])
        raise UserError(
            f"unknown suite {name!r}", f"choose one of {known}, or give a task list with --tasks FILE"
        )
    return read_jsonl(path)[1]


def suite_episode(ref: str) -> EpisodeSpec:
    """``smoke/3`` -> that episode (what ``egoagent run --task smoke/3`` names)."""
    name, _, idx = ref.partition("/")
    eps = load_suite(name)
    if not idx.isdigit() or int(idx) >= len(eps):
        raise UserError(f"suite {name} has no episode {idx!r}", f"use {name}/0 to {name}/{len(eps) - 1}")
    return eps[int(idx)]


def get_task(name: str, index: int) -> TaskSpec:
    """The simulator task of episode ``index`` of a suite (``egoagent run --task smoke/3``)."""
    return instantiate(suite_episode(f"{name}/{index}"))


# -- external task lists ---------------------------------------------------------------------------------------
def _read_tasks(path: Path) -> list[dict[str, Any]]:
    if not path.exists():
        raise UserError(f"task list {path} does not exist", "give a JSON-lines file, one ALFRED task a line")
    rows = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            raise UserError(f"{path}:{n} is not JSON", "write one JSON object a line") from None
        missing = [k for k in ("task_type", "pddl_params") if k not in row]
        if missing:
            raise UserError(
                f"{path}:{n} has no {', '.join(missing)}", "each line needs task_type and pddl_params"
            )
        row.setdefault("task_id", f"{path.stem}-{n}")
        rows.append(row)
    if not rows:
        raise UserError(f"task list {path} is empty")
    return rows


MALFORMED = "malformed ALFRED record"


def malformed(task_type: str, p: TaskParams) -> str | None:
    """Why an ALFRED record's parameters cannot be its task type's (a few recovered ``pddl_params`` are wrong), or
    None. A movable-receptacle task whose object is its own movable receptacle (a cup in a cup), or that names no
    movable receptacle at all, is not a task ALFRED's goal can state; its trial's expert moved something else."""
    if task_type != "pick_and_place_with_movable_recep":
        return None
    from egoagent.sim import vocab

    m, r = p.mrecep_target, p.parent_target
    if m in vocab.STATIC_RECEPTACLES and r in vocab.MOVABLE_RECEPTACLES:
        m, r = r, m  # the slip that task_from_params reads the other way round
    if m not in vocab.MOVABLE_RECEPTACLES:
        return f"{MALFORMED}: the movable receptacle is {m!r}, not a movable class (with parent {r!r})"
    if p.object_target == m:
        return f"{MALFORMED}: the object {p.object_target!r} is its own movable receptacle ({m!r} in a {m!r} on a {r!r})"
    return None


def load_task_list(
    path: Path, floor_plans: list[str] | None = None, suite: str | None = None
) -> tuple[list[EpisodeSpec], list[dict[str, str]]]:
    """Episodes of an external task list, one per description; and the tasks that could not be placed, with why.

    Each task goes to a floor plan of ``floor_plans`` whose ALFRED data positions the receptacles it needs, else to
    one where ``egoagent.sim.furnish`` placed them; one that none of them can hold goes, by the same order, to one of
    the other floor plans (ALFRED's trial was on one of them), the unseen validation ones excepted. A malformed record (``malformed``) is
    skipped with its reason."""
    from egoagent.sim.scenes import list_scenes
    from egoagent.sim.tasks import task_from_params

    pool = floor_plans or list_scenes()
    rest = [fp for fp in list_scenes() if fp not in pool and fp not in UNSEEN_FLOOR_PLANS]
    out: list[EpisodeSpec] = []
    skipped: list[dict[str, str]] = []
    for row in _read_tasks(path):
        tid, task_type = str(row["task_id"]), str(row["task_type"])
        try:
            p = TaskParams(**{k: v for k, v in row["pddl_params"].items() if v != ""})
            alfred_goal(task_type, p)
        except (UserError, ValueError) as e:
            raise UserError(f"{path}: task {tid} has bad parameters: {str(e).splitlines()[0]}") from None
        bad = malformed(task_type, p)
        if bad is not None:
            skipped.append({"task_id": tid, "reason": bad})
            continue
        if row.get("floor_plan"):
            candidates = [floor_plan_name(row["floor_plan"])]
        else:
            candidates = []
            for plans, placed in ((pool, False), (pool, True), (rest, False), (rest, True)):
                candidates = sorted(
                    (fp for fp in plans if fits(fp, task_type, p, placed)),
                    key=lambda fp: _digest(f"{tid}/{fp}"),
                )
                if candidates:
                    break
        task = None
        why = "no floor plan holds the classes it needs"
        for fp in candidates[:5]:
            try:
                task = task_from_params(fp, task_type, p, _digest(tid) % (1 << 30), task_id=tid)
                break
            except UserError as e:
                why = str(e)
        if task is None:
            skipped.append({"task_id": tid, "reason": why})
            continue
        descriptions = row.get("descriptions") or [describe(task_type, p, _digest(tid))]
        for k, text in enumerate(descriptions):
            eid = f"{suite}/{len(out)}" if suite else f"{tid}/{k}"
            out.append(_spec(task, eid, str(text), tid))
    if not out:
        raise UserError(
            f"no task of {path} could be placed on a floor plan", "check the floor plans and parameters"
        )
    return out, skipped
