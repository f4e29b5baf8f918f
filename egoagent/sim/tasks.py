"""Episode generation: seeded object placement, start pose, and tasks of every type (or a custom PDDL goal).

``sample_task`` picks the parameters of a task type valid for the room (ALFRED's GOALS_VALID), then
``task_from_params`` places ALFRED's way: 1-3 instances of each of the scene's pickupable classes in compatible
receptacles (closed openables among them), the task's objects included; the receptacles ``egoagent.sim.furnish``
adds to a floor plan start empty. Every task is replayed by the expert and
carries its primitive path length; an unsolvable placement is redrawn.

A goal over every object of a class (the catalogue's universal task types, or any ``FormulaGoal``) is staged so
that it is false at the start and the agent has to look for it: ``place_universal`` puts 2-4 instances of each
class the goal quantifies over in compatible receptacles, at least one of them inside a closed openable receptacle
that can hold it (a drawer, a cabinet, a fridge), none where the goal wants them; "none in" goals get some in the
receptacle, "every ... closed" some of the class open, "every ... off" several lamps, some on, and the state goals
objects not in the state yet (dishes dirty).
"""

from __future__ import annotations

import random
from typing import Any

from egoagent.catalogue import (
    APPLIANCE,
    STATE_CONDITIONS,
    TASK_TYPES,
    UNIVERSAL_STATES,
    UNIVERSAL_TASK_TYPES,
    TaskParams,
    alfred_goal,
)
from egoagent.errors import UserError
from egoagent.formulas import AnyGoal, FormulaGoal, read_goal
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
    if task_type in UNIVERSAL_TASK_TYPES:
        return  # any room: what the floor plan must hold is checked with the parameters (_check_universal)
    if task_type not in TASK_TYPES:
        raise UserError(
            f"unknown task type {task_type!r}",
            f"choose one of {', '.join(TASK_TYPES + UNIVERSAL_TASK_TYPES)}",
        )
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
    if task_type in UNIVERSAL_TASK_TYPES:
        return _universal_params(scene, task_type, objs, mreceps, lamps)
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
            and task_type not in UNIVERSAL_TASK_TYPES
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
    if isinstance(goal, FormulaGoal):
        _check_universal(scene, task_type, p)
        return _build(scene, task_type, p, goal, seed, task_id)
    for v in goal.variables:
        if v.kind == "receptacle" and v.type not in scene.receptacle_classes():
            raise UserError(
                f"{scene.name} has no {v.type}",
                f"choose a receptacle it has: {', '.join(sorted(scene.receptacle_classes()))}",
            )
    return _build(scene, task_type, p, goal, seed, task_id)


def task_from_goal(floor_plan: str, goal_pddl: str, seed: int, task_id: str | None = None) -> TaskSpec:
    """A "custom" task: a PDDL goal, an existential conjunction (see ``Goal.to_pddl``) or a quantified formula
    (``egoagent.formulas``; staged by ``place_universal``, solvable when the expert knows its shape)."""
    scene = load_scene(floor_plan)
    goal = read_goal(goal_pddl)
    return _build(scene, "custom", TaskParams(), goal, seed, task_id)


def goal_of(task: TaskSpec) -> AnyGoal:
    """The task's goal (a Goal, or a FormulaGoal for a quantified one)."""
    return read_goal(task.goal)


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
    scene: Scene, task_type: str, params: TaskParams, goal: AnyGoal, seed: int, task_id: str | None
) -> TaskSpec:
    from egoagent.sim.expert import solve  # the expert runs the simulator, which imports this module's users

    rng = random.Random(f"{scene.name}/{task_type}/place/{seed}")
    starts = sorted(geometry(scene.name).main)
    for _ in range(MAX_ATTEMPTS):
        if isinstance(goal, FormulaGoal):
            world = place_universal(scene, goal, params, rng)
        else:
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
        if isinstance(goal, FormulaGoal) and _holds_at_start(task):
            continue  # a goal over every object must be false at the start (redraw)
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


# -- goals over every object of a class -------------------------------------------------------------------------
UNIVERSAL_COUNT = (2, 4)  # instances of each class a universal goal quantifies over
UNIVERSAL_LAMPS = 3  # at most this many lamps of the class for "every ... off", at distinct hosts


