"""HouseholdEnv: the built-in simulator behind the Environment protocol (ALFRED's actions, rules and limits).

Perception is ground truth and egocentric: each visible thing with its id, type, distance, state and box in the
300x300 view, plus the free floor in view (``navigable``); with ``render=True`` every observation also carries the
rendered frames (``egoagent.sim.render``). An interaction named by a mask is resolved on the instance frame as ALFRED's
``va_interact`` does (see ``object_at_mask``), and the thing it names is refused when it is beyond reach or not
visible. Refusals are written in AI2-THOR's words; ``egoagent.sim.refusals`` names their kinds. Goal progress is ALFRED's: the best number of goal
conditions met over all bindings of the goal's variables (``near`` = visible and within reach now).
"""

from __future__ import annotations

from egoagent.errors import UserError
from egoagent.formulas import AnyGoal, read_goal
from egoagent.goals import Kind
from egoagent.sim import vocab
from egoagent.sim.api import (
    ACTIONS,
    INTERACT_ACTIONS,
    VIEW_SIZE,
    Action,
    ObjectState,
    ObjectView,
    Observation,
    Pose,
    StepInfo,
    TaskSpec,
)
from egoagent.sim.config import SimConfig
from egoagent.sim.geometry import box, geometry, half_extent
from egoagent.sim.render import FIRST_THING, Frames, Renderer
from egoagent.sim.scenes import load_scene
from egoagent.sim.world import HAND, World

