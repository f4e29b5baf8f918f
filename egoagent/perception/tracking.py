"""Association: detections of successive frames become tracked instances of the agent's own, by class and 3D place.

A detection joins the track of its class that it overlaps in space (its centre near the track's, or inside the
track's box, or the track's centre inside its box); otherwise it starts a new track (``Mug_1``, ``Mug_2``). Each
track is matched at most once per frame, nearest first, so two mugs side by side stay two. A track whose place should
be in view now (it projects into the frame, in range, and the depth there does not hide it) but that no detection
matched has moved or been hidden: it loses its place until a detection of its class with no track to join is seen. Containment is inferred from geometry
(an object's place on or in a receptacle track's box); an openable is believed open once something is seen inside it,
or from what the agent did (``set_open``). The held object is the agent's own belief (``held``), not a detection's;
its view is the one of its class in the hand, else the nearest. What the agent put down is where it put it until
it is picked up or found missing, and is found again only at its container (across the floor and in height).

With a class map's classes and predicted depth (learned perception) three rules allow for the network's errors: the
association gates widen by depth's relative error times the distance (a thing seen from another distance is no
copy of itself); picking a thing up takes the place of a copy of its class beside it; and tracks of different classes
at one place never seen in one frame together are one thing, whose class is the one shown in the most pixels over
the frames (``_fuse_classes``). With ground-truth frames none of them applies: their places and classes are true.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from egoagent.perception.api import Detection, Percept
from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, project

NEAR_GATE = 0.12  # metres: centres this close are the same thing
BOX_MARGIN = 0.03  # metres: a centre this far outside a box still counts as in it
ON_TOP = 0.3  # metres: a centre up to this far above a surface's box stands on it
CHECK_RANGE = 1.5  # metres: a track farther than this is not expected to be detected
OCCLUSION_MARGIN = 0.05  # metres: depth nearer than the track by more than this hides it
HELD_RANGE = 0.8  # metres: a detection of the held class this close to the camera is the held object
# where a held thing shows in the view, low and central (x0, y0, x1, y1 in pixels of the 300x300 frame), and the
# share of a detection's pixels inside it for the detection to be of the held thing, whatever class it was given
HAND_BOX = (90, 210, 210, 300)
HAND_SHARE = 0.8
BOX_SHARE = 0.5  # a receptacle's view is of a track when this share of the smaller box is inside the other
MIN_SIDE = 0.05  # metres: a box seen face-on is given this thickness
INSIDE_MARGIN = 0.05  # metres: a thing seen this deep inside an openable's box shows it open
OPENABLE_GATE = (
    0.45  # metres across the floor: a receptacle's view this close to its track (at a shared height)
)
HEIGHT_SHARE = (
    0.3  # is of it; stacked drawers and cabinets share too little height to be taken for each other
)
# metres across the floor: an openable the agent opened looks different from every pose (a door swung out, a drawer
# slid out, seen from the side), so an unmatched view of its class this close, at most of its height, is of it
OPENED_GATE = 0.8
IN_ROWS = frozenset({"Drawer", "Cabinet"})  # openables that stand side by side, a front's width apart
BASINS = frozenset({"SinkBasin", "BathtubBasin"})
OPENABLE_RECEPTACLES = vocab.OPENABLE & vocab.STATIC_RECEPTACLES
FAUCET_REACH = 0.3  # metres across the floor from a basin's box: a faucet this close is that basin's
CANONICAL_SHARE = 0.8
SAME_POSE_IOU = 0.3  # from an unchanged pose, a receptacle's segment overlaps its last mask at least this much  # a receptacle track this much inside an older one's box of its class is a part of it
OPENED_HEIGHT_SHARE = 0.5
# a view of a small thing showing less than this share of the most pixels it ever showed is of a part of it
PART_SHARE = 0.25
# times the pixels of the class standing for a thing another class must show to take its place
FUSE_MARGIN = 1.5


@dataclass
class Track:
    """One tracked instance: the agent's own name for a thing and what it believes about it."""

    track_id: str
    cls: str
    position: tuple[float, float, float] | None  # None: its whereabouts are unknown
    lo: tuple[float, float, float] | None
    hi: tuple[float, float, float] | None
    first_seen: int
    last_seen: int
    seen: int = 1
    parent: str | None = None  # the receptacle track it is on or in, inferred from geometry
    put_by_agent: bool = False  # its container is where the agent put it (not re-inferred until picked up)
    is_open: bool | None = None  # openables: None until seen open or acted on
    # an open openable's views while open (a drawer slid out, a door swung out): what it holds may stand there
    open_box: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    # a receptacle: its box (lo, hi) holds views of it closed (else only its first view, of it open)
    seen_closed: bool = False
    best_pose: Pose | None = None  # where it was seen from closest
    best_distance: float = math.inf
    peak_pixels: int = 0  # the most pixels it showed in one frame
    # the pixels it showed, summed over the frames it was seen in: the evidence for its class
    votes: int = 0
    # the tracks seen in one frame with it: other things, never one thing read as two classes
    together: set[str] = field(default_factory=set, repr=False)
    # a track of another class at its place with more evidence: the thing it is, read wrong (``_fuse_classes``)
    fused_into: str | None = None
    mask: np.ndarray | None = field(
        default=None, repr=False
    )  # its mask in the latest frame, None if not in it


