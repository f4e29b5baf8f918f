"""Faults in the world: a wrapper around an Environment that makes things go wrong by chance, seeded, and says so.

``FaultyEnv(env, config)`` keeps the ``Environment`` protocol (``reset``, ``step``) and changes nothing of the
simulator it wraps; every fault is an ordinary event of that simulator's world. Each primitive action draws once:
with probability ``rate`` it carries the fault of its kind.

- An interaction (``PickupObject`` ... ``SliceObject``) fails with an AI2-THOR-style error and changes nothing.
- A ``MoveAhead`` is blocked, as by a collision.
- A rotation or a look lets the world change behind the agent's back, once it has turned: an object the agent
  has seen, out of view now, is moved to another receptacle out of view (``object_moved``), or the contents of a
  closed receptacle the agent has seen open change (``contents_changed``; one it left open out of view is shut
  first). Either way a belief goes stale.

Apart from the action's draw, each observation misses detections (``detection_missed``): each object in view, but
the one held, is dropped with probability ``miss_probability(distance)`` = ``rate x distance / visibility``, so
nothing is missed at the agent and ``rate`` is missed at the edge of sight. ``drop_missed`` is the rule for any
detections with a ``distance``; a perception that makes its own detections (gt-frames) sets ``drop_views`` False
and calls ``FaultyEnv.miss_detections`` on them, which draws from the episode's stream and records the misses.

An injected failure reaches the wrapped simulator as an interaction with an id that names nothing, so the simulator
itself counts the failed step toward its limits (ALFRED's 10 failures and 1000 steps) and returns a fresh
observation; the wrapper only puts the real action and its fault's message on it. World changes go through the
simulator's world state (``world``: a ``World``) and keep its invariants (``World.check``). Every fault is
recorded as it happens in ``events`` (a ``FaultEvent`` each, with the primitive step it happened at) and counted in
``counts()``. The draws come from three streams (actions, world changes, detections) seeded from ``config.seed``
and the task's seed: an episode replays exactly, and each action draws the same number whatever happens, so for
the same actions a fault that fires at one rate fires at every higher rate.
"""

from __future__ import annotations

import dataclasses
import random
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

from egoagent.sim import vocab
from egoagent.sim.api import INTERACT_ACTIONS, Action, Environment, Observation, StepInfo, TaskSpec
from egoagent.sim.config import FAULT_MODES, FaultConfig
from egoagent.sim.world import World

NO_OBJECT = (
    "<fault: no such object>"  # the id an injected failure is sent with: it names nothing in any scene
)
LOOK_ACTIONS = ("RotateLeft", "RotateRight", "LookUp", "LookDown")
# Receptacles a moved object is never put in: their appliances change an object's state (cooling, heating, cleaning).
NOT_DESTINATIONS = frozenset({"Fridge", "Microwave", "SinkBasin", "BathtubBasin"})

_INTERACTION_ERRORS = {
    "PickupObject": "{id} is not interactable: another object is in the way",
    "PutObject": "No valid positions to place the held object in {id}",
    "OpenObject": "{id} failed to open: its door is obstructed",
    "CloseObject": "{id} failed to close: its door is obstructed",
    "ToggleObjectOn": "{id} could not be toggled on",
    "ToggleObjectOff": "{id} could not be toggled off",
    "SliceObject": "{id} could not be sliced: the blade slipped",
}
BLOCKED_ERROR = "MoveAhead failed: the agent's path is blocked"


@dataclass(frozen=True)
class FaultEvent:
    """One injected fault: the primitive step it happened at (``Observation.step`` after it), its mode and what."""

    step: int
    mode: str
    action: str | None
    target: str | None = None
    detail: str = ""

    def to_json(self) -> dict[str, Any]:
        return {k: v for k, v in dataclasses.asdict(self).items() if v not in (None, "")}


class HasDistance(Protocol):
    @property
    def distance(self) -> float: ...


D = TypeVar("D", bound=HasDistance)


