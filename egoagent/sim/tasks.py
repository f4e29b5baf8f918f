"""Episode generation: seeded object placement, start pose, and tasks of every type (or a custom PDDL goal).

``sample_task`` picks the parameters of a task type valid for the room (ALFRED's GOALS_VALID), then
``task_from_params`` places ALFRED's way: 1-3 instances of each of the scene's pickupable classes in compatible
receptacles (closed openables among them), the task's objects included; the receptacles ``egoagent.sim.furnish``
adds to a floor plan start empty. Every task is replayed by the expert and
carries its primitive path length; an unsolvable placement is redrawn.
"""

from __future__ import annotations

import random
from typing import Any

from egoagent.catalogue import APPLIANCE, STATE_CONDITIONS, TASK_TYPES, TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.goals import Goal
from egoagent.sim import vocab
from egoagent.sim.api import TaskSpec
from egoagent.sim.geometry import geometry
from egoagent.sim.scenes import Scene, load_scene
from egoagent.sim.world import fixture_hosts, thing_id

DIRTY = frozenset(
    {"Bowl", "Cup", "Mug", "Plate", "Pan", "Pot"}
)  # start dirty, as AI2-THOR's dirtyable dishes
MAX_ATTEMPTS = 8
START_HORIZON = 30  # ALFRED's initial camera horizon
STATE_RECEPTACLE = APPLIANCE
TYPE_STATES = STATE_CONDITIONS
STATE_SET = {"isCleaned": vocab.CLEANABLE, "isHeated": vocab.HEATABLE, "isCooled": vocab.COOLABLE}


def _check_type(scene: Scene, task_type: str) -> None:
    if task_type not in TASK_TYPES:
        raise UserError(f"unknown task type {task_type!r}", f"choose one of {', '.join(TASK_TYPES)}")
    rooms = vocab.ALL_GOALS_VALID[task_type]
    if scene.room not in rooms:
        ok = sorted(t for t in TASK_TYPES if scene.room in vocab.ALL_GOALS_VALID[t])
        raise UserError(
            f"{task_type} is not an ALFRED task for a {scene.room} ({scene.name}); it is for {', '.join(sorted(rooms))}",
            f"choose one of {', '.join(ok)}",
        )


def _candidate_params(scene: Scene, task_type: str) -> list[TaskParams]:
    """Every parameter choice the scene supports for the task type (no sliced variants), over the receptacles ALFRED's
    data positions (those egoagent.sim.furnish placed are left out, so that the generated suites stay as they were)."""
    recs = sorted({r.cls for r in geometry(scene.name).reachable_receptacles() if r.id not in scene.placed})
    placeable = {o for o in scene.object_classes & vocab.PICKUPABLE if any(vocab.accepts(r, o) for r in recs)}
    objs = sorted(placeable - vocab.MOVABLE_RECEPTACLES)
    mreceps = sorted(placeable & vocab.MOVABLE_RECEPTACLES)
    lamps = sorted(scene.object_classes & vocab.LAMPS)
    out: list[TaskParams] = []
    if task_type == "look_at_obj_in_light":
        return [TaskParams(object_target=o, toggle_target=lamp) for o in objs for lamp in lamps]
    if task_type == "pick_and_place_with_movable_recep":
        return [
            TaskParams(object_target=o, mrecep_target=m, parent_target=r)
            for m in mreceps
            for o in objs
            if vocab.accepts(m, o)
            for r in recs
            if vocab.accepts(r, m) and r not in vocab.MOVABLE_RECEPTACLES
        ]
    if task_type == "pick_two_diff_obj_and_place":
        return [
            TaskParams(object_target=a, object2_target=b2, parent_target=r)
            for a in objs
            for b2 in objs
            if a < b2
            for r in recs
            if vocab.accepts(r, a) and vocab.accepts(r, b2)
        ]
    states = TYPE_STATES.get(task_type, ())
    allowed = objs + mreceps if states else objs
    for o in allowed:
        if any(o not in STATE_SET[s] or STATE_RECEPTACLE[s] not in recs for s in states):
            continue
        for r in recs:
            if task_type == "pick_and_place_in_drawer" and r != "Drawer":
                continue
            if not vocab.accepts(r, o) or r in {STATE_RECEPTACLE[s] for s in states}:
                continue
            out.append(TaskParams(object_target=o, parent_target=r))
    return out