def _above(cls: str) -> float:
    """How far (metres) above a receptacle's seen box a thing's centre may be and the thing be on or in it: a thing
    stands on a surface (up to ``ON_TOP`` above it), but is inside an openable (a drawer's front seen just under a
    dresser's top does not hold what stands on the top)."""
    return BOX_MARGIN if cls in vocab.OPENABLE else ON_TOP


def _inside(
    p: tuple[float, float, float],
    lo: tuple[float, ...] | None,
    hi: tuple[float, ...] | None,
    margin: float = BOX_MARGIN,
) -> bool:
    if lo is None or hi is None:
        return False
    return all(lo[k] - margin <= p[k] <= hi[k] + margin for k in range(3))


def in_hand(d: Detection) -> bool:
    """Whether a detection is of what the agent holds: near, and (almost) wholly inside ``HAND_BOX``."""
    if d.distance > HELD_RANGE or not d.pixels:
        return False
    x0, y0, x1, y1 = HAND_BOX
    return int(d.mask[y0:y1, x0:x1].sum()) >= HAND_SHARE * d.pixels


def _meet(
    alo: tuple[float, ...] | None,
    ahi: tuple[float, ...] | None,
    blo: tuple[float, ...] | None,
    bhi: tuple[float, ...] | None,
    margin: float = BOX_MARGIN,
) -> bool:
    """Whether two boxes overlap or touch (within ``margin``) along every axis."""
    if alo is None or ahi is None or blo is None or bhi is None:
        return False
    return all(alo[k] <= bhi[k] + margin and blo[k] <= ahi[k] + margin for k in range(3))


