"""The episode's dynamic part: the faces of the world as it is now (receptacles open or closed, fixtures at their
host, objects where they are, each at a spot of its own that it keeps while others come and go) and the held object
in front of the camera.

Objects are boxes sized by ``boxes.OBJECT_BOXES``, on top of their receptacle, or inside it for openable ones (see
``_object_place``); a closed openable box hides what it holds, an open one loses its front face (a drawer slides out
and loses its top) and shows a door. Fixtures (faucets, lamps) stand at their host; a lamp that is on has a glowing
shade (``colours.GLOW``). The held object is drawn in front of the camera, low in the view.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA_HEIGHT, rotation
from egoagent.sim.render.boxes import object_box
from egoagent.sim.render.colours import hash01
from egoagent.sim.render.faces import FIRST_THING, FaceSet, box_faces, glowing_box_faces, quad
from egoagent.sim.render.floor_plan import PLINTH_HEIGHT, StaticScene, face_index, static_scene
from egoagent.sim.render.materials import Look, look

if TYPE_CHECKING:
    from egoagent.sim.world import World


# the share of a lamp's height that is its shade, which glows when the lamp is on
SHADE_SHARE = {"DeskLamp": 0.4, "FloorLamp": 0.25}


@dataclass
class SceneModel:
    """Everything drawn for one world state: faces, and per thing its box (for placement and tests)."""

    faces: FaceSet
    boxes: dict[str, tuple[np.ndarray, np.ndarray]]
    ids: dict[str, int]


def instance_ids(world: World) -> dict[str, int]:
    """Instance ids of an episode's things: FIRST_THING + rank of the simulator id (stable for the episode)."""
    return {tid: FIRST_THING + i for i, tid in enumerate(sorted(world.things))}


def build_model(
    world: World, ids: dict[str, int], slots: dict[str, tuple[str, float, float, float]] | None = None
) -> SceneModel:
    """Faces of the world as it is now (receptacles open or closed, objects where they are, the held one left out).
    ``slots``: where each object sits on its parent (parent id, and x, z and bottom from the corner of the parent's
    box), kept from earlier calls of one episode so a thing stays where it was put while others come and go, and
    moves with its parent (a drawer sliding out, a plate carried off); updated in place."""
    from egoagent.sim.world import HAND

    slots = {} if slots is None else slots
    st = static_scene(world.scene.name)
    name = world.scene.name
    parts = [st.structure]
    boxes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for rid, rb in st.boxes.items():
        t = world.things[rid]
        col = look(t.cls, name, rid, shared=True)
        lo, hi = rb.lo.copy(), rb.hi.copy()
        front = face_index(rb.front_axis, rb.front_sign)
        if t.cls in vocab.OPENABLE and t.is_open:
            if t.cls == "Drawer":  # slides out, its top open
                shift = np.zeros(3)
                shift[rb.front_axis] = rb.front_sign * (hi - lo)[rb.front_axis] * 0.8
                lo, hi = lo + shift, hi + shift
                parts.append(box_faces(lo, hi, col, ids[rid], drop=(3,), double=True))
            else:  # its front is a door swung open by 90 degrees about one vertical edge
                parts.append(box_faces(lo, hi, col, ids[rid], drop=(front,), double=True))
                parts.append(_door(lo, hi, rb.front_axis, rb.front_sign, col.darker(0.9), ids[rid]))
        elif rb.open_face is not None:
            parts.append(box_faces(lo, hi, col, ids[rid], drop=(rb.open_face,), double=True))
        else:
            parts.append(box_faces(lo, hi, col, ids[rid]))
        boxes[rid] = (lo, hi)
    for t in world.things.values():  # fixtures, at their host
        if t.kind != "fixture" or t.host not in boxes:
            continue
        hlo, hhi = boxes[t.host]
        w, h, d = object_box(t.cls)
        rb = st.boxes[t.host]
        c = (hlo + hhi) / 2
        if t.cls == "FloorLamp":
            side = 2 if rb.front_axis == 0 else 0
            c[side] = hhi[side] + w / 2 + 0.05
            y0 = 0.0
        elif t.cls == "Faucet":  # at the back of the basin
            c[rb.front_axis] = (hlo if rb.front_sign > 0 else hhi)[rb.front_axis] + rb.front_sign * 0.06
            y0 = hhi[1]
        else:
            y0 = hhi[1]
        lo = np.array([c[0] - w / 2, y0, c[2] - d / 2])
        hi = np.array([c[0] + w / 2, y0 + h, c[2] + d / 2])
        boxes[t.id] = (lo, hi)
        colour = look(t.cls, name, t.id, shared=True)
        if t.cls in vocab.LAMPS and t.is_toggled:  # its shade, the top of its box, glows
            cut = hi.copy()
            cut[1] = hi[1] - SHADE_SHARE[t.cls] * (hi[1] - lo[1])
            parts.append(box_faces(lo, cut, colour, ids[t.id]))
            parts.append(glowing_box_faces(np.array([lo[0], cut[1], lo[2]]), hi, ids[t.id]))
        else:
            parts.append(box_faces(lo, hi, colour, ids[t.id]))
    # objects, parents before children (movable receptacles carry what is on them); on one parent, those with a
    # slot kept from before first, so a newcomer takes a free spot instead of pushing them
    pending = sorted(
        (t for t in world.things.values() if t.kind == "object"),
        key=lambda t: (slots.get(t.id, ("",))[0] != t.parent, t.id),
    )
    for tid in [k for k, v in slots.items() if k not in world.things or world.things[k].parent != v[0]]:
        del slots[tid]
    taken: dict[str, list[tuple[float, float, float, float, float, float]]] = {}
    for rb in st.boxes.values():  # nothing is put where a receptacle stands on a surface, or before its door
        if rb.on is not None:
            lo, hi = rb.lo.copy(), rb.hi.copy()
            if rb.cls in vocab.OPENABLE:
                side = 2 if rb.front_axis == 0 else 0
                reach = hi[side] - lo[side]
                if rb.front_sign > 0:
                    hi[rb.front_axis] += reach
                else:
                    lo[rb.front_axis] -= reach
            taken.setdefault(rb.on, []).append((lo[0], hi[0], lo[2], hi[2], lo[1] - 0.01, hi[1]))
    for top in st.boxes.values():  # nor inside another receptacle's box that reaches up through a top
        if top.cls in vocab.OPENABLE:
            continue
        level = top.hi[1]
        for rb in st.boxes.values():
            if rb is top or rb.on == top.id or not (rb.lo[1] < level + 0.005 < rb.hi[1]):
                continue
            x0, x1 = max(rb.lo[0], top.lo[0]), min(rb.hi[0], top.hi[0])
            z0, z1 = max(rb.lo[2], top.lo[2]), min(rb.hi[2], top.hi[2])
            if x0 < x1 and z0 < z1:  # a fridge beside a counter, a basin sunk in it: what is there is hidden
                taken.setdefault(top.id, []).append((x0, x1, z0, z1, level, rb.hi[1]))
    placed = True
    while pending and placed:
        placed = False
        rest = []
        for t in pending:
            if world.anchor(t.id) == HAND:
                continue
            if t.parent is None or t.parent not in boxes:
                rest.append(t)
                continue
            lo, hi = _object_place(world, t.id, t.cls, t.parent, boxes[t.parent], st, slots, taken)
            boxes[t.id] = (lo, hi)
            # nothing a shut openable holds is drawn: drawn inside the shut box, its faces showed through the box's
            # as one-pixel lines where the depth test tied at their edges (an apple in a closed microwave, 17
            # pixels, read as seen inside it: the microwave believed open and never opened, universal/16)
            if not world.enclosed(t.id):
                parts.append(box_faces(lo, hi, look(t.cls, name, t.id), ids[t.id]))
            placed = True
        pending = rest
    return SceneModel(FaceSet.concat(parts), boxes, ids)