def sample_task(floor_plan: str, task_type: str, seed: int) -> TaskSpec:
    """A random solvable task of ``task_type`` on ``floor_plan`` (deterministic in ``seed``)."""
    scene = load_scene(floor_plan)
    _check_type(scene, task_type)
    rng = random.Random(f"{scene.name}/{task_type}/{seed}")
    options = _candidate_params(scene, task_type)
    if not options:
        raise UserError(
            f"{scene.name} has no objects and receptacles for {task_type}", "choose another scene"
        )
    has_knife = bool(scene.object_classes & vocab.SLICERS)
    last: UserError | None = None
    for _ in range(MAX_ATTEMPTS):
        p = rng.choice(options)
        sliced = (
            task_type != "look_at_obj_in_light"
            and has_knife
            and p.object_target in vocab.SLICEABLE
            and rng.random() < 0.3
        )
        params = TaskParams(**{**p.__dict__, "object_sliced": sliced})
        try:
            return task_from_params(
                scene.name,
                task_type,
                params,
                seed,
                task_id=f"{scene.name}-{task_type}-{seed}",
            )
        except UserError as e:
            last = e
    raise last or UserError(f"could not build a solvable {task_type} task on {scene.name}")


def task_from_params(
    floor_plan: str,
    task_type: str,
    params: TaskParams | dict[str, Any],
    seed: int,
    task_id: str | None = None,
) -> TaskSpec:
    """A task from ALFRED-style parameters (``pddl_params``) on a floor plan, with the needed objects placed.

    A movable receptacle given as ``parent_target`` with a static one as ``mrecep_target`` (a slip in a few of
    ALFRED's trials) is read the other way round.
    """
    scene = load_scene(floor_plan)
    _check_type(scene, task_type)
    p = _as_params(params)
    if p.mrecep_target in vocab.STATIC_RECEPTACLES and p.parent_target in vocab.MOVABLE_RECEPTACLES:
        # A few of ALFRED's own trials swap the two; read them the way the task type means them.
        p = TaskParams(**{**p.__dict__, "mrecep_target": p.parent_target, "parent_target": p.mrecep_target})
    _check_classes(p)
    goal = alfred_goal(task_type, p)
    for v in goal.variables:
        if v.kind == "receptacle" and v.type not in scene.receptacle_classes():
            raise UserError(
                f"{scene.name} has no {v.type}",
                f"choose a receptacle it has: {', '.join(sorted(scene.receptacle_classes()))}",
            )
    return _build(scene, task_type, p, goal, seed, task_id)


def task_from_goal(floor_plan: str, goal_pddl: str, seed: int, task_id: str | None = None) -> TaskSpec:
    """A "custom" task: any conjunction of goal conditions written as a PDDL goal (see ``Goal.to_pddl``)."""
    scene = load_scene(floor_plan)
    goal = Goal.from_pddl(goal_pddl)
    return _build(scene, "custom", TaskParams(), goal, seed, task_id)


def goal_of(task: TaskSpec) -> Goal:
    """The task's goal as a Goal."""
    return Goal.from_pddl(task.goal)


def _check_classes(p: TaskParams) -> None:
    """Each parameter names a class of the right sort (ALFRED's own files sometimes swap mrecep and parent)."""
    checks = (
        ("object_target", p.object_target, vocab.PICKUPABLE),
        ("object2_target", p.object2_target, vocab.PICKUPABLE),
        ("mrecep_target", p.mrecep_target, vocab.MOVABLE_RECEPTACLES),
        ("parent_target", p.parent_target, vocab.STATIC_RECEPTACLES),
        ("toggle_target", p.toggle_target, vocab.LAMPS),
    )
    for name, value, allowed in checks:
        if value is not None and value not in allowed:
            raise UserError(
                f"{name} {value!r} is not one of ALFRED's classes for it",
                f"use one of {', '.join(sorted(allowed))}",
            )


def _as_params(params: TaskParams | dict[str, Any]) -> TaskParams:
    if isinstance(params, TaskParams):
        return params
    raw = dict(params)
    fields = set(TaskParams.__dataclass_fields__)
    unknown = set(raw) - fields
    if unknown:
        raise UserError(f"unknown task parameter(s) {sorted(unknown)}", f"use {', '.join(sorted(fields))}")
    return TaskParams(**{k: v for k, v in raw.items() if v not in ("", None) or k == "object_sliced"})