def miss_probability(distance: float, rate: float, visibility: float) -> float:
    """The chance a detection at ``distance`` metres is missed: ``rate`` x distance / visibility, within [0, 1]."""
    if visibility <= 0:
        return 0.0
    return min(1.0, max(0.0, rate * distance / visibility))


def drop_missed(
    detections: Iterable[D],
    rate: float,
    visibility: float,
    rng: random.Random,
    keep: Callable[[D], bool] | None = None,
) -> tuple[list[D], list[D]]:
    """(kept, missed): each detection missed with ``miss_probability(d.distance, ...)``; ``keep(d)`` exempts one.

    One draw per detection, in order, whatever the outcome, so a run is reproducible from its seed."""
    kept: list[D] = []
    missed: list[D] = []
    for d in detections:
        u = rng.random()
        if (keep is None or not keep(d)) and u < miss_probability(d.distance, rate, visibility):
            missed.append(d)
        else:
            kept.append(d)
    return kept, missed


class FaultyEnv:
    """An Environment whose world goes wrong by chance (see the module docstring). It declares the simulator
    protocol (``reset``, ``step``), its own record (``events``, ``counts``, ``trace_section``, ``miss_detections``),
    ``world`` and ``unwrapped``; nothing else of the wrapped simulator passes through: ground-truth queries go
    through ``unwrapped``."""

    def __init__(
        self, env: Environment, config: FaultConfig, visibility: float | None = None, drop_views: bool = True
    ) -> None:
        self.env = env
        # Oracle perception: missed detections are dropped from the observation's ObjectViews. A perception that
        # makes its own detections (gt-frames) sets this False and calls ``miss_detections`` on them instead.
        self.drop_views = drop_views
        self.config = config
        self.modes = frozenset(config.modes)
        sim_cfg = getattr(getattr(env, "unwrapped", env), "config", None)
        self.visibility = visibility or float(getattr(sim_cfg, "visibility_distance", 1.5))
        self.events: list[FaultEvent] = []
        self._act_rng = random.Random(0)
        self._see_rng = random.Random(0)
        self._world_rng = random.Random(0)
        self._seen: set[str] = set()  # ids of objects the agent has been shown
        self._seen_open: set[str] = set()  # openable receptacles the agent has been shown open
        self._step = 0
        self._over = False

    # -- what it declares besides the protocol (nothing else of the wrapped simulator passes through) -----------
    @property
    def unwrapped(self) -> Any:
        """The simulator under every wrapper (``HouseholdEnv``): its ground-truth queries (``goal_progress``,
        ``hidden_classes``) are for evaluation, never for the agent's decisions."""
        return getattr(self.env, "unwrapped", self.env)

    @property
    def world(self) -> World | None:
        """The world state the faults change (the simulator's ``world``); a wrapper above reads the agent's pose
        from it as odometry."""
        world = getattr(self.unwrapped, "world", None)
        return world if isinstance(world, World) else None

    # -- protocol ------------------------------------------------------------------------------------------------
    def reset(self, task: TaskSpec) -> Observation:
        self._act_rng = random.Random(f"faults/actions/{self.config.seed}/{task.seed}")
        self._see_rng = random.Random(f"faults/detections/{self.config.seed}/{task.seed}")
        self._world_rng = random.Random(f"faults/world/{self.config.seed}/{task.seed}")
        self.events = []
        self._seen, self._seen_open = set(), set()
        self._step, self._over = 0, False
        return self._perceive(self.env.reset(task))

    def step(self, action: Action) -> tuple[Observation, float, StepInfo]:
        u, pick = self._act_rng.random(), self._act_rng.random()
        fires = u < self.config.rate and not self._over  # nothing is injected after the end
        mode = self._mode_of(action.name)
        if fires and mode in ("interaction_failed", "move_blocked") and mode in self.modes:
            return self._fail(action, mode)
        obs, cost, info = self.env.step(action)
        self._step = obs.step
        if fires and mode == "world_change":
            # After the step, out of its view: what the observation shows stays true.
            self._change_world(pick)
        return self._perceive(obs), cost, info

    # -- faults --------------------------------------------------------------------------------------------------
    @staticmethod
    def _mode_of(name: str) -> str | None:
        if name in INTERACT_ACTIONS:
            return "interaction_failed"
        if name == "MoveAhead":
            return "move_blocked"
        if name in LOOK_ACTIONS:
            return "world_change"
        return None

    def _fail(self, action: Action, mode: str) -> tuple[Observation, float, StepInfo]:
        """The action fails: the simulator counts a failed step (an interaction naming nothing), with our message."""
        obs, cost, info = self.env.step(Action("PickupObject", NO_OBJECT))
        if obs.success:  # a simulator that accepts any id cannot host this fault
            raise RuntimeError(f"{type(self.env).__name__} accepted an action on {NO_OBJECT!r}")
        target = action.object_id or ("the object under the mask" if action.mask is not None else "?")
        err = BLOCKED_ERROR if mode == "move_blocked" else _INTERACTION_ERRORS[action.name].format(id=target)
        obs = dataclasses.replace(obs, last_action=action.name, error=err)
        info = dataclasses.replace(info, error=err)
        self._record(FaultEvent(obs.step, mode, action.name, action.object_id, err))
        return self._perceive(obs), cost, info

    def _change_world(self, pick: float) -> None:
        world = self.world
        if world is None:
            return
        order = ("object_moved", "contents_changed") if pick < 0.5 else ("contents_changed", "object_moved")
        for mode in order:
            if mode in self.modes and getattr(self, "_" + mode)(world):
                return

    def _object_moved(self, w: World) -> bool:
        """Move a seen object, out of view now and not held, to another receptacle that accepts it."""
        visible = w.visible_cache()
        cands = sorted(
            tid
            for tid in self._seen
            if w.things[tid].kind == "object"
            and w.things[tid].cls in vocab.PICKUPABLE
            and tid != w.held
            and w.things[tid].parent is not None
            and tid not in visible
        )
        if not cands:
            return False
        tid = self._world_rng.choice(cands)
        dest = self._destination(w, tid, exclude={w.anchor(tid)} | set(visible))
        if dest is None:
            return False
        src = w.things[tid].parent
        _relocate(w, tid, dest)
        self._record(FaultEvent(self._step, "object_moved", None, tid, f"moved from {src} to {dest}"))
        return True

    def _contents_changed(self, w: World) -> bool:
        """A closed receptacle the agent has seen open loses one of its objects, or gains one from out of view.

        When none it has seen open is closed now, one left open out of view is closed first (a door someone shut)."""
        visible = w.visible_cache()
        closed = sorted(r for r in self._seen_open if not w.things[r].is_open)
        shut = ""
        if not closed:
            left_open = sorted(r for r in self._seen_open if w.things[r].is_open and r not in visible)
            if not left_open:
                return False
            closed = [self._world_rng.choice(left_open)]
            shut = "closed, and "
        rid = self._world_rng.choice(closed)
        if shut:
            w.things[rid].is_open = False
            w.version += 1
        inside = sorted(t for t in w.children.get(rid, ()) if w.things[t].cls in vocab.PICKUPABLE)
        if inside and self._world_rng.random() < 0.5:
            tid = self._world_rng.choice(inside)
            dest = self._destination(w, tid, exclude={rid} | set(visible))
            if dest is None:
                return bool(shut) and self._record_change(rid, shut.removesuffix(", and "))
            _relocate(w, tid, dest)
            detail = f"{shut}{tid} taken out of {rid} to {dest}"
        else:
            cands = sorted(
                t.id
                for t in w.things.values()
                if t.kind == "object"
                and t.cls in vocab.PICKUPABLE
                and t.id != w.held
                and t.parent is not None
                and t.parent != rid
                and t.id not in visible
                and vocab.accepts(w.things[rid].cls, t.cls)
            )
            if not cands:
                return bool(shut) and self._record_change(rid, shut.removesuffix(", and "))
            tid = self._world_rng.choice(cands)
            src = w.things[tid].parent
            _relocate(w, tid, rid)
            detail = f"{shut}{tid} put into {rid} from {src}"
        return self._record_change(rid, detail)

    def _record_change(self, rid: str, detail: str) -> bool:
        self._record(FaultEvent(self._step, "contents_changed", None, rid, detail))
        return True

    def _destination(self, w: World, tid: str, exclude: set[str]) -> str | None:
        cls = w.things[tid].cls
        dests = sorted(
            r.id
            for r in w.things.values()
            if r.kind == "receptacle"
            and r.cls not in NOT_DESTINATIONS
            and r.id not in exclude
            and vocab.accepts(r.cls, cls)
        )
        return self._world_rng.choice(dests) if dests else None

    # -- perception ----------------------------------------------------------------------------------------------
    def _perceive(self, obs: Observation) -> Observation:
        """Drop missed detections, and remember what the agent was shown (the candidates of world changes)."""
        self._step, self._over = obs.step, obs.done
        if self.drop_views:
            held = obs.held_object
            kept = self.miss_detections(
                obs.objects, obs.step, lambda v: v.object_id == held, lambda v: v.object_id
            )
            if len(kept) != len(obs.objects):
                obs = dataclasses.replace(obs, objects=tuple(kept))
        for v in obs.objects:
            self._seen.add(v.object_id)
            if v.is_receptacle and v.state.is_open:
                self._seen_open.add(v.object_id)
        return obs

    def miss_detections(
        self,
        detections: Iterable[D],
        step: int,
        keep: Callable[[D], bool] | None = None,
        name: Callable[[D], str] = lambda d: f"{getattr(d, 'cls', '?')}@{d.distance:.2f}m",
    ) -> list[D]:
        """The detections not missed at this step (``drop_missed`` with this episode's seeded stream); the misses
        are recorded as one ``detection_missed`` event naming each. Nothing is missed with the mode off."""
        items = list(detections)
        if "detection_missed" not in self.modes or self.config.rate <= 0:
            return items
        kept, missed = drop_missed(items, self.config.rate, self.visibility, self._see_rng, keep)
        if missed:
            names = ",".join(name(d) for d in missed)
            self._record(FaultEvent(step, "detection_missed", None, names, f"{len(missed)} missed"))
        return kept

    def _record(self, event: FaultEvent) -> None:
        self.events.append(event)

    def counts(self) -> dict[str, int]:
        """Injected faults by mode (every mode, zeros included); a missed-detection event counts its objects."""
        out = dict.fromkeys(FAULT_MODES, 0)
        for e in self.events:
            out[e.mode] += e.target.count(",") + 1 if e.mode == "detection_missed" and e.target else 1
        return out

    def trace_section(self) -> dict[str, Any]:
        """What the episode's trace records of the faults: the settings, the counts and every event in order."""
        return {
            "rate": self.config.rate,
            "modes": sorted(self.modes),
            "seed": self.config.seed,
            "counts": self.counts(),
            "events": [e.to_json() for e in self.events],
        }


def _relocate(w: World, tid: str, parent: str) -> None:
    """Put object ``tid`` (with what it holds) in ``parent``, keeping the world's child lists and caches right."""
    t = w.things[tid]
    if t.parent is not None:
        w.children[t.parent].remove(tid)
    t.parent = parent
    w.children.setdefault(parent, []).append(tid)
    w.version += 1  # the visibility and goal caches are keyed on it


def wrap(
    env: Environment, config: FaultConfig, visibility: float | None = None, drop_views: bool = True
) -> Environment:
    """``env`` wrapped in the fault injector when ``config.enabled``, else ``env`` itself. ``drop_views`` False
    for a perception that makes its own detections and misses them through ``FaultyEnv.miss_detections``."""
    return FaultyEnv(env, config, visibility, drop_views) if config.enabled else env
