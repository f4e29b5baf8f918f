"""How a floor plan's receptacle boxes face and sit with each other, as in AI2-THOR.

A receptacle's box faces the nearest reachable floor (``front``); ``settle`` then makes the boxes of one floor plan
sit together (a microwave on its counter top, a basin's top above its counter's, a wall cabinet under the ceiling,
drawers and shelves reaching the front of the furniture they are in). The renderer's floor plan
(``floor_plan.static_scene``) and the simulator's placement of missing receptacles (``egoagent.sim.furnish``) both
use it; it reads no floor plan itself, so the placement can run while a floor plan is being loaded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.render.boxes import BASIN_LIFT
from egoagent.sim.render.faces import CEILING

GRID = 0.25


@dataclass
class ReceptacleBox:
    """A receptacle's box: low and high corners, the axis (0 = x, 2 = z) and sign its front faces; ``open_face``:
    a face left out (a piece of furniture with open shelves in it shows them); ``covered``: something stands close
    above its top (a shelf inside a stand), so what is put on it sits toward its front; ``on``: the surface it
    stands on."""

    id: str
    cls: str
    lo: np.ndarray
    hi: np.ndarray
    front_axis: int
    front_sign: int
    open_face: int | None = None
    covered: bool = False
    on: str | None = None  # the surface it stands on (a microwave's counter top)


def _front(
    scene: object, reach: frozenset[tuple[int, int]], x: float, z: float, pose: Pose
) -> tuple[int, int]:
    """The axis and sign from a receptacle's centre toward the nearest reachable floor (ties: toward its pose)."""
    best: tuple[float, int, int] | None = None
    px, pz = pose.x - x, pose.z - z
    for axis, sign in ((0, 1), (0, -1), (2, 1), (2, -1)):
        for k in range(1, 13):
            cx = x + (sign * k * GRID if axis == 0 else 0.0)
            cz = z + (sign * k * GRID if axis == 2 else 0.0)
            if (round(cx / GRID), round(cz / GRID)) in reach:
                toward = -(px if axis == 0 else pz) * sign  # prefer the side the interaction pose is on
                cand = (k + 0.01 * toward, axis, sign)
                if best is None or cand < best:
                    best = cand
                break
    if best is None:
        return (0, 1 if px >= 0 else -1) if abs(px) >= abs(pz) else (2, 1 if pz >= 0 else -1)
    return best[1], best[2]


STANDS_ON = frozenset({"Microwave", "Safe", "CoffeeMachine", "Toaster", "StoveBurner"})
SURFACES = frozenset(
    {"CounterTop", "DiningTable", "SideTable", "Desk", "Dresser", "TVStand", "CoffeeTable", "Shelf", "Cart"}
)
HOSTS = SURFACES | {"Bed"}
INNER = frozenset({"Drawer", "Cabinet", "Shelf"})
WALL_CABINET_MIN_Y = 1.3
WALL_CABINET_BOTTOM = 1.45
COVERED_CLEARANCE = 0.45  # metres of free height over a top below which what is put on it goes to the front
FLUSH = 0.01  # an inner drawer's or cabinet's front stands this far proud of its host's
MAX_REACH = 0.3  # metres: an inner drawer or cabinet reaches at most this far to its furniture's face
# metres: a drawer centred up to this far above its furniture's recorded top (a nightstand's top drawer at 0.62 m in
# one recorded 0.6 m tall) is in it, and the furniture is as tall as the drawer
THROUGH_TOP = 0.2
PEDESTAL_BELOW = 0.1  # metres: a sink basin recorded with its top this low on no surface stands on a pedestal
PEDESTAL_TOP = 0.85  # metres: the top of a pedestal sink's basin (a bathroom vanity's height)


def _over(inner: ReceptacleBox, host: ReceptacleBox) -> bool:
    """Whether ``inner``'s centre lies over ``host``'s footprint."""
    c = (inner.lo + inner.hi) / 2
    return bool(host.lo[0] <= c[0] <= host.hi[0] and host.lo[2] <= c[2] <= host.hi[2])


def _overlap(a: ReceptacleBox, b: ReceptacleBox) -> float:
    """The volume both boxes share, as a fraction of the smaller one's."""
    inter = np.clip(np.minimum(a.hi, b.hi) - np.maximum(a.lo, b.lo), 0.0, None).prod()
    va, vb = (a.hi - a.lo).prod(), (b.hi - b.lo).prod()
    return float(inter / max(min(va, vb), 1e-9))


