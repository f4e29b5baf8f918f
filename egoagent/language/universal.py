"""Universal and negative descriptions: "put every egg in the fridge", "close all the cabinets", "make sure there is
no apple in the sink". ``read_universal`` reads them by rules over the names the lexicon finds, ahead of the model;
``describe`` writes them, for the generator of universal tasks.

A quantifier is a word right before a name (a few adjectives may stand between): "every", "each", "all (of) the"
with a plural, or, with the negation, "no", "none of the", "not a single", and "any" after a negation ("don't leave
any mug in the sink"). "any" without a negation is existential ("put an apple in any drawer"), and "no" before a
word that is no name ("no longer hot") is no quantifier. A description with no quantifier goes to the model as
before; one with a quantifier is read into one of the eight families of ``UNIVERSAL_TYPES`` by what it says of the
quantified names (turned off, closed, a state change, where they go or must not be), or refused with a one-line
error that names the forms read.
"""

from __future__ import annotations

import functools
import json
import random
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from egoagent.catalogue import REQUIRED_PARAMS, UNIVERSAL_TASK_TYPES, TaskParams
from egoagent.errors import UserError
from egoagent.language.context import best_reading
from egoagent.language.model import STATE_WORDS
from egoagent.language.readings import Reading
from egoagent.language.vocab import (
    CLEANABLE,
    COOLABLE,
    HEATABLE,
    NAMES,
    PICKUPABLE,
    RECEPTACLES,
    Mention,
    find_mentions,
    plural,
)

# The families read here: the goal catalogue's universal task types (it builds their goals).
UNIVERSAL_TYPES: tuple[str, ...] = UNIVERSAL_TASK_TYPES
_CHANGE_TYPE = {"heat": "heat_all", "cool": "cool_all", "clean": "clean_all"}
_CHANGED = {"heat": "heated", "cool": "cooled", "clean": "cleaned"}
_CHANGEABLE = {"heat": HEATABLE, "cool": COOLABLE, "clean": CLEANABLE}
# The appliances a change is made with: "heat every potato in the microwave" names the means, not a place.
_APPLIANCES = {
    "heat": {"Microwave", "StoveBurner"},
    "cool": {"Fridge"},
    "clean": {"SinkBasin", "BathtubBasin"},
}
_TEMPLATES_FILE = Path(__file__).resolve().parent.parent / "data" / "language" / "universal.json"


@functools.cache
def _templates() -> dict[str, Any]:
    """The data file of this module, read once: the families' templates, ALFRED's openable and toggleable classes."""
    data: dict[str, Any] = json.loads(_TEMPLATES_FILE.read_text())
    return data


# Receptacles that open and close, and things that turn off, which the lexicon names (ALFRED's affordances).
OPENABLE_RECEPTACLES: frozenset[str] = frozenset(_templates()["openable"]) & RECEPTACLES
TOGGLES: frozenset[str] = frozenset(_templates()["toggleable"]) & frozenset(NAMES)
_FORMS = (
    "put every apple in the fridge; put all the apples and every tomato on the counter; cook every potato; "
    "close all the cabinets; turn off all the lamps; make sure there is no mug in the sink"
)
_CONFIDENCE = 0.95  # a rule's reading with a name of one class; an ambiguous name shares it among its classes