HELD_AT = np.array([0.0, 0.25, 0.5])  # camera frame: a little below the optical axis, half a metre ahead
HELD_MAX = 0.22  # metres: a long object in the hand is drawn shortened


def held_faces(world: World, pose: Pose, inst: int) -> FaceSet:
    """The held object, in front of the camera at ``HELD_AT`` (it moves with the agent's view)."""
    t = world.things[world.held or ""]
    c = CAMERA_HEIGHT * np.array([0.0, 1.0, 0.0]) + np.array([pose.x, 0.0, pose.z]) + HELD_AT @ rotation(pose)
    half = np.minimum(np.array(object_box(t.cls)), HELD_MAX) / 2
    return box_faces(c - half, c + half, look(t.cls, world.scene.name, t.id), inst)


def _door(lo: np.ndarray, hi: np.ndarray, axis: int, sign: int, col: Look, inst: int) -> FaceSet:
    other = 2 if axis == 0 else 0
    f = (hi if sign > 0 else lo)[axis]
    hinge = lo[other]
    width = hi[other] - lo[other]
    y0, y1 = lo[1], hi[1]
    p0 = [0.0, 0.0, 0.0]
    p1 = [0.0, 0.0, 0.0]
    p0[axis], p0[other] = f, hinge
    p1[axis], p1[other] = f + sign * width, hinge
    normal = [0.0, 0.0, 0.0]
    normal[other] = -1.0
    corners = [
        (p0[0], y0, p0[2]),
        (p1[0], y0, p1[2]),
        (p1[0], y1, p1[2]),
        (p0[0], y1, p0[2]),
    ]
    return quad(corners, (normal[0], normal[1], normal[2]), col, inst)


SLOT_STEPS = 5  # candidate spots per axis over a parent's top
FRONT_STEPS = 9  # candidate spots along the front inside an openable or on a covered top
FRONT_GAP = 0.03  # metres between an enclosed object's front and its parent's front
SHELF_GAP = 0.4  # metres between the levels a tall openable (a fridge) holds things at, from its floor up
LEVEL_PREFERRED = 0.9  # metres: of those levels, the ones nearest this height (a counter's) are filled first


