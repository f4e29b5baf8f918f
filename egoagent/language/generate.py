"""Training sentences generated from ALFRED's goal templates, its vocabulary and paraphrase patterns, with labels.

Each sentence comes with its task type, parameters and the role of every object name in it (``object``,
``object2``, ``parent``, ``mrecep``, ``toggle`` or ``other`` for sources, appliances and tools). Seeded: the same
seed gives the same sentences. Nothing here reads evaluation data. The phrase lists are data, in
``egoagent/data/language/phrases.json`` (read once, by ``phrase_data``); this module composes sentences of them.
"""

from __future__ import annotations

import functools
import json
import random
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from egoagent.catalogue import TASK_TYPES, TaskParams
from egoagent.language.vocab import (
    CLEANABLE,
    COOLABLE,
    HEATABLE,
    LAMPS,
    MOVABLE_RECEPTACLES,
    NAMES,
    PICKUPABLE,
    RECEPTACLES,
    SLICEABLE,
    find_mentions,
    plural,
)

ROLES: tuple[str, ...] = ("other", "object", "object2", "parent", "mrecep", "toggle")
# The task types the parser tells apart. pick_and_place_in_drawer has the same goal as pick_and_place_simple with
# a Drawer, so the parser reads "put X in a drawer" as the ALFRED type.
PARSED_TYPES: tuple[str, ...] = tuple(t for t in TASK_TYPES if t != "pick_and_place_in_drawer")
_WEIGHTS = (1.3, 1.0, 1.0, 1.0, 1.0, 1.0, 1.3, 0.35, 0.25, 0.25, 0.25)


@dataclass(frozen=True)
class Example:
    """A generated description with its labels; ``roles`` is one role per mention ``find_mentions`` finds."""

    text: str
    task_type: str
    params: TaskParams
    roles: tuple[str, ...]


PHRASES_FILE = Path(__file__).resolve().parent.parent / "data" / "language" / "phrases.json"


@functools.cache
def phrase_data() -> dict[str, Any]:
    """The phrase lists' data file, read once (a list's repeats weigh its draws)."""
    data: dict[str, Any] = json.loads(PHRASES_FILE.read_text())
    return data


_P = phrase_data()
PUT: list[str] = _P["put"]
IN: list[str] = _P["in"]
PICK: list[str] = _P["pick"]
MOVE: list[str] = _P["move"]
# state change -> (verbs, adjectives, gerunds, the appliance that makes it)
STATE: dict[str, tuple[list[str], list[str], list[str], str]] = {
    k: (v["verbs"], v["adjectives"], v["gerunds"], v["appliance"]) for k, v in _P["state"].items()
}
INSTR_PREP: dict[str, list[str]] = _P["instrument_prepositions"]
LOOK: list[str] = _P["look"]
UNDER: list[str] = _P["under"]
TURNON: list[str] = _P["turn_on"]
HOLD: list[str] = _P["hold"]
COUNT2: list[str] = _P["count2"]
ADJ: list[str] = _P["adjectives"]
PREFIX: list[str] = _P["prefixes"]
SUFFIX: list[str] = _P["suffixes"]
SRC_PREP: list[str] = _P["source_prepositions"]
# Landmarks people use to say which receptacle they mean ("the cabinet under the sink"), with the prepositions that
# fit: fixed furniture and appliances of kitchens, bathrooms, bedrooms and living rooms.
LANDMARKS: tuple[str, ...] = tuple(_P["landmarks"])
NEAR: list[str] = _P["near"]
BELOW: list[str] = _P["below"]
ABOVE: list[str] = _P["above"]
# Receptacles found under or above fixed things; the others only beside them.
_VERTICAL: set[str] = set(_P["vertical"])
# Ordinals and positions that say which shelf, drawer or cabinet is meant.
ORDINALS: list[str] = _P["ordinals"]
_ORDERED: set[str] = set(_P["ordered"])

# The verbs a description may open with, and the ways an order is told of someone else or passed on.
_VERBS = frozenset(
    w
    for phrase in PUT + PICK + MOVE + LOOK + TURNON + HOLD + [v for k in STATE.values() for v in k[0]]
    for w in phrase.split()[:1]
)
_SUBJECTS: list[str] = _P["subjects"]
_RELAYS: list[str] = _P["relays"]
_TYPO_RATE = 0.1
_DOUBLED: set[str] = set(_P["doubled"])


def _gerund(verb: str) -> str:
    if verb in _DOUBLED:
        return verb + verb[-1] + "ing"
    if verb.endswith("e") and not verb.endswith("ee"):
        return verb[:-1] + "ing"
    return verb + "ing"


def _third(verb: str) -> str:
    if re.search(r"(s|sh|ch|x|z|o)$", verb):
        return verb + "es"
    if re.search(r"[^aeiou]y$", verb):
        return verb[:-1] + "ies"
    return verb + "s"


