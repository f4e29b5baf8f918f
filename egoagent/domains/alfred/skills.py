"""Skills: each abstract plan step becomes the primitive actions that carry it out in the simulator.

``move`` is a breadth-first path over the spatial graph (plus a look-around on arrival at a frontier cell);
heat, cool and clean are ALFRED's appliance routines; putting into a closed openable receptacle opens it first.
Primitives are produced one at a time against the current mental state, so the path always starts where the agent
really is.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

from egoagent.agent.domain import BLOCKED_APPROACH, NO_KNOWN_PATH, NOT_IN_VIEW, SkillError, SkillRefusal
from egoagent.domains.alfred.mental_state import MentalState, stacked_above
from egoagent.domains.alfred.problem import BuiltProblem
from egoagent.domains.alfred.spatial_graph import GRID, PoseKey
from egoagent.planning.api import Atom
from egoagent.sim.api import VIEW_SIZE, Action
from egoagent.sim.camera import CAMERA_HEIGHT

__all__ = ["ScanPolicy", "SkillError", "expand", "look_around"]


@dataclass(frozen=True)
class ScanPolicy:
    """How the agent looks around on arriving at a frontier cell."""

    horizons: tuple[int, ...] = (30, 0)
    turns: int = 4
    # seen through frames, an interaction names its target by its mask in the current frame: when the target is not
    # in view, look up and down for it first, and fail the skill (so the agent replans) rather than send no mask
    find_target: bool = False
    # start at the scan horizon nearest the camera's (the horizon changes are steps, each a frame to render)
    nearest_first: bool = False


HORIZON_RANGE = (-30, 60)
SLIDING = frozenset({"Drawer"})  # openables that slide out toward the agent when opened


def expand(step: Atom, bp: BuiltProblem, ms: MentalState, scan: ScanPolicy) -> Iterator[Action]:
    """Primitive actions for one plan step. Reads ``ms`` lazily: call ``next`` only after updating it."""
    names = {b.object_id: n for n, b in bp.objects.items()}
    for a in _expand(step, bp, ms, scan):
        if scan.find_target and a.object_id is not None:
            yield from _find(a.object_id, ms, names.get(a.object_id))
        yield a


def _find(oid: str, ms: MentalState, name: str | None = None) -> Iterator[Action]:
    """Look up and down until ``oid`` is in the frame (nearest horizons first); a SkillError if it never is.

    In the frame, not only believed visible: a thing the agent just put down is believed where it put it, but
    when perception did not find it again in this frame it has no mask to act on it by, and an interaction sent
    so would be refused ("Bad interact mask") and count as a failure: it is looked for instead."""
    if oid in ms.in_frame or oid == ms.held:
        return
    h0 = int(ms.pose.horizon)
    for d in (15, -15, 30, -30, 45):
        want = h0 + d
        if not HORIZON_RANGE[0] <= want <= HORIZON_RANGE[1]:
            continue
        yield from (Action(x) for x in ms.graph.horizon_actions(int(ms.pose.horizon), want))
        if oid in ms.in_frame:
            return
    # not in view at any horizon: it moved or was hidden, or was never where it was believed seen from; it and
    # what is believed in it here are not planned with again until seen (else the same plan fails the same way)
    here = PoseKey.of(ms.pose).cell
    for b in ms.objects.values():
        if b.object_id == oid or (b.parent == oid and b.pose is not None and b.pose.cell == here):
            b.pose = None
    raise SkillRefusal(NOT_IN_VIEW, f"{oid} is not in view from here", name)


def _expand(step: Atom, bp: BuiltProblem, ms: MentalState, scan: ScanPolicy) -> Iterator[Action]:
    name, args = step[0].lower(), step[1:]
    if name.startswith("explore_"):  # ExploreAct copies execute as their original action
        name = name[len("explore_") :].split("__")[0]
    obj = {n: b.object_id for n, b in bp.objects.items()}

    def target(i: int) -> str:
        try:
            return obj[args[i]]
        except (KeyError, IndexError):
            raise SkillError(f"plan step {step} names an object the problem does not have") from None

    if name == "move":
        yield from _move(args[1], bp, ms, scan)
    elif name in ("pickupobject", "pickupobjectfrom", "pickupobjectfromobject"):
        if name == "pickupobjectfrom":
            yield from _open_if_closed(target(2), ms)
        yield Action("PickupObject", target(1))
    elif name == "putobject":
        yield from _open_if_closed(target(2), ms)
        yield Action("PutObject", target(2))
    elif name == "putobjectinobject":
        yield Action("PutObject", target(2))
    elif name == "openobject":
        rid = target(1)
        if scan.find_target:
            yield from _face(rid, ms)
            yield from _shut_open_drawers(rid, ms)
        b = ms.objects.get(rid)
        if b is None or not b.state.is_open:
            # seen open by now (opened by the put before it in the plan, or a hollow in its depth on arrival): the
            # step's effect holds, and an open of an open thing is a refusal that counts (ALFRED's failure limit)
            yield Action("OpenObject", rid)
        if (
            b is not None
            and b.cls in SLIDING
            and b.state.is_open
            and ms.pose.horizon + 15 <= HORIZON_RANGE[1]
        ):
            # a drawer slides out toward the agent, under the view it was opened in: look down into it
            yield Action("LookDown")
        elif scan.find_target and b is not None and b.state.is_open:
            yield from _look_into(rid, ms)
    elif name == "closeobject":
        yield Action("CloseObject", target(1))
    elif name == "toggleon":
        yield Action("ToggleObjectOn", target(1))
    elif name == "toggleoff":
        yield Action("ToggleObjectOff", target(1))
    elif name == "heatobject":
        o, mw = target(1), target(2)
        if scan.find_target:
            yield from _face(mw, ms)
        yield from _open_if_closed(mw, ms)
        yield Action("PutObject", mw)
        yield Action("CloseObject", mw)
        yield Action("ToggleObjectOn", mw)
        yield Action("ToggleObjectOff", mw)
        yield Action("OpenObject", mw)
        yield Action("PickupObject", o)
    elif name == "coolobject":
        o, fridge = target(1), target(2)
        if scan.find_target:
            yield from _face(fridge, ms)
        yield from _open_if_closed(fridge, ms)
        yield Action("PutObject", fridge)
        yield Action("CloseObject", fridge)
        yield Action("OpenObject", fridge)
        yield Action("PickupObject", o)
    elif name == "cleanobject":
        o, sink = target(1), target(2)
        faucet = _faucet(ms, sink, ms.visible_now)
        if faucet is None and scan.find_target:  # one seen before: looked for when it is its turn
            # (not one already looked for and not found where it was seen: the same plan would fail the same way)
            faucet = _faucet(ms, sink, {i for i, b in ms.objects.items() if b.pose is not None})
        if faucet is None and scan.find_target:  # never seen: looked for from poses that face the basin
            yield from _look_facing(sink, "Faucet", ms)
            faucet = _faucet(ms, sink, ms.visible_now)
        if faucet is None:  # what lacks is the sink's surroundings, seen from elsewhere
            raise SkillRefusal(NOT_IN_VIEW, "no faucet in view at the sink", args[2])
        yield Action("PutObject", sink)
        yield from _to_see(faucet, ms, scan)
        yield Action("ToggleObjectOn", faucet)
        yield Action("ToggleObjectOff", faucet)
        yield Action("PickupObject", o)
    elif name == "sliceobject":
        yield Action("SliceObject", target(1))
    else:
        raise SkillError(f"no skill for plan step {step}")


def _to_see(oid: str, ms: MentalState, scan: ScanPolicy) -> Iterator[Action]:
    """Seen through frames, a thing out of view here (a faucet at the far end of a long basin) is looked for from
    where it was seen before: go there first."""
    b = ms.objects.get(oid)
    if not scan.find_target or oid in ms.visible_now or b is None or b.pose is None:
        return
    if b.pose.cell == PoseKey.of(ms.pose).cell and b.pose.rotation == int(ms.pose.rotation) % 360:
        return
    path = ms.graph.path(ms.pose, b.pose)
    if path is not None:
        yield from (Action(a) for a in path)


FACING_REACH = 1.25  # metres from a thing's seen whereabouts within which poses facing it are tried
FACING_TOLERANCE = 20.0  # degrees off a heading within which a pose counts as facing
FACING_TRIES = 3


def _facing_cells(
    at: tuple[float, float], ms: MentalState, nearest: float
) -> Iterator[tuple[int, int, int, float, float]]:
    """The known free cells from ``nearest`` to ``FACING_REACH`` metres of ``at`` from which it lies straight ahead
    (within ``FACING_TOLERANCE`` of one of the four headings): (cell x, cell z, heading, degrees off it, metres)."""
    for cx, cz in ms.graph.free:
        x, z = cx * GRID, cz * GRID
        dist = math.hypot(at[0] - x, at[1] - z)
        if not nearest <= dist <= FACING_REACH:
            continue
        rot = int(round(math.degrees(math.atan2(at[0] - x, at[1] - z)) % 360 / 90.0)) * 90 % 360
        off = _off_heading(at, x, z, rot)
        if off <= FACING_TOLERANCE:
            yield cx, cz, rot, off, dist


def _look_facing(host: str, cls: str, ms: MentalState) -> Iterator[Action]:
    """Seen through frames, a thing of ``cls`` that belongs to ``host`` (a faucet at the back of a basin seen only
    from its side) may be out of every view taken so far: go to the known free cells near ``host``'s whereabouts
    from which it lies straight ahead (nearest heading first, then the shortest path; at most ``FACING_TRIES``)
    and look at it there until one of ``cls`` is in view."""
    b = ms.objects.get(host)
    if b is None or b.seen_at is None:
        return
    here = PoseKey.of(ms.pose)
    tried: list[tuple[float, int, PoseKey, list[str]]] = []
    for cx, cz, rot, off, dist in _facing_cells(b.seen_at, ms, 0.25):
        if ((cx, cz), rot) == (here.cell, here.rotation):
            continue
        horizon = min(60, max(0, int(round(math.degrees(math.atan2(0.5, dist)) / 15.0)) * 15))
        path = ms.graph.path(ms.pose, PoseKey(cx, cz, rot, horizon))
        if path is not None:
            tried.append((off // 5, len(path), PoseKey(cx, cz, rot, horizon), path))
    for k, (_, _, goal, first) in enumerate(sorted(tried, key=lambda t: t[:2])[:FACING_TRIES]):
        path = (
            first if k == 0 else ms.graph.path(ms.pose, goal)
        )  # after the first try the agent stands elsewhere
        if path is None:
            continue
        for a in path:
            yield Action(a)
            if _class_in_view(ms, cls):
                return
        for want in (goal.horizon + 15, goal.horizon - 15):
            if HORIZON_RANGE[0] <= want <= HORIZON_RANGE[1]:
                yield from (Action(x) for x in ms.graph.horizon_actions(int(ms.pose.horizon), want))
                if _class_in_view(ms, cls):
                    return


# an openable receptacle seen this far off the heading is opened from the side: its door, swung toward the agent,
# hides what is inside (a microwave at the frame's edge shows its door, not the thing heated in it, which then has
# no mask to be taken out by)
SIDE_ON = 25.0  # degrees off the heading


def _off_heading(at: tuple[float, float], x: float, z: float, rot: int) -> float:
    bearing = math.degrees(math.atan2(at[0] - x, at[1] - z)) % 360
    return abs((bearing - rot + 180) % 360 - 180)


def _face(rid: str, ms: MentalState) -> Iterator[Action]:
    """Seen through frames, an openable receptacle about to be opened or used (heat, cool) that is out of the
    frame, or in it more than ``SIDE_ON`` degrees off the heading, is faced first: go to the known free cell within
    ``FACING_REACH`` of its seen whereabouts from which it lies straight ahead (within ``FACING_TOLERANCE``; nearest
    heading first, then the shortest path), looking at the current horizon. No such cell known: the agent stays."""
    b = ms.objects.get(rid)
    if b is None or b.seen_at is None or "openable" not in b.properties or not b.is_receptacle:
        return
    if rid in ms.in_frame and _off_heading(b.seen_at, ms.pose.x, ms.pose.z, int(ms.pose.rotation)) <= SIDE_ON:
        return
    horizon = int(ms.pose.horizon)
    best: tuple[float, int, list[str]] | None = None
    for cx, cz, rot, off, _dist in _facing_cells(b.seen_at, ms, 0.5):
        path = ms.graph.path(ms.pose, PoseKey(cx, cz, rot, horizon))
        if path is not None and (best is None or (off // 5, len(path)) < best[:2]):
            best = (off // 5, len(path), path)
    if best is not None:
        yield from (Action(a) for a in best[2])


def _look_into(rid: str, ms: MentalState) -> Iterator[Action]:
    """Seen through frames, a receptacle just opened whose box is cut by the frame's bottom edge (a low cabinet
    opened from close by: the camera sees its top, its inside is under the view) is looked down into once; cut by
    the top edge only (a wall cabinet), looked up into once. One that fills the frame from top to bottom is in view
    as it is."""
    box = ms.frame_boxes.get(rid)
    if box is None:
        return
    _, y0, _, y1 = box
    low, high = y1 >= VIEW_SIZE - 1, y0 <= 0
    if low and not high and ms.pose.horizon + 15 <= HORIZON_RANGE[1]:
        yield Action("LookDown")
    elif high and not low and ms.pose.horizon - 15 >= HORIZON_RANGE[0]:
        yield Action("LookUp")


def _shut_open_drawers(rid: str, ms: MentalState) -> Iterator[Action]:
    """Seen through frames, a drawer about to be opened under one the agent left open (in the frame now, and
    ``stacked_above`` it) is shut first: slid out over the lower one, it hides what that one holds from every pose
    (a phone and a keychain in a dresser's bottom drawer never showed under the open top drawer, and were believed
    absent: universal/28). Only those in the frame, so that each has its mask at hand, and only those something was
    seen in, so that their insides were in view once (a top drawer opened from the side showed nothing, and the
    keychain in it was seen only later, from elsewhere, because it stayed open: universal/5). Drawers beside it are
    left open: shutting them hides nothing more and costs steps."""
    b = ms.objects.get(rid)
    if rid not in ms.frame_boxes or b is None or b.cls not in SLIDING:
        return
    for oid in sorted(ms.frame_boxes):
        o = ms.objects.get(oid)
        if oid == rid or o is None or o.cls not in SLIDING or not o.state.is_open:
            continue
        if oid in ms.shown_inside and stacked_above(o, b):
            yield Action("CloseObject", oid)


def _class_in_view(ms: MentalState, cls: str) -> bool:
    return any(ms.objects[i].cls == cls for i in ms.visible_now if i in ms.objects)


# metres across the floor: a faucet not known to be a basin's own runs water into it only this close to it (a
# basin seen only in part, its faucet no container; the bathtub's faucet across the bathroom cleans nothing there)
FAUCET_NEAR = 1.5


def _faucet(ms: MentalState, sink: str, among: set[str]) -> str | None:
    """A faucet of ``among``: the sink's own first, else one near it where both were seen through frames (one of
    no other basin first, then the nearest: a basin seen twice may be two tracks, each with its faucet)."""
    faucets = sorted(i for i in among if i in ms.objects and ms.objects[i].cls == "Faucet")
    own = next((i for i in faucets if ms.objects[i].parent == sink), None)
    if own is not None:
        return own
    at = ms.objects[sink].seen_at if sink in ms.objects else None

    def gap(i: str) -> float:
        f = ms.objects[i].seen_at
        return 0.0 if f is None or at is None else math.hypot(f[0] - at[0], f[1] - at[1])

    maybe = [i for i in faucets if gap(i) <= FAUCET_NEAR]
    return min(maybe, key=lambda i: (ms.objects[i].parent is not None, gap(i), i), default=None)


def _open_if_closed(rid: str, ms: MentalState) -> Iterator[Action]:
    b = ms.objects.get(rid)
    if b is not None and "openable" in b.properties and not b.state.is_open:
        yield Action("OpenObject", rid)


def _move(dest: str, bp: BuiltProblem, ms: MentalState, scan: ScanPolicy) -> Iterator[Action]:
    goal: PoseKey | tuple[int, int]
    if dest in bp.poses:
        goal = bp.poses[dest]
    elif dest in bp.cells:
        goal = bp.cells[dest]
    else:
        raise SkillError(f"move to {dest!r}, a location the problem does not have")
    path = ms.graph.path(ms.pose, goal)
    if path is None:  # a known free cell no known way reaches: its approach is blocked (a move was refused)
        cell = goal.cell if isinstance(goal, PoseKey) else goal
        kind = BLOCKED_APPROACH if cell in ms.graph.free else NO_KNOWN_PATH
        raise SkillRefusal(kind, f"no known path to {dest}", dest)
    for a in path:
        yield Action(a)
    if dest in bp.cells:
        yield from look_around(ms, scan)


# a thing seen from afar this far above the camera (a wall cabinet) is out of the view at horizon 0 from close by:
# looking around near it, the agent looks up too
HIGH_ABOVE = 0.4  # metres
UP_HORIZON = -30
SIGHT_NEAR = 1.0  # metres across the floor: a sighting this close to the cell is near it


def look_around(ms: MentalState, scan: ScanPolicy) -> Iterator[Action]:
    """Turn full circle at each scan horizon, so everything within reach of this cell is seen once (and at
    ``UP_HORIZON`` too, near a thing seen high up from afar and not yet within reach)."""
    horizons = list(scan.horizons)
    if scan.find_target and _high_sighting_near(ms) and UP_HORIZON not in horizons:
        horizons.append(UP_HORIZON)
    if scan.nearest_first:
        horizons.sort(key=lambda h: abs(h - int(ms.pose.horizon)))
    for i, h in enumerate(horizons):
        yield from (Action(a) for a in ms.graph.horizon_actions(int(ms.pose.horizon), h))
        for _ in range(scan.turns - 1):
            yield Action("RotateRight" if i % 2 == 0 else "RotateLeft")


def _high_sighting_near(ms: MentalState) -> bool:
    x, z = ms.pose.x, ms.pose.z
    return any(
        height >= CAMERA_HEIGHT + HIGH_ABOVE and math.hypot(sx - x, sz - z) <= SIGHT_NEAR
        for _cls, (sx, sz), height, _since in ms.sighted.values()
    )