def _universal_params(
    scene: Scene, task_type: str, objs: list[str], mreceps: list[str], lamps: list[str]
) -> list[TaskParams]:
    """The parameter choices of a universal task type on a scene, each of which can be staged with a class instance
    hidden in a closed openable receptacle (every family but the lamps' and the openables' own)."""
    reach = geometry(scene.name).reachable_receptacles()
    recs = sorted({r.cls for r in reach})
    count = {c: sum(r.cls == c for r in reach) for c in recs}

    def hides(
        o: str, away: set[str]
    ) -> bool:  # somewhere closed to hide one, away from where the goal wants it
        return any(vocab.accepts(r, o) and r in vocab.OPENABLE and r not in away for r in recs)

    def elsewhere(o: str, r: str) -> bool:
        return any(vocab.accepts(x, o) and x != r for x in recs)

    if task_type == "put_all_in_recep":
        return [
            TaskParams(object_target=o, parent_target=r)
            for o in objs
            for r in recs
            if vocab.accepts(r, o) and hides(o, {r})
        ]
    if task_type == "put_all_two_in_recep":
        return [
            TaskParams(object_target=a, object2_target=b, parent_target=r)
            for a in objs
            for b in objs
            if a < b
            for r in recs
            if vocab.accepts(r, a) and vocab.accepts(r, b) and hides(a, {r}) and hides(b, {r})
        ]
    if task_type in UNIVERSAL_STATES:
        s = UNIVERSAL_STATES[task_type]
        app = STATE_RECEPTACLE[s]
        return [
            TaskParams(object_target=o)
            for o in objs + mreceps
            if o in STATE_SET[s] and app in recs and vocab.accepts(app, o) and hides(o, {app})
        ]
    if task_type == "close_all_recep":
        return [TaskParams(parent_target=r) for r in recs if r in vocab.OPENABLE and count[r] >= 2]
    if task_type == "turn_off_all":
        return [TaskParams(toggle_target=lamp) for lamp in lamps]
    if task_type == "remove_all_from_recep":
        return [
            TaskParams(object_target=o, parent_target=r)
            for o in objs
            for r in recs
            if vocab.accepts(r, o) and elsewhere(o, r) and (r in vocab.OPENABLE or hides(o, {r}))
        ]
    raise AssertionError(task_type)  # pragma: no cover - UNIVERSAL_TASK_TYPES lists every one


def _check_universal(scene: Scene, task_type: str, p: TaskParams) -> None:
    """The floor plan holds what a universal task type needs (the classes are checked by ``_check_classes``)."""
    recs = {r.cls for r in geometry(scene.name).reachable_receptacles()}
    need = set()
    if task_type in ("put_all_in_recep", "put_all_two_in_recep", "remove_all_from_recep", "close_all_recep"):
        need.add(p.parent_target or "")
    if task_type in UNIVERSAL_STATES:
        need.add(STATE_RECEPTACLE[UNIVERSAL_STATES[task_type]])
    missing = sorted(need - recs)
    if missing:
        raise UserError(
            f"{scene.name} has no reachable {', '.join(missing)} for {task_type}",
            f"choose a receptacle it has: {', '.join(sorted(recs))}",
        )
    if task_type == "close_all_recep" and p.parent_target not in vocab.OPENABLE:
        raise UserError(
            f"close_all_recep needs an openable receptacle class, not {p.parent_target}",
            f"use one of {', '.join(sorted(vocab.OPENABLE & recs))}",
        )
    state = UNIVERSAL_STATES.get(task_type)
    if state and p.object_target not in STATE_SET[state]:
        raise UserError(
            f"{task_type}: a {p.object_target} cannot be {state[2:].lower()}",
            f"use one of {', '.join(sorted(STATE_SET[state] & vocab.PICKUPABLE))}",
        )


def _holds_at_start(task: TaskSpec) -> bool:
    from egoagent.sim.env import HouseholdEnv

    env = HouseholdEnv()
    env.reset(task)
    met, total = env.goal_progress()
    return met == total