HELD_BOX = (VIEW_SIZE * 2 // 5, VIEW_SIZE * 2 // 3, VIEW_SIZE * 3 // 5, VIEW_SIZE * 9 // 10)


class HouseholdEnv:
    """One episode at a time on an ALFRED floor plan: ``reset(task)``, then ``step(action)`` until ``done``."""

    def __init__(self, config: SimConfig | None = None, *, render: bool | None = None) -> None:
        self.config = config or SimConfig.model_validate({})
        self.render = self.config.render if render is None else render  # attach frames to every observation
        self.noise = self.config.render_noise  # RGB sensor noise (fraction of 255), seeded per episode
        self._renderer: Renderer | None = None
        self._frames: tuple[tuple[object, ...], Frames] | None = None
        self.world: World | None = None
        self.task: TaskSpec | None = None
        self.goal: AnyGoal | None = None
        self.seen: set[str] = set()
        self.steps = 0
        self.failures = 0
        self._goal_cache: tuple[object, tuple[int, int]] | None = None
        self._props: dict[str, frozenset[str]] = {}
        self._kinds: dict[str, str] = {}  # class -> its things' kind, for this episode's world

    @property
    def unwrapped(self) -> HouseholdEnv:
        """The simulator itself (what a wrapper's ``unwrapped`` reaches, as in Gymnasium)."""
        return self

    # -- protocol ------------------------------------------------------------------------------------------------
    def reset(self, task: TaskSpec) -> Observation:
        load_scene(task.floor_plan)  # UserError for an unknown scene
        geo = geometry(task.floor_plan, self.config.visibility_distance)
        x, z, rot, hor = task.start_pose
        self.world = World(geo, task.world, Pose(float(x), float(z), int(rot) % 360, int(hor)))
        self.task = task
        self.goal = read_goal(task.goal) if task.goal else None
        self._kinds = {t.cls: t.kind for t in self.world.things.values()}
        self.seen = set()  # every thing that has been in view this episode (for evaluation only)
        self.steps = self.failures = 0
        self._goal_cache = None
        self._renderer, self._frames = None, None
        return self._observe(None, True, "")

    def step(self, action: Action) -> tuple[Observation, float, StepInfo]:
        w = self._require()
        if action.name not in ACTIONS:
            raise UserError(f"unknown action {action.name!r}", f"use one of {', '.join(ACTIONS)}")
        if self.done_reason() is not None:
            obs = self._observe(action.name, False, "the episode is over")
            return obs, 0.0, self._info(False, "the episode is over")
        target = action.object_id
        err = ""
        by_mask = action.name in INTERACT_ACTIONS and target is None and action.mask is not None
        if by_mask:
            target = self.object_at_mask(action.mask)
            if target is None:
                err = f"{action.name} failed: Bad interact mask"
            else:
                err = self._reach_refusal(target)
        if not err:
            err = w.apply(action.name, target, seen=by_mask)
        self.steps += 1
        if err:
            self.failures += 1
        obs = self._observe(action.name, not err, err)
        return obs, 1.0, self._info(not err, err)

    # -- queries -------------------------------------------------------------------------------------------------
    def done_reason(self) -> str | None:
        if self.steps >= self.config.max_steps:
            return "max_steps"
        if self.failures >= self.config.max_failures:
            return "max_failures"
        return None

    def goal_progress(self) -> tuple[int, int]:
        """(conditions met, conditions total) of the task's goal in the current world."""
        w = self._require()
        if self.goal is None:
            return 0, 0
        near = "near" in self.goal.predicates
        key = (w.version, w.pose if near else None)
        if self._goal_cache is None or self._goal_cache[0] != key:
            self._goal_cache = (key, self.goal.evaluate(self.candidates(), self.truth, self.kind_of_class))
        return self._goal_cache[1]

    def kind_of_class(self, cls: str) -> Kind:
        """A class's kind in the goal vocabulary: ``receptacle`` for the static receptacles, else ``obj``."""
        return "receptacle" if self._kinds.get(cls) == "receptacle" else "obj"

    def never_seen(self, classes: frozenset[str] | None) -> set[str]:
        """Things of ``classes`` (None: of any class) that have not been in view once this episode."""
        return {
            t.id
            for t in self._require().things.values()
            if t.id not in self.seen and (classes is None or t.cls in classes)
        }

    def hidden_classes(self) -> set[str]:
        """Classes with an instance inside a closed receptacle now (for diagnosing "object not found")."""
        w = self._require()
        return {t.cls for t in w.things.values() if t.kind == "object" and w.enclosed(t.id)}

    def candidates(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for t in self._require().things.values():
            out.setdefault(t.cls, []).append(t.id)
        return out

    def truth(self, predicate: str, args: tuple[str, ...]) -> bool:
        """Whether a goal predicate holds of concrete things now."""
        w = self._require()
        t = w.things[args[0]]
        if predicate == "inReceptacle":
            return args[1] in w.ancestors(t.id)
        if predicate == "inReceptacleObject":
            return t.parent == args[1]
        if predicate == "holds":
            return w.held == t.id
        if predicate == "near":  # with frames, visibility follows them (ALFRED's 10 pixels, within reach)
            return t.id in (self.frame_interactable() if self.render else w.visible_cache())
        attr = {
            "isHeated": "is_hot",
            "isCooled": "is_cool",
            "isCleaned": "is_clean",
            "isSliced": "is_sliced",
            "isToggled": "is_toggled",
            "isOpen": "is_open",
        }[predicate]
        return bool(getattr(t, attr))

    def frames(self) -> Frames:
        """The rendered view of the current state (cached until the world or the pose changes)."""
        w = self._require()
        key = (w.version, w.pose, w.held)
        if self._frames is None or self._frames[0] != key:
            if self._renderer is None:
                self._renderer = Renderer(noise=self.noise, seed=self.task.seed if self.task else 0)
            self._frames = (key, self._renderer.render(w))
        return self._frames[1]

    def mask_candidates(self, mask: object) -> list[tuple[str, float]]:
        """ALFRED's ``va_interact`` ranking: the things under the mask in the instance frame with their IoU, best
        first; only the held object and what allows no interaction (structure: walls, floor, furniture) dropped.
        There is no minimum overlap, and nothing is dropped for its distance: the top thing beyond reach is refused
        afterwards, as AI2-THOR refuses it (``step``), not replaced by a nearer one."""
        import numpy as np

        w = self._require()
        m = np.asarray(mask, dtype=bool)
        if m.shape != (VIEW_SIZE, VIEW_SIZE):
            raise UserError(f"an interaction mask must be {VIEW_SIZE}x{VIEW_SIZE}, got {m.shape}")
        fr = self.frames()
        inst = fr.instance
        under = np.bincount(inst[m], minlength=1)
        total = np.bincount(inst.ravel(), minlength=len(under))
        area = int(m.sum())
        out = []
        for i in np.nonzero(under)[0]:
            name = fr.names.get(int(i))
            if int(i) < FIRST_THING or name is None or name == w.held:
                continue
            inter = int(under[i])
            out.append((name, inter / (area + int(total[i]) - inter)))
        out.sort(key=lambda p: (-p[1], p[0]))
        return out

    def frame_interactable(self) -> dict[str, float]:
        """Things interactable by the frames: at least 10 pixels, within reach of their drawn centre."""
        from egoagent.sim.camera_visibility import interactable_in_frames

        return interactable_in_frames(self.frames(), self._require(), distance=self.drawn_distance)

    def drawn_distance(self, tid: str) -> float:
        """Horizontal metres from the agent to a thing's centre as the renderer draws it (its recorded place when
        it is not drawn)."""
        import math

        w = self._require()
        if self._renderer is None:
            self.frames()
        assert self._renderer is not None
        box = self._renderer.model(w).boxes.get(tid)
        if box is None:
            return w.distance(tid)
        c = (box[0] + box[1]) / 2
        return math.hypot(float(c[0]) - w.pose.x, float(c[2]) - w.pose.z)

    def _reach_refusal(self, target: str) -> str:
        """The simulator's refusal of the thing a mask named, as AI2-THOR refuses it after ``va_interact`` chose it:
        "not visible" when fewer than ALFRED's 10 of its pixels are drawn, "beyond reach" when its drawn centre is
        farther than the visibility distance; "" when it may be acted on."""
        from egoagent.sim.camera_visibility import MIN_PIXELS

        w = self._require()
        fr = self.frames()
        i = fr.ids_of(target)
        if i is None or int((fr.instance == i).sum()) < MIN_PIXELS:
            return f"{target} is not visible"
        d = self.drawn_distance(target)
        if d > w.geo.visibility:
            return f"{target} is beyond reach ({d:.2f} m, reach {w.geo.visibility} m)"
        return ""

    def object_at_mask(self, mask: object) -> str | None:
        """The thing an interaction mask names (the top of ``mask_candidates``), None when nothing is left."""
        ranked = self.mask_candidates(mask)
        return ranked[0][0] if ranked else None

    # -- internals -----------------------------------------------------------------------------------------------
    def _require(self) -> World:
        if self.world is None:
            raise UserError("the environment has no episode", "call reset(task) first")
        return self.world

    def _info(self, ok: bool, err: str) -> StepInfo:
        met, total = self.goal_progress()
        return StepInfo(success=ok, error=err, goal_met=met, goal_total=total, done_reason=self.done_reason())

    def _views(self) -> list[ObjectView]:
        w = self._require()
        seen = {rid: (d, b) for rid, d, b in w.geo.seen(w.pose)}
        out = []
        for tid, dist in w.visible_cache().items():
            t = w.things[tid]
            if t.kind == "receptacle":
                bb = seen[tid][1]
            elif w.anchor(tid) == HAND:
                bb = HELD_BOX
            else:
                bb = box(w.pose, w.position(tid), half_extent(t.cls)) or seen[w.anchor(tid)][1]
            props = self._props.get(t.cls)
            if props is None:
                props = self._props[t.cls] = vocab.properties(t.cls)
            out.append(
                ObjectView(
                    object_id=tid,
                    object_type=t.cls,
                    distance=round(dist, 3),
                    bbox=bb,
                    state=ObjectState(
                        t.is_open, t.is_toggled, t.is_hot, t.is_cool, t.is_clean, t.is_dirty, t.is_sliced
                    ),
                    # objects: their container; fixtures (faucets, lamps): the receptacle they stand at
                    parent_id=t.parent if t.kind == "object" else t.host,
                    is_receptacle=t.kind == "receptacle",
                    properties=props,
                )
            )
        return out

    def _observe(self, last: str | None, ok: bool, err: str) -> Observation:
        w = self._require()
        views = tuple(self._views())
        self.seen.update(v.object_id for v in views)
        return Observation(
            pose=w.pose,
            held_object=w.held,
            objects=views,
            navigable=w.geo.navigable(w.pose),
            last_action=last,
            success=ok,
            error=err,
            step=self.steps,
            failures=self.failures,
            done=self.done_reason() is not None,
            frames=self.frames() if self.render else None,
        )
