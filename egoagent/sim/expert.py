"""The full-observability expert: BFS navigation over the pose graph plus each goal condition's interactions.

It reads the world (which the agent never sees), so it proves a task solvable and gives the primitive path length
ALFRED's path-weighted metrics (PLWSR, PLWGC) need. The plan is executed in the simulator, not just written down.
A goal over every object of a class (``FormulaGoal``, read by ``egoagent.sim.universal.requirements``) is solved
by visiting every matching thing, nearest first, and acting on each: carry it to (or out of) the receptacle, run
the appliance once over all of them, close or switch off each one.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator

from egoagent import graphs
from egoagent.catalogue import APPLIANCE
from egoagent.formulas import FormulaGoal
from egoagent.goals import Goal
from egoagent.sim import vocab
from egoagent.sim.api import Action, Pose, TaskSpec
from egoagent.sim.config import SimConfig
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.geometry import HEADINGS, HORIZON_STEP, SceneGeometry, cell
from egoagent.sim.world import HAND

MAX_BINDINGS = 12


class _Failed(Exception):
    pass


def nav_path(geo: SceneGeometry, start: Pose, goal: Pose) -> list[str]:
    """Shortest MoveAhead/Rotate/Look sequence from ``start`` to ``goal`` (breadth-first over (cell, heading))."""
    s = (*cell(start.x, start.z), start.rotation % 360)
    g = (*cell(goal.x, goal.z), goal.rotation % 360)

    def moves(cur: tuple[int, int, int]) -> Iterator[tuple[str, tuple[int, int, int]]]:
        cx, cz, rot = cur
        fx, fz = HEADINGS[rot]
        for nxt, act in (
            ((cx + fx, cz + fz, rot), "MoveAhead"),
            ((cx, cz, (rot - 90) % 360), "RotateLeft"),
            ((cx, cz, (rot + 90) % 360), "RotateRight"),
        ):
            if (nxt[0], nxt[1]) in geo.cells:
                yield act, nxt

    acts = graphs.path(s, moves, lambda n: n == g)
    if acts is None:
        raise _Failed(f"no path to {goal}")
    dh = goal.horizon - start.horizon
    acts += ["LookDown" if dh > 0 else "LookUp"] * (abs(dh) // HORIZON_STEP)
    return acts


class Expert:
    """Drives a HouseholdEnv to a goal; ``actions`` is what it executed."""

    def __init__(self, env: HouseholdEnv) -> None:
        self.env = env
        self.actions: list[Action] = []

    @property
    def world(self):  # noqa: ANN201 - the env's world
        assert self.env.world is not None
        return self.env.world

    def do(self, name: str, target: str | None = None) -> None:
        obs, _, info = self.env.step(Action(name, target))
        self.actions.append(Action(name, target))
        if not info.success:
            raise _Failed(f"{name}({target}): {info.error}")
        if obs.done:
            raise _Failed("episode limits reached")

    def goto(self, tid: str) -> None:
        """Stand where ``tid`` is interactable (at its receptacle's interaction pose unless it already is)."""
        w = self.world
        if tid in w.visible_cache():
            return
        anchor = w.anchor(tid)
        if anchor == HAND:
            return
        target = w.geo.by_id[anchor].pose
        for a in nav_path(w.geo, w.pose, target):
            self.do(a)

    def reach(self, tid: str) -> None:
        """Go to a thing and open every closed receptacle around it."""
        self.goto(tid)
        w = self.world
        for a in reversed(w.ancestors(tid)):
            t = w.things[a]
            if t.kind == "receptacle" and t.cls in vocab.OPENABLE and not t.is_open:
                self.do("OpenObject", a)

    def pick(self, tid: str) -> None:
        if self.world.held == tid:
            return
        if self.world.held is not None:
            raise _Failed("hand is full")
        self.reach(tid)
        self.do("PickupObject", tid)

    def put(self, rid: str) -> None:
        self.goto(rid)
        t = self.world.things[rid]
        if t.kind == "receptacle" and t.cls in vocab.OPENABLE and not t.is_open:
            self.do("OpenObject", rid)
        self.do("PutObject", rid)

    def first(self, cls: str) -> str:
        ids = sorted(t.id for t in self.world.things.values() if t.cls == cls)
        if not ids:
            raise _Failed(f"no {cls} in the scene")
        return ids[0]

    def slice(self, tid: str) -> None:
        w = self.world
        knives = sorted(t.id for t in w.things.values() if t.cls in vocab.SLICERS)
        if not knives:
            raise _Failed("no knife")
        knife = knives[0]
        home = w.anchor(knife)
        self.pick(knife)
        self.reach(tid)
        self.do("SliceObject", tid)
        spot = w.anchor(tid)
        if (
            spot != HAND
            and vocab.accepts(w.things[spot].cls, "Knife")
            and w.things[spot].cls not in vocab.OPENABLE
        ):
            self.put(spot)
        else:
            self.put(home)

    def heat(self, tid: str) -> None:
        mw = self.first("Microwave")
        self.put(mw)
        self.do("CloseObject", mw)
        self.do("ToggleObjectOn", mw)
        self.do("ToggleObjectOff", mw)
        self.do("OpenObject", mw)
        self.do("PickupObject", tid)
        self.do("CloseObject", mw)

    def cool(self, tid: str) -> None:
        fr = self.first("Fridge")
        self.put(fr)
        self.do("CloseObject", fr)
        self.do("OpenObject", fr)
        self.do("PickupObject", tid)
        self.do("CloseObject", fr)

    def clean(self, tid: str) -> None:
        basin = self.first("SinkBasin")
        faucet = self.world.faucets[basin]
        self.put(basin)
        self.do("ToggleObjectOn", faucet)
        self.do("ToggleObjectOff", faucet)
        self.do("PickupObject", tid)

    def achieve(self, goal: Goal, b: dict[str, str]) -> None:
        """The interaction sequence of every goal condition under binding ``b``."""
        conds: dict[str, dict[str, str | None]] = {v.name: {} for v in goal.variables}
        for c in goal.conditions:
            conds[c.args[0]][c.predicate] = c.args[1] if len(c.args) > 1 else None
        for name, cs in conds.items():
            if "isSliced" in cs and not self.world.things[b[name]].is_sliced:
                self.slice(b[name])
        containers = {cs["inReceptacleObject"] for cs in conds.values() if "inReceptacleObject" in cs}
        order = sorted(conds, key=lambda n: (n in containers, "holds" in conds[n]))
        for name in order:
            cs, tid = conds[name], b[name]
            if not (
                {"isCleaned", "isHeated", "isCooled", "inReceptacle", "inReceptacleObject", "holds"}
                & cs.keys()
            ):
                continue
            self.pick(tid)
            if "isCleaned" in cs:
                self.clean(tid)
            if "isHeated" in cs:
                self.heat(tid)
            if "isCooled" in cs:
                self.cool(tid)
            if "inReceptacleObject" in cs:
                self.put(b[str(cs["inReceptacleObject"])])
            elif "inReceptacle" in cs:
                self.put(b[str(cs["inReceptacle"])])
        for name, cs in conds.items():
            tid = b[name]
            if "isOpen" in cs and not self.world.things[tid].is_open:
                self.goto(tid)
                self.do("OpenObject", tid)
            if "isToggled" in cs and not self.world.things[tid].is_toggled:
                self.goto(tid)
                self.do("ToggleObjectOn", tid)
            if "near" in cs:
                self.goto(tid)


def solve(task: TaskSpec, config: SimConfig | None = None) -> list[Action] | None:
    """A primitive action sequence that reaches the task's goal from its initial state, or None if none was found."""
    env = HouseholdEnv(config)
    env.reset(task)
    goal = env.goal
    if goal is None:
        return []
    if isinstance(goal, FormulaGoal):
        return _solve_universal(env, goal)
    cands = env.candidates()
    domains = [sorted(cands.get(v.type, ())) for v in goal.variables]
    if any(not d for d in domains):
        return None
    tried = 0
    for combo in itertools.product(*domains):
        b = {v.name: o for v, o in zip(goal.variables, combo, strict=True)}
        if any(b[x] == b[y] for x, y in goal.distinct):
            continue
        tried += 1
        if tried > MAX_BINDINGS:
            break
        env.reset(task)
        ex = Expert(env)
        try:
            ex.achieve(goal, b)
        except _Failed:
            continue
        met, total = env.goal_progress()
        if met == total:
            return ex.actions
    return None


def _solve_universal(env: HouseholdEnv, goal: FormulaGoal) -> list[Action] | None:
    from egoagent.sim.universal import requirements

    reqs = requirements(goal)
    if reqs is None:
        return None
    ex = Expert(env)
    try:
        for r in reqs:
            _achieve_every(ex, r)
    except _Failed:
        return None
    met, total = env.goal_progress()
    return ex.actions if met == total else None


def _nearest(ex: Expert, ids: list[str]) -> str:
    w = ex.world

    def d(tid: str) -> tuple[float, str]:
        a = w.anchor(tid)
        x, _, z = w.things[a].position if a != HAND else (w.pose.x, 0.0, w.pose.z)
        return ((x - w.pose.x) ** 2 + (z - w.pose.z) ** 2, tid)

    return min(ids, key=d)


def _reachable(ex: Expert, cls_ok: object) -> list[str]:
    return sorted(r.id for r in ex.world.geo.reachable_receptacles() if cls_ok(r.cls))  # type: ignore[operator]


def _achieve_every(ex: Expert, r: object) -> None:
    """Make one requirement true of every thing of its class, nearest first."""
    from egoagent.sim.universal import Requirement

    assert isinstance(r, Requirement)
    w = ex.world
    env = ex.env

    def _in_class(tid: str) -> bool:
        return any(w.things[a].kind == "receptacle" and w.things[a].cls == r.arg for a in w.ancestors(tid))

    def todo() -> list[str]:
        ids = [t.id for t in w.things.values() if t.cls == r.cls]
        if r.op in ("in", "not_in"):
            return [i for i in ids if (r.op == "in") != _in_class(i)]
        return [i for i in ids if env.truth(r.arg, (i,)) != (r.op == "state")]

    if r.op in ("in", "not_in"):
        if r.op == "in":
            dests = _reachable(ex, lambda c: c == r.arg and vocab.accepts(c, r.cls))
        else:
            dests = _reachable(
                ex, lambda c: c != r.arg and c not in vocab.OPENABLE and vocab.accepts(c, r.cls)
            ) or _reachable(ex, lambda c: c != r.arg and vocab.accepts(c, r.cls))
        if not dests:
            raise _Failed(f"nowhere to put a {r.cls}")
        while todo():
            tid = _nearest(ex, todo())
            ex.pick(tid)
            ex.put(_nearest(ex, dests))
        return
    if r.arg in ("isHeated", "isCooled", "isCleaned"):
        app = APPLIANCE[r.arg]
        dest = next(iter(_reachable(ex, lambda c: c == app)), None)
        if dest is None:
            raise _Failed(f"no reachable {app}")
        pending = todo()
        if not pending:
            return
        while pending:
            tid = _nearest(ex, pending)
            pending.remove(tid)
            ex.pick(tid)
            ex.put(dest)
        if r.arg == "isHeated":
            ex.goto(dest)
            ex.do("CloseObject", dest)
            ex.do("ToggleObjectOn", dest)
            ex.do("ToggleObjectOff", dest)
        elif r.arg == "isCleaned":
            faucet = w.faucets[dest]
            ex.goto(dest)
            ex.do("ToggleObjectOn", faucet)
            ex.do("ToggleObjectOff", faucet)
        return
    verb = {
        ("isOpen", True): "OpenObject",
        ("isOpen", False): "CloseObject",
        ("isToggled", True): "ToggleObjectOn",
        ("isToggled", False): "ToggleObjectOff",
    }.get((r.arg, r.op == "state"))
    if verb is None:
        raise _Failed(f"cannot make every {r.cls} {r.op} {r.arg}")
    while todo():
        tid = _nearest(ex, todo())
        ex.goto(tid)
        ex.do(verb, tid)