# Words that may stand between a quantifier and the name it quantifies (adjectives: "every dirty plate", "all
# the red apples"): at most two, none of them a word that ends the phrase or makes "no" no quantifier.
_BLOCK = (
    "and|or|but|nor|then|to|in|on|into|onto|from|at|by|near|next|with|of|off|out|that|which|who|way|is|are|was|"
    "were|be|it|its|them|they|the|a|an|longer|more|less|matter|need|doubt|sooner|not|one|other|time|where|than|"
    "there|here|if|so|as|put|place|take|leave"
)
_MODS = r"(?:\s+(?!(?:" + _BLOCK + r")\b)[a-z][a-z'-]*){0,2}"
_DET = r"(?:the|your|those|these|my|our)"
_EVERY = re.compile(r"\b(every|each|(each|every) (one|single) of " + _DET + r")" + _MODS + r"\s*$")
_ALL = re.compile(
    r"\b(all|all of " + _DET + r"|all " + _DET + r"|every one of " + _DET + r")" + _MODS + r"\s*$"
)
_NO = re.compile(
    r"\b(no|none of "
    + _DET
    + r"|not (a )?single|not one|(is|are|was|s)(n't| not) (a|an|one)|without (a|an|one)"
    r"|never (a|an))" + _MODS + r"\s*$"
)
# "each" over a group the text counts ("two pencils, each in a drawer") is no universal quantifier.
_EACH = re.compile(r"\beach\b(?!.*\bevery\b)" + _MODS + r"\s*$")
_COUNT = re.compile(r"\b(two|2|three|3|both|pair|couple)\b")
_ANY = re.compile(r"\bany" + _MODS + r"\s*$|\bany of " + _DET + _MODS + r"\s*$")
# What makes "any" negative: a negation earlier in its clause ("do not leave any mug", "there isn't any egg").
_NEGATION = re.compile(r"(\b(not|never|without|no|nor|dont|doesnt|isnt|arent|wont|cant|shouldnt)\b|n't\b)")
_CLAUSE_END = re.compile(r"[.;!?]|,\s*(but|then|and then)\b|\bthen\b")
# "all the apples and (all) the tomatoes": the second name is quantified as the first one is.
_AND = re.compile(r"^\s*(,\s*)?(and|&|as well as|plus|along with)(\s+(the|your))?\s*$")
_OR = re.compile(r"^\s*(,\s*)?(or|nor)(\s+(the|your|any))?\s*$")  # "no apples or tomatoes": neither
_SLICES = re.compile(r"^\s*(slices?|pieces?|wedges?|chunks?|halves)\b")
_SLICES_OF = re.compile(r"\b(slices?|pieces?|wedges?|chunks?|halves) of (the |an? )?$")
# Where things go, and where they come from, said right before a receptacle's name.
_DEST = re.compile(
    r"\b(in|into|on|onto|to|inside|inside of|on top of|in to|within|at)(\s+(the|a|an|your|my|any|one of the))?"
    + _MODS.replace("{0,2}", "{0,1}")
    + r"\s*$"
)
_SRC = re.compile(
    r"\b(from|out of|off|off of|away from|outside of|outside)(\s+(the|a|an|your|my|any))?"
    + _MODS.replace("{0,2}", "{0,1}")
    + r"\s*$"
)
# Verbs of taking things away, and of putting them somewhere: "remove every apple in the fridge" takes them out of
# the fridge, unless the text also says where they go ("... and put them on the counter").
_CLEAR = re.compile(r"\b(remove|clear|clean out|empty|rid)\b")
_PUT = re.compile(
    r"\b(put|place|set|move|bring|carry|leave|drop|store|return|stack|transfer|relocate|deposit|throw|toss)\b"
)
_OFF = re.compile(r"\b(off|unplug\w*|power(ed)? down)\b(?!\s+(of\s+)?((the|a|an|your|my)\s+)?<\d+>)")
_ON = re.compile(
    r"\b(on|lit|running|glowing|burning|left on|switched on|turned on)\b(?!\s+((the|a|an|your|my)\s+)?<)"
)
_CLOSE = re.compile(r"\b(close[sd]?|closing|shut|shuts|shutting)\b")
_TURN_ON = re.compile(
    r"\b(turn|switch|power)(s|ed|ing)?\s+on\b|\b(turn|switch)(s|ed|ing)?\s+(\S+\s+){1,6}?on\b"
)
_OPEN = re.compile(r"\b(open|opened|ajar|unlocked)\b")
# "make sure no plate is dirty": the state not yet changed, said of things none of which may stay so.
_UNDONE = {
    "heat": re.compile(r"\b(raw|uncooked|unheated|cold)\b"),
    "clean": re.compile(r"\b(dirty|unwashed|unclean|filthy|grimy|soiled|stained)\b"),
    "cool": re.compile(r"\b(warm|hot|uncooled|unchilled)\b"),
}
_NOTHING = re.compile(r"\b(nothing|none)\b")