def _build(
    scene: Scene, task_type: str, params: TaskParams, goal: Goal, seed: int, task_id: str | None
) -> TaskSpec:
    from egoagent.sim.expert import solve  # the expert runs the simulator, which imports this module's users

    rng = random.Random(f"{scene.name}/{task_type}/place/{seed}")
    starts = sorted(geometry(scene.name).main)
    for _ in range(MAX_ATTEMPTS):
        world = place(scene, goal, params, rng)
        cx, cz = rng.choice(starts)
        start = (cx * 0.25, cz * 0.25)
        task = TaskSpec(
            task_id=task_id or f"{scene.name}-{task_type}-{seed}",
            task_type=task_type,
            floor_plan=scene.name,
            seed=seed,
            params=params,
            goal=goal.to_pddl(),
            start_pose=(start[0], start[1], rng.choice((0, 90, 180, 270)), START_HORIZON),
            world=world,
        )
        plan = solve(task)
        if plan is not None:
            return task.model_copy(update={"expert_path_length": len(plan)})
    raise UserError(
        f"could not place a solvable {task_type} task on {scene.name} ({goal.to_pddl()})",
        "check that the scene has every receptacle and fixture the goal needs",
    )


def place(scene: Scene, goal: Goal, params: TaskParams, rng: random.Random) -> dict[str, Any]:
    """The initial world: fixtures, 1-3 instances of each pickupable class in compatible receptacles."""
    fixtures = [{"class": c, "host": h} for c, h in fixture_hosts(scene)]
    fixture_classes = {f["class"] for f in fixtures}
    for v in goal.variables:  # a lamp the goal needs but the scene's object list lacks
        if v.kind == "obj" and v.type in vocab.LAMPS and v.type not in fixture_classes:
            hosts = [r for r in scene.receptacles if r.cls in ("SideTable", "Desk", "Dresser")] or list(
                scene.receptacles
            )
            fixtures.append({"class": v.type, "host": hosts[0].id})
            fixture_classes.add(v.type)
    needed: dict[str, int] = {}
    for v in goal.variables:
        if v.kind == "obj" and v.type in vocab.PICKUPABLE:
            needed[v.type] = needed.get(v.type, 0) + 1
    if params.object_sliced and not (scene.object_classes & vocab.SLICERS & set(needed)):
        needed.setdefault("Knife" if "Knife" in scene.object_classes else "ButterKnife", 1)
    classes = sorted((scene.object_classes & vocab.PICKUPABLE) | set(needed))
    # Keep the goal's objects out of where the goal wants them, as ALFRED does.
    avoid: dict[str, set[str]] = {}
    recep_types = {v.name: v.type for v in goal.variables}
    for c in goal.conditions:
        if c.predicate in ("inReceptacle", "inReceptacleObject"):
            avoid.setdefault(recep_types[c.args[0]], set()).add(recep_types[c.args[1]])
        if c.predicate in STATE_RECEPTACLE:
            avoid.setdefault(recep_types[c.args[0]], set()).add(STATE_RECEPTACLE[c.predicate])
    objects: list[dict[str, Any]] = []
    used: set[str] = set()
    for cls in classes:
        # where ALFRED's data puts receptacles; those egoagent.sim.furnish placed start empty unless nothing else fits
        every = [r for r in geometry(scene.name).reachable_receptacles() if vocab.accepts(r.cls, cls)]
        fits = [r for r in every if r.id not in scene.placed] or (every if cls in needed else [])
        spots = [r for r in fits if r.cls not in avoid.get(cls, set())] or fits
        if not spots:
            if cls in needed:
                raise UserError(
                    f"{scene.name} has no reachable receptacle that can hold a {cls}", "choose another scene"
                )
            continue
        count = max(needed.get(cls, 0), rng.randint(1, 3))
        for i in range(count):
            r = rng.choice(spots)
            x, y, z = r.position
            oid = thing_id(cls, x + rng.uniform(-0.2, 0.2), y + 0.05, z + rng.uniform(-0.2, 0.2))
            while oid in used:
                oid = thing_id(cls, x + rng.uniform(-0.3, 0.3), y + 0.05 + i * 0.01, z)
            used.add(oid)
            state = {"is_dirty": True} if cls in DIRTY else {}
            objects.append({"id": oid, "class": cls, "parent": r.id, "state": state})
    return {"fixtures": fixtures, "objects": objects, "open": [], "toggled": [], "held": None}


def supported_task_types(floor_plan: str) -> list[str]:
    """The task types ALFRED allows in the room whose objects and receptacles the floor plan has."""
    scene = load_scene(floor_plan)
    return [t for t in TASK_TYPES if scene.room in vocab.ALL_GOALS_VALID[t] and _candidate_params(scene, t)]
