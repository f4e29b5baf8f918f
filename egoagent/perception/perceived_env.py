"""The simulator as seen through perception: observations made of tracked instances, actions sent as masks.

``PerceivedEnv`` wraps a rendering simulator (``egoagent.sim.api.Environment`` whose observations carry frames)
and keeps that protocol, so the ALFRED mental state and skills run on it unchanged, but nothing of the simulator's
ground truth reaches them:

- Each observation's objects are the tracker's instances (``Mug_2``) within reach and in the current frame, with the
  container inferred from geometry, open or closed from what was seen (inside it, or a hollow in its depth) and
  done, a lamp on or off as its shade was seen (``egoagent.perception.lamps``), and the other states (heated,
  cooled, cleaned, sliced, switched on) from what the agent did, by ALFRED's rules (a heatable thing in a microwave
  that was turned on is hot). The free floor is what depth showed. The held object is the one the agent picked up.
- A refusal reaches the agent as its kind alone (``egoagent.sim.refusals``: "already_open", "out_of_reach", ...),
  never the simulator's words with their ids and classes; the kind is what it reads ("already_open" makes the
  track open, "not_pickupable" says the track is not what it seemed). The simulator's words go to the trace only
  (``StepInfo.sim_error``).
- An interaction naming a track is sent as that track's mask in the current frame; a track not in the frame is sent
  with an empty mask, which the simulator refuses (bad_interact_mask), a failure that counts. The simulator picks
  the target from the mask (``HouseholdEnv.object_at_mask``): a wrong association acts on the wrong thing, and a
  thing beyond reach under most of the mask is refused (out_of_reach).
- The perception, and the observation's ``frames``, get only what the mode may see (``egoagent.perception.views``:
  RGB alone in ``learned``; RGB, depth and a frame-local instance labelling with its classes in ``gt-frames``).
- The pose is the agent's own odometry: the start pose, then each successful move, turn and look added to it.
- With a fault injector (``egoagent.sim.faults.FaultyEnv``) inside it, its missed-detection rule (rate x distance /
  visibility, seeded) drops detections before they are tracked, and each miss is recorded as its fault.

Only the ``Environment`` protocol (``reset``, ``step``) is offered: nothing of the simulator is forwarded. Evaluation
(goal progress, the classes hidden in closed receptacles, the trace's diagnosis) reaches the simulator through
``unwrapped``, which the agent's side never reads.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import numpy as np

from egoagent.perception.api import Detection, Percept, Perception
from egoagent.perception.gt_frames import GtFramesPerception
from egoagent.perception.tracking import Track, Tracker
from egoagent.perception.views import GT_FRAMES_SEES, view_of
from egoagent.sim import vocab
from egoagent.sim.api import (
    INTERACT_ACTIONS,
    VIEW_SIZE,
    Action,
    Environment,
    ObjectState,
    ObjectView,
    Observation,
    Pose,
    StepInfo,
    TaskSpec,
)
from egoagent.sim.geometry import HEADINGS, HORIZON_STEP
from egoagent.sim.refusals import REFUTING, Refusal, kind_of

GRID = 0.25
# metres: a track this close to the edge of reach is not offered (its place is an estimate, and what stands at it,
# a faucet at the back of its basin, may be farther)
REACH_MARGIN = 0.25
SMALL_MARGIN = 0.08  # metres: a small thing's (not a receptacle's) margin is this plus half its seen width
EMPTY_MASK = np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)
EMPTY_MASK.flags.writeable = False
REFUTED_MARGIN = 0.15  # metres around a refuted track's box where a new track of its class is that blob again
HAND_FRAMES = 3  # frames after a pick-up whose in-hand pixels are summed to judge the held thing's class
HAND_EVIDENCE = 150  # in-hand pixels, summed, before the held thing's class is judged
HAND_MAJORITY = 2.0  # times the held class's in-hand pixels another class must show to refute the held track


@dataclasses.dataclass
class Believed:
    """States the agent infers for one track from what it did (the frames do not show them), and a lamp's light as
    it was last seen."""

    is_toggled: bool = False
    is_hot: bool = False
    is_cool: bool = False
    is_clean: bool = False
    is_sliced: bool = False


def _bbox(mask: np.ndarray) -> tuple[int, int, int, int]:
    rows = np.flatnonzero(mask.any(1))
    cols = np.flatnonzero(mask.any(0))
    if not len(rows):
        return (0, 0, 0, 0)
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


class PerceivedEnv:
    """A simulator seen through a Perception and a Tracker (see the module docstring)."""

    def __init__(
        self, env: Environment, perception: Perception | None = None, visibility: float | None = None
    ) -> None:
        self.env = env
        self.perception = perception or GtFramesPerception()
        # how far the perception's outputs are trusted to act on (ground-truth frames: fully): its depth's relative
        # error, widening the reach margin; the pixels a track must have shown before it is acted on (static
        # receptacles, other things); whether what shows in the hand says what the agent holds (``_check_held``);
        # whether its classes come from a class map (what shows in the hand is then the held thing, any class)
        self.depth_error = float(getattr(self.perception, "depth_error", 0.0))
        self.act_pixels: tuple[int, int] = tuple(getattr(self.perception, "act_pixels", (0, 0)))  # type: ignore[assignment]
        self.reads_hand = bool(getattr(self.perception, "reads_hand", True))
        self.learned_classes = bool(getattr(self.perception, "learned_classes", False))
        self.sees: frozenset[str] = frozenset(getattr(self.perception, "sees", GT_FRAMES_SEES))
        self.pose: Pose | None = None  # the agent's odometry: its start pose plus its own successful motions
        self.tracker = Tracker(self.learned_classes, self.depth_error)
        self.believed: dict[str, Believed] = {}
        # the agent's reach (metres): given, or the simulator's setting of it
        self.visibility = (
            float(visibility)
            if visibility is not None
            else float(getattr(getattr(env, "config", None), "visibility_distance", 1.5))
        )
        self.last_percept: Percept | None = None
        self.blocked: set[tuple[int, int]] = (
            set()
        )  # cells a MoveAhead into failed: never offered as free again
        self.missed = 0  # detections dropped by the fault injector's rule this episode
        self.obstacles: set[tuple[int, int]] = set()  # cells depth showed an obstacle in (and no floor)
        self.floor_seen: set[tuple[int, int]] = set()  # cells whose floor depth showed free (not assumed so)
        self.just_put: str | None = None  # the track the last action put down (see ``_convert``)
        # the tracks whose inferred states the last action changed (a thing heated in the closed microwave the
        # agent turned on): told to the agent with that observation, seen or not (see ``_convert``)
        self.changed: set[str] = set()
        # (track, cell) pairs where an interaction sent with the track's mask named nothing within reach
        self.out_of_reach: set[tuple[str, tuple[int, int]]] = set()
        # tracks whose mask named a thing that cannot do what was asked ("X is not pickupable"): not what they
        # seemed (a class map's blob on a safe taken for a pillow), never offered again; they keep absorbing
        # their own re-detections, so the same blob does not come back as a new track
        self.refuted: set[str] = set()
        # (class, box) of each refuted track: a later track of its class there is the same wrong blob
        self.refuted_places: list[tuple[str, tuple[float, ...], tuple[float, ...]]] = []
        # since the last pick-up: frames judged, and pixels per class seen in the hand (``_check_held``)
        self.hand_frames = 0
        self.hand_votes: dict[str, int] = {}
        self.relabelled: list[tuple[str, str]] = []  # (refuted held track, the track it turned out to be)

    @property
    def unwrapped(self) -> Any:
        """The simulator under every wrapper, for evaluation (goal progress, diagnosis); never the agent's."""
        inner: Any = self.env
        while "env" in vars(inner):
            inner = vars(inner)["env"]
        return inner

    # -- protocol ------------------------------------------------------------------------------------------------
    def reset(self, task: TaskSpec) -> Observation:
        # where the episode's time goes, in seconds: the simulator with its renderer (``world``), the Perception
        # (``perception``: the network in the learned mode) and the rest of turning a percept into tracks and
        # views (``tracking``)
        self.seconds = {"world": 0.0, "perception": 0.0, "tracking": 0.0}
        self.tracker = Tracker(self.learned_classes, self.depth_error)
        self.believed = {}
        self.blocked = set()
        self.obstacles = set()
        self.floor_seen = set()
        self.missed = 0
        self.just_put = None
        self.changed = set()
        self.out_of_reach = set()
        self.refuted = set()
        self.refuted_places = []
        self.hand_frames, self.hand_votes, self.relabelled = 0, {}, []
        # the odometry's origin: where the agent starts (its own frame; every later pose is its own motions)
        x, z, rot, hor = task.start_pose
        self.pose = Pose(float(x), float(z), int(rot) % 360, int(hor))
        t = time.perf_counter()
        obs = self.env.reset(task)
        self.seconds["world"] += time.perf_counter() - t
        return self._timed_convert(obs, "")

    def step(self, action: Action) -> tuple[Observation, float, StepInfo]:
        sent = self._as_mask(action)
        self.just_put = None
        self.changed = set()
        before = self.pose
        t = time.perf_counter()
        obs, cost, info = self.env.step(sent)
        self.seconds["world"] += time.perf_counter() - t
        told = ""
        if info.success:
            self._moved(action)
            self._did(action)
        else:
            kind = kind_of(info.error)
            told = kind.value
            self._told(action, kind)
            if action.name == "MoveAhead" and before is not None:  # the cell ahead is not floor to stand on
                th = math.radians(before.rotation)
                self.blocked.add(
                    (round(before.x / GRID + math.sin(th)), round(before.z / GRID + math.cos(th)))
                )
        info = dataclasses.replace(info, error=told, sim_error=info.sim_error or info.error)
        return self._timed_convert(obs, told), cost, info

    def _timed_convert(self, obs: Observation, told: str) -> Observation:
        """``_convert``, its time split: what ``_convert`` spent in the Perception is counted there, the rest is
        tracking."""
        t, before = time.perf_counter(), self.seconds["perception"]
        seen = self._convert(obs, told)
        self.seconds["tracking"] += time.perf_counter() - t - (self.seconds["perception"] - before)
        return seen

    def _moved(self, action: Action) -> None:
        """Odometry: a successful motion moves the agent's pose as the action says (a step of ``GRID`` ahead, a
        quarter turn, a ``HORIZON_STEP`` look)."""
        p = self.pose
        assert p is not None, "step() before reset()"
        if action.name == "MoveAhead":
            fx, fz = HEADINGS[p.rotation]
            # a step of the 0.25 m grid: from the cell it stands in to the next one
            x, z = (round(p.x / GRID) + fx) * GRID, (round(p.z / GRID) + fz) * GRID
            self.pose = Pose(x, z, p.rotation, p.horizon)
        elif action.name in ("RotateLeft", "RotateRight"):
            turn = -90 if action.name == "RotateLeft" else 90
            self.pose = Pose(p.x, p.z, (p.rotation + turn) % 360, p.horizon)
        elif action.name in ("LookUp", "LookDown"):
            look = -HORIZON_STEP if action.name == "LookUp" else HORIZON_STEP
            self.pose = Pose(p.x, p.z, p.rotation, p.horizon + look)

    # -- actions -------------------------------------------------------------------------------------------------
    def _as_mask(self, action: Action) -> Action:
        if action.name not in INTERACT_ACTIONS or action.object_id is None:
            return action
        t = self.tracker.tracks.get(action.object_id)
        mask = t.mask if t is not None and t.mask is not None else EMPTY_MASK
        return Action(action.name, None, mask)

    def _did(self, action: Action) -> None:
        """Fold a successful action's known effects into the tracks' beliefs."""
        tid = action.object_id
        tr = self.tracker
        if tid is None or action.name not in INTERACT_ACTIONS:
            return
        b = self.believed.setdefault(tid, Believed())
        if action.name == "PickupObject":
            tr.set_held(tid)
            self.hand_frames, self.hand_votes = 0, {}  # what is in the hand is judged afresh
        elif action.name == "PutObject":
            held = tr.held
            if held is not None:
                tr.set_put(held, tid)  # found again in the next frame, where it was put
                self.just_put = held
            tr.set_held(None)
        elif action.name in ("OpenObject", "CloseObject"):
            tr.set_open(tid, action.name == "OpenObject", acted=True)
        elif action.name in ("ToggleObjectOn", "ToggleObjectOff"):
            b.is_toggled = action.name == "ToggleObjectOn"
        elif action.name == "SliceObject":
            b.is_sliced = True
        before = {k: dataclasses.replace(v) for k, v in self.believed.items()}
        self._effects()
        self.changed = {k for k, v in self.believed.items() if v != before.get(k, Believed())}

    def _told(self, action: Action, kind: Refusal) -> None:
        """What a refusal's kind says about the target (the agent is told nothing else: no id, no class)."""
        tid = action.object_id
        if tid is None or tid not in self.tracker.tracks:
            return
        t = self.tracker.tracks[tid]
        bad_mask = kind is Refusal.BAD_INTERACT_MASK and t.mask is not None and bool(t.mask.any())
        if kind in (Refusal.OUT_OF_REACH, Refusal.NOT_VISIBLE) or bad_mask:
            # what the track's mask named is beyond reach (its place was underestimated: a mug deep in a fridge),
            # or a mask in the frame named nothing: not offered from this cell again
            pose = self.last_percept.pose if self.last_percept is not None else None  # where it was sent from
            if pose is not None and t.mask is not None and t.mask.any():
                self.out_of_reach.add((tid, (round(pose.x / GRID), round(pose.z / GRID))))
        elif kind in REFUTING or kind is Refusal.CANNOT_PLACE_THERE:
            # the thing under the mask cannot do what was asked: the track is not what it seemed (a put the
            # receptacle refused: the receptacle track is taken to be the wrong one, the held thing is judged by
            # what shows in the hand, ``_check_held``)
            self._refute(t)
        elif kind in (Refusal.ALREADY_OPEN, Refusal.ALREADY_CLOSED):
            self.tracker.set_open(tid, kind is Refusal.ALREADY_OPEN)
        elif kind is Refusal.CLOSED and action.name == "PutObject":
            self.tracker.set_open(tid, False)
        elif kind in (Refusal.ALREADY_ON, Refusal.ALREADY_OFF):
            self.believed.setdefault(tid, Believed()).is_toggled = kind is Refusal.ALREADY_ON

    def _refute(self, t: Track) -> None:
        self.refuted.add(t.track_id)
        if t.position is not None:
            lo = t.lo if t.lo is not None else t.position
            hi = t.hi if t.hi is not None else t.position
            self.refuted_places.append((t.cls, lo, hi))

    def _check_held(self, given: list[tuple[Detection, Track]]) -> None:
        """After a pick-up, what shows in the hand says what was picked up. Over the first ``HAND_FRAMES`` frames,
        the pixels of the pickupable detections the tracker gave to the held track (``tracking.in_hand``) are summed
        per class. When another class shows ``HAND_MAJORITY`` times the held track's (a wrong blob of the class map
        was taken for the target, and the thing under its mask was picked up), the held track is refuted and a new
        track of that class is the held thing: the agent knows it holds something else, and replans."""
        tr = self.tracker
        held = tr.tracks.get(tr.held or "")
        if held is None or self.hand_frames >= HAND_FRAMES or not self.reads_hand:
            return
        self.hand_frames += 1
        for d, t in given:
            if t is held and (d.cls in vocab.PICKUPABLE or d.cls in vocab.PIECES):
                self.hand_votes[d.cls] = self.hand_votes.get(d.cls, 0) + d.pixels
        votes = self.hand_votes
        if sum(votes.values()) < HAND_EVIDENCE:
            return
        best = max(votes, key=lambda c: (votes[c], c))
        if best == held.cls or votes[best] < HAND_MAJORITY * votes.get(held.cls, 0):
            return
        self._relabel_held(best)
        self.hand_frames = HAND_FRAMES  # judged

    def _relabel_held(self, cls: str) -> None:
        """The held thing is of ``cls``, not the held track's class: the track is refuted (it was a wrong blob) and
        a new track of ``cls`` is held, with what the agent did to it."""
        tr = self.tracker
        old = tr.tracks[tr.held or ""]
        self.refuted.add(old.track_id)
        new = tr.hold_new(cls)
        b = self.believed.pop(old.track_id, None)
        if b is not None:
            self.believed[new.track_id] = b
        self.relabelled.append((old.track_id, new.track_id))

    def _refute_at_refuted_places(self) -> None:
        """A track of a refuted track's class whose place is in that track's box (with ``REFUTED_MARGIN``) is
        refuted too: the same wrong blob, taken for a new thing."""
        if not self.refuted_places:
            return
        m = REFUTED_MARGIN
        for t in self.tracker.tracks.values():
            if t.track_id in self.refuted or t.position is None or t.track_id == self.tracker.held:
                continue
            p = t.position
            if any(
                c == t.cls and all(lo[k] - m <= p[k] <= hi[k] + m for k in range(3))
                for c, lo, hi in self.refuted_places
            ):
                self.refuted.add(t.track_id)

    def _effects(self) -> None:
        """ALFRED's appliance rules over the tracks: a running microwave heats, the fridge cools, a running faucet
        cleans what is in its basin."""
        tr = self.tracker
        appliances = [r for r in tr.tracks.values() if r.cls in ("Microwave", "Fridge", "Faucet")]
        if not appliances:
            return
        contents: dict[str, list[Track]] = {}
        for t in tr.tracks.values():
            if t.parent is not None:
                contents.setdefault(t.parent, []).append(t)
        for r in appliances:
            rb = self.believed.get(r.track_id, Believed())
            inside = contents.get(r.track_id, [])
            if r.cls == "Microwave" and rb.is_toggled:
                for t in inside:
                    if t.cls in vocab.HEATABLE or t.cls in vocab.HEATABLE_PIECES:
                        self.believed.setdefault(t.track_id, Believed()).is_hot = True
            elif r.cls == "Fridge":
                for t in inside:
                    if t.cls in vocab.COOLABLE or t.cls in vocab.COOLABLE_PIECES:
                        self.believed.setdefault(t.track_id, Believed()).is_cool = True
            elif r.cls == "Faucet" and rb.is_toggled and r.parent is not None:
                basin = tr.container(r.parent)
                for t in tr.tracks.values():
                    if (
                        t.parent is not None
                        and tr.container(t.parent) == basin
                        and (t.cls in vocab.CLEANABLE or t.cls in vocab.CLEANABLE_PIECES)
                    ):
                        self.believed.setdefault(t.track_id, Believed()).is_clean = True

    # -- observations --------------------------------------------------------------------------------------------
    def _missed(self, percept: Percept, obs: Observation) -> Percept:
        """The fault injector's missed-detection rule on these detections, when one is inside (it records them)."""
        from egoagent.sim.faults import FaultyEnv

        inner: Any = self.env
        while inner is not None and not isinstance(inner, FaultyEnv):
            inner = inner.__dict__.get("env")
        if inner is None:
            return percept
        held = self.tracker.tracks.get(self.tracker.held or "")
        before = len(percept.detections)
        kept = inner.miss_detections(
            percept.detections,
            obs.step,
            keep=lambda d: held is not None and d.cls == held.cls and d.distance <= 0.8,
        )
        self.missed += before - len(kept)
        return dataclasses.replace(percept, detections=kept)

    def _convert(self, obs: Observation, told: str) -> Observation:
        """The agent's observation of the simulator's ``obs``: tracks, free floor, the odometry pose, the mode's
        view of the frames, and ``told``, the refusal's kind, as its error."""
        assert self.pose is not None, "step() before reset()"
        if obs.frames is None:
            from egoagent.errors import UserError

            raise UserError(
                f"{self.perception.mode} perception needs rendered frames",
                "run the simulator with rendering on (render=True)",
            )
        view = view_of(obs.frames, self.sees)
        # what the perception is given: the view and the odometry pose, nothing of the simulator's observation
        sensed = Observation(pose=self.pose, held_object=None, objects=(), frames=view, step=obs.step)
        t0 = time.perf_counter()
        raw = self.perception.perceive(sensed)
        self.seconds["perception"] += time.perf_counter() - t0
        percept = self._missed(raw, obs)
        self.last_percept = percept
        given = self.tracker.update(percept)
        self._unsure_which_put()
        # a lamp seen lit or dark is on or off, a receptacle seen hollow is open, whatever was believed
        for d, t in given:
            if d.lit is not None:
                self.believed.setdefault(t.track_id, Believed()).is_toggled = d.lit
            if d.shows_open and t.is_open is not True:
                self.tracker.set_open(t.track_id, True)
        self._check_held(given)
        self._refute_at_refuted_places()
        self._effects()
        held = self.tracker.held
        views, sighted = [], []
        for t in self.tracker.in_view():
            if t.track_id in self.refuted or t.fused_into is not None:
                continue
            if self._within_reach(t, sensed) and self._trusted(t):
                views.append(self._view(t, sensed, 0.3 if t.track_id == held else None))
            elif t.position is not None:
                # beyond reach, or too small a blob to act on yet: a sighting, to be seen closer
                p = t.position
                sighted.append((t.track_id, t.cls, round(p[0], 3), round(p[2], 3), round(p[1], 3)))
        if held is not None and all(v.object_id != held for v in views):
            views.append(self._view(self.tracker.tracks[held], sensed, distance=0.3))
        put = self.tracker.tracks.get(self.just_put or "")
        if put is not None and put.position is None and all(v.object_id != put.track_id for v in views):
            # what the agent just put down is where it put it, seen or not (inside a safe below the view, say):
            # its container is its belief until it is seen again or picked up
            box = self.tracker.tracks.get(put.parent or "")
            at = box.position if box is not None and box.position is not None else None
            near = math.hypot(at[0] - self.pose.x, at[2] - self.pose.z) if at is not None else 0.5
            views.append(self._view(put, sensed, distance=near))
        for tid in sorted(self.changed):
            # what the agent's action changed out of sight (heated inside the closed microwave it turned on): told
            # with this observation, where the agent believes it (in its container), without a mask to act by
            ch = self.tracker.tracks.get(tid)
            if ch is None or ch.parent is None or ch.track_id in self.refuted or ch.fused_into is not None:
                continue
            if ch.mask is not None or any(v.object_id == tid for v in views):  # in the frame: as perceived
                continue
            box = self.tracker.tracks.get(ch.parent)
            at = ch.position or (box.position if box is not None else None)
            near = math.hypot(at[0] - self.pose.x, at[2] - self.pose.z) if at is not None else 0.5
            views.append(self._view(ch, sensed, distance=near))
        self.obstacles |= percept.obstacle_cells
        self.floor_seen |= percept.free_cells - percept.blind_cells
        self.obstacles -= self.floor_seen  # its floor was seen
        free = percept.free_cells - self.blocked - (percept.blind_cells & self.obstacles)
        nav = tuple(sorted((a * GRID, b * GRID) for a, b in free))
        # a cell only ever assumed free (under the view's lower edge) that depth now shows an obstacle in is taken
        # back; one whose floor was seen keeps it (an overhanging top seen from elsewhere is no obstacle)
        taken_back = percept.obstacle_cells - self.floor_seen
        seen_blocked = tuple(sorted((a * GRID, b * GRID) for a, b in taken_back))
        return Observation(
            pose=self.pose,
            held_object=held,
            objects=tuple(views),
            navigable=nav,
            last_action=obs.last_action,
            blocked=seen_blocked,
            sighted=tuple(sighted),
            success=obs.success,
            error=told,
            step=obs.step,
            failures=obs.failures,
            done=obs.done,
            frames=view,
        )

    def _unsure_which_put(self) -> None:
        """Which of two like things at a container is the one the agent put there is not known (the tracker's
        ``ambiguous`` pairs): what the agent did to that one (washed, heated, cooled) is believed of neither, so a
        goal over every one of them does it again instead of being believed of the wrong one."""
        for put, other in self.tracker.ambiguous:
            a = self.believed.setdefault(put, Believed())
            b = self.believed.setdefault(other, Believed())
            for k in ("is_hot", "is_cool", "is_clean"):
                both = getattr(a, k) and getattr(b, k)
                setattr(a, k, both)
                setattr(b, k, both)

    def _within_reach(self, t: Track, obs: Observation) -> bool:
        if t.track_id == self.tracker.held:
            return True
        if t.position is None:
            return False
        if (t.track_id, (round(obs.pose.x / GRID), round(obs.pose.z / GRID))) in self.out_of_reach:
            return False
        d = math.hypot(t.position[0] - obs.pose.x, t.position[2] - obs.pose.z)
        margin = REACH_MARGIN
        if t.cls not in vocab.STATIC_RECEPTACLES and t.lo is not None and t.hi is not None:
            # a small thing's place is off by at most about half its size (depth sees its near side)
            margin = min(REACH_MARGIN, SMALL_MARGIN + max(t.hi[0] - t.lo[0], t.hi[2] - t.lo[2]) / 2)
        # and a predicted depth is off by its relative error: a thing believed at 1.2 m may be drawn at 1.6 m, and
        # an interaction sent to it is refused ("Bad interact mask") and counts as a failure
        return d * (1.0 + self.depth_error) <= self.visibility - margin

    def _trusted(self, t: Track) -> bool:
        """Whether a track has shown enough of itself to be acted on: a blob of the class map that never showed
        ``act_pixels`` is mostly of the wrong class (see ``egoagent.perception.learned.perception.ACT_PIXELS``), and
        acting on it is a refusal that counts."""
        if t.track_id == self.tracker.held:
            return True
        receptacle, thing = self.act_pixels
        return t.peak_pixels >= (receptacle if t.cls in vocab.STATIC_RECEPTACLES else thing)

    def _view(self, t: Track, obs: Observation, distance: float | None = None) -> ObjectView:
        b = self.believed.get(t.track_id, Believed())
        if distance is None:
            assert t.position is not None
            distance = math.hypot(t.position[0] - obs.pose.x, t.position[2] - obs.pose.z)
        state = ObjectState(
            is_open=bool(t.is_open),
            is_toggled=b.is_toggled,
            is_hot=b.is_hot,
            is_cool=b.is_cool,
            is_clean=b.is_clean,
            is_dirty=False,  # not seen, and never needed: cleaning is what the goals ask for
            is_sliced=b.is_sliced,
        )
        return ObjectView(
            object_id=t.track_id,
            object_type=t.cls,
            distance=round(distance, 3),
            bbox=_bbox(t.mask) if t.mask is not None else (0, 0, 0, 0),
            state=state,
            parent_id=t.parent,
            is_receptacle=t.cls in vocab.STATIC_RECEPTACLES,
            properties=vocab.properties(t.cls),
            position=t.position,
        )

    # -- for tests and the trace ------------------------------------------------------------------------------------
    def detections(self) -> list[Detection]:
        return list(self.last_percept.detections) if self.last_percept else []