def _an(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


class _Builder:
    """Joins text pieces, remembering the span and role of each object name put in."""

    def __init__(self) -> None:
        self.parts: list[str] = []
        self.spans: list[tuple[int, int, str]] = []
        self.pos = 0

    def add(self, text: str, role: str | None = None) -> None:
        if not text:
            return
        if self.parts and not self.parts[-1].endswith(" ") and not text.startswith((",", ".", " ")):
            self.parts.append(" ")
            self.pos += 1
        if role is not None:
            self.spans.append((self.pos, self.pos + len(text), role))
        self.parts.append(text)
        self.pos += len(text)

    def text(self) -> str:
        return "".join(self.parts)


class Generator:
    """Random labelled descriptions of every parsed task type."""

    def __init__(self, seed: int = 0) -> None:
        self.rng = random.Random(seed)

    # -- noun phrases ---------------------------------------------------------------------------------------------
    def name(self, cls: str, pl: bool = False) -> str:
        names = [n for n in NAMES[cls] if not n.startswith(("throw", "dispose", "discard", "toss"))]
        # Favour the usual names: the first ones listed.
        idx = min(int(self.rng.expovariate(0.6)), len(names) - 1)
        n = names[idx] if self.rng.random() < 0.85 else self.rng.choice(names)
        if self.rng.random() < 0.04:
            n = n.replace(" ", "")
        return plural(n) if pl else n

    def det(self, head: str, definite_ok: bool = True) -> str:
        r = self.rng.random()
        if r < 0.42:
            return _an(head)
        if r < 0.82 and definite_ok:
            return "the"
        if r < 0.9:
            return ""
        return self.rng.choice(["one", "some", "a", "that", "this", "your"]) if definite_ok else _an(head)

    def np(
        self,
        b: _Builder,
        cls: str,
        role: str,
        state: str = "",
        sliced: bool = False,
        pl: bool = False,
        count: str = "",
    ) -> None:
        """A noun phrase naming ``cls``: "a heated slice of apple", "two pencils", "the red mug"."""
        rng = self.rng
        adj = rng.choice(ADJ) if not state else ""
        name = self.name(cls, pl)
        if sliced:  # always said: a sliced label on a sentence that does not say so would teach noise
            form = rng.random()
            piece = rng.choice(["slice", "piece", "slice", "wedge", "chunk", "cut"])
            pieces = piece + "s" if pl else piece
            if form < 0.35:
                pre = f"{state} {pieces} of" if state else f"{pieces} of"
                pre = (count or ("" if pl else self.det(pre))) + " " + pre
                b.add(pre.strip())
                b.add(rng.choice(["", "", "sliced", "the"]))
                b.add(self.name(cls), role)
            elif form < 0.7:
                pre = " ".join(w for w in (state, "sliced" if rng.random() < 0.3 else "") if w)
                head = pre or name
                b.add((count or ("" if pl else self.det(head))) + (" " + pre if pre else ""))
                b.add(self.name(cls), role)
                b.add(pieces)
            else:
                pre = " ".join(w for w in (state, rng.choice(["sliced", "cut", "chopped", "sliced"])) if w)
                b.add((count or ("" if pl else self.det(pre))) + " " + pre)
                b.add(name, role)
            return
        first = state or adj or name
        d = count if count else ("" if pl and rng.random() < 0.6 else self.det(first))
        b.add(" ".join(w for w in (d, state, adj) if w))
        b.add(name, role)

    def rnp(self, b: _Builder, cls: str, role: str, landmark: float = -1.0) -> None:
        """A receptacle phrase: "the counter", "a drawer", "the kitchen table", "the cabinet under the sink"."""
        name = self.name(cls)
        b.add(
            self.rng.choice(["the", "the", "the", "a", "", "the", "your", "one"])
            if self.rng.random() < 0.92
            else ""
        )
        # which shelf or drawer, by an ordinal or its position: a place, not a count ("the second shelf")
        ordinal = cls in _ORDERED and self.rng.random() < 0.2
        if ordinal:
            b.add(self.rng.choice(ORDINALS))
        b.add(name, role)
        if ordinal and self.rng.random() < 0.4:
            b.add(self.rng.choice(["from the top", "from the bottom", "from the left", "from the right"]))
        if landmark < 0:
            landmark = {"parent": 0.2, "mrecep": 0.04}.get(role, 0.0)
        if role in ("parent", "other", "mrecep") and self.rng.random() < landmark:
            self.landmark(b, cls)

    def landmark(self, b: _Builder, cls: str) -> None:
        """ "under the sink", "to the left of the stove", "of the dresser": which one of ``cls`` is meant."""
        rng = self.rng
        marks = [c for c in LANDMARKS if c != cls]
        if cls in ("Drawer", "Shelf", "Cabinet") and rng.random() < 0.25:
            b.add(rng.choice(["of the", "in the", "on the", "of", "in"]))
            self.rnp(
                b, rng.choice(["Desk", "Dresser", "SideTable", "TVStand", "CounterTop", "Cabinet"]), "other"
            )
            return
        if cls in _VERTICAL and rng.random() < 0.6:
            prep = rng.choice(BELOW if rng.random() < 0.6 else ABOVE)
        else:
            prep = rng.choice(NEAR)
        b.add(prep)
        if not prep.endswith(" the"):
            b.add(rng.choice(["the", "the", "the", "a", ""]))
        b.add(self.name(rng.choice(marks)), "other")

    # -- pieces ---------------------------------------------------------------------------------------------------
    def put_into(self, b: _Builder, parent: str, obj_ref: str | None = "it") -> None:
        """ "put it in the fridge" (or "throw it away" for the garbage can)."""
        rng = self.rng
        if parent == "GarbageCan" and rng.random() < 0.2 and obj_ref:
            b.add(rng.choice(["throw", "toss"]))
            b.add(obj_ref)
            b.add("away")
            self._relabel_last(b, "GarbageCan", "parent")
            return
        b.add(rng.choice(PUT))
        if obj_ref:
            b.add(obj_ref)
        b.add(rng.choice(IN))
        self.rnp(b, parent, "parent")

    def _relabel_last(self, b: _Builder, cls: str, role: str) -> None:
        """Mark the whole text from the last verb on as one span (used for "throw it away")."""
        text = b.text()
        m = list(re.finditer(r"(throw|toss)\s+\S+\s+away|(throw|toss)\s+(away|out)|dispose", text))
        if m:
            b.spans.append((m[-1].start(), m[-1].end(), role))

    def src(self, b: _Builder, avoid: set[str]) -> None:
        if self.rng.random() < 0.3:
            choices = sorted(RECEPTACLES - avoid - MOVABLE_RECEPTACLES)
            b.add(self.rng.choice(SRC_PREP))
            self.rnp(b, self.rng.choice(choices), "other", landmark=0.15)

    def instr(self, b: _Builder, kind: str, p: float = 0.5) -> None:
        if self.rng.random() < p:
            b.add(self.rng.choice(INSTR_PREP[kind]))
            self.rnp(b, STATE[kind][3], "other")

    # -- task types -----------------------------------------------------------------------------------------------
    def example(self) -> Example:
        task = self.rng.choices(PARSED_TYPES, weights=_WEIGHTS)[0]
        return getattr(self, "_" + task)()

    def _voice(self, body: str, spans: list[tuple[int, int, str]]) -> tuple[str, str, int]:
        """Who the description speaks to or of: an order to the agent ("put ..."), the action named ("putting
        ..."), someone's action told ("a person puts ...") or an order passed on ("have the robot put ...").
        Returns the text before the body, the body, and how far the body's spans move."""
        rng = self.rng
        first = body.split(" ", 1)[0]
        r = rng.random()
        if first not in _VERBS or any(s < len(first) for s, _, _ in spans) or r < 0.7:
            return rng.choice(PREFIX), body, 0
        if r < 0.8:
            new, pre = _gerund(first), ""
        elif r < 0.9:
            new, pre = _third(first), rng.choice(_SUBJECTS) + " "
        else:
            new, pre = first, rng.choice(_RELAYS) + " "
        return pre, new + body[len(first) :], len(new) - len(first)

    def _typo(self, text: str) -> str:
        """One slip of the keyboard in a longer word (two letters swapped, so every span keeps its place)."""
        words = [m for m in re.finditer(r"[a-z]{5,}", text)]
        if not words:
            return text
        m = self.rng.choice(words)
        j = self.rng.randrange(m.start() + 1, m.end() - 2)
        return text[:j] + text[j + 1] + text[j] + text[j + 2 :]

    def _finish(self, b: _Builder, task: str, params: TaskParams) -> Example | None:
        rng = self.rng
        pre, body, moved = self._voice(b.text(), b.spans)
        b.spans = [(s + moved, e + moved, r) for s, e, r in b.spans]
        text = pre + body + rng.choice(SUFFIX)
        if rng.random() < _TYPO_RATE:
            text = self._typo(text)
        shift = len(pre)
        if rng.random() < 0.6:
            text = text[:1].upper() + text[1:]
        elif rng.random() < 0.1:
            text = text.upper() if rng.random() < 0.2 else text.title()
        spans = [(s + shift, e + shift, r) for s, e, r in b.spans]
        roles = []
        for m in find_mentions(text):
            role = "other"
            for s, e, r in spans:
                if m.start < e and s < m.end:
                    role = r
                    break
            roles.append(role)
        if not any(r == "object" for r in roles):
            return None
        return Example(text, task, params, tuple(roles))

    def _objects(self, pool: frozenset[str], sliced_ok: bool = True) -> tuple[str, bool]:
        cls = self.rng.choice(sorted(pool))
        sliced = sliced_ok and cls in SLICEABLE and self.rng.random() < 0.45
        return cls, sliced

    def _parent(self, avoid: set[str]) -> str:
        pool = sorted(RECEPTACLES - avoid - {"Toaster", "CoffeeMachine"})
        common = [
            "CounterTop",
            "DiningTable",
            "Fridge",
            "GarbageCan",
            "SinkBasin",
            "Cabinet",
            "Drawer",
            "Shelf",
            "SideTable",
            "Desk",
            "Dresser",
            "Bed",
            "Sofa",
            "ArmChair",
            "CoffeeTable",
            "Microwave",
        ]
        common = [c for c in common if c not in avoid]
        return self.rng.choice(common if self.rng.random() < 0.5 else pool)

    def _slice_intro(self, b: _Builder, obj: str) -> bool:
        """ "slice the apple with a knife," then the object is referred to as "a slice"; True if used."""
        rng = self.rng
        if rng.random() > 0.3:
            return False
        b.add(rng.choice(["slice", "cut", "cut up", "chop"]))
        b.add(rng.choice(["the", "a", "an" if obj[0] in "AEIOU" else "a", ""]))
        b.add(self.name(obj), "object")
        if rng.random() < 0.6:
            b.add(rng.choice(["with", "using"]))
            self.rnp(b, rng.choice(["Knife", "Knife", "ButterKnife"]), "other")
        b.add(rng.choice([",", " and", ", then", " then"]))
        return True

    def _simple(self, b: _Builder, obj: str, sliced: bool, parent: str, state: str = "") -> None:
        rng = self.rng
        if sliced and self._slice_intro(b, obj):
            b.add(rng.choice(PUT))
            if (
                state
            ):  # the change is said of the slice ("a heated slice"): a label never says more than the text
                b.add(f"{_an(state)} {state} {rng.choice(['slice', 'piece', 'slice of it'])}")
            else:
                b.add(rng.choice(["a slice", "a piece", "one slice", "a slice of it", "it", "a piece of it"]))
            b.add(rng.choice(IN))
            self.rnp(b, parent, "parent")
            return
        form = rng.random()
        if form < 0.35:
            b.add(rng.choice(PUT))
            self.np(b, obj, "object", state, sliced)
            self.src(b, {parent})
            b.add(rng.choice(IN))
            self.rnp(b, parent, "parent")
            if rng.random() < 0.06:  # a thing of the same kind as a landmark: "next to the other mugs"
                b.add(rng.choice(["next to the other", "beside the other", "by the other", "with the other"]))
                b.add(self.name(obj, pl=rng.random() < 0.6), "other")
        elif form < 0.55:
            b.add(rng.choice(PICK))
            self.np(b, obj, "object", state, sliced)
            self.src(b, {parent})
            b.add(rng.choice([" and", ",", ", then", " then", " and then"]))
            self.put_into(b, parent, rng.choice(["it", "it", "", "them"]))
        elif form < 0.7:
            b.add(rng.choice(MOVE))
            self.np(b, obj, "object", state, sliced)
            if rng.random() < 0.6:
                b.add("from")
                self.rnp(b, rng.choice(sorted(RECEPTACLES - {parent} - MOVABLE_RECEPTACLES)), "other")
            b.add(rng.choice(["to", "over to", "into", "onto"]))
            self.rnp(b, parent, "parent")
        elif form < 0.8:
            self.np(b, obj, "object", state, sliced)
            # or the end state said instead of the action: "the mug should end up in the sink"
            b.add(
                rng.choice(
                    IN
                    + [
                        "goes in",
                        "goes on",
                        "belongs in",
                        "should go in",
                        "should end up in",
                        "needs to be on",
                    ]
                    + ["has to be in", "is to be placed on", "must be left in", "ends up on"]
                )
            )
            self.rnp(b, parent, "parent")
        elif form < 0.88 and parent == "GarbageCan":
            b.add(
                rng.choice(["throw away", "throw out", "dispose of", "discard", "trash", "toss out"]),
                "parent",
            )
            self.np(b, obj, "object", state, sliced)
        else:
            b.add(rng.choice(PUT))
            self.np(b, obj, "object", state, sliced)
            b.add(rng.choice(["away", "down", ""]))
            b.add(rng.choice(IN))
            self.rnp(b, parent, "parent")

    def _pick_and_place_simple(self) -> Example:
        while True:
            obj, sliced = self._objects(PICKUPABLE)
            parent = self._parent({obj})
            b = _Builder()
            self._simple(b, obj, sliced, parent)
            ex = self._finish(b, "pick_and_place_simple", TaskParams(obj, parent, object_sliced=sliced))
            if ex and (parent != "GarbageCan" or "parent" in ex.roles or "throw" in ex.text.lower()):
                if "parent" not in ex.roles:  # "throw away the X": the verb names the garbage can
                    continue
                return ex

    def _stateful(self, task: str, kinds: tuple[str, ...]) -> Example:
        rng = self.rng
        pools = {"heat": HEATABLE, "cool": COOLABLE, "clean": CLEANABLE}
        pool = frozenset.intersection(*(pools[k] for k in kinds))
        while True:
            obj, sliced = self._objects(pool)
            avoid = {obj} | {STATE[k][3] for k in kinds}
            parent = self._parent(avoid)
            b = _Builder()
            verbs = [rng.choice(STATE[k][0]) for k in kinds]
            adjs = [rng.choice(STATE[k][1]) for k in kinds]
            form = rng.random()
            if rng.random() < 0.3:
                self._state_more(b, obj, sliced, parent, kinds)
            elif form < 0.3:  # put a heated apple in the garbage can
                adj = (
                    adjs[0]
                    if len(adjs) == 1
                    else rng.choice([", ", " and ", " "]).join(adjs).replace(" ,", ",")
                )
                self._simple(b, obj, sliced, parent, state=adj)
            elif form < 0.6:  # heat an apple (in the microwave) and put it in the garbage can
                if rng.random() < 0.3:
                    b.add(rng.choice(PICK))
                    self.np(b, obj, "object", "", sliced)
                    self.src(b, {parent})
                    b.add(rng.choice([",", " and", " then"]))
                    ref = "it"
                else:
                    ref = ""
                for i, (k, v) in enumerate(zip(kinds, verbs, strict=True)):
                    if i:
                        b.add(rng.choice([",", " and", ", then", " then"]))
                    b.add(v)
                    if ref or i:
                        b.add("it")
                    else:
                        self.np(b, obj, "object", "", sliced)
                    self.instr(b, k)
                b.add(
                    rng.choice(
                        [" and", ",", ", then", " then", " and then", ", and", ". then", " before you"]
                    )
                )
                self.put_into(b, parent, rng.choice(["it", "it", "", "it back"]))
            elif form < 0.75:  # put an apple in the garbage can after heating it
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
                b.add(rng.choice(["after", "once you finish", "after first", "but first"]))
                for i, k in enumerate(kinds):
                    if i:
                        b.add("and")
                    b.add(rng.choice(STATE[k][2]) if "first" not in b.parts[-1] else rng.choice(STATE[k][0]))
                    b.add("it")
                    self.instr(b, k, 0.4)
            elif form < 0.88:  # put an apple in the microwave (to heat it), then put it in the garbage can
                if (
                    rng.random() < 0.25
                ):  # or the way told as stops: take an apple to the microwave, then to ...
                    b.add(rng.choice(MOVE))
                    self.np(b, obj, "object", "", sliced)
                    self.src(b, {parent})
                    b.add(rng.choice(["to", "over to", ", to", "into"]))
                    self.rnp(b, STATE[kinds[0]][3], "other")
                    for k, v in zip(kinds[1:], verbs[1:], strict=True):
                        b.add(rng.choice([", ", " and "]) + v)
                        b.add("it")
                        self.instr(b, k, 0.5)
                    b.add(rng.choice([", then to", ", to", " and then to", ", then over to", " then to"]))
                    self.rnp(b, parent, "parent")
                    ex = self._finish(b, task, TaskParams(obj, parent, object_sliced=sliced))
                    if ex and "parent" in ex.roles:
                        return ex
                    continue
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["in", "into", "inside"]))
                self.rnp(b, STATE[kinds[0]][3], "other")
                if rng.random() < 0.5:
                    b.add(rng.choice(["to", "and"]))
                    b.add(verbs[0])
                    b.add("it")
                for k, v in zip(kinds[1:], verbs[1:], strict=True):
                    b.add("and")
                    b.add(v)
                    b.add("it")
                    self.instr(b, k, 0.5)
                b.add(rng.choice([", then", " and", " then", ", and then", ", take it out and"]))
                self.put_into(b, parent, rng.choice(["it", "it", ""]))
            else:  # put an apple that has been heated in the garbage can
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["that has been", "that was", "that is", "which was", "you have", ""]))
                b.add(" and ".join(adjs))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            ex = self._finish(b, task, TaskParams(obj, parent, object_sliced=sliced))
            if ex and "parent" in ex.roles:
                return ex

    def _state_more(self, b: _Builder, obj: str, sliced: bool, parent: str, kinds: tuple[str, ...]) -> None:
        """More ways people say an object is heated, cooled or cleaned on its way to the receptacle."""
        rng = self.rng
        phrase = {
            "heat": [
                "heat {it} up",
                "warm {it} up",
                "make {it} hot",
                "make {it} warm",
                "get {it} hot",
                "cook {it}",
                "microwave {it}",
                "heat {it} in the microwave",
                "warm {it} in the microwave",
                "cook {it} in the microwave",
                "put {it} in the microwave and turn it on",
                "zap {it} in the microwave",
                "let {it} heat up in the microwave",
                "give {it} a quick heat",
            ],
            "cool": [
                "cool {it} down",
                "chill {it}",
                "make {it} cold",
                "get {it} cold",
                "let {it} cool in the fridge",
                "put {it} in the fridge to chill",
                "chill {it} in the fridge",
                "cool {it} in the refrigerator",
                "put {it} in the fridge for a while",
                "refrigerate {it}",
                "freeze {it}",
                "let {it} get cold in the freezer",
                "put {it} in the freezer to cool",
            ],
            "clean": [
                "rinse {it} off",
                "wash {it} off",
                "rinse {it}",
                "wash {it}",
                "clean {it} off",
                "give {it} a rinse",
                "give {it} a wash",
                "run {it} under the water",
                "rinse {it} under the faucet",
                "wash {it} in the sink",
                "clean {it} in the sink",
                "rinse {it} in the sink",
                "run {it} under the tap",
                "rinse {it} with water",
                "put {it} in the sink and turn on the water",
                "scrub {it} in the sink",
            ],
        }
        form = rng.random()
        if form < 0.45:  # warm the apple up in the microwave, then put it on the table
            for i, k in enumerate(kinds):
                if i:
                    b.add(rng.choice([",", " and", ", then", " then", ", and then"]))
                pre, _, post = rng.choice(phrase[k]).partition("{it}")
                b.add(pre.strip())
                if i == 0:
                    self.np(b, obj, "object", "", sliced)
                else:
                    b.add("it")
                b.add(post.strip())
            b.add(
                rng.choice([" and", ",", ", then", " then", " and then", ", and", ". then", ", after that"])
            )
            self.put_into(b, parent, rng.choice(["it", "it", "", "it back", "it down"]))
        elif form < 0.75:  # pick up an apple, warm it up and put it on the table
            b.add(rng.choice(PICK))
            self.np(b, obj, "object", "", sliced)
            self.src(b, {parent})
            for k in kinds:
                b.add(rng.choice([",", " and", ", then", " then"]))
                b.add(rng.choice(phrase[k]).format(it="it"))
            b.add(rng.choice([" and", ",", ", then", " then", " and then", ", and", " before you"]))
            self.put_into(b, parent, rng.choice(["it", "it", "", "it back"]))
        else:  # put an apple on the table once you have warmed it up / after making it cold
            b.add(rng.choice(PUT))
            good = {
                "heat": {"hot", "warm", "heated"},
                "cool": {"cold", "chilled"},
                "clean": {"clean", "wet", "rinsed", "washed"},
            }
            kind_adj = [rng.choice(sorted(good[k])) for k in kinds]
            use_adj = rng.random() < 0.4
            self.np(b, obj, "object", " and ".join(kind_adj) if use_adj else "", sliced)
            b.add(rng.choice(IN))
            self.rnp(b, parent, "parent")
            if not use_adj:
                b.add(rng.choice(["after you", "once you", "but first", "after you have", "when you"]))
                b.add(" and ".join(rng.choice(phrase[k]).format(it="it") for k in kinds))

    def _pick_clean_then_place_in_recep(self) -> Example:
        return self._stateful("pick_clean_then_place_in_recep", ("clean",))

    def _pick_heat_then_place_in_recep(self) -> Example:
        return self._stateful("pick_heat_then_place_in_recep", ("heat",))

    def _pick_cool_then_place_in_recep(self) -> Example:
        return self._stateful("pick_cool_then_place_in_recep", ("cool",))

    def _pick_clean_and_heat_then_place_in_recep(self) -> Example:
        return self._stateful(
            "pick_clean_and_heat_then_place_in_recep", tuple(self.rng.sample(["clean", "heat"], 2))
        )

    def _pick_clean_and_cool_then_place_in_recep(self) -> Example:
        return self._stateful(
            "pick_clean_and_cool_then_place_in_recep", tuple(self.rng.sample(["clean", "cool"], 2))
        )

    def _pick_heat_and_cool_then_place_in_recep(self) -> Example:
        return self._stateful(
            "pick_heat_and_cool_then_place_in_recep", tuple(self.rng.sample(["heat", "cool"], 2))
        )

    def _pick_two_obj_and_place(self) -> Example:
        rng = self.rng
        while True:
            obj, sliced = self._objects(PICKUPABLE)
            parent = self._parent({obj})
            b = _Builder()
            form = rng.random()
            count = rng.choice(COUNT2)
            if form < 0.45:
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced, pl=True, count=count)
                self.src(b, {parent})
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            elif form < 0.6:
                b.add(rng.choice(PICK))
                self.np(b, obj, "object", "", sliced, pl=True, count=count)
                self.src(b, {parent})
                b.add(rng.choice([" and", ",", ", then"]))
                self.put_into(b, parent, rng.choice(["them", "them", "both", "them both", "each"]))
            elif form < 0.8:  # put a pencil in the drawer, then put another pencil in the drawer
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
                b.add(rng.choice([", then", " and", ". then", ", and then", " then"]))
                b.add(rng.choice(PUT + PICK[:3]))
                if rng.random() < 0.5:
                    b.add(rng.choice(["another", "a second", "one more", "the other", "another one"]))
                    if rng.random() < 0.6:
                        b.add(self.name(obj), "object")
                else:
                    b.add(rng.choice(["another", "a second", "one more"]))
                    b.add(self.name(obj), "object")
                if rng.random() < 0.7:
                    b.add(rng.choice(IN + ["there", "next to it"]))
                    if not b.parts[-1].endswith(("there", "it")):
                        self.rnp(b, parent, "parent")
            elif form < 0.9:
                b.add(rng.choice(MOVE))
                self.np(b, obj, "object", "", sliced, pl=True, count=count)
                b.add(rng.choice(["to", "onto", "into"]))
                self.rnp(b, parent, "parent")
            else:  # bare plural or fragment
                if rng.random() < 0.5:
                    b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced, pl=True, count=count if rng.random() < 0.6 else "")
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            ex = self._finish(b, "pick_two_obj_and_place", TaskParams(obj, parent, object_sliced=sliced))
            if ex and "parent" in ex.roles:
                return ex

    def _pick_two_diff_obj_and_place(self) -> Example:
        rng = self.rng
        while True:
            obj, obj2 = rng.sample(sorted(PICKUPABLE), 2)
            parent = self._parent({obj, obj2})
            b = _Builder()
            if rng.random() < 0.6:
                b.add(rng.choice(PUT))
                self.np(b, obj, "object")
                b.add(rng.choice(["and", "as well as", "along with", "together with", "plus"]))
                self.np(b, obj2, "object2")
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            else:
                b.add(rng.choice(PUT))
                self.np(b, obj, "object")
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
                b.add(rng.choice([", then", " and", " and also", ", and then"]))
                b.add(rng.choice(PUT))
                self.np(b, obj2, "object2")
                b.add(rng.choice(["there", "in it", "there too", "next to it", "as well"]))
            ex = self._finish(b, "pick_two_diff_obj_and_place", TaskParams(obj, parent, object2_target=obj2))
            if ex and "object2" in ex.roles and "parent" in ex.roles:
                return ex

    def _pick_and_place_with_movable_recep(self) -> Example:
        rng = self.rng
        while True:
            mrecep = rng.choice(sorted(MOVABLE_RECEPTACLES))
            obj, sliced = self._objects(PICKUPABLE - {mrecep} - {"Pan", "Pot", "Box", "Laptop", "Pillow"})
            parent = self._parent({obj, mrecep})
            b = _Builder()
            form = rng.random()
            if rng.random() < 0.4:
                self._mrecep_more(b, obj, mrecep, parent, sliced)
            elif sliced and rng.random() < 0.3 and self._slice_intro(b, obj):
                b.add(rng.choice(PUT))
                b.add(rng.choice(["a slice", "a piece", "it", "a slice of it"]))
                b.add(rng.choice(["in", "on", "into", "onto"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice([" and", ", then", " then"]))
                b.add(rng.choice(PUT + MOVE))
                b.add(rng.choice(["it", "the " + self.name(mrecep)]))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            elif form < 0.35:  # put a pencil in a mug and put the mug on the desk
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                self.src(b, {parent, mrecep})
                b.add(rng.choice(["in", "on", "into", "onto", "inside"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice([" and", ", then", " then", ", and", " and then"]))
                b.add(rng.choice(PUT + MOVE))
                if rng.random() < 0.5:
                    b.add("the")
                    b.add(self.name(mrecep), "mrecep")
                else:
                    b.add(rng.choice(["it", "them", "both", "it all", "the whole thing"]))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            elif form < 0.6:  # put a mug with a pencil (in it) on the desk
                b.add(rng.choice(PUT + MOVE))
                self.np(b, mrecep, "mrecep")
                b.add(
                    rng.choice(["with", "containing", "holding", "that has", "that contains", "of", "with"])
                )
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["", "", "in it", "inside", "inside it", "on it"]))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            elif form < 0.75:  # put a pencil in a mug on the desk
                b.add(rng.choice(PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["in", "on", "into", "inside"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            elif form < 0.9:  # pick up the mug, put a pencil in it and put it on the desk
                b.add(rng.choice(PICK))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice([",", " and", " then"]))
                b.add(rng.choice(PUT))
                b.add("it")
                b.add(rng.choice(["in", "on", "into", "inside"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice([",", " and", ", then", " then", ", and then"]))
                b.add(rng.choice(PUT + MOVE))
                b.add(rng.choice(["the " + self.name(mrecep), "it", "them", "both"]))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")
            else:  # move the pencil in a mug to the desk
                b.add(rng.choice(MOVE + PUT))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["in", "on", "inside", "using", "with", "in a"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice(["to", "onto", "into", "over to"]))
                self.rnp(b, parent, "parent")
            params = TaskParams(obj, parent, mrecep_target=mrecep, object_sliced=sliced)
            ex = self._finish(b, "pick_and_place_with_movable_recep", params)
            if ex and "parent" in ex.roles and "mrecep" in ex.roles:
                return ex

    def _mrecep_more(self, b: _Builder, obj: str, mrecep: str, parent: str, sliced: bool) -> None:
        """More ways of saying an object travels in a movable receptacle."""
        rng = self.rng
        form = rng.random()
        if form < 0.3:  # place the pot holding a potato in the fridge / a bowl with a key in it on the table
            b.add(rng.choice(PUT + MOVE))
            self.np(b, mrecep, "mrecep")
            b.add(
                rng.choice(
                    [
                        "with",
                        "holding",
                        "containing",
                        "that holds",
                        "that has",
                        "that contains",
                        "with",
                        "carrying",
                        "filled with",
                        "that has got",
                        "which holds",
                        "which contains",
                        "with",
                    ]
                )
            )
            self.np(b, obj, "object", "", sliced)
            b.add(
                rng.choice(["in it", "inside", "inside it", "in it", "", "on it", "inside of it", "in there"])
            )
            b.add(rng.choice(IN + ["over to", "to"]))
            self.rnp(b, parent, "parent")
        elif form < 0.5:  # carry the pencil in a mug to the desk / bring a key in a bowl over to the table
            b.add(rng.choice(MOVE + ["put", "place", "set"]))
            self.np(b, obj, "object", "", sliced)
            b.add(rng.choice(["in", "inside", "on", "in", "within", "using", "with", "by way of", "via"]))
            self.rnp(b, mrecep, "mrecep")
            b.add(rng.choice(["to", "over to", "onto", "into", "to", "on", "in"]))
            self.rnp(b, parent, "parent")
        elif form < 0.65:  # using a bowl, move a key to the table
            b.add(rng.choice(["using", "with", "in", "with the help of", "by means of"]))
            self.rnp(b, mrecep, "mrecep")
            b.add(",")
            b.add(rng.choice(MOVE + PUT))
            self.np(b, obj, "object", "", sliced)
            b.add(rng.choice(["to", "onto", "into", "over to", "on", "in"]))
            self.rnp(b, parent, "parent")
        elif form < 0.8:  # pick up a bowl, put a key in it, and put it on the table
            b.add(rng.choice(PICK))
            self.np(b, mrecep, "mrecep")
            b.add(rng.choice([",", " and", " then", ", then"]))
            b.add(rng.choice(PUT))
            self.np(b, obj, "object", "", sliced)
            b.add(rng.choice(["in it", "inside it", "on it", "into it", "inside"]))
            b.add(rng.choice([",", " and", ", then", " then", ", and"]))
            b.add(rng.choice(PUT + MOVE))
            b.add(rng.choice(["it", "the " + self.name(mrecep), "both", "them", "everything"]))
            b.add(rng.choice(IN + ["over to"]))
            self.rnp(b, parent, "parent")
        else:  # put a key in a bowl, then put it on the table / the bowl with the key goes on the table
            if rng.random() < 0.5:
                b.add(rng.choice(PUT + PICK[:3]))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["in", "into", "inside", "on"]))
                self.rnp(b, mrecep, "mrecep")
                b.add(rng.choice([", then", " and", " then", ". then", ", and", " before you"]))
                b.add(rng.choice(PUT + MOVE))
                b.add(rng.choice(["it", "the " + self.name(mrecep), "them", "the two", "it all"]))
                b.add(rng.choice(IN + ["over to"]))
                self.rnp(b, parent, "parent")
            else:
                self.np(b, mrecep, "mrecep")
                b.add(rng.choice(["with", "containing", "holding"]))
                self.np(b, obj, "object", "", sliced)
                b.add(rng.choice(["goes", "belongs", "should go", "must go", "needs to go"]))
                b.add(rng.choice(IN))
                self.rnp(b, parent, "parent")

    def _look_at_obj_in_light(self) -> Example:
        rng = self.rng
        while True:
            obj = rng.choice(sorted(PICKUPABLE - {"Pan", "Pot"}))
            lamp = rng.choice(sorted(LAMPS))
            b = _Builder()
            form = rng.random()
            if rng.random() < 0.35:
                self._look_more(b, obj, lamp)
            elif form < 0.35:  # examine a book under the lamp
                b.add(rng.choice(LOOK))
                self.np(b, obj, "object")
                self.src(b, set())
                b.add(rng.choice(UNDER))
                self.rnp(b, lamp, "toggle")
                if rng.random() < 0.2:
                    b.add(rng.choice(["light", "lighting", "'s light"]))
            elif form < 0.6:  # pick up a book and turn on the lamp
                b.add(rng.choice(PICK + HOLD))
                self.np(b, obj, "object")
                self.src(b, set())
                b.add(rng.choice([" and", ", then", " then", ", and", " and then", " while you"]))
                b.add(rng.choice(TURNON))
                self.rnp(b, lamp, "toggle")
                if rng.random() < 0.2:
                    b.add(rng.choice(["to look at it", "to examine it", "on", "to see it better"]))
            elif form < 0.75:  # turn on the lamp while holding a book
                b.add(rng.choice(TURNON))
                self.rnp(b, lamp, "toggle")
                if rng.random() < 0.2:
                    b.add(rng.choice(["on", "next to", "by"]))
                    self.rnp(b, rng.choice(["Desk", "SideTable", "Dresser", "Shelf"]), "other")
                b.add(
                    rng.choice(
                        [
                            "while holding",
                            "while carrying",
                            "with",
                            "holding",
                            "and look at",
                            "to examine",
                            "and examine",
                            "and hold",
                            "to look at",
                            "to read",
                        ]
                    )
                )
                self.np(b, obj, "object")
            elif form < 0.9:  # carry a book to the lamp and turn it on
                b.add(rng.choice(MOVE + HOLD))
                self.np(b, obj, "object")
                b.add(rng.choice(["to", "over to", "near", "by", "next to", "towards"]))
                self.rnp(b, lamp, "toggle")
                b.add(
                    rng.choice(
                        [
                            "and turn it on",
                            "and switch it on",
                            "and turn on the light",
                            "then turn it on",
                            "to examine it",
                            "and look at it",
                            "",
                        ]
                    )
                )
            elif form < 0.93:  # a book under the lamp / look at a book in the light
                b.add(rng.choice(LOOK + [""]))
                self.np(b, obj, "object")
                b.add(rng.choice(["in the light of", "under", "by", "with", "using", "in"]))
                self.rnp(b, lamp, "toggle")
            else:
                self._look_more(b, obj, lamp)
            params = TaskParams(obj, toggle_target=lamp)
            ex = self._finish(b, "look_at_obj_in_light", params)
            if ex and "toggle" in ex.roles:
                return ex

    def lamp_np(self, b: _Builder, lamp: str) -> None:
        """The lamp, often just "the light" or "the lamp"."""
        rng = self.rng
        if rng.random() < 0.4:
            b.add(rng.choice(["the", "the", "a", ""]))
            b.add(rng.choice(["light", "lamp", "lamp", "lamp light", "lamplight"]), "toggle")
        else:
            self.rnp(b, lamp, "toggle")

    def _look_more(self, b: _Builder, obj: str, lamp: str) -> None:
        """More ways of saying: look at an object by the light of a lamp."""
        rng = self.rng
        form = rng.random()
        if form < 0.2:  # look at a book by lamp light / under the light
            b.add(rng.choice(LOOK))
            self.np(b, obj, "object")
            b.add(
                rng.choice(
                    ["by", "under", "by the light of", "in the light of", "under the light of", "in", "with"]
                )
            )
            self.lamp_np(b, lamp)
            b.add(rng.choice(["", "", "light", "'s light", "turned on", "on"]))
        elif form < 0.4:  # with a book in hand, turn on the lamp / holding a book, switch the lamp on
            if rng.random() < 0.5:
                b.add("with")
                self.np(b, obj, "object")
                b.add(rng.choice(["in hand", "in your hand", "in hand,", "in your hands,"]))
            else:
                b.add(rng.choice(["holding", "while holding", "carrying", "while carrying"]))
                self.np(b, obj, "object")
                b.add(",")
            if rng.random() < 0.5:
                b.add(rng.choice(TURNON))
                self.lamp_np(b, lamp)
            else:
                b.add(rng.choice(["turn", "switch", "flip"]))
                self.lamp_np(b, lamp)
                b.add("on")
        elif form < 0.6:  # turn the lamp on while holding a book / turn on the light and look at the book
            if rng.random() < 0.5:
                b.add(rng.choice(["turn", "switch", "flip"]))
                self.lamp_np(b, lamp)
                b.add("on")
            else:
                b.add(rng.choice(TURNON))
                self.lamp_np(b, lamp)
            b.add(
                rng.choice(
                    [
                        "while holding",
                        "while you hold",
                        "while carrying",
                        "and look at",
                        "and examine",
                        "and inspect",
                        "to look at",
                        "to read",
                        "and check",
                        "with",
                        "holding",
                    ]
                )
            )
            self.np(b, obj, "object")
        elif form < 0.8:  # pick up a book and look at it under the lamp / with the lamp on
            b.add(rng.choice(PICK + HOLD))
            self.np(b, obj, "object")
            self.src(b, set())
            b.add(rng.choice([" and", ", then", " then", ", and", ","]))
            b.add(rng.choice(LOOK))
            b.add("it")
            if rng.random() < 0.5:
                b.add(rng.choice(["under", "by", "in the light of", "by the light of", "near", "beneath"]))
                self.lamp_np(b, lamp)
            else:
                b.add(rng.choice(["with", "after turning on", "after switching on", "once you turn on"]))
                self.lamp_np(b, lamp)
                if b.parts[-1] != "on" and "turn" not in " ".join(b.parts[-3:]):
                    b.add(rng.choice(["on", "turned on", "switched on", "lit"]))
        else:  # go to the lamp with a book, turn it on / hold a book up to the light
            b.add(rng.choice(["hold", "hold up", "carry", "bring", "take"]))
            self.np(b, obj, "object")
            b.add(rng.choice(["up to", "to", "over to", "under", "near", "next to", "close to"]))
            self.lamp_np(b, lamp)
            b.add(
                rng.choice(
                    [
                        "",
                        "and turn it on",
                        ", switch it on",
                        "and turn on the light",
                        "and look at it",
                        "to see it",
                    ]
                )
            )


def generate(n: int, seed: int = 0) -> list[Example]:
    """``n`` labelled descriptions, the same for the same seed."""
    g = Generator(seed)
    return [g.example() for _ in range(n)]