_Role = tuple[int, frozenset[str] | set[str]]  # a role's name (its mention index) and the classes it may take


@dataclass(frozen=True)
class _Quant:
    """A name a quantifier reaches: its mention index and whether the quantifier is universal or negative."""

    index: int
    negative: bool


def _is_plural(m: Mention) -> bool:
    low = m.text.lower()
    return m.plural or low.endswith("s") or low.endswith(("men", "ves", "ice"))


def _skeleton(text: str, ms: list[Mention]) -> tuple[str, list[int]]:
    """The text in lower case with each name replaced by ``<i>``, and where each ``<i>`` starts."""
    low = "".join(c if len(c.lower()) != 1 else c.lower() for c in text).replace("\u2019", "'")
    out, at, pos = [], 0, []
    for i, m in enumerate(ms):
        out.append(low[at : m.start])
        pos.append(sum(len(s) for s in out))
        out.append(f"<{i}>")
        at = m.end
    out.append(low[at:])
    return "".join(out), pos


def _quantifiers(skel: str, pos: list[int], ms: list[Mention]) -> list[_Quant | None]:
    """Which names a quantifier reaches, and which one."""
    out: list[_Quant | None] = []
    counted = bool(_COUNT.search(_unnamed(skel)))
    for i, m in enumerate(ms):
        start = pos[i - 1] + len(f"<{i - 1}>") if i else 0
        before = skel[start : pos[i]]
        after = skel[pos[i] + len(f"<{i}>") :]
        q: _Quant | None = None
        if _NO.search(before):
            q = _Quant(i, True)
        elif _EVERY.search(before) and not (counted and _EACH.search(before)):
            q = _Quant(i, False)
        elif _ALL.search(before) and (_is_plural(m) or _SLICES.match(after)):
            q = _Quant(i, False)
        else:
            hit = _ANY.search(before)
            if hit is not None:
                clause = _CLAUSE_END.split(skel[: start + hit.start()])[-1]
                if _NEGATION.search(clause):
                    q = _Quant(i, True)
        prev = out[i - 1] if i else None
        if q is None and prev is not None and (_AND.match(before) or (prev.negative and _OR.match(before))):
            q = _Quant(i, prev.negative)
        out.append(q)
    return out


def _choose(m: Mention, allowed: frozenset[str] | set[str], others: list[str]) -> list[tuple[str, float]]:
    """The classes the name may mean in its role, best first with their shares: the name's usual reading unless
    the other things named favour another one (as the model's readings choose)."""
    cands = [c for c in m.classes if c in allowed]
    if len(cands) < 2:
        return [(c, 1.0) for c in cands]
    ranked = best_reading(cands, [o for o in others if o not in cands])
    evidence = dict(best_reading(cands, others, prior=False))
    top = max(cands, key=lambda c: evidence[c])
    first = top if evidence[top] >= 1.5 * evidence[cands[0]] else cands[0]
    # the usual reading first with the largest share, the others after it in the rooms' order
    shares = sorted((p for _, p in ranked), reverse=True)
    order = [first] + [c for c, _ in ranked if c != first]
    return list(zip(order, shares, strict=True))


def _refuse(text: str, why: str) -> UserError:
    return UserError(
        f"cannot read the universal task in {text.strip()!r}: {why}",
        f"say it in one of the forms read, e.g. {_FORMS}",
    )


