"""BabyAI's mission language -> an ordered goal: stages of clauses, each clause an action on a described object.

The grammar is the one BabyAI's level generator speaks (``minigrid.envs.babyai.core.verifier``)::

    mission := part ", then " part | part " after you " part | part
    part    := clause " and " clause | clause
    clause  := "go to " obj | "pick up " obj | "open " obj | "put " obj " next to " obj
    obj     := ("a" | "the") [colour] ("door" | "key" | "ball" | "box" | "object") [location]
    location:= "in front of you" | "behind you" | "on your left" | "on your right"

"A, then B" is two stages (A first); "A after you B" is B first, then A; "A and B" is one stage whose clauses may
be done in any order. Location words are relative to the agent's pose at the start of the episode and restrict
the description to objects in the room it starts in. Anything else raises ``UserError``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from egoagent.errors import UserError

COLOURS = ("red", "green", "blue", "purple", "yellow", "grey")
TYPES = ("door", "key", "ball", "box")
LOCATIONS = {
    "in front of you": "front",
    "behind you": "behind",
    "on your left": "left",
    "on your right": "right",
}
Kind = Literal["goto", "pickup", "open", "putnext"]
EXAMPLE = "missions read like 'go to the red ball', 'open a door, then pick up the key on your left'"


@dataclass(frozen=True)
class ObjDesc:
    """A described set of objects: type (None for "object"), colour, location word (front/behind/left/right)."""

    type: str | None
    color: str | None = None
    loc: str | None = None
    definite: bool = False  # "the" (the generator found one match) rather than "a"

    def text(self) -> str:
        words = ["the" if self.definite else "a"] + ([self.color] if self.color else [])
        words.append(self.type or "object")
        loc = {v: k for k, v in LOCATIONS.items()}.get(self.loc or "")
        return " ".join(words + ([loc] if loc else []))


@dataclass(frozen=True)
class Clause:
    """One action instruction: ``kind`` on ``obj`` (for putnext, ``obj`` next to ``fixed``)."""

    kind: Kind
    obj: ObjDesc
    fixed: ObjDesc | None = None

    def text(self) -> str:
        verb = {"goto": "go to", "pickup": "pick up", "open": "open", "putnext": "put"}[self.kind]
        tail = f" next to {self.fixed.text()}" if self.fixed else ""
        return f"{verb} {self.obj.text()}{tail}"


@dataclass(frozen=True)
class Mission:
    """The parsed mission: stages to achieve in order; the clauses of one stage in any order."""

    text: str
    stages: tuple[tuple[Clause, ...], ...]

    @property
    def clauses(self) -> list[Clause]:
        return [c for s in self.stages for c in s]


def _bad(text: str, why: str) -> UserError:
    return UserError(f"mission {text!r} is outside BabyAI's grammar: {why}", EXAMPLE)


def parse_obj(words: list[str], text: str) -> ObjDesc:
    if not words or words[0] not in ("a", "the"):
        raise _bad(text, f"an object description starts with 'a' or 'the', not {' '.join(words)!r}")
    definite, rest = words[0] == "the", words[1:]
    color = None
    if rest and rest[0] in COLOURS:
        color, rest = rest[0], rest[1:]
    if not rest or (rest[0] not in TYPES and rest[0] != "object"):
        raise _bad(text, f"expected one of {', '.join(TYPES)} or 'object' in {' '.join(words)!r}")
    otype = None if rest[0] == "object" else rest[0]
    tail = " ".join(rest[1:])
    if tail and tail not in LOCATIONS:
        raise _bad(text, f"unknown location {tail!r} (use {', '.join(repr(k) for k in LOCATIONS)})")
    return ObjDesc(otype, color, LOCATIONS.get(tail), definite)


def parse_clause(s: str, text: str) -> Clause:
    words = s.split()
    if words[:2] == ["go", "to"]:
        return Clause("goto", parse_obj(words[2:], text))
    if words[:2] == ["pick", "up"]:
        obj = parse_obj(words[2:], text)
        if obj.type == "door":
            raise _bad(text, "a door cannot be picked up")
        return Clause("pickup", obj)
    if words[:1] == ["open"]:
        obj = parse_obj(words[1:], text)
        if obj.type != "door":
            raise _bad(text, "only doors are opened ('open the red door')")
        return Clause("open", obj)
    if words[:1] == ["put"]:
        for i in range(1, len(words) - 1):
            if words[i : i + 2] == ["next", "to"]:
                moved = parse_obj(words[1:i], text)
                if moved.type == "door":
                    raise _bad(text, "a door cannot be moved")
                return Clause("putnext", moved, parse_obj(words[i + 2 :], text))
        raise _bad(text, "'put X' needs 'next to Y'")
    raise _bad(text, f"{s!r} does not start with 'go to', 'pick up', 'open' or 'put'")


def _part(s: str, text: str) -> tuple[Clause, ...]:
    pieces = s.split(" and ")
    if len(pieces) > 2:
        raise _bad(text, "at most two clauses are joined by 'and'")
    return tuple(parse_clause(p.strip(), text) for p in pieces)


def parse_mission(text: str) -> Mission:
    """``text`` (a BabyAI mission) as ordered stages; ``UserError`` for anything outside the grammar."""
    s = " ".join(text.strip().lower().rstrip(".").split())
    if not s:
        raise _bad(text, "it is empty")
    if ", then " in s:
        a, _, b = s.partition(", then ")
        stages: tuple[tuple[Clause, ...], ...] = (_part(a, text), _part(b, text))
    elif " after you " in s:
        a, _, b = s.partition(" after you ")
        stages = (_part(b, text), _part(a, text))
    else:
        stages = (_part(s, text),)
    if any(", then " in x or " after you " in x for st in stages for x in [c.text() for c in st]):
        raise _bad(text, "only one 'then' or 'after you' per mission")
    return Mission(text, stages)