def _abutting(a: ReceptacleBox, b: ReceptacleBox) -> int | None:
    """The axis along which two boxes facing one way overlap a little, side by side or one over the other (drawers
    10 cm apart in a coffee table, drawn 16 cm tall), so that they should meet halfway through what they share;
    None when they do not overlap, or face different ways, or share most of the box (the two doors of one cabinet)."""
    if (a.front_axis, a.front_sign) != (b.front_axis, b.front_sign):
        return None
    shared = np.minimum(a.hi, b.hi) - np.maximum(a.lo, b.lo)
    if (shared <= 0.0).any():
        return None
    gaps = np.abs((a.lo + a.hi) - (b.lo + b.hi)) / 2
    gaps[a.front_axis] = -1.0
    axis = int(np.argmax(gaps))
    return axis if gaps[axis] > shared[axis] / 2 else None


def settle(boxes: dict[str, ReceptacleBox]) -> None:
    """Make the receptacles of one floor plan sit with each other as they do in AI2-THOR (in place):
    - furniture whose top a drawer, cabinet or shelf in it reaches through (or is recorded just above) is as tall
      as that drawer;
    - a receptacle that stands on a surface (``STANDS_ON``) and reaches into it sits on its top; one on no surface
      that a drawer or cabinet below it reaches into sits on that one's top;
    - a sink basin in a counter has its top just above the counter's, where it shows; one on no counter recorded
      at the floor (a pedestal sink's foot) has its top at ``PEDESTAL_TOP``;
    - a wall cabinet's underside is at ``WALL_CABINET_BOTTOM`` or on what stands below it, and below the ceiling;
    - two openables of a class that share most of their box (the two doors of one cabinet) split it between them,
      and two that overlap a little, side by side or one over the other (drawers 10 cm apart in a coffee table),
      meet halfway through what they share instead of drawing their fronts over each other; none reaches below the
      floor;
    - a drawer, cabinet or shelf inside a piece of furniture reaches to that furniture's face on its front side
      (up to ``MAX_REACH``; one whose face that way is farther faces the way its furniture does), and furniture
      with a shelf in it is drawn open on that side;
    - a top with something close above it is ``covered``."""
    bs = list(boxes.values())
    for b in bs:  # furniture is as tall as the drawers in it: its top covers a drawer recorded through it
        if b.cls not in INNER:
            continue
        c = (b.lo + b.hi) / 2
        for h in bs:
            if h is not b and h.cls in HOSTS and h.cls != b.cls and _over(b, h):
                if h.lo[1] <= c[1] <= h.hi[1] + THROUGH_TOP and h.hi[1] < b.hi[1]:
                    h.hi[1] = b.hi[1] + FLUSH
    for b in bs:
        if b.cls in STANDS_ON:
            for h in bs:
                if h is not b and h.cls in SURFACES and _over(b, h) and b.lo[1] - 0.05 <= h.hi[1] < b.hi[1]:
                    lift = h.hi[1] - b.lo[1]
                    b.lo[1] += lift
                    b.hi[1] += lift
                    b.on = h.id
                    break
            else:
                # on no surface, it stands on the furniture a drawer or cabinet below it is in: drawn through
                # that drawer's box, the drawer's front hid what is inside it (an egg in a microwave, universal/86)
                for h in bs:
                    if (
                        h.cls in INNER
                        and _over(b, h)
                        and (h.lo[1] + h.hi[1]) < (b.lo[1] + b.hi[1])
                        and b.lo[1] - 0.05 <= h.hi[1] < b.hi[1]
                    ):
                        lift = h.hi[1] - b.lo[1]
                        b.lo[1] += lift
                        b.hi[1] += lift
                        break
        elif b.cls == "SinkBasin":
            for h in bs:
                if h is not b and h.cls in SURFACES and _over(b, h) and b.hi[1] < h.hi[1] + BASIN_LIFT:
                    if h.hi[1] - b.hi[1] < 0.4:
                        drop = b.hi[1] - b.lo[1]
                        b.hi[1] = h.hi[1] + BASIN_LIFT
                        b.lo[1] = b.hi[1] - drop
                        break
            else:
                if b.hi[1] < PEDESTAL_BELOW:
                    # a sink recorded at its foot on the floor (a bathroom's pedestal sink): its basin was drawn
                    # under the floor, where nothing shows and no faucet is found at it (universal/77)
                    lift = PEDESTAL_TOP - b.hi[1]
                    b.lo[1] += lift
                    b.hi[1] += lift
    for b in bs:
        if b.cls == "Cabinet" and (b.lo[1] + b.hi[1]) / 2 >= WALL_CABINET_MIN_Y:
            below = [h.hi[1] for h in bs if h is not b and _over(b, h) and h.hi[1] <= (b.lo[1] + b.hi[1]) / 2]
            b.lo[1] = max([WALL_CABINET_BOTTOM, *[y + 0.01 for y in below]])
            b.hi[1] = min(max(b.hi[1], b.lo[1] + 0.3), CEILING - 0.02)
    for i, a in enumerate(bs):
        for b in bs[i + 1 :]:
            if a.cls != b.cls or a.cls not in vocab.OPENABLE or _overlap(a, b) < 0.5:
                continue
            ca, cb = (a.lo + a.hi) / 2, (b.lo + b.hi) / 2
            axis = 0 if abs(ca[0] - cb[0]) >= abs(ca[2] - cb[2]) else 2
            first, second = (a, b) if ca[axis] <= cb[axis] else (b, a)
            lo, hi = min(a.lo[axis], b.lo[axis]), max(a.hi[axis], b.hi[axis])
            mid = (lo + hi) / 2
            first.lo[axis], first.hi[axis] = lo, mid
            second.lo[axis], second.hi[axis] = mid, hi
    for i, a in enumerate(bs):
        for b in bs[i + 1 :]:
            along = _abutting(a, b) if a.cls == b.cls and a.cls in vocab.OPENABLE else None
            if along is not None:
                first, second = (a, b) if a.lo[along] + a.hi[along] <= b.lo[along] + b.hi[along] else (b, a)
                cut = (second.lo[along] + first.hi[along]) / 2
                first.hi[along], second.lo[along] = cut, cut
    for b in bs:
        if b.cls in vocab.OPENABLE and b.lo[1] < 0.0:
            b.lo[1] = 0.0
    for b in bs:
        if b.cls not in INNER:
            continue
        c = (b.lo + b.hi) / 2
        for h in bs:
            if h is b or h.cls not in HOSTS or h.cls == b.cls or not _over(b, h):
                continue
            if not (h.lo[1] - 1e-3 <= c[1] <= h.hi[1] + 1e-3) or b.hi[1] > h.hi[1] + 0.05:
                continue
            ax, sg = b.front_axis, b.front_sign
            face = (h.hi if sg > 0 else h.lo)[ax]
            edge = b.hi if sg > 0 else b.lo
            if sg * (face - edge[ax]) > MAX_REACH and (h.front_axis, h.front_sign) != (ax, sg):
                # its face that way is far across the furniture (a desk's drawer faced toward the floor beside
                # the desk and ran 1.4 m through it): it faces the way its furniture does
                ax, sg = b.front_axis, b.front_sign = h.front_axis, h.front_sign
                face = (h.hi if sg > 0 else h.lo)[ax]
                edge = b.hi if sg > 0 else b.lo
            if sg * (edge[ax] - face) < FLUSH and sg * (face - edge[ax]) <= MAX_REACH:
                edge[ax] = face + sg * FLUSH
            if b.cls == "Shelf":
                h.open_face = face_index(ax, sg)
    for b in bs:
        c = (b.lo + b.hi) / 2
        for h in bs:
            if h is b or not _over(b, h) or h.lo[1] < b.hi[1] - 1e-3:
                continue
            if h.lo[1] - b.hi[1] < COVERED_CLEARANCE:
                b.covered = True
                break
        if b.cls == "Shelf":
            for h in bs:
                if (
                    h is not b
                    and h.cls in HOSTS
                    and _over(b, h)
                    and h.lo[1] <= c[1]
                    and b.hi[1] < h.hi[1] - 0.05
                ):
                    b.covered = True


def face_index(axis: int, sign: int) -> int:
    """The index (as ``box_faces`` numbers them) of the box face on side ``sign`` of ``axis``."""
    return {(0, -1): 0, (0, 1): 1, (2, -1): 4, (2, 1): 5}[(axis, sign)]