def place_universal(
    scene: Scene, goal: FormulaGoal, params: TaskParams, rng: random.Random
) -> dict[str, Any]:
    """The initial world for a goal over every object of a class (see the module docstring): the scene's other
    pickupable classes placed as ``place`` places them, the quantified classes re-placed so that the goal is false
    and at least one instance of each is hidden in a closed openable receptacle that can hold it."""
    from egoagent.sim.universal import requirements

    reqs = requirements(goal)
    if reqs is None:
        raise UserError(
            f"the simulator cannot stage the goal {goal.to_pddl()}",
            "write a conjunction of (forall (?o - obj) (imply (objectType ?o <Class>Type) BODY)), BODY one of "
            "(exists (?r - receptacle) (and (receptacleType ?r <R>Type) (inReceptacle ?o ?r))), its negation, "
            "a state predicate or its negation",
        )
    world = place(scene, Goal((), ()), params, rng)
    movable = sorted({r.cls for r in reqs if r.kind == "obj" and r.cls in vocab.PICKUPABLE})
    world["objects"] = [o for o in world["objects"] if o["class"] not in movable]
    reachable = list(geometry(scene.name).reachable_receptacles())
    used = {o["id"] for o in world["objects"]}
    for cls in movable:
        mine = [r for r in reqs if r.cls == cls]
        avoid = {r.arg for r in mine if r.op == "in"}
        avoid |= {STATE_RECEPTACLE[r.arg] for r in mine if r.op == "state" and r.arg in STATE_RECEPTACLE}
        inside = sorted({r.arg for r in mine if r.op == "not_in"})
        fits = [r for r in reachable if vocab.accepts(r.cls, cls)]
        spots = [r for r in fits if r.cls not in avoid]
        if not spots:
            raise UserError(
                f"{scene.name} has no reachable receptacle that can hold a {cls} away from {', '.join(avoid)}",
                "choose another scene",
            )
        first: list[Any] = []
        for rc in inside:  # "none in R": some start in R
            at = [r for r in fits if r.cls == rc]
            if not at:
                raise UserError(
                    f"{scene.name} has no reachable {rc} that can hold a {cls}", "choose another scene"
                )
            first.append(rng.choice(at))
        if not any(r.cls in vocab.OPENABLE for r in first):
            hidden = [r for r in spots if r.cls in vocab.OPENABLE]
            if hidden:  # one where the agent has to open something to see it
                first.append(rng.choice(hidden))
        count = max(len(first), rng.randint(*UNIVERSAL_COUNT))
        rest = [r for r in spots if r not in first]
        rng.shuffle(rest)
        chosen = first + [
            rest[i % len(rest)] if rest else rng.choice(spots) for i in range(count - len(first))
        ]
        dirty = cls in DIRTY or any(r.op == "state" and r.arg == "isCleaned" for r in mine)
        for i, r in enumerate(chosen):
            x, y, z = r.position
            oid = thing_id(cls, x + rng.uniform(-0.2, 0.2), y + 0.05, z + rng.uniform(-0.2, 0.2))
            while oid in used:
                oid = thing_id(cls, x + rng.uniform(-0.3, 0.3), y + 0.05 + i * 0.01, z)
            used.add(oid)
            state = {"is_dirty": True} if dirty else {}
            world["objects"].append({"id": oid, "class": cls, "parent": r.id, "state": state})
    for req in reqs:
        if req.kind == "receptacle" and req.op == "not_state" and req.arg == "isOpen":
            mine_r = sorted(r.id for r in reachable if r.cls == req.cls)
            k = rng.randint(1, min(3, len(mine_r))) if mine_r else 0
            world["open"] = sorted(set(world["open"]) | set(rng.sample(mine_r, k)))
        if req.cls in vocab.LAMPS and req.op in ("state", "not_state") and req.arg == "isToggled":
            lamps = _lamps(scene, world, req.cls, reachable, rng)
            if req.op == "not_state":
                k = rng.randint(1, len(lamps))
                world["toggled"] = sorted(set(world["toggled"]) | set(rng.sample(lamps, k)))
    return world


def _lamps(
    scene: Scene, world: dict[str, Any], cls: str, reachable: list[Any], rng: random.Random
) -> list[str]:
    """Lamps of ``cls`` at up to ``UNIVERSAL_LAMPS`` distinct reachable hosts (the scene's own first), with ids."""
    prefs = (
        "Desk",
        "SideTable",
        "Dresser",
        "Shelf",
        "CoffeeTable",
        "TVStand",
        "DiningTable",
        "ArmChair",
        "Sofa",
    )
    by_id = {r.id: r for r in scene.receptacles}
    fixtures = [f for f in world["fixtures"] if f["class"] != cls]
    own = [f["host"] for f in world["fixtures"] if f["class"] == cls]
    hosts = [r.id for r in reachable if r.cls in prefs and r.id not in own]
    rng.shuffle(hosts)
    n = rng.randint(min(2, len(own) + len(hosts)), min(UNIVERSAL_LAMPS, len(own) + len(hosts)))
    reach = {r.id for r in reachable}
    ids = []
    for h in (own + hosts)[:n]:
        hx, hy, hz = by_id[h].position
        fid = thing_id(cls, hx, hy + 0.1, hz)
        fixtures.append({"class": cls, "host": h, "id": fid})
        if h in reach:  # one the agent can reach to switch
            ids.append(fid)
    if not ids:
        raise UserError(f"{scene.name} has no reachable place for a {cls}", "choose another scene")
    world["fixtures"] = fixtures
    return ids


def supports(floor_plan: str, task_type: str) -> bool:
    """Whether the floor plan has objects and receptacles for the task type (any of the catalogue's types)."""
    scene = load_scene(floor_plan)
    if task_type not in UNIVERSAL_TASK_TYPES and scene.room not in vocab.ALL_GOALS_VALID.get(task_type, ()):
        return False
    return bool(_candidate_params(scene, task_type))