def _union(
    box: tuple[tuple[float, float, float], tuple[float, float, float]] | None,
    other: tuple[tuple[float, float, float], tuple[float, float, float]],
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """The box holding both (``box`` None: ``other``)."""
    if box is None:
        return other
    (alo, ahi), (blo, bhi) = box, other
    return (
        (min(alo[0], blo[0]), min(alo[1], blo[1]), min(alo[2], blo[2])),
        (max(ahi[0], bhi[0]), max(ahi[1], bhi[1]), max(ahi[2], bhi[2])),
    )


def _centre(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> tuple[float, float, float]:
    return ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2)


def _set_box(t: Track, box: tuple[tuple[float, float, float], tuple[float, float, float]]) -> None:
    """Give ``t`` the box ``(lo, hi)`` and its centre for its place."""
    t.lo, t.hi = box
    t.position = _centre(*box)


def _dist(a: tuple[float, float, float], b: tuple[float, float, float]) -> float:
    return math.dist(a, b)


def _well_inside(
    p: tuple[float, float, float], lo: tuple[float, ...] | None, hi: tuple[float, ...] | None
) -> bool:
    """Inside a box by ``INSIDE_MARGIN`` on every side (on top of it is not in it)."""
    if lo is None or hi is None:
        return False
    return all(lo[k] + INSIDE_MARGIN <= p[k] <= hi[k] - INSIDE_MARGIN for k in range(3))


def _height_share(
    alo: tuple[float, ...] | None,
    ahi: tuple[float, ...] | None,
    blo: tuple[float, ...] | None,
    bhi: tuple[float, ...] | None,
) -> float:
    """The share of the shorter of two height ranges that the other covers."""
    if alo is None or ahi is None or blo is None or bhi is None:
        return 0.0
    inter = min(ahi[1], bhi[1]) - max(alo[1], blo[1])
    return max(0.0, inter) / max(min(ahi[1] - alo[1], bhi[1] - blo[1]), MIN_SIDE)


def _volume(lo: tuple[float, ...] | None, hi: tuple[float, ...] | None) -> float:
    if lo is None or hi is None:
        return 0.0
    return math.prod(max(hi[k] - lo[k], MIN_SIDE) for k in range(3))


def _overlap_share(
    alo: tuple[float, ...] | None,
    ahi: tuple[float, ...] | None,
    blo: tuple[float, ...] | None,
    bhi: tuple[float, ...] | None,
) -> float:
    """The share of the smaller box inside the larger one (each side at least ``MIN_SIDE``)."""
    if alo is None or ahi is None or blo is None or bhi is None:
        return 0.0
    inter = va = vb = 1.0
    for k in range(3):
        a0, a1 = alo[k], max(ahi[k], alo[k] + MIN_SIDE)
        b0, b1 = blo[k], max(bhi[k], blo[k] + MIN_SIDE)
        inter *= max(0.0, min(a1, b1) - max(a0, b0))
        va *= a1 - a0
        vb *= b1 - b0
    return inter / min(va, vb)


class Tracker:
    """The tracked instances of one episode."""

    def __init__(self, hand_any_class: bool = False, depth_error: float = 0.0) -> None:
        # whether what shows in the hand is the held thing whatever class it was given (a class map's classes; with
        # ground-truth classes a detection of another class there is another thing, a second soap bar in the basin)
        self.hand_any_class = hand_any_class
        # the depth's relative error (0 for ground-truth depth): a place back-projected from predicted depth is off
        # by up to this times its distance, so a view of a tracked thing may land that far from its track, and the
        # association gates widen by it (else each view from another distance starts a copy of the thing)
        self.depth_error = depth_error
        # class maps only: a thing read as one class in some frames and another in others is tracked twice at one
        # place; the class shown in more pixels over the frames wins (``_fuse_classes``), and each change of the
        # winner is kept here (step, the track hidden, the track it was fused into)
        self.fused: list[tuple[int, str, str]] = []
        self.tracks: dict[str, Track] = {}
        self._counts: dict[str, int] = {}
        self.step = 0
        self.held: str | None = None
        # the openable the agent just opened or closed, with its mask then: its new look is at that place in the
        # next frame, seen from the same pose (see ``update``)
        self._acted: tuple[str, np.ndarray] | None = None
        # the last frame's pose and the masks its receptacles had: from the same pose, a receptacle is the
        # segment of its class over its last mask (an interaction changes a frame, not where furniture is)
        self._last: tuple[Pose, dict[str, np.ndarray]] | None = None
        # this frame's (put track, other track) pairs: what the agent put was found again at its container beside
        # another view of its class that no placed track explained (a second egg in the fridge it put one in): which
        # of the two it put is not known (see ``ambiguous_refinds``)
        self.ambiguous: list[tuple[str, str]] = []

    # -- association --------------------------------------------------------------------------------------------
    def _matches(self, d: Detection, t: Track) -> float | None:
        """The cost of giving ``d`` to ``t`` (smaller is better), None when they cannot be one thing.

        Small things match by their centres; a receptacle, seen a part at a time, when most of the smaller of the
        two boxes lies inside the other."""
        if d.cls != t.cls or d.position is None or t.position is None:
            return None
        gap = _dist(d.position, t.position)
        slack = self.depth_error * d.distance  # 0 with ground-truth depth
        m = BOX_MARGIN + slack
        stacked = t.cls in vocab.STATIC_RECEPTACLES and _height_share(d.lo, d.hi, t.lo, t.hi) < HEIGHT_SHARE
        if gap <= self._near_gate(d.distance) and not stacked:
            # (drawers stacked 10 cm apart in a coffee table have centres this close, and share no height)
            return gap
        if t.cls in vocab.STATIC_RECEPTACLES:
            # furniture does not move: a view of it (a door opened, a drawer slid out, a part of a tall fridge)
            # is of a track near it across the floor at a height they share, or mostly inside its box
            across = math.hypot(d.position[0] - t.position[0], d.position[2] - t.position[2])
            # (drawers and cabinets stand in rows, a neighbour's front 0.45 m away at the same height: their shut
            # ones are matched by their boxes below, and only an open one's changed look by its nearness)
            near = t.is_open is True or t.cls not in IN_ROWS
            if (
                near
                and across <= OPENABLE_GATE + slack
                and _height_share(d.lo, d.hi, t.lo, t.hi) >= HEIGHT_SHARE
            ):
                return across
            # a part of it seen alone (the top edge of a cabinet under a counter, a sliver at the frame's edge)
            # lies within what was seen of it, or what was seen of it lies within the new view
            return gap if self._on_box(d, t) else None
        if _inside(d.position, t.lo, t.hi, m) or _inside(t.position, d.lo, d.hi, m):
            return gap
        return None

    def update(self, percept: Percept) -> list[tuple[Detection, Track]]:
        """Fold one frame's detections in; returns each detection with the track it was given to."""
        self.step += 1
        for t in self.tracks.values():
            t.mask = None
        self.ambiguous = []
        refound: list[tuple[Detection, Track]] = []  # views that took a track that had lost its place
        dets = [d for d in percept.detections if d.position is not None]
        out: list[tuple[Detection, Track]] = []
        taken: set[str] = set()
        free: list[Detection] = []
        acted, self._acted = self._acted, None
        held = self.tracks.get(self.held) if self.held else None
        # the held thing is the view of its class in the hand, else the nearest one of its class within
        # ``HELD_RANGE``: another of its class on a table beside the agent is that thing, not the held one (a card
        # put on a side table, taken for the card picked up next, lost its place there)
        in_reach = [d for d in dets if held is not None and d.cls == held.cls and d.distance <= HELD_RANGE]
        hand = min(in_reach, key=lambda d: (not in_hand(d), d.distance), default=None)
        for d in dets:
            if held is not None and d is hand:
                held.mask, held.last_seen = d.mask, self.step
                taken.add(held.track_id)
                out.append((d, held))
            elif held is not None and self.hand_any_class and in_hand(d):
                # what shows in the hand is the held thing, whatever class the frame gave it: not a new thing
                # there to act on (a class map's shelf on a held laptop was put into, and the mask named nothing)
                out.append((d, held))
            else:
                free.append(d)
        given: dict[int, Track] = {}
        if acted is not None and acted[0] in self.tracks:
            # the openable just opened or closed changed its look (a door out, a drawer slid out, or back): the
            # view of its class overlapping where it was in the frame, from the same pose, is of it
            opened = self.tracks[acted[0]]
            ov = [(int((d.mask & acted[1]).sum()), i) for i, d in enumerate(free) if d.cls == opened.cls]
            if ov and max(ov)[0] > 0:
                i = max(ov)[1]
                given[i] = opened
                taken.add(opened.track_id)
                # closed again: what shows now is its body, whatever was seen of it open; its box seen closed
                # before it was opened still holds (it was kept while open), and grows by this view, which may be
                # a part of it (from close by, a microwave's top edge only: that alone, its box was 0 m tall, and
                # its next views, at no height shared, started copies of it)
                if not opened.is_open:
                    d = free[i]
                    if opened.seen_closed and opened.lo is not None and opened.hi is not None:
                        if d.lo is not None and d.hi is not None:
                            _set_box(opened, _union((opened.lo, opened.hi), (d.lo, d.hi)))
                    else:
                        opened.position, opened.lo, opened.hi = d.position, d.lo, d.hi
        if self._last is not None and self._last[0] == percept.pose:
            overlaps = []
            for tid, m in self._last[1].items():
                last = self.tracks.get(tid)
                if last is None or tid in taken:
                    continue
                area = int(m.sum())
                for i, d in enumerate(free):
                    if i in given or d.cls != last.cls:
                        continue
                    inter = int((d.mask & m).sum())
                    iou = inter / max(1, area + d.pixels - inter)
                    if iou >= SAME_POSE_IOU:
                        overlaps.append((-iou, i, tid))
            for _, i, tid in sorted(overlaps):
                if i not in given and tid not in taken:
                    given[i] = self.tracks[tid]
                    taken.add(tid)
        if self.depth_error > 0:
            self._refind_put(free, given, taken)
        pairs = []
        by_class: dict[str, list[Track]] = {}
        for t in self.tracks.values():
            by_class.setdefault(t.cls, []).append(t)
        for i, d in enumerate(free):
            if i in given:
                continue
            # beside an opened openable of its class, a view is the opened one's changed look (its door swung out
            # over its neighbour) or a closed one's unchanged look, which lies on the closed one's box: a closed
            # neighbour takes it by box only, not across the floor (a cabinet beside the one opened took the open
            # one's view, was told "already open" and believed open, and the bowl in it was never seen:
            # universal/64)
            opened_near = (
                d.cls in vocab.OPENABLE
                and not self.hand_any_class
                and self._opened_near(d, set()) is not None
            )
            for t in by_class.get(d.cls, ()):  # a detection matches only a track of its class
                if t.track_id in taken:
                    continue
                if opened_near and not t.is_open and not self._on_box(d, t):
                    continue
                cost = self._matches(d, t)
                if cost is not None:
                    pairs.append((cost, i, t.track_id))
        pairs.sort()
        for _, i, tid in pairs:
            if i in given or tid in taken:
                continue
            given[i] = self.tracks[tid]
            taken.add(tid)
        # a detection with no placed track to join takes a track of its class that lost its place (the thing moved
        # and is found again), else starts a track of its own
        for i, d in enumerate(free):
            t = given.get(i)  # type: ignore[assignment]
            if t is None and d.cls in vocab.OPENABLE and d.cls in vocab.STATIC_RECEPTACLES:
                t = self._opened_near(d, taken)
                if t is not None:
                    self._refresh(t, d, percept.pose)
                elif self._opened_near(d, set(), touching=True) is not None:
                    t = self._new(d, percept.pose)  # beside a view of an opened one: a part of it, open too
                    t.is_open = True
            if t is None:
                lost = [
                    u
                    for u in self.tracks.values()
                    if u.cls == d.cls
                    and u.position is None
                    and u.track_id not in taken
                    and u.track_id != self.held
                    and u.cls not in vocab.STATIC_RECEPTACLES
                    and (
                        not u.put_by_agent or self._put_there(d, u)
                    )  # what the agent put is found where it was put
                    and not self._shut_away_from(d, u)
                ]
                if lost:
                    # what the agent put down here first (it is here), then the longest known
                    t = min(lost, key=lambda u: (not u.put_by_agent, u.first_seen, u.track_id))
                    t.position, t.lo, t.hi = d.position, d.lo, d.hi
                    t.best_distance = math.inf
                    taken.add(t.track_id)
                    self._refresh(t, d, percept.pose, first=True)
                    t.seen += 1
                else:
                    t = self._new(d, percept.pose)
                refound.append((d, t))
            else:
                self._refresh(t, d, percept.pose)
            taken.add(t.track_id)
            out.append((d, t))
        self.ambiguous = self._ambiguous_refinds(refound)
        self._forget_missing(percept, taken)
        if self.hand_any_class:
            self._fuse_classes([t for _, t in out], percept.pose)
        self._infer_containment()
        self._last = (
            percept.pose,
            {t.track_id: t.mask for d, t in out if t.cls in vocab.STATIC_RECEPTACLES and t.mask is not None},
        )
        return out

    def _refind_put(self, free: list[Detection], given: dict[int, Track], taken: set[str]) -> None:
        """With predicted depth: what the agent put down is the view of its class at its container (the nearest to
        the container's centre), before any other track of its class can take that view, and a track of its class
        that would have taken it is a copy of it (a phantom laptop tracked on the table the agent then put a laptop
        on took the laptop's view, and the agent believed two laptops there and picked the put one again)."""
        for t in self.tracks.values():
            if not t.put_by_agent or t.position is not None or t.track_id in taken or t.track_id == self.held:
                continue
            box = self.tracks.get(t.parent or "")
            if box is None or box.position is None:
                continue
            near = [
                (_dist(d.position, box.position), i)
                for i, d in enumerate(free)
                if i not in given and d.cls == t.cls and d.position is not None and self._at_parent(d, t)
            ]
            if not near:
                continue
            i = min(near)[1]
            given[i] = t
            taken.add(t.track_id)
            for u in self.of_class(t.cls):
                if (
                    u is not t
                    and u.track_id not in taken
                    and u.track_id != self.held
                    and u.position is not None
                    and self._matches(free[i], u) is not None
                ):
                    u.position, u.parent = None, None

    def _ambiguous_refinds(self, refound: list[tuple[Detection, Track]]) -> list[tuple[str, str]]:
        """(put track, other track) for each thing the agent put that was found again this frame at its container
        beside another view of its class that took a lost or new track: from one frame nothing tells which of the
        two was put there (an egg put in a fridge it had not seen inside, two eggs seen there later: the one given
        the put egg's track was the other, and the egg cleaned was believed the dirty one)."""
        out = []
        for _d, t in refound:
            if not t.put_by_agent:
                continue
            for e, u in refound:
                if u is not t and u.cls == t.cls and not u.put_by_agent and self._at_parent(e, t):
                    out.append((t.track_id, u.track_id))
        return out

    def _at_parent(self, d: Detection, u: Track) -> bool:
        box = self.tracks.get(u.parent or "")
        if box is None or box.lo is None or box.hi is None or d.position is None:
            return True
        x, y, z = d.position
        # with predicted depth both the receptacle's box and the view are off by its error: a laptop put on a
        # table and seen again beside the box was another laptop, and the agent believed it had put two
        m = OPENED_GATE / 2 + self.depth_error * d.distance
        # and at its height, as ``_infer_containment`` reads in or on: an egg put in a sink is not the egg seen in
        # the microwave above it
        e = BOX_MARGIN + self.depth_error * d.distance
        if not (
            box.lo[0] - m <= x <= box.hi[0] + m
            and box.lo[2] - m <= z <= box.hi[2] + m
            and box.lo[1] - e <= y <= box.hi[1] + _above(box.cls) + e
        ):
            return False
        if _inside(d.position, box.lo, box.hi, e):
            return True
        # beside its box, within the margin, but inside another openable receptacle's box: in that one (the egg
        # seen in the microwave beside the fridge was taken for the cleaned egg put in the fridge, and never
        # cleaned: universal/86); a track of the container's class on its box is a copy of the container, not another
        return not any(
            r is not box
            and r.cls in OPENABLE_RECEPTACLES
            and _inside(d.position, r.lo, r.hi, 0.0)
            and not (r.cls == box.cls and _meet(r.lo, r.hi, box.lo, box.hi))
            for r in self.tracks.values()
        )

    def _put_there(self, d: Detection, u: Track) -> bool:
        """Whether ``d`` may be the view of ``u``, which the agent put down and lost sight of, found again where it
        was put: near its container (``_at_parent``), and not inside another openable, a drawer or cabinet whose
        box holds the view (a candle put on a counter, seen nowhere since, took the view of a candle in the open
        cabinet under the counter; that candle was believed put, and was never fetched: universal/33)."""
        if not self._at_parent(d, u):
            return False
        assert d.position is not None
        r = self._container_at(d.position, d.lo, d.cls)
        if r is None or r.cls not in vocab.OPENABLE:
            return True
        bottom = d.lo[1] if d.lo is not None else d.position[1]
        if r.hi is not None and r.hi[1] <= bottom + BOX_MARGIN:
            # on the openable's top, not in it: a side table's top drawer reaches up to the top the card was put
            # on (taken for a card in the drawer, it was put on the table again and again: universal/6)
            return True
        put = self.tracks.get(u.parent or "")
        return put is not None and self.container(put.track_id) == self.container(r.track_id)

    def _shut_away_from(self, d: Detection, u: Track) -> bool:
        """Whether ``d`` is inside an open openable receptacle that ``u``, a thing that lost its place and that the
        agent did not put there, was last seen outside of: what shows inside a fridge once opened was shut in it,
        not a thing last seen on a counter (a heated apple lost from view on the counter took the view of the
        apple in the fridge, which was never heated: universal/36)."""
        if u.put_by_agent or d.position is None or u.lo is None or u.hi is None:
            return False
        last = _centre(u.lo, u.hi)
        for r in self.tracks.values():
            if r.cls not in OPENABLE_RECEPTACLES or r.is_open is not True or r.lo is None or r.hi is None:
                continue
            if _inside(d.position, r.lo, r.hi, 0.0) and not _inside(last, r.lo, r.hi, BOX_MARGIN):
                return True
        return False

    def _on_box(self, d: Detection, t: Track) -> bool:
        """Whether a receptacle's view lies on its track's box: its centre in it, the track's centre in the view's,
        or most of the smaller box inside the other."""
        m = BOX_MARGIN + self.depth_error * d.distance
        assert d.position is not None
        if t.position is None:
            return False
        if _inside(d.position, t.lo, t.hi, m) or _inside(t.position, d.lo, d.hi, m):
            return True
        return _overlap_share(d.lo, d.hi, t.lo, t.hi) >= BOX_SHARE

    def _opened_near(self, d: Detection, taken: set[str], touching: bool = False) -> Track | None:
        """The track believed open, of ``d``'s class and not yet matched, that ``d`` is a changed view of.
        ``touching``: only one whose box, or the box its views since it opened showed, ``d``'s box meets: a part
        of an opened one lies on it or on its opened part (a door swung out), while the closed drawer beside an
        open one in a row stands clear of both (one 20 cm along the row from an open drawer, taken for a part of
        it and born open, was never opened, and the sponge in it never seen: universal/89)."""
        best, best_gap = None, math.inf
        for u in self.tracks.values():
            if u.cls != d.cls or u.is_open is not True or u.position is None or u.track_id in taken:
                continue
            if touching and not (
                _meet(d.lo, d.hi, u.lo, u.hi) or (u.open_box and _meet(d.lo, d.hi, *u.open_box))
            ):
                continue
            assert d.position is not None
            across = math.hypot(d.position[0] - u.position[0], d.position[2] - u.position[2])
            if across <= OPENED_GATE and across < best_gap:
                if _height_share(d.lo, d.hi, u.lo, u.hi) >= OPENED_HEIGHT_SHARE:
                    best, best_gap = u, across
        return best

    def _new(self, d: Detection, pose: Pose) -> Track:
        n = self._counts.get(d.cls, 0) + 1
        self._counts[d.cls] = n
        t = Track(f"{d.cls}_{n}", d.cls, d.position, d.lo, d.hi, self.step, self.step)
        self._refresh(t, d, pose, first=True)
        self.tracks[t.track_id] = t
        return t

    def _refresh(self, t: Track, d: Detection, pose: Pose, first: bool = False) -> None:
        if not first:
            t.seen += 1
            big = t.cls in vocab.STATIC_RECEPTACLES
            if big and t.cls in vocab.OPENABLE and t.is_open:
                # an open one keeps the box it was seen with closed; its views now (a door out, a drawer slid out)
                # make a box of their own, where what is in it may be seen
                if d.lo is not None and d.hi is not None:
                    t.open_box = _union(t.open_box, (d.lo, d.hi))
            elif big and t.lo is not None and t.hi is not None and d.lo is not None and d.hi is not None:
                # a receptacle is seen a part at a time: its box is what all views showed
                t.seen_closed = True
                _set_box(t, _union((t.lo, t.hi), (d.lo, d.hi)))
            elif not (big or t.lo is None or d.pixels >= PART_SHARE * t.peak_pixels):
                # a thing seen a part at a time (a sliver at the frame's edge, the rest hidden) is where its fuller
                # views put it: the median and box of a sliver are off by half the thing (a loaf seen by its end
                # got a box 3 cm wide, 16 cm from the loaf, and its next full view started a copy of it)
                pass
            else:
                t.position, t.lo, t.hi = d.position, d.lo, d.hi
        t.last_seen = self.step
        t.mask = d.mask
        t.peak_pixels = max(t.peak_pixels, d.pixels)
        t.votes += d.pixels
        if d.distance < t.best_distance:
            t.best_distance, t.best_pose = d.distance, pose

    def _fuse_classes(self, seen: list[Track], pose: Pose) -> None:
        """Class evidence fused over frames (classes from a class map): tracks of different classes whose centres
        lie within the association gate of each other and that were never seen in one frame together are one
        thing read as another class in some frames (a credit card read as a watch). Such tracks are grouped (any
        chain of them, from the tracks seen now), and the track of the class shown in the most pixels over the
        frames (``votes``) stands for the group; the others are fused into it and not offered (``fused_into``)
        until the evidence turns. Receptacles that do not move are left out: things stand on or in them."""
        here = {t.track_id for t in seen}
        for t in seen:
            t.together |= here - {t.track_id}
        cands = [t for t in self.tracks.values() if self._fusible(t)]
        root = {t.track_id: t.track_id for t in cands}

        def find(x: str) -> str:
            while root[x] != x:
                root[x] = root[root[x]]
                x = root[x]
            return x

        now = [t for t in cands if t.track_id in here]
        for t in now:
            assert t.position is not None
            gate = self._near_gate(math.hypot(t.position[0] - pose.x, t.position[2] - pose.z))
            for u in cands:
                if u.cls == t.cls or u.track_id in t.together:
                    continue
                assert u.position is not None
                if _dist(t.position, u.position) <= gate:
                    root[find(u.track_id)] = find(t.track_id)
        groups: dict[str, list[Track]] = {}
        for t in cands:
            groups.setdefault(find(t.track_id), []).append(t)
        for t in now:
            group = groups[find(t.track_id)]
            if len(group) == 1:
                if t.fused_into is not None and t.fused_into != self.held:  # what it was fused into moved
                    t.fused_into = None
                continue
            lead = max(group, key=lambda u: (u.votes, -u.first_seen, u.track_id))
            # the class standing for it changes only when another's evidence is clearly more
            standing = [
                u for u in group if u.fused_into is None and any(v.fused_into == u.track_id for v in group)
            ]
            if standing and standing[0].votes * FUSE_MARGIN >= lead.votes:
                lead = standing[0]
            for u in group:
                into = None if u is lead else lead.track_id
                if into is not None and u.fused_into != into:
                    self.fused.append((self.step, u.track_id, into))
                u.fused_into = into

    def _fusible(self, t: Track) -> bool:
        """A placed thing that can be picked up (or a piece of one): never the furniture things stand on."""
        return (
            t.position is not None
            and t.track_id != self.held
            and (t.cls in vocab.PICKUPABLE or t.cls in vocab.PIECES)
        )

    def _near_gate(self, distance: float) -> float:
        """How close two centres seen from ``distance`` are the same thing: predicted depth widens it."""
        return NEAR_GATE + self.depth_error * distance

    def _forget_missing(self, percept: Percept, taken: set[str]) -> None:
        """Tracks that should show in this frame but were not detected lose their place."""
        depth = percept.depth
        if depth is None:
            return
        h, w = depth.shape
        for t in self.tracks.values():
            if t.track_id in taken or t.position is None or t.track_id == self.held:
                continue
            if t.cls in vocab.STATIC_RECEPTACLES:
                continue  # furniture does not move: a view that misses it is a partial one
            box = self.tracks.get(t.parent or "")
            if box is not None and box.cls in vocab.OPENABLE and not box.is_open:
                continue  # inside a closed receptacle: not expected in view
            if math.hypot(t.position[0] - percept.pose.x, t.position[2] - percept.pose.z) > CHECK_RANGE:
                continue
            q = project(percept.pose, t.position, CAMERA)
            if q is None:
                continue
            u, v, z = q
            if not (2 <= u < w - 2 and 2 <= v < h - 2):
                continue
            if depth[int(v), int(u)] < z - OCCLUSION_MARGIN:
                continue  # something nearer stands in front of where it was
            # not where it was: nor where the agent put it (its container is re-inferred where it is seen again)
            t.position, t.parent, t.put_by_agent = None, None, False

    def _infer_containment(self) -> None:
        for t in self.tracks.values():
            if t.cls in vocab.STATIC_RECEPTACLES or t.position is None or t.track_id == self.held:
                continue
            if t.last_seen != self.step or t.put_by_agent:  # not seen now, or put by the agent: keeps it
                continue
            best = self._container_at(t.position, t.lo, t.cls, t.track_id)
            if t.cls == "Faucet":  # it stands at the back of its basin, above its rim: the basin next to it
                best = self._basin_of(t) or best
            if best is not None and best.cls in vocab.STATIC_RECEPTACLES:
                best = self._canonical(best)  # furniture is seen a part at a time
            t.parent = best.track_id if best else None
            if (
                best is not None
                and best.cls in vocab.OPENABLE
                and best.is_open is None
                and _well_inside(t.position, best.lo, best.hi)
            ):
                # something seen well inside it shows it open, unless the agent knows better (it closed it, or
                # was told it is closed): a box sunk into a counter holds what stands on the counter
                best.is_open = True

    def _container_at(
        self,
        position: tuple[float, float, float],
        lo: tuple[float, float, float] | None,
        cls: str,
        exclude: str | None = None,
    ) -> Track | None:
        """The receptacle track a thing of ``cls`` seen at ``position`` (its box's bottom corner ``lo``) is on or
        in, by geometry alone (before ``_canonical``), None if no receptacle's box holds it."""
        # of the boxes that hold its centre, the surface it rests on: the highest top under its bottom (a phone on a
        # desk's top, not on the shelf a centimetre under that top; an apple on the plate on the counter);
        # inside boxes only (a spoon in a drawer in a dresser), the smallest (the drawer)
        best, best_key = None, (math.inf, math.inf)
        x, y, z = position
        bottom = lo[1] if lo is not None else y
        for r in self.tracks.values():
            if r.cls not in vocab.RECEPTACLE_CLASSES or r.lo is None or r.hi is None or r.position is None:
                continue
            if r.track_id == exclude:
                continue
            if r.cls in vocab.MOVABLE_RECEPTACLES and not vocab.accepts(r.cls, cls):
                # a pot, bowl or plate holds only what ALFRED lets it hold: a pot seen at a pot's place is
                # that pot seen again, or one beside it, never one in it (a pot believed in a pot was picked
                # "from" it, and its track was no thing in view: universal/88)
                continue
            boxes = [(r.lo, r.hi)] + ([r.open_box] if r.is_open and r.open_box is not None else [])
            for blo, bhi in boxes:
                if not (blo[0] - BOX_MARGIN <= x <= bhi[0] + BOX_MARGIN):
                    continue
                if not (blo[2] - BOX_MARGIN <= z <= bhi[2] + BOX_MARGIN):
                    continue
                if not (blo[1] - BOX_MARGIN <= y <= bhi[1] + _above(r.cls)):
                    continue
                vol = (bhi[0] - blo[0]) * (bhi[2] - blo[2])
                key = (-bhi[1] if bhi[1] <= bottom + BOX_MARGIN else math.inf, vol)
                if key < best_key:
                    best, best_key = r, key
        return best

    def _basin_of(self, f: Track) -> Track | None:
        """The basin track nearest a faucet across the floor, if its box (widened by ``FAUCET_REACH``) holds it."""
        assert f.position is not None
        x, _, z = f.position
        best, best_d = None, math.inf
        for r in self.tracks.values():
            if r.cls not in BASINS or r.lo is None or r.hi is None or r.position is None:
                continue
            dx = max(r.lo[0] - x, 0.0, x - r.hi[0])
            dz = max(r.lo[2] - z, 0.0, z - r.hi[2])
            d = math.hypot(dx, dz)
            if d <= FAUCET_REACH and d < best_d:
                best, best_d = r, d
        return best

    def _canonical(self, r: Track) -> Track:
        """The receptacle a thing is in: ``r``, or the older track of its class whose box holds most of ``r``'s (a
        part of it first seen alone and tracked as a thing of its own), so that one receptacle's contents and
        fixtures share one container."""
        older = [
            u
            for u in self.tracks.values()
            if u.cls == r.cls
            and u.first_seen < r.first_seen
            and u.position is not None
            and _overlap_share(r.lo, r.hi, u.lo, u.hi) >= CANONICAL_SHARE
            and _volume(r.lo, r.hi) <= _volume(u.lo, u.hi)
        ]
        return min(older, key=lambda u: (u.first_seen, u.track_id)) if older else r

    def container(self, track_id: str | None) -> str | None:
        """The canonical receptacle track of ``track_id`` (see ``_canonical``), None for None."""
        r = self.tracks.get(track_id or "")
        if r is None or r.cls not in vocab.STATIC_RECEPTACLES:
            return track_id
        return self._canonical(r).track_id

    # -- what the agent did -------------------------------------------------------------------------------------
    def set_held(self, track_id: str | None) -> None:
        """The agent picked ``track_id`` up (or put down what it held, with None)."""
        if track_id is not None and track_id in self.tracks:
            t = self.tracks[track_id]
            if self.depth_error > 0 and t.position is not None:
                # with predicted depth one thing is often tracked twice at its place (views from two distances):
                # a copy of its class there is the thing just picked up, not one left behind (a laptop taken
                # from a table, its copy still believed there, was taken again and put beside the first)
                gate = self._near_gate(CHECK_RANGE)
                for u in self.of_class(t.cls):
                    if u is not t and u.position is not None and _dist(u.position, t.position) <= gate:
                        u.position, u.parent = None, None
            t.position, t.parent, t.put_by_agent = None, None, False
        self.held = track_id

    def hold_new(self, cls: str) -> Track:
        """A new track of ``cls`` for what the agent holds (found to be another thing than the held track): it has
        no place until it is put down."""
        n = self._counts.get(cls, 0) + 1
        self._counts[cls] = n
        t = Track(f"{cls}_{n}", cls, None, None, None, self.step, self.step)
        self.tracks[t.track_id] = t
        self.set_held(t.track_id)
        return t

    def set_put(self, track_id: str, receptacle: str) -> None:
        """The agent put ``track_id`` in or on ``receptacle``: that is its container until it is picked up."""
        if track_id in self.tracks:
            t = self.tracks[track_id]
            t.parent, t.position, t.put_by_agent = receptacle, None, True
        if self.held == track_id:
            self.held = None

    def set_open(self, track_id: str, is_open: bool, acted: bool = False) -> None:
        """``track_id`` is open (or closed); ``acted``: the agent just opened or closed it."""
        if track_id in self.tracks:
            t = self.tracks[track_id]
            t.is_open = is_open
            if not is_open:
                if acted:
                    self._close_copies(t)
                t.open_box = None
            if acted and t.mask is not None and t.cls in vocab.STATIC_RECEPTACLES:
                self._acted = (track_id, t.mask)
            if is_open and t.position is not None:
                # copies of it from views a part at a time (their boxes overlap, at its height) open with it
                for u in self.of_class(t.cls):
                    if u is t or u.position is None or u.is_open:
                        continue
                    if _height_share(u.lo, u.hi, t.lo, t.hi) < OPENED_HEIGHT_SHARE:
                        continue
                    if _inside(u.position, t.lo, t.hi) or _inside(t.position, u.lo, u.hi):
                        u.is_open = True

    def _close_copies(self, t: Track) -> None:
        """The agent closed ``t``: the tracks believed open that lie in its box, or in the box its views since it opened
        showed (a drawer's slid-out part, seen from aside as a track of its own), at its height, are views of it and
        close with it. Left open, such a copy lost its place once the drawer was shut (nothing is drawn where it was)
        and "every drawer closed" stayed unsolvable for an open drawer the agent could never reach again, until the
        step limit (universal/94)."""
        boxes = [(t.lo, t.hi)] + ([t.open_box] if t.open_box is not None else [])
        for u in self.of_class(t.cls):
            if u is t or u.position is None or u.is_open is not True:
                continue
            for lo, hi in boxes:
                if lo is None or hi is None or _height_share(u.lo, u.hi, lo, hi) < OPENED_HEIGHT_SHARE:
                    continue
                if _inside(u.position, lo, hi):
                    u.is_open, u.open_box = False, None
                    break

    # -- queries ------------------------------------------------------------------------------------------------
    def of_class(self, cls: str) -> list[Track]:
        return [t for t in self.tracks.values() if t.cls == cls]

    def in_view(self) -> list[Track]:
        return [t for t in self.tracks.values() if t.mask is not None]
