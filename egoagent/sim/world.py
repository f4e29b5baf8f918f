"""The world state of one episode and ALFRED's action rules over it (no perception, no goals: see env.py).

Things are static receptacles (from the floor plan), objects (placed by the task generator; each is in exactly one
receptacle, movable receptacle, or the agent's hand) and fixtures (faucets at sink/bathtub basins, lamps), which sit
at a host receptacle and never move. Slicing sets ``is_sliced`` on the object (egoagent's goals are about it) and
spawns ``vocab.PIECES_PER_SLICE`` pieces of ``<Class>Sliced`` where it lies, objects of their own with ALFRED's
rules for pieces (``Tomato|...|TomatoSliced_1`` may go on a plate). Boxes (movable, openable in AI2-THOR) are
always open.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from typing import Any

from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.geometry import HEADINGS, HORIZON_MAX, HORIZON_MIN, HORIZON_STEP, SceneGeometry, cell
from egoagent.sim.placement import check_world
from egoagent.sim.scenes import Scene

HAND = "<hand>"
STATE_KEYS = ("is_open", "is_toggled", "is_hot", "is_cool", "is_clean", "is_dirty", "is_sliced")


@dataclass
class Thing:
    """One object, receptacle or fixture and its ALFRED state."""

    id: str
    cls: str
    kind: str  # "receptacle" | "object" | "fixture"
    parent: str | None = None  # objects: receptacle id, movable receptacle id, or None when held
    host: str | None = None  # fixtures: the receptacle they stand at
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)  # receptacles and fixtures; objects: offset only
    is_open: bool = False
    is_toggled: bool = False
    is_hot: bool = False
    is_cool: bool = False
    is_clean: bool = False
    is_dirty: bool = False
    is_sliced: bool = False

    def state(self) -> dict[str, bool]:
        return {k: getattr(self, k) for k in STATE_KEYS if getattr(self, k)}


def offset_of(thing_id: str) -> tuple[float, float]:
    """A small deterministic (x, z) offset so objects in one receptacle do not share a box."""
    h = zlib.crc32(thing_id.encode())
    return ((h % 17) - 8) * 0.012, (((h // 17) % 17) - 8) * 0.012


def fixture_hosts(scene: Scene) -> list[tuple[str, str]]:
    """(fixture class, host receptacle id): a faucet at every basin, lamps the scene has at a fitting receptacle."""
    out = [("Faucet", r.id) for r in scene.receptacles if r.cls in ("SinkBasin", "BathtubBasin")]
    prefs = {
        "DeskLamp": ("Desk", "SideTable", "Dresser", "Shelf", "CoffeeTable", "TVStand", "DiningTable"),
        "FloorLamp": (
            "SideTable",
            "ArmChair",
            "Sofa",
            "Bed",
            "Dresser",
            "Desk",
            "CoffeeTable",
            "TVStand",
            "Shelf",
        ),
    }
    for lamp, classes in prefs.items():
        if lamp not in scene.object_classes:
            continue
        hosts = [r for c in classes for r in scene.receptacles if r.cls == c] or list(scene.receptacles)
        if hosts:
            out.append((lamp, hosts[0].id))
    return out


def thing_id(cls: str, x: float, y: float, z: float) -> str:
    """An AI2-THOR style id: ``Apple|+01.25|+00.95|-00.50``."""
    return f"{cls}|{x:+06.2f}|{y:+06.2f}|{z:+06.2f}"


class World:
    """Mutable episode state: things, the agent's pose and held object; ``apply`` performs one action."""

    def __init__(self, geo: SceneGeometry, world: dict[str, Any], pose: Pose) -> None:
        self.geo = geo
        self.scene = geo.scene
        check_world(world, self.scene.name, [r.id for r in self.scene.receptacles])  # UserError when damaged
        self.things: dict[str, Thing] = {}
        for r in self.scene.receptacles:
            self.things[r.id] = Thing(r.id, r.cls, "receptacle", position=r.position)
        fixtures = world.get("fixtures")
        if fixtures is None:
            fixtures = [{"class": c, "host": h} for c, h in fixture_hosts(self.scene)]
        for f in fixtures:
            hx, hy, hz = self.things[f["host"]].position
            fid = f.get("id") or thing_id(f["class"], hx, hy + 0.1, hz)
            self.things[fid] = Thing(fid, f["class"], "fixture", host=f["host"], position=(hx, hy + 0.1, hz))
        for o in world.get("objects", []):
            self.things[o["id"]] = Thing(o["id"], o["class"], "object", parent=o["parent"])
            for k, v in o.get("state", {}).items():
                setattr(self.things[o["id"]], k, bool(v))
        for rid in world.get("open", []):
            self.things[rid].is_open = True
        for tid in world.get("toggled", []):
            self.things[tid].is_toggled = True
        self.held: str | None = world.get("held")
        self.pose = pose
        self.children: dict[str, list[str]] = {}
        for t in self.things.values():
            if t.kind == "object" and t.parent is not None:
                self.children.setdefault(t.parent, []).append(t.id)
        self.faucets: dict[str, str] = {
            t.host: t.id for t in self.things.values() if t.cls == "Faucet" and t.host
        }
        self.version = 0  # bumped on every state change (goal checks are cached on it)
        self._apply_effects()

    # -- structure ----------------------------------------------------------------------------------------------
    def anchor(self, tid: str) -> str:
        """The static receptacle a thing is at (itself for a receptacle), or HAND when it is carried."""
        t = self.things[tid]
        while True:
            if t.kind == "receptacle":
                return t.id
            if t.kind == "fixture":
                return t.host or ""
            if t.parent is None:
                return HAND
            t = self.things[t.parent]

    def ancestors(self, tid: str) -> list[str]:
        out = []
        p = self.things[tid].parent
        while p is not None:
            out.append(p)
            p = self.things[p].parent
        return out

    def enclosed(self, tid: str) -> bool:
        """Whether the thing is inside a closed receptacle (and so neither visible nor interactable)."""
        return any(
            self.things[a].cls in vocab.OPENABLE
            and self.things[a].kind == "receptacle"
            and not self.things[a].is_open
            for a in self.ancestors(tid)
        )

    def position(self, tid: str) -> tuple[float, float, float]:
        t = self.things[tid]
        if t.kind != "object":
            return t.position
        a = self.anchor(tid)
        if a == HAND:
            return (self.pose.x, 1.0, self.pose.z)
        ax, ay, az = self.things[a].position
        ox, oz = offset_of(tid)
        return (ax + ox, ay + 0.05, az + oz)

    def visible(self) -> dict[str, float]:
        """Visible things and their distance: receptacles in view and range, what is at them and not enclosed, the held object."""
        seen = {rid: d for rid, d, _ in self.geo.seen(self.pose)}
        out = dict(seen)
        for t in self.things.values():
            if t.kind == "receptacle":
                continue
            a = self.anchor(t.id)
            if a == HAND:
                out[t.id] = 0.3
            elif a in seen and not self.enclosed(t.id):
                out[t.id] = seen[a]
        return out

    def interactable(self, tid: str) -> bool:
        return tid in self.visible_cache()

    def visible_cache(self) -> dict[str, float]:
        key = (self.version, self.pose)
        if getattr(self, "_vis_key", None) != key:
            self._vis = self.visible()
            self._vis_key = key
        return self._vis

    # -- actions --------------------------------------------------------------------------------------------------
    def apply(self, name: str, target: str | None, seen: bool = False) -> str:
        """Perform one action; returns "" on success or the AI2-THOR-style error message (and changes nothing).
        ``seen``: the target was resolved from the rendered frame (in view, within reach), not by the rule."""
        if name == "MoveAhead":
            fx, fz = HEADINGS[self.pose.rotation]
            cx, cz = cell(self.pose.x, self.pose.z)
            nxt = (cx + fx, cz + fz)
            if nxt not in self.geo.cells:
                return "MoveAhead failed: the agent's path is blocked"
            self.pose = Pose(nxt[0] * 0.25, nxt[1] * 0.25, self.pose.rotation, self.pose.horizon)
            return ""
        if name in ("RotateLeft", "RotateRight"):
            turn = -90 if name == "RotateLeft" else 90
            self.pose = Pose(self.pose.x, self.pose.z, (self.pose.rotation + turn) % 360, self.pose.horizon)
            return ""
        if name in ("LookUp", "LookDown"):
            h = self.pose.horizon + (-HORIZON_STEP if name == "LookUp" else HORIZON_STEP)
            if not HORIZON_MIN <= h <= HORIZON_MAX:
                return (
                    f"{name} failed: the camera horizon is limited to [{HORIZON_MIN}, {HORIZON_MAX}] degrees"
                )
            self.pose = Pose(self.pose.x, self.pose.z, self.pose.rotation, h)
            return ""
        if target is None:
            return f"{name} needs a target object"
        if target not in self.things:
            return f"Object ID appears to be invalid: {target}"
        if (not seen and target not in self.visible_cache()) or target == self.held:
            if target == self.held and name != "PickupObject":
                return f"{target} is held by the agent"
            if target == self.held:
                return "Agent is already holding an object"
            return f"{target} is not visible or not within {self.geo.visibility} m"
        err = getattr(self, "_" + name)(self.things[target])
        if not err:
            self._apply_effects()
            self.version += 1
        return err

    def _PickupObject(self, t: Thing) -> str:
        if self.held is not None:
            return f"Agent is already holding an object ({self.held})"
        if t.kind != "object" or not vocab.pickupable(t.cls):
            return f"{t.id} is not pickupable"
        self._move(t.id, None)
        self.held = t.id
        return ""

    def _PutObject(self, r: Thing) -> str:
        if self.held is None:
            return "Agent is not holding any object"
        held = self.things[self.held]
        if r.kind == "fixture" or (r.kind == "object" and r.cls not in vocab.MOVABLE_RECEPTACLES):
            return f"{r.id} is not a receptacle"
        if r.kind == "object" and self.anchor(r.id) == HAND:
            return f"cannot put {held.id} into {r.id}, which the agent is carrying"
        if not vocab.accepts(r.cls, held.cls):
            return f"{held.cls} cannot be placed in {r.cls} ({r.id})"
        if r.kind == "receptacle" and r.cls in vocab.OPENABLE and not r.is_open:
            return f"{r.id} is closed: open it before putting an object in it"
        self._move(held.id, r.id)
        self.held = None
        return ""

    def _OpenObject(self, t: Thing) -> str:
        if t.kind != "receptacle" or t.cls not in vocab.OPENABLE:
            return f"{t.id} is not openable"
        if t.is_open:
            return f"{t.id} is already open"
        t.is_open = True
        return ""

    def _CloseObject(self, t: Thing) -> str:
        if t.kind != "receptacle" or t.cls not in vocab.OPENABLE:
            return f"{t.id} is not openable"
        if not t.is_open:
            return f"{t.id} is already closed"
        t.is_open = False
        return ""

    def _ToggleObjectOn(self, t: Thing) -> str:
        if t.cls not in vocab.TOGGLEABLE:
            return f"{t.id} is not toggleable"
        if t.is_toggled:
            return f"{t.id} is already on"
        t.is_toggled = True
        return ""

    def _ToggleObjectOff(self, t: Thing) -> str:
        if t.cls not in vocab.TOGGLEABLE:
            return f"{t.id} is not toggleable"
        if not t.is_toggled:
            return f"{t.id} is already off"
        t.is_toggled = False
        return ""

    def _SliceObject(self, t: Thing) -> str:
        if t.cls not in vocab.SLICEABLE or t.kind != "object":
            return f"{t.id} is not sliceable"
        if self.held is None or self.things[self.held].cls not in vocab.SLICERS:
            return "Agent must be holding a knife to slice"
        if t.is_sliced:
            return f"{t.id} is already sliced"
        t.is_sliced = True
        piece = vocab.piece_of(t.cls)
        for k in range(1, vocab.PIECES_PER_SLICE + 1):
            pid = f"{t.id}|{piece}_{k}"
            self.things[pid] = Thing(
                pid, piece, "object", is_hot=t.is_hot, is_cool=t.is_cool, is_clean=t.is_clean
            )
            self._move(pid, t.parent)
        return ""

    def _move(self, tid: str, parent: str | None) -> None:
        t = self.things[tid]
        if t.parent is not None:
            self.children[t.parent].remove(tid)
        t.parent = parent
        if parent is not None:
            self.children.setdefault(parent, []).append(tid)

    def _inside(self, rid: str) -> list[Thing]:
        out: list[Thing] = []
        stack = list(self.children.get(rid, ()))
        while stack:
            t = self.things[stack.pop()]
            out.append(t)
            stack.extend(self.children.get(t.id, ()))
        return out

    def _apply_effects(self) -> None:
        """ALFRED's state changes: heat in a running microwave, cool in the fridge, clean under a running faucet."""
        for r in self.things.values():
            if r.kind != "receptacle":
                continue
            if r.cls == "Microwave" and r.is_toggled:
                for t in self._inside(r.id):
                    t.is_hot = t.is_hot or t.cls in vocab.HEATABLE or t.cls in vocab.HEATABLE_PIECES
            elif r.cls == "Fridge":
                for t in self._inside(r.id):
                    t.is_cool = t.is_cool or t.cls in vocab.COOLABLE or t.cls in vocab.COOLABLE_PIECES
            elif r.cls == "SinkBasin" and r.id in self.faucets and self.things[self.faucets[r.id]].is_toggled:
                for t in self._inside(r.id):
                    if t.cls in vocab.CLEANABLE or t.cls in vocab.CLEANABLE_PIECES:
                        t.is_clean, t.is_dirty = True, False

    # -- checks ---------------------------------------------------------------------------------------------------
    def distance(self, tid: str) -> float:
        x, _, z = self.position(tid)
        return math.hypot(x - self.pose.x, z - self.pose.z)

    def check(self) -> None:
        """Raise AssertionError if the world is corrupt (an object in two places, a held object in a receptacle)."""
        placed: dict[str, str | None] = {}
        for parent, kids in self.children.items():
            for k in kids:
                assert k not in placed, f"{k} is in two places"
                assert self.things[k].parent == parent, f"{k} parent mismatch"
                placed[k] = parent
        for t in self.things.values():
            if t.kind == "object":
                if t.parent is None:
                    assert t.id == self.held, f"{t.id} is nowhere"
                else:
                    assert t.id in placed
        if self.held is not None:
            assert self.things[self.held].parent is None, "the held object is in a receptacle"