def read_universal(text: str, ms: list[Mention]) -> list[Reading] | None:
    """The readings of a universal or negative description, best first; None if no quantifier reaches a name (the
    model reads it); ``UserError`` if one does but the description is none of the families read."""
    skel, pos = _skeleton(text, ms)
    quants = _quantifiers(skel, pos, ms)
    qs = [q for q in quants if q is not None]
    if not qs:
        if _NOTHING.search(skel) and re.search(r"\b(nothing|none)\b[^.;]*\b(in|on|inside)\b", skel):
            if not any(m.cls in PICKUPABLE for m in ms):
                raise _refuse(text, "it says nothing may be left somewhere but not what kind of thing")
        return None
    if len({q.negative for q in qs}) > 1:
        raise _refuse(text, "it mixes 'every' and 'no'")
    negative = qs[0].negative
    names = [m.cls for m in ms]
    unnamed = _unnamed(skel)
    for q in qs:
        after = skel[pos[q.index] + len(f"<{q.index}>") :]
        before = skel[: pos[q.index]]
        if _SLICES.match(after) or _SLICES_OF.search(before):
            raise _refuse(text, "slices are not read in a universal task")

    def others(i: int) -> list[str]:
        return [c for j, c in enumerate(names) if j != i]

    def reads(task: str, roles: dict[str, _Role]) -> list[Reading]:
        chosen = {k: _choose(ms[i], allowed, others(i)) for k, (i, allowed) in roles.items()}
        if any(not v for v in chosen.values()):
            return []
        best = {k: v[0][0] for k, v in chosen.items()}
        conf = _CONFIDENCE
        for v in chosen.values():
            conf *= v[0][1]
        out = [Reading(task, _params(best), conf)]
        for k, v in chosen.items():
            for c, p in v[1:]:
                out.append(Reading(task, _params({**best, k: c}), _CONFIDENCE * p))
        return out

    # 1. things turned off: "turn off all the lamps", "make sure no lamp is on"
    lamp_like = [q for q in qs if set(ms[q.index].classes) & TOGGLES]
    off_said = bool(_OFF.search(skel)) if not negative else bool(_ON.search(skel))
    if lamp_like and off_said and len(qs) == 1:
        r = reads("turn_off_all", {"toggle_target": (lamp_like[0].index, TOGGLES)})
        if r:
            return r
    if lamp_like and not negative and _TURN_ON.search(skel) and not off_said:
        raise _refuse(text, "turning every one on is not a goal read")
    # 2. things closed: "close all the cabinets", "make sure no drawer is open"
    openable = [q for q in qs if set(ms[q.index].classes) & OPENABLE_RECEPTACLES]
    close_said = bool(_OPEN.search(unnamed)) if negative else bool(_CLOSE.search(unnamed))
    if openable and close_said and len(qs) == 1:
        r = reads("close_all_recep", {"parent_target": (openable[0].index, OPENABLE_RECEPTACLES)})
        if r:
            return r
    if openable and not negative and _OPEN.search(unnamed) and not close_said and len(qs) == 1:
        raise _refuse(text, "opening every one is not a goal read")
    things = [q for q in qs if ms[q.index].cls in PICKUPABLE]
    if not things:
        raise _refuse(
            text, "the quantifier reaches a place or appliance, not the things to move, close or turn off"
        )
    thing_idx = {q.index for q in things}
    places = [
        j
        for j, m in enumerate(ms)
        if j not in thing_idx and (m.cls in RECEPTACLES or set(m.classes) & RECEPTACLES)
    ]
    verbs = set(_templates()["verb_words"])
    # a place named by the act of putting there ("throw away every apple") is where they go
    dests = [
        j for j in places if _DEST.search(_before(skel, pos, j)) or set(ms[j].text.lower().split()) & verbs
    ]
    srcs = [j for j in places if _SRC.search(_before(skel, pos, j))]
    changes = _changes(skel, unnamed, ms, negative)
    if negative:
        # 3. none of them somewhere: "make sure there is no apple in the sink", "leave no mug on the table"
        if len({ms[q.index].cls for q in things}) > 1:
            raise _refuse(text, "it keeps two kinds of thing out of a place; say one")
        where = (dests + srcs + places)[:1]
        if where:
            return reads(
                "remove_all_from_recep",
                {"object_target": (things[0].index, PICKUPABLE), "parent_target": (where[0], RECEPTACLES)},
            ) or _raise(_refuse(text, "its place cannot hold such a thing"))
        # 4. none of them left unchanged: "make sure no plate is dirty"
        if len(changes) == 1:
            return _change_readings(text, ms, changes.pop(), things, reads)
        raise _refuse(text, "it says no such thing may be, but not where or in what state")
    removing = bool(_CLEAR.search(unnamed)) and not _PUT.search(unnamed)
    where = srcs[:1] or ([j for j in places if quants[j] is None][:1] if removing else [])
    if where and (removing or not [j for j in dests if j not in srcs]):
        # 5. every one taken out: "take every mug out of the cabinet", "remove all the cups on the table"
        if len({ms[q.index].cls for q in things}) > 1:
            raise _refuse(text, "it takes two kinds of thing out of a place; say one")
        return reads(
            "remove_all_from_recep",
            {"object_target": (things[0].index, PICKUPABLE), "parent_target": (where[0], RECEPTACLES)},
        )
    dest_set = {ms[j].cls for j in dests if j not in srcs}
    if changes:
        # 6. every one changed: "cook every potato", "wash all the plates in the sink"
        if len(changes) > 1:
            raise _refuse(text, "two state changes for every one is not a goal read")
        kind = next(iter(changes))
        if dest_set - _APPLIANCES[kind]:
            raise _refuse(text, "a state change and a place for every one is not a goal read")
        return _change_readings(text, ms, kind, things, reads)
    pure_dests = [j for j in dests if j not in srcs]
    if pure_dests:
        # 7. every one put somewhere: "put every egg in the fridge", "put all the apples and every tomato..."
        if len({ms[j].cls for j in pure_dests}) > 1:
            raise _refuse(text, "it names two places for them; a universal task has one")
        if any(quants[j] is not None for j in pure_dests):
            raise _refuse(text, "'every' over the places is not read, only over the things moved")
        kinds = list(dict.fromkeys(ms[q.index].cls for q in things))
        dest = (pure_dests[0], RECEPTACLES)
        if len(kinds) == 1:
            return reads(
                "put_all_in_recep", {"object_target": (things[0].index, PICKUPABLE), "parent_target": dest}
            )
        if len(kinds) == 2:
            second = next(q for q in things if ms[q.index].cls != kinds[0])
            return reads(
                "put_all_two_in_recep",
                {
                    "object_target": (things[0].index, PICKUPABLE),
                    "object2_target": (second.index, PICKUPABLE),
                    "parent_target": dest,
                },
            )
        raise _refuse(text, "more than two kinds of thing at once is not read")
    raise _refuse(text, "it says what every one is but not where it goes or what is done to it")