def _object_place(
    world: World,
    tid: str,
    cls: str,
    parent: str,
    pbox: tuple[np.ndarray, np.ndarray],
    st: StaticScene,
    slots: dict[str, tuple[str, float, float, float]],
    taken: dict[str, list[tuple[float, float, float, float, float, float]]],
) -> tuple[np.ndarray, np.ndarray]:
    """An object's box: on top of its parent, or inside it when the parent is openable (on its floor, or on one of
    the levels ``SHELF_GAP`` apart of a tall one). Its spot is the one it had (``slots``), else the first free one
    among candidates over the parent (``taken``: boxes already there, and other receptacles' boxes reaching up
    through its top) in a stable order of its own: inside an
    openable or on a covered top, along the front (the camera sees in from the front), centre first, the level
    nearest ``LEVEL_PREFERRED`` first; otherwise spread over the top. Where nothing is free, the spot overlapping
    least."""
    w, h, d = object_box(cls)
    plo, phi = pbox
    p = world.things[parent]
    rb = st.boxes.get(parent)
    inside = p.kind == "receptacle" and p.cls in vocab.OPENABLE and rb is not None
    to_front = rb is not None and (inside or rb.covered)
    if inside:  # drawn to fit: what pokes out of a shut box shows through it
        h = min(h, max(phi[1] - plo[1] - 0.04, 0.01))
        w = min(w, max(phi[0] - plo[0] - 0.04, 0.01))
        d = min(d, max(phi[2] - plo[2] - 0.04, 0.01))
        levels = [max(plo[1] + 0.02, PLINTH_HEIGHT + 0.01)]  # above the plinth drawn under furniture
        while levels[-1] + 1.75 * SHELF_GAP <= phi[1]:  # a level with room above it for most things
            levels.append(levels[-1] + SHELF_GAP)
    else:
        levels = [max(phi[1] + 0.001, PLINTH_HEIGHT + 0.005)]
    mine = taken.setdefault(parent, [])
    kept = slots.get(tid)
    if kept is not None and kept[0] == parent:
        # kept relative to the parent's box, so a thing moves with it (a drawer sliding out, a carried plate)
        x, z, y0 = plo[0] + kept[1], plo[2] + kept[2], plo[1] + kept[3]
    else:
        margin = 0.02
        steps = FRONT_STEPS if to_front else SLOT_STEPS
        xs = np.linspace(plo[0] + w / 2 + margin, phi[0] - w / 2 - margin, steps)
        zs = np.linspace(plo[2] + d / 2 + margin, phi[2] - d / 2 - margin, steps)
        if plo[0] + w / 2 + margin > phi[0] - w / 2 - margin:
            xs = np.array([(plo[0] + phi[0]) / 2])
        if plo[2] + d / 2 + margin > phi[2] - d / 2 - margin:
            zs = np.array([(plo[2] + phi[2]) / 2])
        spots = [(float(cx), float(cz)) for cx in xs for cz in zs]
        if to_front and rb is not None:
            ax, sg = rb.front_axis, rb.front_sign
            ext = (w if ax == 0 else d) / 2
            front = (phi if sg > 0 else plo)[ax] - sg * (ext + FRONT_GAP)
            spots = sorted({(front, cz) if ax == 0 else (cx, front) for cx, cz in spots})
            mid = (plo + phi) / 2
            side = 2 if ax == 0 else 0

            def along(q: tuple[float, float]) -> tuple[float, float]:
                # centre first, then outward, the side away from a door's hinge (its low end) before that one
                off = (q[1] if side == 2 else q[0]) - mid[side]
                return round(off if off >= 0 else -1.5 * off, 3), hash01(tid, f"{q}")

            spots.sort(key=along)
        else:
            spots.sort(key=lambda q: hash01(tid, f"{q[0]:.3f},{q[1]:.3f}"))
        levels.sort(key=lambda y: abs(y - LEVEL_PREFERRED))
        cands = [(q[0], q[1], y) for y in levels for q in spots]

        def overlap(q: tuple[float, float, float]) -> float:
            tot = 0.0
            for a0, a1, b0, b1, c0, c1 in mine:
                ox = min(q[0] + w / 2, a1) - max(q[0] - w / 2, a0)
                oz = min(q[1] + d / 2, b1) - max(q[1] - d / 2, b0)
                oy = min(q[2] + h, c1) - max(q[2], c0)
                if ox > 0 and oz > 0 and oy > 0:
                    tot += ox * oz
            return tot

        x, z, y0 = min(cands, key=lambda q: (overlap(q) > 1e-9, overlap(q)))
        slots[tid] = (parent, x - plo[0], z - plo[2], y0 - plo[1])
    mine.append((x - w / 2, x + w / 2, z - d / 2, z + d / 2, y0, y0 + h))
    return np.array([x - w / 2, y0, z - d / 2]), np.array([x + w / 2, y0 + h, z + d / 2])
