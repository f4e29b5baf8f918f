"""Checks a task's placement (``TaskSpec.world``) against its floor plan before the simulator builds a world on it.

The placement is what the task generator wrote: ``fixtures`` (class, host receptacle, optional id), ``objects``
(id, class, parent, state), the ids ``open`` and ``toggled``, and the ``held`` object. A task file is user input,
so a damaged placement (a parent that names nothing, a parent cycle, an unknown class, a wrong type) is refused
with one line naming the problem instead of a KeyError in ``World`` or an endless walk in ``World.anchor``.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from typing import Any

from egoagent.errors import UserError
from egoagent.sim import vocab

KEYS = ("fixtures", "objects", "open", "toggled", "held")
FIXTURE_CLASSES = frozenset({"Faucet", *vocab.LAMPS})
OBJECT_CLASSES = frozenset(vocab.OBJECT_CLASSES) | vocab.PIECES
STATE_KEYS = ("is_open", "is_toggled", "is_hot", "is_cool", "is_clean", "is_dirty", "is_sliced")
FIX = 'write a task file with `egoagent tasks sample`, or repair its "world"'


def _bad(problem: str) -> UserError:
    return UserError(f"the task's world (placement): {problem}", FIX)


def _short(x: Any) -> str:
    s = repr(x)
    return s if len(s) <= 80 else s[:77] + "..."


def _str(x: Any, what: str) -> str:
    if not isinstance(x, str) or not x:
        raise _bad(f"{what} is {_short(x)}, not a non-empty string")
    return x


def _list(world: Mapping[str, Any], key: str) -> list[Any]:
    v = world.get(key, [])
    if not isinstance(v, list):
        raise _bad(f'"{key}" is a {type(v).__name__}, not a list')
    return v


def check_world(world: Any, floor_plan: str, receptacles: Collection[str]) -> None:
    """Raise ``UserError`` (one line) unless ``world`` is a placement a ``World`` of ``floor_plan`` can be built
    on; ``receptacles`` are the floor plan's receptacle ids."""
    if not isinstance(world, Mapping):
        raise _bad(f"it is a {type(world).__name__}, not an object")
    unknown = sorted(str(k) for k in world if k not in KEYS)
    if unknown:
        raise _bad(f"unknown key {_short(unknown[0])} (it may have {', '.join(KEYS)})")
    recs = set(receptacles)
    ids: set[str] = set(recs)
    fixtures = world.get("fixtures")
    if fixtures is not None:
        if not isinstance(fixtures, list):
            raise _bad(f'"fixtures" is a {type(fixtures).__name__}, not a list')
        for i, f in enumerate(fixtures):
            if not isinstance(f, Mapping):
                raise _bad(f"fixture {i} is a {type(f).__name__}, not an object")
            cls = _str(f.get("class"), f"fixture {i}'s class")
            if cls not in FIXTURE_CLASSES:
                raise _bad(
                    f"fixture {i}'s class {_short(cls)} is not one of {', '.join(sorted(FIXTURE_CLASSES))}"
                )
            host = _str(f.get("host"), f"fixture {i}'s host")
            if host not in recs:
                raise _bad(f"fixture {i}'s host {_short(host)} is not a receptacle of {floor_plan}")
            if f.get("id") is not None:
                ids.add(_str(f["id"], f"fixture {i}'s id"))
    parents: dict[str, str | None] = {}
    for i, o in enumerate(_list(world, "objects")):
        if not isinstance(o, Mapping):
            raise _bad(f"object {i} is a {type(o).__name__}, not an object")
        oid = _str(o.get("id"), f"object {i}'s id")
        if oid in ids or oid in parents:
            raise _bad(f"the id {_short(oid)} is given twice")
        cls = _str(o.get("class"), f"object {_short(oid)}: class")
        if cls not in OBJECT_CLASSES:
            raise _bad(f"object {_short(oid)} has the unknown class {_short(cls)}")
        parent = o.get("parent")
        parents[oid] = None if parent is None else _str(parent, f"object {_short(oid)}: parent")
        state = o.get("state", {})
        if not isinstance(state, Mapping):
            raise _bad(f"object {_short(oid)}: state is a {type(state).__name__}, not an object")
        for k, v in state.items():
            if k not in STATE_KEYS:
                raise _bad(f"object {_short(oid)} has the unknown state {_short(k)}")
            if not isinstance(v, bool):
                raise _bad(f"object {_short(oid)}: state {k} is {_short(v)}, not true or false")
    everything = ids | set(parents)
    for key in ("open", "toggled"):
        for tid in _list(world, key):
            if _str(tid, f'an id in "{key}"') not in everything:
                raise _bad(f'"{key}" names {_short(tid)}, which is not in the task or {floor_plan}')
    held = world.get("held")
    if held is not None and _str(held, '"held"') not in parents:
        raise _bad(f'"held" names {_short(held)}, which is not an object of the task')
    for oid, parent in parents.items():
        if parent is None:
            if oid != held:
                raise _bad(f"object {_short(oid)} has no parent and is not held")
            continue
        if oid == held:
            raise _bad(f"the held object {_short(oid)} also has a parent")
        seen = {oid}
        while parent is not None and parent not in recs:
            if parent not in parents:
                raise _bad(
                    f"object {_short(oid)}: parent {_short(parent)} is not in the task or {floor_plan}"
                )
            if parent in seen:
                raise _bad(f"object {_short(oid)}: its parents form a cycle (through {_short(parent)})")
            seen.add(parent)
            parent = parents[parent]