def _raise(e: UserError) -> list[Reading]:
    raise e


def _before(skel: str, pos: list[int], j: int) -> str:
    """The text between name ``j`` and the name before it."""
    start = skel.rfind(">", 0, pos[j]) + 1
    return skel[start : pos[j]]


def _unnamed(skel: str) -> str:
    return re.sub(r"<\d+>", " ", skel)


def _changes(skel: str, unnamed: str, ms: list[Mention], negative: bool) -> set[str]:
    """The state changes the text asks of the quantified things: said by a cue word outside the names, or, for
    heating, by the microwave's name used as the verb ("microwave every potato"); with "no", by the state not yet
    changed ("no plate is dirty")."""
    if negative:
        return {k for k, r in _UNDONE.items() if r.search(unnamed)}
    said = {k for k, r in STATE_WORDS.items() if r.search(unnamed)}
    for i, m in enumerate(ms):
        if m.cls == "Microwave" and re.search(
            rf"(^|[.;!?,]\s*|\b(please|then|and|to)\s+)<{i}>\s+(every|each|all|them|it)\b", skel
        ):
            said.add("heat")
    return said


def _change_readings(
    text: str,
    ms: list[Mention],
    kind: str,
    things: list[_Quant],
    reads: Callable[[str, dict[str, _Role]], list[Reading]],
) -> list[Reading]:
    """The reading of "every one changed" (``kind``: heat, cool or clean)."""
    if len({ms[q.index].cls for q in things}) > 1:
        raise _refuse(text, "a state change of two kinds of thing at once is not read")
    r = reads(_CHANGE_TYPE[kind], {"object_target": (things[0].index, _CHANGEABLE[kind])})
    if not r:
        raise _refuse(text, f"that thing cannot be made {_CHANGED[kind]}")
    return r


@functools.cache
def names_for(cls: str) -> tuple[str, ...]:
    """The names of ``cls`` that, singular and plural, the lexicon reads as ``cls`` alone (so a description written
    with them is read back as that class), less those that say an act ("throw it away")."""
    out = []
    verbs = set(_templates()["verb_words"])
    for name in NAMES.get(cls, ()):
        ok = not set(name.split()) & verbs
        for form in (name, plural(name)):
            ms = find_mentions(form)
            if len(ms) != 1 or ms[0].classes != (cls,) or ms[0].text != form:
                ok = False
        if ok:
            out.append(name)
    return tuple(out)


def describe(task_type: str, params: TaskParams, rng: random.Random) -> str:
    """An English description of a universal task (one of ``UNIVERSAL_TYPES``), in one of a few phrasings chosen
    with ``rng``; ``read_universal`` (and so ``egoagent parse``) reads it back as ``task_type`` and ``params``.
    ``UserError`` if the task type is not one of them, a parameter it needs is missing, or a class has no name
    the lexicon reads as that class alone."""
    data = _templates()
    if task_type not in data["templates"]:
        raise UserError(
            f"no descriptions of task type {task_type!r}", f"choose one of {', '.join(UNIVERSAL_TYPES)}"
        )
    fields: dict[str, str] = {}
    for key, attr in (
        ("o", "object_target"),
        ("o2", "object2_target"),
        ("p", "parent_target"),
        ("t", "toggle_target"),
    ):
        cls = getattr(params, attr)
        if cls is None:
            continue
        names = names_for(cls)
        if not names:
            raise UserError(
                f"the lexicon has no name that reads as {cls} alone", "give the class an unambiguous name"
            )
        name = rng.choice(names)
        fields[key], fields[key + "s"] = name, plural(name)
    on = params.parent_target in data["on_receptacles"]
    fields["in"], fields["out"] = ("on", "off") if on else ("in", "out of")
    options = [t for t in data["templates"][task_type] if all(f in fields for f in _placeholders(t))]
    if not options:
        raise UserError(f"task type {task_type} needs {', '.join(REQUIRED_PARAMS[task_type])}")
    return rng.choice(options).format(**fields)


def role_classes(task_type: str) -> dict[str, frozenset[str]]:
    """The classes each parameter of a universal task type may take, as ``read_universal`` reads them and
    ``describe`` writes them (a receptacle that cannot hold the object is the caller's to leave out: ``fits``)."""
    kind = {v: k for k, v in _CHANGE_TYPE.items()}.get(task_type)
    if kind is not None:
        return {"object_target": frozenset(_CHANGEABLE[kind])}
    if task_type == "close_all_recep":
        return {"parent_target": OPENABLE_RECEPTACLES}
    if task_type == "turn_off_all":
        return {"toggle_target": TOGGLES}
    if task_type not in UNIVERSAL_TASK_TYPES:
        raise UserError(
            f"{task_type!r} is no universal task type", f"choose one of {', '.join(UNIVERSAL_TYPES)}"
        )
    out = {"object_target": PICKUPABLE, "parent_target": RECEPTACLES}
    if task_type == "put_all_two_in_recep":
        out["object2_target"] = PICKUPABLE
    return out


def _placeholders(template: str) -> list[str]:
    return re.findall(r"\{(\w+)\}", template)


def _params(roles: dict[str, str]) -> TaskParams:
    """Task parameters from role -> class (``object_target``, ``parent_target``, ...)."""
    return TaskParams(
        object_target=roles.get("object_target"),
        parent_target=roles.get("parent_target"),
        toggle_target=roles.get("toggle_target"),
        object2_target=roles.get("object2_target"),
    )
